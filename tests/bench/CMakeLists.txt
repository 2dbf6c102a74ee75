# Benchmarks (label bench): not run by scripts/test; run them by hand or with
# `ctest --preset bench`, and record the figures in docs/performance.md.
if(NOT PENUMBRA_BUILD_TESTS)
  return()
endif()

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE Penumbra::renderer_cpu Penumbra::synthetic Penumbra::ui
  VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingVolume
  VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2)
vtk_module_autoinit(TARGETS bench_render MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
penumbra_target_defaults(bench_render)
add_test(NAME bench_render COMMAND bench_render)
set_tests_properties(bench_render PROPERTIES LABELS bench TIMEOUT 3600)

add_executable(bench_segy_read bench_segy_read.cpp)
target_link_libraries(bench_segy_read PRIVATE Penumbra::seismic)
penumbra_target_defaults(bench_segy_read)

add_executable(bench_volume bench_volume.cpp)
target_link_libraries(bench_volume PRIVATE Penumbra::synthetic Penumbra::volume)
penumbra_target_defaults(bench_volume)
add_test(NAME bench_volume COMMAND bench_volume ${PENUMBRA_TEST_SCRATCH_DIR}/bench-volume)
set_tests_properties(bench_volume PROPERTIES LABELS bench TIMEOUT 1800)

add_test(NAME bench_import COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_import.sh $<TARGET_FILE:penumbra>
                                    $<TARGET_FILE:bench_segy_read> ${PENUMBRA_TEST_SCRATCH_DIR}/bench-import)
set_tests_properties(bench_import PROPERTIES LABELS bench TIMEOUT 3600)

add_test(NAME bench_open_horizons COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_open_horizons.sh
                                           $<TARGET_FILE:penumbra> ${PENUMBRA_TEST_SCRATCH_DIR}/bench-open-horizons)
set_tests_properties(bench_open_horizons PROPERTIES LABELS bench TIMEOUT 1800)

add_executable(bench_ui bench_ui.cpp)
target_link_libraries(bench_ui PRIVATE Penumbra::ui Penumbra::synthetic)
target_include_directories(bench_ui PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)
penumbra_target_defaults(bench_ui)
add_test(NAME bench_ui COMMAND bench_ui)
set_tests_properties(bench_ui PROPERTIES LABELS bench TIMEOUT 1200)

add_executable(bench_tracker bench_tracker.cpp)
target_link_libraries(bench_tracker PRIVATE Penumbra::horizons Penumbra::synthetic)
penumbra_target_defaults(bench_tracker)
add_test(NAME bench_tracker COMMAND bench_tracker)
set_tests_properties(bench_tracker PROPERTIES LABELS bench TIMEOUT 1200)

# A count, not a timing: the occlusion work of the GPU benchmark's views (needs no GPU).
add_executable(bench_occlusion_work bench_occlusion_work.cpp)
target_link_libraries(bench_occlusion_work PRIVATE Penumbra::renderer_common)
target_include_directories(bench_occlusion_work PRIVATE ${PROJECT_SOURCE_DIR}/tests/gpu)
penumbra_target_defaults(bench_occlusion_work)
add_test(NAME bench_occlusion_work COMMAND bench_occlusion_work)
set_tests_properties(bench_occlusion_work PROPERTIES LABELS bench TIMEOUT 600)

add_executable(bench_store bench_store.cpp)
target_link_libraries(bench_store PRIVATE Penumbra::store Penumbra::volume)
penumbra_target_defaults(bench_store)
add_test(NAME bench_store COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_store.sh $<TARGET_FILE:penumbra>
                                   $<TARGET_FILE:bench_store> ${PENUMBRA_TEST_SCRATCH_DIR}/bench-store)
set_tests_properties(bench_store PROPERTIES LABELS bench TIMEOUT 3600)
add_test(NAME bench_stream COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_stream.sh $<TARGET_FILE:penumbra>
                                    $<TARGET_FILE:bench_store> ${PENUMBRA_TEST_SCRATCH_DIR}/bench-stream)
set_tests_properties(bench_stream PROPERTIES LABELS bench TIMEOUT 7200)
