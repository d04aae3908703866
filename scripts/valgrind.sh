#!/usr/bin/env bash
# Runs the Release program under Valgrind memcheck (docs/reliability.md): `vacts analyze` on the
# paper's case study and a small sweep (20 rows, generated into a temporary folder). Any memory
# error or definite/indirect leak fails (exit status 3 from Valgrind, reported here).
#
# Environment: VACTS_BUILD (build folder holding the `vacts` program, default build).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
build=${VACTS_BUILD:-build}
exe="$build/vacts"
if [ ! -x "$exe" ]; then
  echo "valgrind: $exe not found; build it first (scripts/build.sh)" >&2
  exit 2
fi
start=$(date +%s)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# definite and indirect leaks are errors; "possibly lost" blocks of thread pools (TBB keeps its
# workers until exit) are reported but not counted.
vg=(valgrind --error-exitcode=3 --leak-check=full --errors-for-leak-kinds=definite,indirect
    --show-leak-kinds=definite,indirect --track-origins=yes --quiet)

case_study=studies/paper/case_study.yaml
[ -f "$case_study" ] || case_study=studies/paper/four_spaces.yaml

# A 20-row sweep of the case study's system: 4 drum radii x 5 inclinations.
cat >"$tmp/small.yaml" <<'YAML'
vacts: 1
name: valgrind_small
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, axial_offset: 0.02,
          mount: {offset: [0, 0, -0.05], rot_z: 0}}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50, length: 1.0}
    - {quadrotor: 1, azimuth: 120, inclination: 50, length: 1.0}
    - {quadrotor: 2, azimuth: -120, inclination: 50, length: 1.0}
sweep:
  - {path: winch.drum_radius, values: {from: 0.01, to: 0.04, count: 4}}
  - {path: "cables[*].inclination", values: {from: 10, to: 70, count: 5}}
YAML

status=0
run() {
  local what=$1
  shift
  local t0
  t0=$(date +%s)
  if "${vg[@]}" "$@" >"$tmp/out.txt" 2>"$tmp/err.txt"; then
    echo "valgrind: $what: clean ($(( $(date +%s) - t0 )) s)"
  else
    local rc=$?
    echo "valgrind: $what: FAILED (exit $rc)" >&2
    tail -n 60 "$tmp/err.txt" >&2
    status=1
  fi
}
run "analyze $case_study" "$exe" analyze "$case_study" --json
# A FlyCrane (two cables per quadrotor): the tension polygons and their certification.
flycrane=studies/flycrane/flycrane.yaml
[ -f "$flycrane" ] && run "analyze $flycrane" "$exe" analyze "$flycrane" --json
run "sweep of 20 rows" "$exe" sweep "$tmp/small.yaml" --out "$tmp/out" --threads 2
if [ -f "$tmp/out/results.csv" ]; then
  rows=$(( $(wc -l <"$tmp/out/results.csv") - 1 ))
  if [ "$rows" -ne 20 ]; then
    echo "valgrind: the sweep wrote $rows rows, expected 20" >&2
    status=1
  fi
else
  echo "valgrind: the sweep wrote no $tmp/out/results.csv" >&2
  status=1
fi
echo "valgrind: total $(( $(date +%s) - start )) s"
exit $status
