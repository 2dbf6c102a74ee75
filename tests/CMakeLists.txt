# Cross-module tests. Module unit tests live next to their code (modules/*/tests).
#   unit: CLI and install checks    gui: Qt Test on the real widgets    render: CPU renderer
#   gpu: CUDA parity and interop (device only)    bench: benchmarks (not run by scripts/test)
add_subdirectory(unit)
add_subdirectory(gui)
add_subdirectory(render)
add_subdirectory(gpu)
add_subdirectory(bench)
