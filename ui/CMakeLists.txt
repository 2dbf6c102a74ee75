# The Qt workspace, in two libraries:
#   penumbra_ui_models: the session (what the workspace shows and edits), the project controller
#     (open, save, recover, lock, autosave), the item models, the undo commands and the job runner
#     (background work). Qt Core and Gui only, no widgets: tested headless.
#   penumbra_ui: the widgets: main window, 3D and slice views, docks, dialogs, the render service.
# src/ is split by role: models/, commands/, jobs/, views/, docks/, dialogs/, workspace/.
add_library(penumbra_ui_models STATIC
  include/penumbra/ui/ProjectBridge.h
  include/penumbra/ui/SurveySession.h
  src/models/SurveySession.cpp
  src/models/ProjectBridge.cpp
  src/models/AxisTicks.h
  src/models/HorizonListModel.h
  src/models/HorizonListModel.cpp
  src/models/OpacityPointsModel.h
  src/models/OpacityPointsModel.cpp
  src/models/HorizonPicking.h
  src/models/HorizonTracking.h
  src/models/HorizonTracking.cpp
  src/models/HorizonPicking.cpp
  src/models/ProjectController.h
  src/models/ProjectController.cpp
  src/commands/Commands.h
  src/commands/Commands.cpp
  src/jobs/JobRunner.h
  src/jobs/JobRunner.cpp)
add_library(Penumbra::ui_models ALIAS penumbra_ui_models)
set_target_properties(penumbra_ui_models PROPERTIES AUTOMOC ON)
target_include_directories(penumbra_ui_models
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(penumbra_ui_models
  PUBLIC Penumbra::scene Penumbra::seismic Penumbra::tf Penumbra::horizons Penumbra::project
         Penumbra::renderer Qt6::Gui
  PRIVATE Penumbra::survey)
penumbra_target_defaults(penumbra_ui_models)

# The 3D view and its render service alone: Qt Widgets and OpenGL, the models and the renderer,
# no VTK, GeographicLib or PROJ of its own, so that a small program can run the real View3D on
# the GPU machine with only Qt's xcb runtime carried (tests/gpu/gpu_view3d.cpp).
add_library(penumbra_ui_view3d STATIC
  src/workspace/RenderService.h
  src/workspace/RenderService.cpp
  src/views/View3D.h
  src/views/View3D.cpp
  include/penumbra/ui/DoView.h
  src/views/DoView.cpp)
add_library(Penumbra::ui_view3d ALIAS penumbra_ui_view3d)
set_target_properties(penumbra_ui_view3d PROPERTIES AUTOMOC ON)
target_include_directories(penumbra_ui_view3d PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(penumbra_ui_view3d
  PUBLIC Penumbra::ui_models Qt6::Widgets Qt6::OpenGLWidgets PRIVATE Qt6::OpenGL)
penumbra_target_defaults(penumbra_ui_view3d)

add_library(penumbra_ui STATIC
  include/penumbra/ui/Application.h
  include/penumbra/ui/MainWindow.h
  src/workspace/Application.cpp
  src/workspace/Workspace.h
  src/workspace/Workspace.cpp
  include/penumbra/ui/SuiteModule.h
  include/penumbra/ui/PenumbraModule.h
  src/workspace/PenumbraModule.cpp
  src/views/SliceView.h
  src/views/SliceView.cpp
  src/docks/DockBody.h
  src/docks/SessionDock.h
  src/docks/DockWheelGuard.h
  src/docks/DockWheelGuard.cpp
  src/docks/Docks.h
  src/docks/Docks.cpp
  src/docks/HorizonsDock.h
  src/docks/HorizonsDock.cpp
  src/docks/SectionDisplayDock.h
  src/docks/SectionDisplayDock.cpp
  src/docks/SliceDock.h
  src/docks/SliceDock.cpp
  src/docks/TransferFunctionEditor.h
  src/docks/TransferFunctionEditor.cpp
  src/dialogs/ImportWizard.h
  src/dialogs/ImportWizard.cpp)
add_library(Penumbra::ui ALIAS penumbra_ui)
set_target_properties(penumbra_ui PROPERTIES AUTOMOC ON)
target_include_directories(penumbra_ui
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(penumbra_ui
  PUBLIC Penumbra::ui_models Penumbra::ui_view3d Qt6::Widgets Qt6::OpenGLWidgets
  PRIVATE Penumbra::horizons_vtp Penumbra::synthetic Penumbra::survey Penumbra::GeographicLib PROJ::proj Qt6::OpenGL
          VTK::CommonCore)
# The About box names segyio's version, which its headers do not carry: ask the package.
execute_process(COMMAND dpkg-query -W -f=${Version} libsegyio-dev OUTPUT_VARIABLE PENUMBRA_SEGYIO_VERSION
                ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT PENUMBRA_SEGYIO_VERSION)
  set(PENUMBRA_SEGYIO_VERSION "unknown")
endif()
target_compile_definitions(penumbra_ui PRIVATE PENUMBRA_SEGYIO_VERSION="${PENUMBRA_SEGYIO_VERSION}")
penumbra_target_defaults(penumbra_ui)

# The models alone, without a window (QAbstractItemModelTester).
penumbra_add_qt_test(ui_models tests/test_models.cpp LIBS Penumbra::ui_models Penumbra::synthetic)
# The project lifecycle without a window (a fake workspace, a fake clock).
penumbra_add_qt_test(ui_project_controller tests/test_project_controller.cpp LIBS Penumbra::ui_models Penumbra::synthetic)
# The job runner: delivery on the GUI thread, errors, cancel, replace, quitting mid-job.
penumbra_add_qt_test(ui_jobs tests/test_jobs.cpp LIBS Penumbra::ui_models)

# The suite module as a Qt plugin (SuiteModule.h): the workspace's libraries linked in, loaded by
# a host with QPluginLoader. In lib/penumbra/plugins/ of the install tree.
add_library(penumbra_suite_plugin MODULE plugin/PenumbraPlugin.cpp)
set_target_properties(penumbra_suite_plugin PROPERTIES AUTOMOC ON OUTPUT_NAME penumbra-suite
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/penumbra/plugins)
target_link_libraries(penumbra_suite_plugin PRIVATE Penumbra::ui)
penumbra_target_defaults(penumbra_suite_plugin)
install(TARGETS penumbra_suite_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/penumbra/plugins)
# Its interface, header only (Qt and the renderer's Backends.h), for hosts that load it.
install(FILES include/penumbra/ui/SuiteModule.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/penumbra/ui
  COMPONENT development)

