#!/usr/bin/env bash
# Builds the Debian package of build/ (cpack -G DEB) and checks it (docs/model.md §15):
#   bash scripts/check_deb.sh            # content, dependencies, and the program, the Python
#                                        # module and examples/cpp run from its unpacked files
#   bash scripts/check_deb.sh --docker   # also installs it with apt in a clean debian:12 container
#                                        # (needs a Docker daemon and Debian's archive) and runs it
# CTest runs the first form without the examples/cpp step (package_deb, VACTS_DEB_QUICK=1).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${VACTS_BUILD:-$here/build}
docker=0
[ "${1:-}" = "--docker" ] && docker=1
fail() { echo "check_deb: $*" >&2; exit 1; }

start=$(date +%s)
work=$(mktemp -d "$build/deb-check.XXXXXX")
trap 'rm -rf "$work"' EXIT
(cd "$build" && cpack -G DEB -B "$work/pkg" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log" >&2; fail "cpack failed"; }
deb=$(ls "$work"/pkg/vacts_*.deb)
echo "check_deb: built $(basename "$deb") ($(du -k "$deb" | cut -f1) kB) in $(( $(date +%s) - start )) s"

# Control fields: name, version, architecture, and the dependencies a Debian 12 system must bring.
# dpkg-deb -f parses the control file (a malformed field fails here).
[ "$(dpkg-deb -f "$deb" Package)" = vacts ] || fail "Package field"
[ "$(dpkg-deb -f "$deb" Architecture)" = amd64 ] || fail "Architecture field"
depends=$(dpkg-deb -f "$deb" Depends) || fail "unparsable control file"
for d in libc6 libstdc++6 libyaml-cpp libtbb libssl libnlopt libipopt python3-pandas libeigen3-dev \
         nlohmann-json3-dev libcgal-dev libzstd-dev python3-zstandard; do
  grep -q "$d" <<<"$depends" || fail "Depends lacks $d: $depends"
done

# Content: the program, headers, libraries, CMake package, Python module.
content=$(dpkg-deb -c "$deb" | awk '{print $6}')
for f in ./usr/bin/vacts ./usr/include/vacts/study/study.hpp ./usr/include/vacts/wrench/analysis.hpp \
         ./usr/lib/libvacts_wrench.a ./usr/lib/libvacts_hull.a ./usr/lib/cmake/vacts/vactsConfig.cmake \
         ./usr/lib/cmake/vacts/vactsConfigVersion.cmake ./usr/lib/cmake/vacts/vactsTargets.cmake \
         ./usr/lib/python3/dist-packages/vacts/__init__.py; do
  grep -qx "$f" <<<"$content" || fail "the package lacks $f"
done
grep -q '^./usr/lib/python3/dist-packages/vacts/_vacts.*\.so$' <<<"$content" || fail "no extension module"
if grep -q '/build/\|/work/' <<<"$content"; then fail "build paths in the package"; fi

# Unpacked (dpkg -x, no installation): the program and the module give what build/ gives.
dpkg-deb -x "$deb" "$work/root"
study=$here/studies/paper/case_study.yaml
cmp <("$work/root/usr/bin/vacts" analyze "$study" --json) <("$build/vacts" analyze "$study" --json) \
  || fail "the packaged program's analysis differs"
PYTHONPATH=$work/root/usr/lib/python3/dist-packages /usr/bin/python3 -c "
import sys, vacts
assert vacts.__file__.startswith('$work/root/'), vacts.__file__
print('check_deb: packaged module', vacts.__version__, 'margin', vacts.analyze(sys.argv[1])['capacity_margin'])
" "$study"
if [ "${VACTS_DEB_QUICK:-0}" != 1 ]; then
  # The CMake package is relocatable: examples/cpp against the unpacked /usr.
  cmake -S "$here/examples/cpp" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/root/usr" >/dev/null
  cmake --build "$work/example" >/dev/null
  "$work/example/capacity_margin" "$study"
fi
if [ $docker = 1 ]; then
  cp "$deb" "$work/vacts.deb"
  docker run --rm -v "$work:/deb:ro" -v "$here/studies:/studies:ro" debian:12 sh -ec '
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq /deb/vacts.deb >/dev/null
    vacts analyze /studies/paper/case_study.yaml
    python3 -c "import vacts; print(vacts.analyze(\"/studies/paper/case_study.yaml\")[\"capacity_margin\"])"'
fi
echo "check_deb: ok in $(( $(date +%s) - start )) s"
