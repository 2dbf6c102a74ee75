# penumbra_core: errors, progress, parallel loops and atomic file writes shared by every module.
add_library(penumbra_core STATIC src/AtomicFile.cpp)
add_library(Penumbra::core ALIAS penumbra_core)
target_include_directories(penumbra_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(penumbra_core PUBLIC Threads::Threads)
penumbra_target_defaults(penumbra_core)

penumbra_add_unit_test(core_tests tests/test_atomic_file.cpp tests/test_parallel.cpp LIBS Penumbra::core)
