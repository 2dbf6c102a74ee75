# penumbra_core: errors, progress, parallel loops, atomic file and folder writes, and input-file
# checks shared by every module.
add_library(penumbra_core STATIC src/AtomicFile.cpp src/FileChecks.cpp src/StagedFolder.cpp)
add_library(Penumbra::core ALIAS penumbra_core)
# Export.h of the SDK's Data library (modules/CMakeLists.txt) is generated there.
target_include_directories(penumbra_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/modules/generated>)
target_link_libraries(penumbra_core PUBLIC Threads::Threads)
penumbra_target_defaults(penumbra_core)

penumbra_add_unit_test(core_tests tests/test_atomic_file.cpp tests/test_parallel.cpp
  tests/test_file_checks.cpp tests/test_staged_folder.cpp LIBS Penumbra::core)
