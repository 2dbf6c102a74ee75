# Qt Test GUI tests (label gui). Widget tests use the offscreen platform; the GL test needs a
# display (scripts/test runs ctest under xvfb-run).
penumbra_add_qt_test(gui_main_window test_main_window.cpp LIBS Penumbra::ui Penumbra::synthetic)
target_include_directories(gui_main_window PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)

penumbra_add_qt_test(gui_workspace test_workspace.cpp TIMEOUT 600
  LIBS Penumbra::ui Penumbra::synthetic Penumbra::survey Penumbra::GeographicLib)
target_include_directories(gui_workspace PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)

penumbra_add_qt_test(gui_view3d_gl test_view3d_gl.cpp GL LIBS Penumbra::ui Penumbra::synthetic)
target_include_directories(gui_view3d_gl PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)

penumbra_add_qt_test(gui_interpretation test_interpretation.cpp TIMEOUT 600
  LIBS Penumbra::ui Penumbra::synthetic Penumbra::project nlohmann_json::nlohmann_json)
target_include_directories(gui_interpretation PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)

penumbra_add_qt_test(gui_daily_use test_daily_use.cpp TIMEOUT 300 LIBS Penumbra::ui Penumbra::synthetic
  Penumbra::attributes)
target_include_directories(gui_daily_use PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)

penumbra_add_qt_test(gui_section_views test_section_views.cpp TIMEOUT 300
  LIBS Penumbra::ui Penumbra::synthetic)
target_include_directories(gui_section_views PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)

penumbra_add_qt_test(gui_view_controls test_view_controls.cpp TIMEOUT 300
  LIBS Penumbra::ui Penumbra::synthetic)
target_include_directories(gui_view_controls PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)

penumbra_add_qt_test(gui_reopen test_reopen.cpp TIMEOUT 300
  LIBS Penumbra::ui Penumbra::synthetic Penumbra::project)
target_include_directories(gui_reopen PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)
# Its own Xvfb and openbox (a window manager maximises after mapping): GL, so not offscreen.
penumbra_add_qt_test(gui_reopen_wm test_reopen_wm.cpp GL TIMEOUT 300
  LIBS Penumbra::ui Penumbra::synthetic Penumbra::project)
target_include_directories(gui_reopen_wm PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)
set_tests_properties(gui_reopen_wm PROPERTIES SKIP_RETURN_CODE 77)

penumbra_add_qt_test(gui_render_project test_render_project.cpp TIMEOUT 300
  LIBS Penumbra::ui Penumbra::synthetic)
target_include_directories(gui_render_project PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)
target_compile_definitions(gui_render_project PRIVATE PENUMBRA_CLI_PATH="$<TARGET_FILE:penumbra-cli>")
add_dependencies(gui_render_project penumbra-cli)

penumbra_add_qt_test(gui_do_view test_do_view.cpp TIMEOUT 300
  LIBS Penumbra::ui Penumbra::synthetic)

# The suite module loaded as a plugin by a host of the test's own (it links the session's
# models only, to read the survey position).
penumbra_add_qt_test(gui_suite_module test_suite_module.cpp TIMEOUT 300
  LIBS Penumbra::ui_models Penumbra::synthetic Qt6::Widgets)
target_compile_definitions(gui_suite_module PRIVATE
  PENUMBRA_CLI_PATH="$<TARGET_FILE:penumbra-cli>"
  PENUMBRA_SUITE_PLUGIN_PATH="$<TARGET_FILE:penumbra_suite_plugin>")
add_dependencies(gui_suite_module penumbra-cli penumbra_suite_plugin)
