# penumbra synth --segy, then import that SEG-Y as an HDF5 store and as a .pvol (float32 and
# uint8), and read the store with h5py alone (read_store_with_h5py.py): the layout docs/formats.md
# documents is what a reader without Penumbra finds. Skipped (a "SKIP:" line) without python3-h5py.
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${PYTHON}" -c "import h5py, numpy" RESULT_VARIABLE has_h5py OUTPUT_QUIET ERROR_QUIET)
if(NOT has_h5py EQUAL 0)
  message("SKIP: ${PYTHON} has no h5py (scripts/install-deps installs python3-h5py)")
  return()
endif()
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ARGN} failed (${rc}):\n${out}\n${err}")
  endif()
  message("${out}")
endfunction()
# 300 samples: three levels (300 → 150 → 75), odd edges included.
run("${PENUMBRA}" synth --size 40x36x300 --seed 4 --out "${WORK}/synth" --segy "${WORK}/synth.sgy")
foreach(type float32 uint8)
  run("${PENUMBRA}" import "${WORK}/synth.sgy" --out "${WORK}/store-${type}" --format hdf5 --type ${type}
      --brick-size 16 --crs EPSG:23031 --quiet)
  run("${PENUMBRA}" import "${WORK}/synth.sgy" --out "${WORK}/pvol-${type}" --type ${type} --crs EPSG:23031 --quiet)
  run("${PYTHON}" "${SCRIPT}" "${WORK}/store-${type}" "${WORK}/pvol-${type}")
endforeach()
