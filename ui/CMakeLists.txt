# penumbra_ui: the Qt Widgets workspace (main window, docks, slice views, later the 3D view).
add_library(penumbra_ui STATIC
  include/penumbra/ui/Application.h
  include/penumbra/ui/MainWindow.h
  include/penumbra/ui/SurveySession.h
  include/penumbra/ui/DemoSurvey.h
  include/penumbra/ui/ImageFiles.h
  include/penumbra/ui/RenderScene.h
  src/Application.cpp
  src/DemoSurvey.cpp
  src/ImageFiles.cpp
  src/RenderScene.cpp
  src/MainWindow.cpp
  src/SurveySession.cpp
  src/SliceView.h
  src/SliceView.cpp
  src/SliceDock.h
  src/SliceDock.cpp)
add_library(Penumbra::ui ALIAS penumbra_ui)
set_target_properties(penumbra_ui PROPERTIES AUTOMOC ON)
target_include_directories(penumbra_ui
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(penumbra_ui
  PUBLIC Penumbra::seismic Penumbra::tf Penumbra::renderer Qt6::Widgets
  PRIVATE Penumbra::synthetic Qt6::OpenGLWidgets Penumbra::OpenImageIO)
penumbra_target_defaults(penumbra_ui)
