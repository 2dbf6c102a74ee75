penumbra_add_qt_test(gui_main_window test_main_window.cpp LIBS Penumbra::ui Penumbra::synthetic)
target_include_directories(gui_main_window PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)
