# libFuzzer targets (clang only): configure with the `fuzz` preset, then e.g.
#   build/fuzz/bin/fuzz_segy_import -max_total_time=600 tests/fuzz/corpus/segy
# Findings and run counts are recorded in docs/reliability.md.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PENUMBRA_BUILD_FUZZERS needs clang (libFuzzer)")
endif()
add_executable(fuzz_segy_import fuzz_segy_import.cpp)
target_link_libraries(fuzz_segy_import PRIVATE Penumbra::seismic)
penumbra_target_defaults(fuzz_segy_import)
target_link_options(fuzz_segy_import PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_project_manifest fuzz_project_manifest.cpp)
target_link_libraries(fuzz_project_manifest PRIVATE Penumbra::project Penumbra::synthetic nlohmann_json::nlohmann_json)
target_compile_definitions(fuzz_project_manifest PRIVATE PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
penumbra_target_defaults(fuzz_project_manifest)
target_link_options(fuzz_project_manifest PRIVATE -fsanitize=fuzzer)
