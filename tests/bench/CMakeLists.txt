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
