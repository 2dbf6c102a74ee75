#!/usr/bin/env bash
# A survey larger than memory, streamed: penumbra synth writes a float32 HDF5 store of SIZE
# (default 2500x2000x2000 inlines × crosslines × samples, 40 GB) trace by trace; bench_store reads
# its first inline, crossline and time slice cold; penumbra render --stream renders it at 512²
# from a cold page cache (the first frame from the coarsest level, then the bricks each frame
# asked for), at interactive quality (what the 3D view shows first) and at final quality; and the
# peer, a PEER³ survey (default 1024: 4.3 GB) that fits in memory, renders
# the same view in memory and streamed. Peak resident memory from GNU time.
#   tests/bench/bench_stream.sh PENUMBRA BENCH_STORE WORKDIR [SIZE] [PEER] [RENDER OPTIONS...]
set -euo pipefail
penumbra=$1 reader=$2 work=$3 size=${4:-2500x2000x2000} peer=${5:-1024}
shift $(( $# < 5 ? $# : 5 ))
view=(--width 512 --height 512 --camera 120,40,1 --step 2 --stats "$@")
mkdir -p "$work"
cold() { sync; echo 3 > /proc/sys/vm/drop_caches 2> /dev/null || true; }
timed() {  # label, then the command: prints "label: peak RSS MB" after the command's output
  local label=$1; shift
  local rss
  rss=$( { /usr/bin/time -f "%M" "$@" > "$work/out.txt"; } 2>&1 | tail -1)
  cat "$work/out.txt"
  echo "$label: peak RSS $((rss / 1024)) MB"
}
for spec in "$size" "${peer}x${peer}x${peer}"; do
  dir="$work/store-$spec"
  if [ ! -f "$dir/volume.h5" ]; then
    rm -rf "$dir"
    t0=$(date +%s.%N)
    timed "synth $spec" "$penumbra" synth --size "$spec" --format hdf5 --out "$dir"
    echo "synth $spec: $(python3 -c "print(f'{$(date +%s.%N) - $t0:.0f}')") s"
  fi
done
big="$work/store-$size" small="$work/store-${peer}x${peer}x${peer}"
echo "store: $(du -BM "$big/volume.h5" | cut -f1)"
"$reader" "$big/volume.h5"
cold
timed "render --stream --quality interactive $size" "$penumbra" render --volume "$big" --stream \
  --quality interactive --out "$work/big-interactive.png" "${view[@]}"
cold
timed "render --stream $size" "$penumbra" render --volume "$big" --stream --out "$work/big.png" "${view[@]}"
cold
timed "render --stream $peer³" "$penumbra" render --volume "$small" --stream --out "$work/peer-streamed.png" "${view[@]}"
cold
timed "render in memory $peer³" "$penumbra" render --volume "$small" --backend cpu --out "$work/peer.png" "${view[@]}"
