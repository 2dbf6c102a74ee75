# The command line (penumbra_cli: the headless commands, Qt Core only), the desktop application
# `penumbra` (the workspace, and the same commands as `penumbra <command>`), and `penumbra-cli`
# (the commands alone, without the GUI libraries).
add_library(penumbra_cli STATIC
  src/cli/Cli.h
  src/cli/CliCommon.cpp
  src/cli/CliSynth.cpp
  src/cli/CliRender.cpp
  src/cli/CliSegy.cpp
  src/cli/CliTrack.cpp
  src/cli/CliProject.cpp
  src/cli/CliAttribute.cpp
  src/cli/CliGrid.cpp)
target_compile_definitions(penumbra_cli PUBLIC PENUMBRA_VERSION="${PROJECT_VERSION}")
target_include_directories(penumbra_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(penumbra_cli
  PUBLIC Qt6::Core
  PRIVATE Penumbra::attributes Penumbra::scene Penumbra::project Penumbra::horizons Penumbra::synthetic Penumbra::seismic
          Penumbra::tf Penumbra::renderer Penumbra::survey nlohmann_json::nlohmann_json)
penumbra_target_defaults(penumbra_cli)

add_executable(penumbra src/main.cpp ${PENUMBRA_RESOURCES_QRC})
target_link_libraries(penumbra PRIVATE penumbra_cli Penumbra::ui Qt6::Widgets)
set_target_properties(penumbra PROPERTIES AUTOMOC OFF AUTORCC ON)
penumbra_target_defaults(penumbra)

add_executable(penumbra-cli src/cli_main.cpp)
target_link_libraries(penumbra-cli PRIVATE penumbra_cli)
penumbra_target_defaults(penumbra-cli)
install(TARGETS penumbra penumbra-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
