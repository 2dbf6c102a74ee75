# penumbra_tf: transfer functions (colour points + opacity curve), presets and JSON files, and
# the seismic colour maps of the 2D views.
add_library(penumbra_tf STATIC src/TransferFunction.cpp src/Colormaps.cpp)
add_library(Penumbra::tf ALIAS penumbra_tf)
target_include_directories(penumbra_tf PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_tf PUBLIC Penumbra::core nlohmann_json::nlohmann_json)
penumbra_target_defaults(penumbra_tf)

penumbra_add_unit_test(tf_tests tests/test_transfer_function.cpp tests/test_colormaps.cpp
  LIBS Penumbra::tf)
