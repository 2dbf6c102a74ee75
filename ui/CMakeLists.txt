# The Qt workspace, in two libraries:
#   penumbra_ui_models: the session (what the workspace shows and edits), the project controller
#     (open, save, recover, lock, autosave), the item models, the undo commands and the job runner
#     (background work). Qt Core and Gui only, no widgets: tested headless.
#   penumbra_ui: the widgets: main window, 3D and slice views, docks, dialogs, the render service.
#   penumbra_widgets (Penumbra::Widgets, the SDK's widget library, docs/sdk.md): the three above
#     as one shared object with only include/penumbra/ui's API (PENUMBRA_WIDGETS_EXPORT) visible.
#     The application and the tests link the static libraries; hosts and the plugin link this.
# src/ is split by role: models/, commands/, jobs/, views/, docks/, dialogs/, workspace/, and
# widgets/ (the SDK's SectionView, TransferFunctionEditor and HorizonTools).
# include/penumbra/ui holds the installed headers and nothing else.
add_library(penumbra_widgets SHARED src/widgets/WidgetsLibrary.cpp)
add_library(Penumbra::Widgets ALIAS penumbra_widgets)
include(GenerateExportHeader)
generate_export_header(penumbra_widgets BASE_NAME PENUMBRA_WIDGETS
  EXPORT_FILE_NAME ${CMAKE_CURRENT_BINARY_DIR}/generated/penumbra/ui/Export.h)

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
         $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(penumbra_ui_models
  PUBLIC Penumbra::scene Penumbra::seismic Penumbra::tf Penumbra::horizons Penumbra::project
         Penumbra::renderer Qt6::Gui
  PRIVATE Penumbra::survey Penumbra::store)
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
  src/workspace/Application.h
  src/workspace/MainWindow.h
  src/workspace/Application.cpp
  src/workspace/Workspace.h
  src/workspace/Workspace.cpp
  include/penumbra/ui/SuiteModule.h
  include/penumbra/ui/PenumbraModule.h
  src/workspace/PenumbraModule.cpp
  src/views/SliceView.h
  src/views/SliceView.cpp
  src/views/SectionPainting.h
  src/views/SectionPainting.cpp
  src/views/LineView.h
  src/views/LineView.cpp
  src/docks/DockBody.h
  src/docks/SessionDock.h
  src/docks/DockWheelGuard.h
  src/docks/DockWheelGuard.cpp
  src/docks/Docks.h
  src/docks/LightDial.h
  src/docks/LightDial.cpp
  src/docks/Docks.cpp
  src/docks/HorizonsDock.h
  src/docks/HorizonsDock.cpp
  src/docks/SectionDisplayDock.h
  src/docks/SectionDisplayDock.cpp
  src/docks/SliceDock.h
  src/docks/SliceDock.cpp
  src/docks/LineDock.h
  src/docks/LineDock.cpp
  src/docks/TransferFunctionDock.h
  src/docks/TransferFunctionDock.cpp
  src/dialogs/ImportWizard.h
  src/dialogs/ImportWizard.cpp
  src/dialogs/AttributeDialog.h
  src/dialogs/AttributeDialog.cpp
  src/dialogs/ModalJob.h
  src/dialogs/ModalJob.cpp
  include/penumbra/ui/SectionView.h
  include/penumbra/ui/TransferFunctionEditor.h
  include/penumbra/ui/HorizonTools.h
  src/widgets/EmbeddedDock.h
  src/widgets/SectionView.cpp
  src/widgets/TransferFunctionEditor.cpp
  src/widgets/HorizonTools.cpp)
add_library(Penumbra::ui ALIAS penumbra_ui)
set_target_properties(penumbra_ui PROPERTIES AUTOMOC ON)
target_include_directories(penumbra_ui
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(penumbra_ui
  PUBLIC Penumbra::ui_models Penumbra::ui_view3d Qt6::Widgets Qt6::OpenGLWidgets
  PRIVATE Penumbra::attributes Penumbra::horizons_vtp Penumbra::synthetic Penumbra::survey Penumbra::GeographicLib PROJ::proj Qt6::OpenGL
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

# Penumbra::Widgets: the static libraries above linked whole into the shared object, hidden but
# for the exported API. What they link in turn (the modules, the renderer, VTK, PROJ) comes as
# plain archives; Penumbra::Data and Render are its public dependencies.
set(_widgets_libs penumbra_ui_models penumbra_ui_view3d penumbra_ui)
penumbra_link_archives_whole(penumbra_widgets ${_widgets_libs})
target_link_libraries(penumbra_widgets PUBLIC Penumbra::Data Qt6::Widgets Qt6::OpenGLWidgets
  PRIVATE ${_widgets_libs})
target_include_directories(penumbra_widgets PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(penumbra_widgets PROPERTIES OUTPUT_NAME penumbra-widgets EXPORT_NAME Widgets
  VERSION ${PENUMBRA_SDK_VERSION} SOVERSION ${PENUMBRA_SDK_SOVERSION}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON INSTALL_RPATH "$ORIGIN")
target_compile_definitions(penumbra_widgets PRIVATE PENUMBRA_WIDGETS_VERSION="${PENUMBRA_SDK_VERSION}")
penumbra_target_defaults(penumbra_widgets)
install(TARGETS penumbra_widgets EXPORT PenumbraWidgetsTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT development)
install(DIRECTORY include/penumbra ${CMAKE_CURRENT_BINARY_DIR}/generated/penumbra
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
install(EXPORT PenumbraWidgetsTargets NAMESPACE Penumbra:: COMPONENT development
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Penumbra)

# The suite module as a Qt plugin (SuiteModule.h): a PenumbraModule of the shared Penumbra::Widgets,
# loaded by a host with QPluginLoader. In lib/penumbra/plugins/ of the install tree.
add_library(penumbra_suite_plugin MODULE plugin/PenumbraPlugin.cpp)
set_target_properties(penumbra_suite_plugin PROPERTIES AUTOMOC ON OUTPUT_NAME penumbra-suite
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/penumbra/plugins INSTALL_RPATH "$ORIGIN/../..")
target_link_libraries(penumbra_suite_plugin PRIVATE Penumbra::Widgets)
penumbra_target_defaults(penumbra_suite_plugin)
install(TARGETS penumbra_suite_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/penumbra/plugins)
