#!/usr/bin/env bash
# The attributes' speed and memory (docs/performance.md, "Seismic attributes"):
#   tests/bench/bench_attributes.sh CLI SCRATCH [THREADS]
# 1. Speed: a 1 GiB float32 survey (512 × 512 × 1024, HDF5 store): envelope and semblance,
#    each the median of 3 runs, with their peak RSS.
# 2. Memory: a survey with the 40 GB benchmark survey's inline (2000 crosslines × 2000 samples,
#    16 MB) but 192 inlines (3 GB): the peak RSS of envelope and semblance. The streaming holds a
#    few slabs of inlines and the writer's brick layer, so the peak depends on the inline, not on
#    the number of inlines (docs/attributes.md).
# Surveys the script finds in SCRATCH are reused; GNU time gives the peak RSS.
set -euo pipefail
cli=${1:?usage: bench_attributes.sh CLI SCRATCH [THREADS]}
scratch=${2:?usage: bench_attributes.sh CLI SCRATCH [THREADS]}
threads=${3:-2}
mkdir -p "$scratch"
[ -e "$scratch/gib/dataset.json" ] ||
  "$cli" synth --size 512x512x1024 --format hdf5 --out "$scratch/gib" > /dev/null 2>&1
[ -e "$scratch/wide/dataset.json" ] ||
  "$cli" synth --size 192x2000x2000 --format hdf5 --out "$scratch/wide" > /dev/null 2>&1
run() {  # survey kind → "seconds peak-MB"
  /usr/bin/time -f "%e %M" -o "$scratch/time.txt" "$cli" attribute --volume "$scratch/$1" \
    --kind "$2" --threads "$threads" --out "$scratch/out" --force --quiet > /dev/null
  awk '{printf "%.2f %.0f\n", $1, $2 / 1024}' "$scratch/time.txt"
}
echo "| survey | attribute | run 1 s | run 2 s | run 3 s | median s | peak RSS MB |"
echo "|---|---|---|---|---|---|---|"
for kind in envelope semblance; do
  times=() rss=0
  for r in 1 2 3; do
    read -r s m < <(run gib "$kind")
    times+=("$s"); rss=$(( m > rss ? m : rss ))
  done
  median=$(printf '%s\n' "${times[@]}" | sort -n | sed -n 2p)
  echo "| 512 × 512 × 1024 float32 (1 GiB) | $kind | ${times[0]} | ${times[1]} | ${times[2]} | $median | $rss |"
done
for kind in envelope semblance; do
  read -r s m < <(run wide "$kind")
  echo "| 192 × 2000 × 2000 float32 (3 GB, the 40 GB survey's inline) | $kind | $s | | | | $m |"
done
rm -rf "$scratch/out"
