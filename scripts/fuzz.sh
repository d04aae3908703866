#!/usr/bin/env bash
# Fuzzes the study loader and the path resolver with libFuzzer for a bounded time
# (docs/reliability.md). Builds the two targets of fuzz/ with clang++ into build-fuzz (only
# src/model and src/study, instrumented with ASan + UBSan), seeds them with every study of the
# repository (copied at run time), runs them, and fails when an input crashes, hangs or exhausts
# memory: such inputs are copied into tests/data/fuzz-regressions/{load,path}/ so that
# tests/reliability_test.cpp replays them from then on.
#
# Environment: VACTS_FUZZ_SECONDS (total fuzzing time, default 60: 2/3 loader, 1/3 paths),
# VACTS_JOBS (build parallelism, default 2).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
seconds=${VACTS_FUZZ_SECONDS:-60}
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 2 ]; then
  echo "fuzz: VACTS_FUZZ_SECONDS must be an integer >= 2, got '$seconds'" >&2
  exit 2
fi
jobs=${VACTS_JOBS:-2}
build=build-fuzz
start=$(date +%s)

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++ \
  -DVACTS_FUZZ=ON -DVACTS_TESTS=OFF -DVACTS_BENCHMARKS=OFF -DVACTS_PYTHON=OFF >/dev/null
cmake --build "$build" -j "$jobs" --target study_load_fuzz study_path_fuzz
built=$(date +%s)
echo "fuzz: build took $(( built - start )) s"

# Seed corpora, rebuilt from the repository on every run (nothing duplicated in git).
seeds="$build/seeds"
rm -rf "$seeds"
mkdir -p "$seeds/load" "$seeds/path" "$build/corpus/load" "$build/corpus/path"
n=0
while IFS= read -r -d '' f; do
  n=$((n + 1))
  cp "$f" "$seeds/load/$(printf '%04d' "$n")-$(basename "$f")"
done < <(find studies tests/data/good tests/data/bad fuzz/seeds/load tests/data/fuzz-regressions/load \
           -type f -size -65k -print0 2>/dev/null | sort -z)
# Path seeds: every sweep path written in the studies, against each of the three base studies.
cp fuzz/seeds/path/* "$seeds/path/"
k=0
while IFS= read -r p; do
  for sel in 0 1 2; do
    k=$((k + 1))
    printf "\\x0$sel%s" "$p" > "$seeds/path/study-$k"
  done
done < <(grep -rhoE 'path: *"?[A-Za-z_][^",}]*' studies tests/data/good 2>/dev/null \
           | sed -E 's/path: *"?//' | sort -u)
if [ -d tests/data/fuzz-regressions/path ]; then
  find tests/data/fuzz-regressions/path -type f -exec cp {} "$seeds/path/" \;
fi
echo "fuzz: seeds: $(ls "$seeds/load" | wc -l) study files, $(ls "$seeds/path" | wc -l) paths"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
load_s=$(( seconds * 2 / 3 ))
path_s=$(( seconds - load_s ))
status=0
for target in load path; do
  case $target in load) t=$load_s ;; path) t=$path_s ;; esac
  art="$build/artifacts/$target"
  rm -rf "$art"
  mkdir -p "$art"
  log="$build/fuzz-$target.log"
  set +e
  "$build/fuzz/study_${target}_fuzz" -max_total_time="$t" -max_len=65536 -timeout=5 \
    -rss_limit_mb=2048 -dict=fuzz/study.dict -print_final_stats=1 -artifact_prefix="$art/" \
    "$build/corpus/$target" "$seeds/$target" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || true)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+' "$log" | tail -n 1 || true)
  echo "fuzz: $target: ${t} s, ${execs:-?} executions, ${cov:-no coverage line}, exit $rc"
  found=0
  for a in "$art"/*; do
    [ -e "$a" ] || continue
    found=1
    mkdir -p "tests/data/fuzz-regressions/$target"
    dest="tests/data/fuzz-regressions/$target/$(basename "$a")"
    cp "$a" "$dest"
    echo "fuzz: $target: NEW FAILING INPUT kept as $dest"
  done
  if [ "$rc" -ne 0 ] || [ "$found" -ne 0 ]; then
    status=1
    echo "fuzz: $target failed; the end of $log:" >&2
    tail -n 40 "$log" >&2
  fi
done
echo "fuzz: total $(( $(date +%s) - start )) s"
exit $status
