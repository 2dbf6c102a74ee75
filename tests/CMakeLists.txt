# Cross-module tests. Module unit tests live next to their code (modules/*/tests).
#   unit: CLI and install checks    gui: Qt Test on the real widgets    render: CPU renderer
#   gpu: CUDA parity and interop (device only)    bench: benchmarks (not run by scripts/test)
add_subdirectory(unit)
add_subdirectory(gui)
add_subdirectory(render)
add_subdirectory(gpu)
add_subdirectory(bench)

# The SDK: a host project built against the installed tree (tests/sdk), and the product's
# includes kept to the renderer's public headers.
add_test(NAME sdk_host COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR}
  -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${PENUMBRA_TEST_SCRATCH_DIR}/sdk_host
  -P ${PROJECT_SOURCE_DIR}/tests/sdk/HostAgainstInstall.cmake)
set_tests_properties(sdk_host PROPERTIES LABELS unit TIMEOUT 600)
add_test(NAME sdk_private_headers COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${PROJECT_SOURCE_DIR}/tests/sdk/PrivateHeaders.cmake)
set_tests_properties(sdk_private_headers PROPERTIES LABELS unit)
