#!/usr/bin/env bash
# Installs every Debian 12 package that vacts needs to build, test, benchmark and plot.
# Idempotent: packages already present are left as they are; nothing is downloaded otherwise.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev                # linear algebra (fixed-size types on the hot path)
  coinor-libipopt-dev          # Ipopt (with MUMPS) for the design optimisation
  libnlopt-cxx-dev             # NLopt: global search (DIRECT-L, multistart)
  libcgal-dev libgmp-dev libmpfr-dev   # CGAL convex hulls: coupled wrench sets, test oracle
  libsuitesparse-dev           # SPQR/CHOLMOD: sparse kinematics for large systems
  libyaml-cpp-dev              # study files
  nlohmann-json3-dev           # result metadata, --json output
  libfmt-dev                   # {fmt}'s Dragonbox: the shortest round-trip numbers of the tables
  libcli11-dev                 # command line
  libtbb-dev                   # parallel sweeps
  libssl-dev                   # SHA-256 of study files recorded in results
  zlib1g-dev                   # gzip result tables (vacts sweep --compress gzip)
  libzstd-dev                  # zstd result tables (vacts sweep --compress zstd)
  libglpk-dev                  # LP oracle in the tests (thrust space, capacity margin)
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin   # optional distributed sweeps (-DVACTS_MPI=ON)
  clang libclang-rt-14-dev     # libFuzzer and sanitizer runtimes
  clang-tidy                   # scripts/tidy.sh: static analysis (run-clang-tidy)
  valgrind
  python3-matplotlib python3-numpy   # plots (run with /usr/bin/python3)
  python3-yaml                 # study files in the independent reference (scripts/reference/)
  pybind11-dev python3-pybind11 python3-dev   # the Python module `vacts` (python/, docs/model.md §15)
  python3-pandas               # vacts.sweep/simulate return DataFrames; the examples use them
  python3-zstandard            # pandas' reader of results.csv.zst (--compress zstd)
  python3-pytest               # the module's tests (python/tests, run by ctest)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
