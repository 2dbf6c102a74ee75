# penumbra_seismic: SEG-Y reading, writing and import through segyio 1.8.3, and dataset folders
# (survey.json + volume.pvol).
add_library(penumbra_seismic STATIC src/Segy.cpp src/Dataset.cpp src/Import.cpp)
add_library(Penumbra::seismic ALIAS penumbra_seismic)
target_include_directories(penumbra_seismic PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_seismic PUBLIC Penumbra::survey Penumbra::volume Penumbra::store PRIVATE Penumbra::segyio)
penumbra_target_defaults(penumbra_seismic)

penumbra_add_unit_test(seismic_tests
  tests/test_segy_real.cpp tests/test_segy_roundtrip.cpp tests/test_segy_damaged.cpp
  tests/test_dataset.cpp tests/test_store_import.cpp
  LIBS Penumbra::seismic Penumbra::synthetic Penumbra::segyio Penumbra::GeographicLib)
penumbra_add_unit_test(segy_scan_memory_tests tests/test_segy_scan_memory.cpp
  LIBS Penumbra::seismic Penumbra::synthetic Penumbra::segyio)
