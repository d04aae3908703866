#!/usr/bin/env bash
# End-to-end throughput of `vacts sweep` (docs/sweep.md "Figures"): the paper's case study
# (docs/model.md §7) with the drum radius and the common inclination swept
# (studies/bench/throughput.yaml: 1000 x 3000 = 3 million rows by default), run by the real
# program with 1 thread and with every core; reports rows/s (wall clock, results.csv written and
# renamed, results.json written), the CPU time per row, and the share of the machine's CPU time
# the hypervisor stole meanwhile (/proc/stat "steal": on a shared virtual machine the wall-clock
# rate falls with it while the CPU time per row does not).
# Usage: scripts/sweep_throughput.sh [path/to/vacts] [radii] [inclinations]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
vacts=${1:-$here/build/vacts}
radii=${2:-1000}
inclinations=${3:-3000}
[ -x "$vacts" ] || { echo "sweep_throughput: $vacts is not built (scripts/build.sh)" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/vacts-throughput.XXXXXX")
trap 'rm -rf "$work"' EXIT
# The committed workload, with the two `count:` of its sweep set to RADII and INCLINATIONS.
awk -v radii="$radii" -v inclinations="$inclinations" '
  /^sweep:/ { in_sweep = 1 }
  in_sweep && /count: [0-9]+/ { k++; sub(/count: [0-9]+/, "count: " (k == 1 ? radii : inclinations)) }
  { print }' "$here/studies/bench/throughput.yaml" > "$work/study.yaml"
rows=$((radii * inclinations))
cores=$(nproc)
echo "sweep_throughput: $rows rows, $(uname -m), $cores cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
steal_now() { awk '/^cpu /{print $9, $2+$3+$4+$5+$6+$7+$8+$9}' /proc/stat; }
for threads in 1 "$cores"; do
  rm -rf "$work/out"
  s0=$(steal_now)
  start=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$work/cpu" \
    "$vacts" sweep "$work/study.yaml" --out "$work/out" --threads "$threads" --no-progress >/dev/null
  end=$(date +%s.%N)
  s1=$(steal_now)
  bytes=$(stat -c %s "$work/out/results.csv")
  read -r user sys < "$work/cpu"
  awk -v r="$rows" -v s="$start" -v e="$end" -v t="$threads" -v b="$bytes" -v u="$user" \
      -v y="$sys" -v st="$s0 $s1" 'BEGIN {
    split(st, x, " ");
    printf "threads %d: %.2f s, %.0f rows/s, %.1f MB/s of CSV (%d bytes), %.2f us CPU per row, steal %.0f%%\n",
           t, e - s, r / (e - s), b / (e - s) / 1e6, b, (u + y) / r * 1e6,
           100 * (x[3] - x[1]) / (x[4] - x[2]) }'
done
