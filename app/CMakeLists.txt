# The penumbra executable: the desktop application and the headless subcommands.
add_executable(penumbra
  src/main.cpp
  src/CliCommon.cpp
  src/CliSynth.cpp
  src/CliRender.cpp
  src/CliSegy.cpp
  src/CliTrack.cpp
  src/CliProject.cpp
  ${PENUMBRA_RESOURCES_QRC})
target_compile_definitions(penumbra PRIVATE PENUMBRA_VERSION="${PROJECT_VERSION}")
target_link_libraries(penumbra PRIVATE
  Penumbra::ui Penumbra::project Penumbra::horizons Penumbra::synthetic Penumbra::seismic Penumbra::tf Penumbra::renderer Penumbra::survey nlohmann_json::nlohmann_json Qt6::Core Qt6::Widgets)
set_target_properties(penumbra PROPERTIES AUTOMOC OFF AUTORCC ON)
penumbra_target_defaults(penumbra)
install(TARGETS penumbra RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
