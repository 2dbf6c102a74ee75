# Image baselines, one line per case: `penumbra render` (CPU backend) of the small synthetic
# dataset against a PNG stored in baselines/, within the threshold CompareBaseline.cmake states.
# After a deliberate change of the image: PENUMBRA_UPDATE_BASELINES=1 ctest -R render_baseline
find_program(PENUMBRA_IDIFF idiff)
if(NOT PENUMBRA_IDIFF)
  message(STATUS "render baselines: no idiff (openimageio-tools), not declared")
  return()
endif()
function(penumbra_render_baseline name)
  add_test(NAME render_baseline_${name}
    COMMAND ${CMAKE_COMMAND} -DPENUMBRA=$<TARGET_FILE:penumbra> -DIDIFF=${PENUMBRA_IDIFF}
            -DBASELINE=${CMAKE_CURRENT_SOURCE_DIR}/baselines/${name}.png
            -DOUT=${PENUMBRA_TEST_SCRATCH_DIR}/render-baselines/${name}.png
            "-DARGS=--volume;${PENUMBRA_TEST_SCRATCH_DIR}/cli-synth;${ARGN}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/CompareBaseline.cmake)
  set_tests_properties(render_baseline_${name} PROPERTIES LABELS render FIXTURES_REQUIRED small_synth_dataset)
endfunction()

penumbra_render_baseline(do_oblique --shading do --width 200 --height 150 --camera 120,40,1)
penumbra_render_baseline(ea_oblique --shading ea --width 200 --height 150 --camera 120,40,1)
penumbra_render_baseline(do_ortho_db2 --shading do --width 200 --height 150 --camera 30,25,1 --ortho --occlusion-interval 2)
penumbra_render_baseline(do_close_wide_cone --shading do --width 200 --height 150 --camera 200,-20,0.6 --cone-angle 50)
penumbra_render_baseline(do_interactive --shading do --width 200 --height 150 --camera 300,60,1 --quality interactive)
