# Runs a command and checks its exit code exactly (so a crash or an abort, which end by a signal,
# never pass as "an error was reported") and, optionally, that its stderr matches a pattern and
# holds exactly one line.
# Usage: cmake -DCOMMAND="a;b;c" -DEXPECTED=1 [-DSTDERR_MATCHES=regex] [-DONE_LINE=ON] -P ExpectExit.cmake
if(DEFINED GARBAGE AND NOT EXISTS "${GARBAGE}")
  # 10 KB of bytes that are not SEG-Y (written once; deterministic).
  string(REPEAT "garbage-not-segy-" 600 text)
  file(WRITE "${GARBAGE}" "${text}")
endif()
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT "${rc}" STREQUAL "${EXPECTED}")
  message(FATAL_ERROR "exit status '${rc}', expected ${EXPECTED}\nstdout: ${out}\nstderr: ${err}")
endif()
if(DEFINED STDERR_MATCHES AND NOT err MATCHES "${STDERR_MATCHES}")
  message(FATAL_ERROR "stderr does not match '${STDERR_MATCHES}':\n${err}")
endif()
if(ONE_LINE)
  string(STRIP "${err}" stripped)
  string(FIND "${stripped}" "\n" newline)
  if(NOT newline EQUAL -1)
    message(FATAL_ERROR "stderr has more than one line:\n${err}")
  endif()
endif()
