# penumbra_synthetic: the deterministic synthetic survey (folds, normal faults of known throw, a
# channel, Ricker wavelet, noise at a chosen SNR) with its true horizons, at the F3 location.
add_library(penumbra_synthetic STATIC src/Synthetic.cpp)
add_library(Penumbra::synthetic ALIAS penumbra_synthetic)
target_include_directories(penumbra_synthetic PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_synthetic PUBLIC Penumbra::seismic Penumbra::horizons)
penumbra_target_defaults(penumbra_synthetic)

penumbra_add_unit_test(synthetic_tests tests/test_synthetic.cpp LIBS Penumbra::synthetic)
