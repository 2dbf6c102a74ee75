# A host that is not Penumbra (issue "A suite module a host application can embed", part 3): a
# separate project, configured against an installed Penumbra (CMAKE_PREFIX_PATH=<prefix>), never
# against its build tree. tests/sdk/HostAgainstInstall.cmake installs, configures, builds and runs
# it as the ctest test sdk_host.
cmake_minimum_required(VERSION 3.25)
project(PenumbraSdkHost LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Penumbra 0.2 REQUIRED COMPONENTS Render Data Widgets)

# Penumbra::Render alone: no Qt on this program's link line.
add_executable(render_only render_only.cpp)
target_link_libraries(render_only PRIVATE Penumbra::Render)

# Penumbra::Data and Render: a project's scene, rendered as the CLI renders it.
add_executable(data_host data_host.cpp)
target_link_libraries(data_host PRIVATE Penumbra::Data)

find_package(Qt6 REQUIRED COMPONENTS Widgets Test)
# Penumbra::Widgets: the DO view, a section view, the transfer-function editor and the horizon
# tools in a host's own layout, on one session.
add_executable(widgets_host widgets_host.cpp)
set_target_properties(widgets_host PROPERTIES AUTOMOC ON)
target_link_libraries(widgets_host PRIVATE Penumbra::Widgets Qt6::Test)

# A Qt host that loads the installed suite module plugin: Qt and SuiteModule.h, nothing else.
get_filename_component(PENUMBRA_PREFIX "${Penumbra_DIR}/../../.." ABSOLUTE)
add_executable(plugin_host plugin_host.cpp)
target_include_directories(plugin_host PRIVATE ${PENUMBRA_PREFIX}/include)
# SuiteModule.h includes the renderer's Backends.h (header only for this host: no link).
target_include_directories(plugin_host PRIVATE $<TARGET_PROPERTY:Penumbra::Render,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(plugin_host PRIVATE GLM_ENABLE_EXPERIMENTAL)
target_link_libraries(plugin_host PRIVATE Qt6::Widgets Qt6::Test)

enable_testing()
add_test(NAME render_only COMMAND render_only)
set(PENUMBRA_SDK_PROJECT "" CACHE FILEPATH "A project for plugin_host to open")
set(PENUMBRA_SDK_PLUGIN_PROJECT "" CACHE FILEPATH "A copy of it for plugin_host, which moves a slice")
add_test(NAME plugin_host COMMAND plugin_host
  ${PENUMBRA_PREFIX}/lib/penumbra/plugins/libpenumbra-suite.so ${PENUMBRA_SDK_PLUGIN_PROJECT})
set_tests_properties(plugin_host PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
add_test(NAME widgets_host COMMAND widgets_host)
set_tests_properties(widgets_host PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
set(PENUMBRA_SDK_PROJECT_IMAGE "" CACHE FILEPATH "penumbra-cli render --project's image of it, 320 × 240")
add_test(NAME data_host COMMAND data_host ${PENUMBRA_SDK_PROJECT} ${PENUMBRA_SDK_PROJECT_IMAGE} 320 240)
