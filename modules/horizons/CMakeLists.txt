# penumbra_horizons: the horizon model, the auto-tracker, hole filling and ASCII/.vtp exchange.
add_library(penumbra_horizons STATIC src/Horizon.cpp src/Tracker.cpp src/Gridding.cpp src/HorizonIO.cpp
  src/MapGrid.cpp src/Contours.cpp src/ArbitraryLine.cpp)
add_library(Penumbra::horizons ALIAS penumbra_horizons)
target_include_directories(penumbra_horizons PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_horizons
  PUBLIC Penumbra::survey Penumbra::volume)
penumbra_target_defaults(penumbra_horizons)
# The .vtp export (writeHorizonVtp), a library of its own: only its users link VTK.
add_library(penumbra_horizons_vtp STATIC src/HorizonVtp.cpp)
add_library(Penumbra::horizons_vtp ALIAS penumbra_horizons_vtp)
target_link_libraries(penumbra_horizons_vtp
  PUBLIC Penumbra::horizons PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
penumbra_target_defaults(penumbra_horizons_vtp)

penumbra_add_unit_test(horizons_tests tests/test_tracker.cpp tests/test_horizon_io.cpp
  tests/test_map_grid.cpp tests/test_contours.cpp tests/test_arbitrary_line.cpp
  LIBS Penumbra::horizons_vtp Penumbra::synthetic VTK::IOXML VTK::CommonDataModel)
