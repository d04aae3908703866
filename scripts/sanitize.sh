#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer + UndefinedBehaviorSanitizer (-DVACTS_SANITIZE=ON,
# -O1, line tables only (-g1: symbolised reports, quicker to build), assertions on) into build-asan and runs it with CTest (docs/reliability.md).
# The library's areas are compiled as unity builds (CMAKE_UNITY_BUILD: each area's files in
# batches of 8, so that the headers they share, Eigen's templates, nlohmann::json, yaml-cpp and
# CLI11, are parsed and instantiated once per batch; CGAL's one file, src/wrench/hull.cpp, is a
# target of its own): about a quarter less CPU for the library and the program, a sixth of the
# whole build (docs/reliability.md "CI time"). Files with options of their own (the kernels' -ffp-contract=off,
# the certification's -frounding-math) are compiled alone, as CMake does for any file with
# COMPILE_OPTIONS; the Release build in build/ compiles every file alone, which is what catches a
# file that does not include what it uses.
# Any sanitizer report fails the test that triggered it (halt_on_error), hence this script.
#
# Tests excluded under ASan: those labelled `slow` (set by their owners for tests that take
# minutes under a 2-5x sanitizer slowdown) and the regex in VACTS_ASAN_EXCLUDE (default below);
# docs/reliability.md lists which and why.
#
# Environment: VACTS_JOBS (build and test parallelism, default 2), VACTS_ASAN_EXCLUDE (a CTest
# regex of test names to skip; default: none beyond the `slow` label).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
jobs=${VACTS_JOBS:-2}
build=build-asan
start=$(date +%s)
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f "$build/Makefile" ]; then generator=(-G Ninja); fi
cmake -S . -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DVACTS_SANITIZE=ON -DVACTS_BENCHMARKS=OFF -DVACTS_TESTS=ON -DVACTS_PYTHON=OFF \
  -DCMAKE_UNITY_BUILD=ON >/dev/null
cmake --build "$build" -j "$jobs"
built=$(date +%s)
echo "sanitize: build took $(( built - start )) s"

# detect_leaks: LeakSanitizer at exit; halt_on_error and -fno-sanitize-recover: the first report
# ends the test with a failure; print_stacktrace: UBSan reports say where.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
exclude=()
if [ -n "${VACTS_ASAN_EXCLUDE:-}" ]; then exclude=(-E "$VACTS_ASAN_EXCLUDE"); fi
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 900 -LE slow "${exclude[@]}"
echo "sanitize: tests took $(( $(date +%s) - built )) s; total $(( $(date +%s) - start )) s"
