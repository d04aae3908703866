#!/usr/bin/env bash
# Regression harness (issue #12): runs two vacts programs on the same studies and compares every
# output file byte for byte with `cmp`.
#
#   scripts/regress.sh [--work DIR] [--ignore REGEX]... OLD_VACTS NEW_VACTS
#   scripts/regress.sh old-build/vacts build/vacts   # old-build/: a build of the code before the change
#
# What is run, by both programs, on the study files of THIS checkout (the same absolute paths, so
# that the paths the programs print are equal):
#   - every study of studies/, tests/data/reference/ (with unsupported/) and tests/data/good/:
#     `check`, `analyze` (text) and `analyze --json`; `sweep` when it has a `sweep:` section,
#     `optimize` when it has `optimize:`, `simulate` when it has `simulate:`;
#   - every study of tests/data/bad/: `check` (the error message and the exit status);
#   - the studies the CLI tests write themselves: tests/cli/simulate.cmake's 3 s run of the
#     experiment, and tests/cli/sweep_mpi.cmake's 340-row table of three statuses, swept whole and
#     as 3 shards joined by `merge`.
# Each run keeps its stdout, stderr, exit status and every file it writes. Sweeps run with
# `--threads 1 --no-progress` (the two programs run side by side, one core each).
#
# Sampled (documented subset): the workloads of studies/bench/ (throughput.yaml has 3,000,000 rows,
# million.yaml 1,000,200) are each swept as the three shards 0/1000, 500/1000 and 999/1000 (about
# 1,000 to 3,000 rows each: its start, middle and end).
#
# Ignored, because they differ from one run to the next (replaced by <ignored> in both files
# before `cmp`; nothing else is ignored):
#   - JSON lines whose key is `wall_time`, `wall_time_s`, `seconds` or
#     `simulated_seconds_per_wall_second` (results.json, summary.json, optimum.json);
#   - on stdout, the durations of `sweep` ("in 0.186 s with"), `simulate`
#     ("in 0.49 s wall (71.3 x real time)") and `optimize` (its line "time 2.65 s").
# `--ignore REGEX` (repeatable) also blanks every line matching the extended regex REGEX in both
# files, for a change a branch makes on purpose (say which in the commit).
#
# Output: one line per differing or missing file, then one summary line. Exit status 0 when every
# file is identical, 1 on any difference, 2 on bad usage. The runs are kept in the work folder
# (default: a fresh folder under ${TMPDIR:-/tmp}); `diff -r` of its old/ and new/ shows the details.
# About 1 minute on 2 cores.
set -uo pipefail

usage() {
  echo "usage: scripts/regress.sh [--work DIR] [--ignore REGEX]... OLD_VACTS NEW_VACTS" >&2
  exit 2
}
work=""
ignores=()
while [ $# -gt 0 ]; do
  case "$1" in
  --work) [ $# -ge 2 ] || usage; work=$2; shift 2 ;;
  --ignore) [ $# -ge 2 ] || usage; ignores+=("$2"); shift 2 ;;
  -h | --help) sed -n '2,34p' "$0"; exit 0 ;;
  --*) usage ;;
  *) break ;;
  esac
done
[ $# -eq 2 ] || usage
for b in "$1" "$2"; do
  if [ ! -x "$b" ]; then
    echo "regress: $b is not an executable vacts program" >&2
    exit 2
  fi
done
old=$(realpath "$1")
new=$(realpath "$2")
repo=$(cd "$(dirname "$0")/.." && pwd)
if [ -z "$work" ]; then
  work=$(mktemp -d "${TMPDIR:-/tmp}/vacts-regress.XXXXXX")
else
  rm -rf "$work"
  mkdir -p "$work"
fi
work=$(realpath "$work")

# The studies the CLI tests write (same text as tests/cli/simulate.cmake and sweep_mpi.cmake).
gen="$work/generated"
mkdir -p "$gen"
sed '/^simulate:/,$d' "$repo/studies/paper/experiment.yaml" >"$gen/cli_simulate_short.yaml"
cat >>"$gen/cli_simulate_short.yaml" <<'EOF'
simulate:
  duration: 3
  output: {every: 20}
  waypoints:
    - {time: 2, payload: [0, 0, 0.2], lengths: [1.05, 1.05, 1.05]}
EOF
cat >"$gen/cli_mpi_mixed.yaml" <<'EOF'
vacts: 1
name: mpi_mixed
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
  - {path: quadrotor.thrust_min, values: [0, 3]}
  - {path: quadrotor.thrust_max, values: [2, 4.5]}
  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: 5}}
  - {path: "cables[*].inclination", values: {from: 0, to: 80, step: 5}}
EOF

studies=()
while IFS= read -r f; do studies+=("$f"); done < <(
  cd "$repo" && find studies tests/data/reference tests/data/good -type f \
    \( -name '*.yaml' -o -name '*.json' \) | LC_ALL=C sort)

# run OUT NAME ARGS...: runs "$vacts ARGS" in OUT/NAME (its cwd), keeping stdout, stderr, status.
run() {
  local dir=$1/$2
  shift 2
  mkdir -p "$dir"
  (cd "$dir" && "$vacts" "$@" >stdout.txt 2>stderr.txt; echo $? >status.txt)
}

has_section() { grep -q "^$1:" "$2"; }

# all OUT: every run of one program into OUT.
all() {
  local out=$1 f key s
  for f in "${studies[@]}"; do
    key=${f//\//_}
    s="$repo/$f"
    run "$out" "$key/check" check "$s"
    run "$out" "$key/analyze" analyze "$s"
    run "$out" "$key/analyze_json" analyze "$s" --json
    if has_section sweep "$s"; then
      if [[ "$f" == studies/bench/* ]]; then
        for i in 0 500 999; do
          run "$out" "$key/sweep_shard_$i" sweep "$s" --shard "$i/1000" --out out --threads 1 \
            --no-progress
        done
      else
        run "$out" "$key/sweep" sweep "$s" --out out --threads 1 --no-progress
      fi
    fi
    if has_section optimize "$s"; then run "$out" "$key/optimize" optimize "$s" --out out; fi
    if has_section simulate "$s"; then run "$out" "$key/simulate" simulate "$s" --out out; fi
  done
  for s in "$repo"/tests/data/bad/*; do
    run "$out" "bad_$(basename "$s")/check" check "$s"
  done
  run "$out" generated_cli_simulate_short/simulate simulate "$gen/cli_simulate_short.yaml" --out out
  s="$gen/cli_mpi_mixed.yaml"
  run "$out" generated_cli_mpi_mixed/check check "$s"
  run "$out" generated_cli_mpi_mixed/sweep sweep "$s" --out out --threads 1 --no-progress
  for i in 0 1 2; do
    run "$out" generated_cli_mpi_mixed/shard_$i sweep "$s" --shard "$i/3" --out out --threads 1 \
      --no-progress
  done
  run "$out" generated_cli_mpi_mixed/merge merge ../shard_0/out ../shard_1/out ../shard_2/out \
    --out out
}

start=$(date +%s)
vacts=$old all "$work/old" &
pid_old=$!
vacts=$new all "$work/new" &
pid_new=$!
wait "$pid_old" "$pid_new"

# normalize FILE: prints FILE with the run-dependent fields blanked (see the header).
normalize() {
  local expr=(-e 's/^([[:space:]]*"(wall_time|wall_time_s|seconds|simulated_seconds_per_wall_second)": )[-+0-9.eEinfa]+/\1<ignored>/'
    -e 's/ in [-+0-9.eE]+ s with / in <ignored> s with /'
    -e 's/^time [-+0-9.eE]+ s$/time <ignored> s/'
    -e 's/ in [-+0-9.eE]+ s wall \([-+0-9.eE]+ x real time\)/ in <ignored> s wall (<ignored> x real time)/')
  local r
  for r in "${ignores[@]}"; do
    expr+=(-e "\\#${r//#/\\#}#s#.*#<ignored by --ignore>#")
  done
  sed -E "${expr[@]}" "$1"
}

files=0
differ=0
missing=0
cd "$work"
while IFS= read -r rel; do
  files=$((files + 1))
  if [ ! -f "old/$rel" ]; then
    echo "only new: $rel"
    missing=$((missing + 1))
  elif [ ! -f "new/$rel" ]; then
    echo "only old: $rel"
    missing=$((missing + 1))
  elif ! cmp -s <(normalize "old/$rel") <(normalize "new/$rel"); then
    echo "differs: $rel ($(cmp <(normalize "old/$rel") <(normalize "new/$rel") 2>&1 |
      sed -E 's#^/dev/fd/[0-9]+ /dev/fd/[0-9]+ ##'))"
    differ=$((differ + 1))
  fi
done < <( (cd old && find . -type f; cd ../new && find . -type f) | sed 's#^\./##' | LC_ALL=C sort -u)

echo "regress: $files files, $differ differ, $missing only in one run ($(($(date +%s) - start)) s;" \
  "old $old, new $new; runs in $work)"
[ "$differ" -eq 0 ] && [ "$missing" -eq 0 ]
