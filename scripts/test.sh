#!/usr/bin/env bash
# The README's test command: installs what is missing, builds into build/, runs every test.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash scripts/setup.sh
bash scripts/build.sh
start=$(date +%s)
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 600
echo "test: release suite took $(( $(date +%s) - start )) s"
# Reliability (docs/reliability.md): ASan+UBSan suite, a bounded fuzzing run, Valgrind on the
# Release program. Each prints its own time.
bash scripts/sanitize.sh
bash scripts/fuzz.sh
bash scripts/valgrind.sh
