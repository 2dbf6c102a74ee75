#!/usr/bin/env bash
# Import throughput on a ~1 GB synthetic SEG-Y in formats 1 (IBM) and 5 (IEEE), against the peer
# from the same run: Python segyio's segyio.tools.cube on the same file (segyio from PyPI, in a
# throw-away virtual environment). Every figure is the best of 3 warm runs (file in page cache).
#   tests/bench/bench_import.sh PENUMBRA BENCH_SEGY_READ WORKDIR
set -euo pipefail
penumbra=$1 reader=$2 work=$3
mkdir -p "$work"
venv="$work/venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q segyio numpy
fi
"$venv/bin/python" -c "import importlib.metadata as m; print('python segyio', m.version('segyio'))"
echo "| format | file MB | Penumbra scan+read (MB/s) | Penumbra import to .pvol (MB/s) | segyio.tools.cube (MB/s) | ratio read/cube |"
echo "|---|---|---|---|---|---|"
for format in 1 5; do
  sgy="$work/synth-f$format.sgy"
  [ -f "$sgy" ] || "$penumbra" synth --size 640 --seed 3 --out "$work/synth-dataset" --force --segy "$sgy" --segy-format $format > /dev/null
  mb=$(python3 -c "import os; print(f'{os.path.getsize(\"$sgy\")/1e6:.0f}')")
  cat "$sgy" > /dev/null  # warm the page cache
  read=$("$reader" "$sgy" 3 | awk '/^best/ {print $4}')
  best_import=999999
  for r in 1 2 3; do
    rm -rf "$work/imported"
    t0=$(date +%s.%N)
    "$penumbra" import "$sgy" --out "$work/imported" --force --quiet > /dev/null
    t1=$(date +%s.%N)
    best_import=$(python3 -c "print(min($best_import, $t1 - $t0))")
  done
  cube=$("$venv/bin/python" - "$sgy" <<'PY'
import sys, time, segyio
best = 1e30
for _ in range(3):
    t0 = time.perf_counter()
    with segyio.open(sys.argv[1], "r") as f:
        cube = segyio.tools.cube(f)
    best = min(best, time.perf_counter() - t0)
import os
print(f"{os.path.getsize(sys.argv[1]) / 1e6 / best:.0f}")
PY
)
  import_rate=$(python3 -c "print(f'{$mb / $best_import:.0f}')")
  ratio=$(python3 -c "print(f'{$read / $cube:.2f}')")
  echo "| $format | $mb | $read | $import_rate | $cube | $ratio |"
done
