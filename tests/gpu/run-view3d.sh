#!/usr/bin/env bash
# The real 3D view on the GPU machine: tests/gpu/gpu_view3d (View3D, its render service and the
# self-checked CUDA renderer) in a window on a carried Xvfb, GL from the NVIDIA driver through
# glvnd (__GLX_VENDOR_LIBRARY_NAME=nvidia; Xvfb's own GLX needs Mesa's swrast, carried too).
# Checks the frame read back from the view's GL pixel buffer against the CPU oracle and times a
# scripted orbit (60 interactive frames, then the final frame).
# What travels: over the 64 MiB one device call carries, hence two calls on the same warm machine
# (scripts/prepare-gpu-carry --view3d makes both archives):
#   1. carry .gpu-mesa (with .gpu-prebuilt and .gl, the same call may run the prebuilt tests):
#      tests/gpu/run-view3d.sh --unpack-only
#      (Mesa's swrast and LLVM, unpacked into /tmp/penumbra-view3d: /tmp stays while the machine
#      is held, the working tree's ignored folders do not)
#   2. at once (the machine is given back after 30 s idle), carry .gpu-view3d and .gl:
#      tests/gpu/run-view3d.sh [gpu_view3d arguments]
#      (gpu_view3d, Qt's xcb runtime, Xvfb; .gl: the glvnd runtime, scripts/prepare-gpu-carry)
# Here, without a GPU, try it with --allow-cpu: the same run through the host-copy path.
# If GLX gives no device frames, the run is repeated with Qt's EGL-on-X11 integration.
# Logs go to $OUT (or /tmp/penumbra-gpu).
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${OUT:-/tmp/penumbra-gpu}
mkdir -p "$out"
cd "$root" || exit 1
carry=${PENUMBRA_VIEW3D_DIR:-/tmp/penumbra-view3d}
mkdir -p "$carry"
for archive in .gpu-mesa/mesa.tar.xz .gpu-view3d/view3d.tar.xz; do
  [ -f "$archive" ] || continue
  stamp=$carry/.$(basename "$archive").$(cat "$(dirname "$archive")/commit" 2>/dev/null)
  [ -f "$stamp" ] && continue
  tar -C "$carry" --strip-components=1 -xJf "$archive" || { echo "could not unpack $archive"; exit 1; }
  touch "$stamp"
  echo "unpacked $archive into $carry"
done
[ "${1:-}" = --unpack-only ] && exit 0
for need in bin/gpu_view3d dri/swrast_dri.so; do
  [ -e "$carry/$need" ] || { echo "FAIL: $carry/$need missing: carry .gpu-mesa (--unpack-only) and .gpu-view3d"; exit 1; }
done
# glvnd (libGL, libGLX, libEGL dispatch) where the NVIDIA driver's vendor libraries expect it.
if ls .gl/*.deb > /dev/null 2>&1 && ! ldconfig -p | grep -q 'libGLX.so.0 '; then
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
fi
export LD_LIBRARY_PATH=$carry/lib QT_PLUGIN_PATH=$carry/plugins LIBGL_DRIVERS_PATH=$carry/dri
export FONTCONFIG_FILE=$carry/fonts/fonts.conf PENUMBRA_VIEW3D_CARRY=$carry
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp/penumbra-view3d-runtime}
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
# Xvfb runs xkbcomp from /usr/bin to compile its keymap.
[ -x /usr/bin/xkbcomp ] || cp "$carry/bin/xkbcomp" /usr/bin/xkbcomp
display=${PENUMBRA_VIEW3D_DISPLAY:-77}
"$carry/bin/Xvfb" ":$display" -screen 0 1920x1080x24 -nolisten tcp -xkbdir "$carry/share/X11/xkb" \
  > "$out/xvfb.log" 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null; wait $xvfb 2>/dev/null' EXIT
# The server is up once its socket exists (or it has died).
for _ in $(seq 200); do
  [ -S "/tmp/.X11-unix/X$display" ] && break
  kill -0 $xvfb 2>/dev/null || { echo "Xvfb failed:"; tail -20 "$out/xvfb.log"; exit 1; }
  sleep 0.1
done
[ -S "/tmp/.X11-unix/X$display" ] || { echo "Xvfb did not start within 20 s"; tail -20 "$out/xvfb.log"; exit 1; }
echo "Xvfb libraries from outside the carry: $(grep -o '/[^ ]*\.so[^ ]*' /proc/$xvfb/maps | grep -v "^$carry" | sort -u | tr '\n' ' ')"
export DISPLAY=:$display
command -v nvidia-smi > /dev/null && export __GLX_VENDOR_LIBRARY_NAME=${__GLX_VENDOR_LIBRARY_NAME:-nvidia}
summary='^(display|survey|renderer|image path|parity|orbit|final frame|libraries|SKIP|FAIL|gpu_view3d)'
timeout 400 "$carry/bin/gpu_view3d" "$@" > "$out/gpu_view3d.log" 2>&1
status=$?
grep -E "$summary" "$out/gpu_view3d.log"
if [ $status -ne 0 ] && [ $status -ne 77 ] && ! grep -q '^image path: device frames' "$out/gpu_view3d.log"; then
  echo "--- GLX gave no device frames (status $status); again with EGL on X11:"
  grep -iE 'qt\.|glx|egl|could not' "$out/gpu_view3d.log" | head -10
  QT_XCB_GL_INTEGRATION=xcb_egl timeout 400 "$carry/bin/gpu_view3d" "$@" > "$out/gpu_view3d-egl.log" 2>&1
  status=$?
  grep -E "$summary" "$out/gpu_view3d-egl.log"
fi
# The NVIDIA GL waits for a 60 Hz vertical blank at every swap (the default on a desktop too);
# once more without it, for the frame times of the view's own pipeline.
if [ $status -eq 0 ] && [ -n "${__GLX_VENDOR_LIBRARY_NAME:-}" ]; then
  echo "--- again without waiting for the vertical blank (__GL_SYNC_TO_VBLANK=0):"
  __GL_SYNC_TO_VBLANK=0 timeout 400 "$carry/bin/gpu_view3d" "$@" > "$out/gpu_view3d-novsync.log" 2>&1
  grep -E '^(orbit|final frame|FAIL|gpu_view3d)' "$out/gpu_view3d-novsync.log"
fi
exit $status
