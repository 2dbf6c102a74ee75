# Every C++ and CUDA source follows the top-level .clang-format (clang-format 14, Debian 12's).
# Fails with the list of files that clang-format would change.
set(bad "")
foreach(dir app modules renderer ui tests)
  file(GLOB_RECURSE sources "${SOURCE_DIR}/${dir}/*.cpp" "${SOURCE_DIR}/${dir}/*.h" "${SOURCE_DIR}/${dir}/*.cu"
       "${SOURCE_DIR}/${dir}/*.cuh")
  foreach(f IN LISTS sources)
    execute_process(COMMAND "${CLANG_FORMAT}" --dry-run --Werror "${f}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(NOT rc EQUAL 0)
      file(RELATIVE_PATH rel "${SOURCE_DIR}" "${f}")
      list(APPEND bad "${rel}")
    endif()
  endforeach()
endforeach()
if(bad)
  list(JOIN bad "\n  " lines)
  message(FATAL_ERROR "Not formatted (run clang-format-14 -i on them):\n  ${lines}")
endif()
