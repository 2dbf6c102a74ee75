#!/usr/bin/env bash
# Opening a project of many horizons: `penumbra --screenshot` (open, lay out, paint the slice
# views with every horizon's line, render the 3D view's final frame, save the window) on a 32³
# synthetic survey with 0, 2000 and 20 000 visible horizons, best of 3 on the offscreen platform.
# The 0-horizon project is the peer: what opening costs without them.
#   tests/bench/bench_open_horizons.sh PENUMBRA WORKDIR
set -euo pipefail
penumbra=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
"$penumbra" synth --size 32 --out "$work/vol" > /dev/null 2>&1
echo "| horizons | manifest MB | open to screenshot, s (best of 3) | per horizon, ms |"
echo "|---|---|---|---|"
for n in 0 2000 20000; do
  args=()
  for ((i = 0; i < n; i++)); do args+=(--horizon "$work/vol/horizon_1.txt"); done
  "$penumbra" new-project --volume "$work/vol" "${args[@]}" --out "$work/p$n/p.penumbra" > /dev/null
  best=999999
  for r in 1 2 3; do
    t0=$(date +%s.%N)
    QT_QPA_PLATFORM=offscreen "$penumbra" --screenshot "$work/p$n.png" "$work/p$n/p.penumbra" > /dev/null 2>&1
    t1=$(date +%s.%N)
    best=$(python3 -c "print(min($best, $t1 - $t0))")
  done
  [ "$n" = 0 ] && base=$best
  python3 -c "
import os
n, best, base = $n, $best, $base
mb = os.path.getsize('$work/p$n/p.penumbra') / 1e6
per = f'{(best - base) / n * 1e3:.2f}' if n else '—'
print(f'| {n} | {mb:.1f} | {best:.2f} | {per} |')"
done
