#!/usr/bin/env bash
# Layout rules of issue #12 that a grep can check (docs/architecture.md), run by CTest as `layout`:
#   include  an algorithm area (model, kinematics, dynamics, wrench, control, sim, optimize)
#            includes yaml-cpp, nlohmann or a vacts/study/ header (they take typed settings);
#   lines    a source file (src/, include/, python/, C++) has over 700 lines;
#   outside  a tracked file names a path outside the repository: the design folder of the project's
#            first sessions (shared/design, the paper's folder), an absolute /work/ or /home/ path,
#            or a relative ../ path that climbs out of the checkout from the file's folder
#            (tests/data/bad/ and fuzz/ hold such paths as hostile input on purpose).
#
#   scripts/check_layout.sh [REPO]   exit 0: no violation beyond the known offenders; 1 otherwise;
#                                    77 (skipped) outside a git checkout
#
# KNOWN lists the offenders of the tree this script was written on, which other branches of the
# round remove; each is printed as "known:", a listed one that is gone as "fixed (remove it from
# KNOWN)". Empty the list as they go: a new violation fails at once.
set -uo pipefail
repo=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$repo" || exit 2
repo=$(pwd -P)
if ! git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "check_layout: $repo is not a git checkout (the rules read the tracked files); skipped"
  exit 77
fi

KNOWN=()

found=()
# include: the algorithm areas see neither file formats nor the study reader.
for area in model kinematics dynamics wrench control sim optimize; do
  for f in $(git ls-files "src/$area" "include/vacts/$area" | grep -E '\.(cpp|hpp|h)$'); do
    if grep -qE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](yaml-cpp/|nlohmann/|vacts/study/)' "$f"; then
      found+=("include $f")
    fi
  done
done
# lines: one concept per file.
for f in $(git ls-files src include python | grep -E '\.(cpp|hpp|h|cc)$'); do
  n=$(wc -l <"$f")
  if [ "$n" -gt 700 ]; then found+=("lines $f"); fi
done
# outside: paths that leave the repository (one git grep over the tracked text files).
skip='^(tests/data/bad/|fuzz/|scripts/check_layout\.sh(:|$)|scripts/check_deb\.sh(:|$))'
while IFS= read -r f; do
  found+=("outside $f")
done < <(git grep -lIE 'shared/design|shared/paper|/work/|/home/' | grep -vE "$skip")
declare -A climbs=()
while IFS= read -r hit; do
  f=${hit%%:*}
  rel=${hit#*:}
  [ -n "${climbs[$f]:-}" ] && continue
  target=$(realpath -m "$(dirname "$f")/$rel")
  case "$target/" in "$repo"/*) ;; *) climbs[$f]=1 ;; esac
done < <(git grep -oIE '(\.\./)+[A-Za-z0-9_.-]*' | grep -vE "$skip")
for f in "${!climbs[@]}"; do
  case " ${found[*]} " in *" outside $f "*) ;; *) found+=("outside $f") ;; esac
done

fail=0
for v in "${found[@]}"; do
  known=0
  for k in "${KNOWN[@]}"; do [ "$k" = "$v" ] && known=1; done
  if [ "$known" = 1 ]; then
    echo "known: $v"
  else
    echo "violation: $v"
    fail=1
  fi
done
for k in "${KNOWN[@]}"; do
  still=0
  for v in "${found[@]}"; do [ "$k" = "$v" ] && still=1; done
  [ "$still" = 1 ] || echo "fixed (remove it from KNOWN): $k"
done
echo "check_layout: ${#found[@]} violations, $fail new"
exit "$fail"
