# One-line test declarations (in the spirit of F3D's): every test gets a label and, where it
# needs them, the shared SEG-Y crops and a writable scratch folder.
include_guard(GLOBAL)

# The real SEG-Y crops live beside the checkout in ../shared/data; a clone elsewhere has none and
# the tests that need them report themselves as skipped.
set(PENUMBRA_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder holding small.sgy and f3.sgy")
get_filename_component(PENUMBRA_TEST_DATA_DIR "${PENUMBRA_TEST_DATA_DIR}" ABSOLUTE)
set(PENUMBRA_TEST_SCRATCH_DIR "${PROJECT_BINARY_DIR}/test-scratch")
file(MAKE_DIRECTORY "${PENUMBRA_TEST_SCRATCH_DIR}")

# penumbra_add_unit_test(<name> <sources...> [LABEL unit|gui|render|gpu|bench] [LIBS <targets...>]
#                        [ENV <VAR=value...>] [TIMEOUT seconds])
function(penumbra_add_unit_test name)
  if(NOT PENUMBRA_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "LIBS;ENV" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")
  penumbra_target_defaults(${name})
  set(_env
    "PENUMBRA_TEST_DATA=${PENUMBRA_TEST_DATA_DIR}"
    "PENUMBRA_TEST_SCRATCH=${PENUMBRA_TEST_SCRATCH_DIR}/${name}"
    "PENUMBRA_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "PENUMBRA_BINARY_DIR=${PROJECT_BINARY_DIR}"
    ${ARG_ENV})
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    TEST_PREFIX "${name}."
    PROPERTIES LABELS "${ARG_LABEL}" ENVIRONMENT "${_env}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

# penumbra_add_qt_test(<name> <sources...> [LIBS <targets...>] [GL]): a Qt Test GUI test, label gui.
# Widget-only tests run on the offscreen platform; GL tests need a display (xvfb-run).
function(penumbra_add_qt_test name)
  if(NOT PENUMBRA_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "GL" "TIMEOUT" "LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE Qt6::Test ${ARG_LIBS})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")
  penumbra_target_defaults(${name})
  add_test(NAME ${name} COMMAND ${name})
  set(_env
    "PENUMBRA_TEST_DATA=${PENUMBRA_TEST_DATA_DIR}"
    "PENUMBRA_TEST_SCRATCH=${PENUMBRA_TEST_SCRATCH_DIR}/${name}"
    "PENUMBRA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(NOT ARG_GL)
    list(APPEND _env "QT_QPA_PLATFORM=offscreen")
  elseif(PENUMBRA_SANITIZE MATCHES "address")
    # Under Xvfb the xcb platform talks to a session bus whose libdbus leaks a buffer at exit, and
    # Mesa's swrast_dri.so is unloaded with 2 × 56 bytes still allocated, which LeakSanitizer can
    # then no longer attribute or suppress. Both are outside Penumbra: no session bus, and leak
    # checking off for GL tests only (address and UB checks stay on). See docs/reliability.md.
    list(APPEND _env "DBUS_SESSION_BUS_ADDRESS=disabled:" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS gui ENVIRONMENT "${_env}" TIMEOUT ${ARG_TIMEOUT})
endfunction()
