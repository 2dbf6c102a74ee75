# Renders with `penumbra render ARGS --out OUT` and compares OUT with the stored BASELINE through
# OpenImageIO's idiff: the test fails when more than 0.1 % of the pixels differ by more than
# 2/255 in any channel (the CPU renderer is deterministic; the slack is for libm differences
# between machines in the transfer function's opacity correction). PENUMBRA_UPDATE_BASELINES=1 stores OUT as the
# new baseline instead (after a deliberate change of the image, reviewed by eye).
# Usage: cmake -DPENUMBRA=... -DIDIFF=... -DBASELINE=x.png -DOUT=y.png "-DARGS=a;b" -P CompareBaseline.cmake
get_filename_component(outDir "${OUT}" DIRECTORY)
file(MAKE_DIRECTORY "${outDir}")
execute_process(COMMAND "${PENUMBRA}" render ${ARGS} --backend cpu --out "${OUT}"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "penumbra render failed (${rc}): ${err}")
endif()
if(UPDATE OR "$ENV{PENUMBRA_UPDATE_BASELINES}" STREQUAL "1")
  file(COPY_FILE "${OUT}" "${BASELINE}")
  message(STATUS "baseline updated: ${BASELINE}")
  return()
endif()
if(NOT EXISTS "${BASELINE}")
  message(FATAL_ERROR "no baseline ${BASELINE} (run with -DUPDATE=ON once, and look at it)")
endif()
execute_process(COMMAND "${IDIFF}" -fail 0.008 -failpercent 0.1 -warn 0.004 "${BASELINE}" "${OUT}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE report)
if(NOT rc EQUAL 0 AND NOT rc EQUAL 1)  # 0: same, 1: within the failure threshold
  message(FATAL_ERROR "${OUT} differs from ${BASELINE} (idiff ${rc}):\n${report}")
endif()
