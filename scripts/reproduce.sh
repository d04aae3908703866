#!/usr/bin/env bash
# The README's main command: installs what is missing, builds vacts into build/, runs every study of
# the paper's case study (studies/paper/), and draws every figure into results/paper/.
#
#   bash scripts/reproduce.sh            # everything
#   VACTS=path/to/vacts bash scripts/reproduce.sh   # use an existing binary, skip setup and build
#
# Full sweep tables go to build/paper-runs/<study>/ (some are several MB); results/paper/ keeps the
# figures (PNG + SVG), the small summary tables the plot scripts write, each sweep's results.json
# (the resolved study, conventions, version, counts, best row, wall time) and the CSV of the sweeps
# that are small enough to keep in git (< 100 kB).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"

if [ -z "${VACTS:-}" ]; then
  bash scripts/setup.sh
  generator=()
  if command -v ninja >/dev/null 2>&1 && [ ! -f build/Makefile ]; then generator=(-G Ninja); fi
  cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j "${VACTS_JOBS:-$(nproc)}" --target vacts
  VACTS=build/vacts
fi
if [ ! -x "$VACTS" ]; then
  echo "reproduce: $VACTS is not an executable vacts program" >&2
  exit 2
fi
py=/usr/bin/python3
runs=${VACTS_RUNS:-build/paper-runs}
out=results/paper
mkdir -p "$runs" "$out/data"
start=$(date +%s)

sweep() {  # sweep STUDY_NAME: runs studies/paper/NAME.yaml into $runs/NAME and keeps the small files
  local name=$1 t0
  t0=$(($(date +%s%N) / 1000000))
  "$VACTS" sweep "studies/paper/$name.yaml" --out "$runs/$name" >"$runs/$name.log" 2>&1 || {
    echo "reproduce: vacts sweep studies/paper/$name.yaml failed:" >&2
    cat "$runs/$name.log" >&2
    exit 1
  }
  printf 'reproduce: sweep %-20s %6d rows %7d ms\n' "$name" \
    "$(($(wc -l <"$runs/$name/results.csv") - 1))" "$(($(date +%s%N) / 1000000 - t0))"
  cp "$runs/$name/results.json" "$out/data/$name.json"
  if [ "$(stat -c %s "$runs/$name/results.csv")" -lt 100000 ]; then
    cp "$runs/$name/results.csv" "$out/data/$name.csv"
  else
    rm -f "$out/data/$name.csv"
  fi
}

for s in inclination inclination_acts manipulability manipulability_acts corridor corridor_acts \
  drum_radius servo yaw yaw_acts yaw_mount yaw_mount_fixed; do
  sweep "$s"
done
"$VACTS" analyze studies/paper/four_spaces.yaml --json >"$out/data/four_spaces.json"
echo "reproduce: analyze four_spaces -> $out/data/four_spaces.json"

cd scripts
$py plot_inclination.py "../$runs/inclination" "../$runs/inclination_acts" "../$out"
$py plot_manipulability.py "../$runs/manipulability" "../$runs/manipulability_acts" "../$out"
$py plot_corridor.py "../$runs/corridor" "../$runs/corridor_acts" "../$out"
$py plot_drum_radius.py "../$runs/drum_radius" "../$out"
$py plot_servo.py "../$runs/servo" "../$out"
$py plot_four_spaces.py "../$out/data/four_spaces.json" "../$out"
$py plot_yaw.py "../$runs" "../$out"
cd ..

# The other parts' paper studies, when they exist: the experiment (Figs. realtracking and
# finalexp_l, simulated) and the optimal winch placement. Their big tables stay in $runs.
if [ -f studies/paper/experiment.yaml ]; then
  "$VACTS" simulate studies/paper/experiment.yaml --out "$runs/experiment" >"$runs/experiment.log"
  tail -n 3 "$runs/experiment.log" | sed 's/^/reproduce: simulate: /'
  mkdir -p "$out/experiment"
  cp "$runs/experiment/summary.json" "$out/experiment/summary.json"
  $py scripts/plot_experiment.py "$runs/experiment" "$out"
fi
if [ -f studies/paper/rigid_platform.yaml ]; then
  # The rigid-payload variant: six quadrotors, a 2 kg platform, a yaw turn and a resize.
  "$VACTS" simulate studies/paper/rigid_platform.yaml --out "$runs/rigid_platform" \
    >"$runs/rigid_platform.log"
  tail -n 4 "$runs/rigid_platform.log" | sed 's/^/reproduce: simulate: /'
  mkdir -p "$out/rigid_platform"
  cp "$runs/rigid_platform/summary.json" "$out/rigid_platform/summary.json"
  $py scripts/plot_rigid_platform.py "$runs/rigid_platform" "$out"
fi
if [ -f studies/paper/winch_placement.yaml ]; then
  # Exit status 1 is "not converged" (the optimum is still written); anything else is a failure.
  rc=0
  "$VACTS" optimize studies/paper/winch_placement.yaml --out "$runs/winch_placement" \
    >"$runs/winch_placement.log" 2>&1 || rc=$?
  if [ "$rc" -gt 1 ]; then
    cat "$runs/winch_placement.log" >&2
    exit 1
  fi
  head -n 1 "$runs/winch_placement.log" | sed 's/^/reproduce: /'
  mkdir -p "$out/winch_placement"
  cp "$runs/winch_placement.log" "$out/winch_placement/report.txt"
  cp "$runs/winch_placement/optimum.json" "$out/winch_placement/optimum.json"
fi

echo "reproduce: done in $(($(date +%s) - start)) s; figures:"
find "$out" -maxdepth 1 -name '*.png' | sort | sed 's/^/  /'
echo "tables: $out/*.csv (summaries), $out/data/ (sweep metadata and small tables), $runs/ (full)"
