# penumbra_ui: the Qt Widgets workspace (main window, 3D view, slice docks, transfer-function
# editor, render parameters, base map, survey readout, SEG-Y import wizard).
add_library(penumbra_ui STATIC
  include/penumbra/ui/Application.h
  include/penumbra/ui/DemoSurvey.h
  include/penumbra/ui/ImageFiles.h
  include/penumbra/ui/MainWindow.h
  include/penumbra/ui/ProjectBridge.h
  include/penumbra/ui/RenderScene.h
  include/penumbra/ui/SurveySession.h
  src/Application.cpp
  src/Commands.h
  src/Commands.cpp
  src/DemoSurvey.cpp
  src/Docks.h
  src/Docks.cpp
  src/ImageFiles.cpp
  src/HorizonsDock.h
  src/HorizonsDock.cpp
  src/ProjectBridge.cpp
  src/ImportWizard.h
  src/ImportWizard.cpp
  src/MainWindow.cpp
  src/RenderScene.cpp
  src/RenderService.h
  src/RenderService.cpp
  src/SliceDock.h
  src/SliceDock.cpp
  src/SliceView.h
  src/SliceView.cpp
  src/SurveySession.cpp
  src/TransferFunctionEditor.h
  src/TransferFunctionEditor.cpp
  src/View3D.h
  src/View3D.cpp)
add_library(Penumbra::ui ALIAS penumbra_ui)
set_target_properties(penumbra_ui PROPERTIES AUTOMOC ON)
target_include_directories(penumbra_ui
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(penumbra_ui
  PUBLIC Penumbra::seismic Penumbra::tf Penumbra::horizons Penumbra::project Penumbra::renderer Qt6::Widgets Qt6::OpenGLWidgets
  PRIVATE Penumbra::synthetic Penumbra::survey Penumbra::OpenImageIO Penumbra::GeographicLib PROJ::proj
          Qt6::OpenGL VTK::CommonCore)
# The About box names segyio's version, which its headers do not carry: ask the package.
execute_process(COMMAND dpkg-query -W -f=${Version} libsegyio-dev OUTPUT_VARIABLE PENUMBRA_SEGYIO_VERSION
                ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT PENUMBRA_SEGYIO_VERSION)
  set(PENUMBRA_SEGYIO_VERSION "unknown")
endif()
target_compile_definitions(penumbra_ui PRIVATE PENUMBRA_SEGYIO_VERSION="${PENUMBRA_SEGYIO_VERSION}")
penumbra_target_defaults(penumbra_ui)
