# penumbra_store: the bricked multi-resolution volume store (levels of detail in chunked HDF5),
# written inline by inline with bounded memory and read by boxes. HDF5 stays behind its headers.
add_library(penumbra_store STATIC src/VolumeStore.cpp src/Hdf5Store.cpp src/BrickCache.cpp)
add_library(Penumbra::store ALIAS penumbra_store)
target_include_directories(penumbra_store PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_store PUBLIC Penumbra::volume Penumbra::survey PRIVATE Penumbra::HDF5 ZLIB::ZLIB)
penumbra_target_defaults(penumbra_store)

penumbra_add_unit_test(store_tests tests/test_store.cpp LIBS Penumbra::store Penumbra::HDF5 ZLIB::ZLIB)
