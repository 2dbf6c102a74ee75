# penumbra render --stream as a user runs it: a store rendered from its bricks converges (nothing
# missing at the end, the first frame coarser) within a budget, and a memory budget too small
# for the view leaves bricks out without failing.
# Usage: cmake -DPENUMBRA=... -DWORK=dir -P RenderStreamCli.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORK}")
function(run out)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ARGN} failed (${rc}):\n${stdout}\n${err}")
  endif()
  set(${out} "${stdout}" PARENT_SCOPE)
endfunction()
# 64 × 300 × 300 with 16³ bricks: 4 × 19 × 19 bricks at level 0 (23 MB), three levels.
run(ignored "${PENUMBRA}" synth --size 64x300x300 --seed 5 --format hdf5 --brick-size 16
    --out "${WORK}/store")
function(stream_stats out)
  run(json "${PENUMBRA}" render --volume "${WORK}/store" --stream --out "${WORK}/s.png"
      --width 320 --height 240 --stats ${ARGN})
  if(NOT EXISTS "${WORK}/s.png")
    message(FATAL_ERROR "render --stream wrote no image")
  endif()
  set(${out} "${json}" PARENT_SCOPE)
endfunction()
function(field json key out)
  string(JSON value GET "${json}" stream ${key})
  set(${out} "${value}" PARENT_SCOPE)
endfunction()

stream_stats(json)
field("${json}" bricks_missing missing)
field("${json}" frames_to_converge frames)
field("${json}" bricks_loaded loaded)
if(NOT missing EQUAL 0 OR NOT frames EQUAL 2 OR loaded LESS 1)
  message(FATAL_ERROR "did not converge in two frames with the default budget:\n${json}")
endif()
string(JSON coarser GET "${json}" stream coarser_samples)
if(NOT coarser EQUAL 0)
  message(FATAL_ERROR "the converged frame still sampled coarser levels:\n${json}")
endif()

# A 1 MiB budget holds 64 float32 bricks of 16³ at most: fewer than the view asks for.
stream_stats(json --brick-budget 1)
field("${json}" bricks_left_out left)
field("${json}" bricks_missing missing)
field("${json}" bytes_loaded bytes)
if(left LESS 1 OR missing LESS 1 OR bytes GREATER 1048576)
  message(FATAL_ERROR "a 1 MiB budget was not kept:\n${json}")
endif()
message("converged with ${loaded} bricks; a 1 MiB budget left ${left} out")
