# penumbra_volume: the regular-grid volume (uint8 / float32), statistics, quantisation, slices and
# the memory-mapped native file format.
add_library(penumbra_volume STATIC src/Volume.cpp src/Statistics.cpp src/VolumeFile.cpp)
add_library(Penumbra::volume ALIAS penumbra_volume)
target_include_directories(penumbra_volume PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_volume PUBLIC Penumbra::core)
penumbra_target_defaults(penumbra_volume)

penumbra_add_unit_test(volume_tests
  tests/test_volume.cpp tests/test_statistics.cpp tests/test_volume_file.cpp
  LIBS Penumbra::volume)
