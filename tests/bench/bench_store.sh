#!/usr/bin/env bash
# The HDF5 store against the .pvol, on one synthetic float32 SEG-Y (EDGE³, default 1024: 4.3 GB):
# import wall time and peak resident memory (GNU time's maximum RSS) for each output, the files'
# sizes, then bench_store's cold and warm slice reads and whole-cube reads of the results.
#   tests/bench/bench_store.sh PENUMBRA BENCH_STORE WORKDIR [EDGE]
set -euo pipefail
penumbra=$1 reader=$2 work=$3 edge=${4:-1024}
mkdir -p "$work"
sgy="$work/synth-$edge.sgy"
[ -f "$sgy" ] || "$penumbra" synth --size "$edge" --seed 3 --out "$work/synth-dataset" --force --segy "$sgy" > /dev/null
rm -rf "$work/synth-dataset"
mb=$(python3 -c "import os; print(f'{os.path.getsize(\"$sgy\")/1e6:.0f}')")
echo "SEG-Y: $sgy, $mb MB"
echo "| output | import s | MB/s of SEG-Y | peak RSS MB | file MB |"
echo "|---|---|---|---|---|"
run_import() {  # name, then import options
  local name=$1; shift
  rm -rf "$work/$name"
  sync
  echo 3 > /proc/sys/vm/drop_caches 2> /dev/null || true  # a cold SEG-Y where allowed (root)
  local t0 t1 rss
  t0=$(date +%s.%N)
  rss=$( { /usr/bin/time -f "%M" "$penumbra" import "$sgy" --out "$work/$name" --quiet "$@" > /dev/null; } 2>&1 | tail -1)
  t1=$(date +%s.%N)
  local file
  file="$work/$name/volume.pvol"
  [ -f "$file" ] || file="$work/$name/volume.h5"
  python3 -c "
import os
s = $t1 - $t0
print(f'| $name | {s:.1f} | {$mb / s:.0f} | {$rss / 1024:.0f} | {os.path.getsize(\"$file\") / 1e6:.0f} |')"
}
run_import pvol-float32 --format pvol
run_import hdf5-float32 --format hdf5
run_import hdf5-float32-deflate --format hdf5 --compression deflate
run_import pvol-uint8 --format pvol --type uint8
run_import hdf5-uint8 --format hdf5 --type uint8
echo
"$reader" "$work/pvol-float32/volume.pvol" "$work/hdf5-float32/volume.h5" \
  "$work/hdf5-float32-deflate/volume.h5" "$work/hdf5-uint8/volume.h5"
