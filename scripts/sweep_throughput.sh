#!/usr/bin/env bash
# End-to-end throughput of `vacts sweep` (docs/sweep.md "Figures"): generates the paper's case
# study (model.md section 7) with the drum radius and the common inclination swept
# (ROWS ~ 3 million by default), runs the real program with 1 thread and with every core, and
# reports rows/s (wall clock, results.csv written and renamed, results.json written).
# Usage: scripts/sweep_throughput.sh [path/to/vacts] [radii] [inclinations]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
vacts=${1:-$here/build/vacts}
radii=${2:-1000}
inclinations=${3:-3000}
[ -x "$vacts" ] || { echo "sweep_throughput: $vacts is not built (scripts/build.sh)" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/vacts-throughput.XXXXXX")
trap 'rm -rf "$work"' EXIT
cat > "$work/study.yaml" <<YAML
vacts: 1
name: throughput
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, axial_offset: 0.02}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 50}
    - {quadrotor: 1, azimuth: 120,  inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
sweep:
  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: $radii}}
  - {path: "cables[*].inclination", values: {from: 0, to: 80, count: $inclinations}}
YAML
rows=$((radii * inclinations))
cores=$(nproc)
echo "sweep_throughput: $rows rows, $(uname -m), $cores cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
for threads in 1 "$cores"; do
  rm -rf "$work/out"
  start=$(date +%s.%N)
  "$vacts" sweep "$work/study.yaml" --out "$work/out" --threads "$threads" --no-progress >/dev/null
  end=$(date +%s.%N)
  bytes=$(stat -c %s "$work/out/results.csv")
  awk -v r="$rows" -v s="$start" -v e="$end" -v t="$threads" -v b="$bytes" 'BEGIN {
    printf "threads %d: %.2f s, %.0f rows/s, %.1f MB/s of CSV (%d bytes)\n", t, e - s, r / (e - s),
           b / (e - s) / 1e6, b }'
done
