#!/usr/bin/env bash
# Builds renderer/ on its own (no Qt, no VTK: cmake -S renderer) on the GPU machine and runs the
# gpu-labelled tests and the GPU benchmark. Only nvcc, cmake and ninja are needed there, plus
# what travels with the working tree:
#   .gl/*.deb       glvnd runtime (libEGL, libOpenGL, ...), unpacked with dpkg -x
#   .gpu-include/   copies of /usr/include/{glm,EGL,KHR,GL} (scripts/prepare-gpu-carry makes both)
# Usage, from the repository root:
#   tests/gpu/run-on-device.sh [--bench-first] [--quick-bench|--goal-bench|--no-bench|--profile]
#                              [--profile]
#   tests/gpu/run-on-device.sh --bench-only
#   tests/gpu/run-on-device.sh --prebuilt [--profile]
#                              (carry .gpu-prebuilt and .gl: scripts/prepare-gpu-carry --prebuilt)
# (--goal-bench: only the 1 GiB uint8 case of the issue's 60 fps goal)
# Logs go to $OUT (or /tmp/penumbra-gpu).
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${OUT:-/tmp/penumbra-gpu}
mkdir -p "$out"
cd "$root" || exit 1
# The carried glvnd runtime (EGL and GL dispatch), pointed at the NVIDIA driver's EGL vendor.
unpack_glvnd() {
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
  export __EGL_VENDOR_LIBRARY_FILENAMES=${__EGL_VENDOR_LIBRARY_FILENAMES:-/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json}
  [ -f "$__EGL_VENDOR_LIBRARY_FILENAMES" ] || unset __EGL_VENDOR_LIBRARY_FILENAMES
}
nvidia-smi --query-gpu=name,memory.total,driver_version,compute_cap,clocks.max.sm --format=csv,noheader | tee "$out/device.txt"
# Nsight Compute on one interval kernel of the graph scheme and one batch kernel, mid-frame, where
# the toolkit has it, and the machine code of every kernel (for instruction counts per
# pixel-interval). $1: the gpu_bench binary.
profile_bench() {
  local bench=$1 cuobjdump ncu k
  cuobjdump=$(command -v cuobjdump || ls /usr/local/cuda/bin/cuobjdump 2>/dev/null || true)
  [ -n "$cuobjdump" ] && "$cuobjdump" -sass "$bench" 2>&1 | gzip > "$out/gpu_bench.sass.gz"
  ncu=$(command -v ncu || ls /usr/local/cuda/bin/ncu 2>/dev/null || true)
  if [ -z "$ncu" ]; then
    echo "profile: no ncu on this machine"
    return
  fi
  for k in "intervalKernel 400" "batchKernel 50" "occlusionOnlyIntervalKernel 400"; do
    set -- $k
    timeout 150 "$ncu" -k "regex:$1" --launch-skip "$2" --launch-count 1 --section SpeedOfLight \
      --section ComputeWorkloadAnalysis --section MemoryWorkloadAnalysis --section Occupancy \
      --section WarpStateStats --section LaunchStats "$bench" --profile \
      > "$out/ncu-$1.txt" 2>&1 || echo "profile: ncu on $1 failed (see ncu-$1.txt)"
    grep -E "Duration|Throughput|Pipe|Registers|Achieved Occupancy|Stall|Warp Cycles|Issued|Busy|Hit Rate|ERR" "$out/ncu-$1.txt" | head -40
  done
}
# The lines of the test logs that summarise them.
results='(device|EGL|budget|over the|with a|a pool|[0-9]+ failures|interop|pixel|texture|too large|downsampled|bad scene|errors|[0-9]+ cases|uint8|float32|persistent|resident|batched|SKIP|FAIL)'
# --prebuilt: no build at all. The benchmark's 1 GiB uint8 case, then gpu_parity, gpu_streamed,
# gpu_errors, gpu_stream_bench (the 40 GB streamed survey) and
# (where .gl is carried) gpu_interop, from binaries compiled on the development machine
# (.gpu-prebuilt/commit names their commit): the least device time that still checks the schemes
# against Graph and the CPU oracle.
if [ "${1:-}" = --prebuilt ]; then
  tests="gpu_parity gpu_streamed gpu_errors"
  if ls .gl/*.deb > /dev/null 2>&1; then
    unpack_glvnd
    tests="$tests gpu_interop"
  fi
  echo "prebuilt from $(cat .gpu-prebuilt/commit)$( [ -s .gpu-prebuilt/uncommitted ] && echo ' plus uncommitted changes')"
  status=0
  .gpu-prebuilt/gpu_bench --case "1024^3 uint8,1024^3 float32" > "$out/gpu-bench.log" 2>&1 || status=1
  sed -n '/vs graph\|^floor\|^| volume/,$p' "$out/gpu-bench.log"
  for t in $tests; do
    .gpu-prebuilt/$t > "$out/$t.log" 2>&1 || { status=1; echo "$t FAILED"; }
    grep -E "^$results" "$out/$t.log" | tail -30
  done
  if [ -x .gpu-prebuilt/gpu_stream_bench ]; then
    .gpu-prebuilt/gpu_stream_bench > "$out/gpu-stream-bench.log" 2>&1 || { status=1; echo "gpu_stream_bench FAILED"; }
    cat "$out/gpu-stream-bench.log"
  fi
  [ "${2:-}" = --profile ] && profile_bench .gpu-prebuilt/gpu_bench
  exit $status
fi
unpack_glvnd
build=/tmp/penumbra-renderer-build
cmake -S renderer -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90-real \
  -DGLM_INCLUDE_DIR="$root/.gpu-include" -DPENUMBRA_GL_INCLUDE_DIR="$root/.gpu-include" \
  -DPENUMBRA_EGL_INCLUDE_DIR="$root/.gpu-include" > "$out/configure.log" 2>&1 || { tail -30 "$out/configure.log"; exit 1; }
# --bench-only: build and run only the benchmark's 1 GiB uint8 case (the least device time that
# still times every scheme and compares their frames with the graph scheme's).
if [ "${1:-}" = --bench-only ]; then
  cmake --build "$build" -j "$(nproc)" --target gpu_bench > "$out/build.log" 2>&1 || { tail -40 "$out/build.log"; exit 1; }
  "$build/bin/gpu_bench" --case "1024^3 uint8,1024^3 float32" > "$out/gpu-bench.log" 2>&1
  status=$?
  sed -n '/vs graph\|^floor\|^| volume/,$p' "$out/gpu-bench.log"
  exit $status
fi
cmake --build "$build" -j "$(nproc)" > "$out/build.log" 2>&1 || { tail -40 "$out/build.log"; exit 1; }
status=0
# --bench-first (before the other arguments): the benchmark before the tests, for runs that may
# be cut short (the benchmark compares every scheme's frame with the graph scheme's too).
if [ "${1:-}" = --bench-first ]; then
  shift
  "$build/bin/gpu_bench" --case "1024^3 uint8,1024^3 float32" > "$out/gpu-bench.log" 2>&1 || status=1
  sed -n '/vs graph\|^floor\|^| volume/,$p' "$out/gpu-bench.log"
fi
ctest --test-dir "$build" -L gpu -LE bench --output-on-failure -V > "$out/gpu-tests.log" 2>&1 || status=1
grep -E "^[0-9]+: $results|Test +#|tests passed|tests failed" "$out/gpu-tests.log"
case "${1:-}" in
  --no-bench) ;;
  --quick-bench) "$build/bin/gpu_bench" --quick > "$out/gpu-bench.log" 2>&1 || status=1 ;;
  --goal-bench) "$build/bin/gpu_bench" --case "1024^3 uint8,1024^3 float32" > "$out/gpu-bench.log" 2>&1 || status=1 ;;
  --profile) ;;
  *) "$build/bin/gpu_bench" > "$out/gpu-bench.log" 2>&1 || status=1 ;;
esac
[ -f "$out/gpu-bench.log" ] && sed -n '/^| volume/,$p' "$out/gpu-bench.log"
# --profile (after any of the above as a second argument, or alone).
if [ "${1:-}" = --profile ] || [ "${2:-}" = --profile ]; then
  profile_bench "$build/bin/gpu_bench"
fi
exit $status
