# new-project from the synthetic dataset and one of its true-horizon files (plain "IL XL Z" lines,
# Z in samples): the manifest holds that horizon with one defined cell per line of the file.
# Usage: cmake -DPENUMBRA=... -DDATASET=dir -DWORK=dir -P NewProjectCli.cmake
file(REMOVE_RECURSE "${WORK}")
set(manifest "${WORK}/p.penumbra")
execute_process(COMMAND "${PENUMBRA}" new-project --volume "${DATASET}" --horizon "${DATASET}/horizon_1.txt"
                        --out "${manifest}" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "new-project failed (${rc}): ${err}")
endif()
file(STRINGS "${DATASET}/horizon_1.txt" lines)
list(LENGTH lines lineCount)
file(READ "${manifest}" json)
string(JSON horizons LENGTH "${json}" horizons)
string(JSON name GET "${json}" horizons 0 name)
string(JSON defined GET "${json}" horizons 0 grid defined)
string(JSON gridFile GET "${json}" horizons 0 grid file)
if(NOT horizons EQUAL 1 OR NOT name STREQUAL "horizon_1" OR NOT defined EQUAL lineCount)
  message(FATAL_ERROR "manifest: ${horizons} horizon(s), name '${name}', ${defined} defined cells; "
                      "expected 1, 'horizon_1', ${lineCount} (the file's lines)")
endif()
if(NOT EXISTS "${WORK}/${gridFile}")
  message(FATAL_ERROR "the horizon grid ${gridFile} named by the manifest is missing")
endif()
