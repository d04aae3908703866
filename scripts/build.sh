#!/usr/bin/env bash
# Configures and builds vacts into build/ (Release, with MPI: the mpirun tests of
# tests/cli/sweep_mpi.cmake then run in the normal ctest; setup.sh installs OpenMPI). Extra
# arguments go to cmake's configure step (e.g. -DVACTS_MPI=OFF).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
jobs=${VACTS_JOBS:-$(nproc)}
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f build/Makefile ]; then generator=(-G Ninja); fi
cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DVACTS_MPI=ON "$@" >/dev/null
cmake --build build -j "$jobs"
