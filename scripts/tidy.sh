#!/usr/bin/env bash
# Static analysis (docs/reliability.md, "Static analysis"): runs clang-tidy 14 (run-clang-tidy,
# the repository's .clang-tidy) over every .cpp of src/, tests/, benchmarks/ and fuzz/, and over
# the project's own headers they include (include/, tests/support/, fuzz/). Prints one summary
# line (files, warnings, counts by check) and exits 1 when any warning remains in the project's
# files, 2 when it cannot run.
#
# Needs a configured build dir with compile_commands.json: VACTS_BUILD (default build; e.g.
# `cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DVACTS_MPI=ON`). The fuzz targets are
# only in a clang fuzz build, so their files are checked with the flags of a library file of that
# build dir. Takes 23 min of CPU (about 24 s per file): about 12 min on 2 idle cores, 30 min of
# wall measured on the shared 2-core machine; that is why .ci/run does not call it. The full
# clang-tidy output is kept in <build dir>/tidy.log.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
build=${VACTS_BUILD:-build}
db="$build/compile_commands.json"
if [ ! -f "$db" ]; then
  echo "tidy: $db not found: configure $build with cmake first (VACTS_BUILD names the dir)" >&2
  exit 2
fi
for tool in run-clang-tidy clang-tidy python3; do
  if ! command -v "$tool" >/dev/null; then
    echo "tidy: $tool not found (scripts/setup.sh installs clang-tidy)" >&2
    exit 2
  fi
done
start=$(date +%s)

# A compilation database of exactly the project's .cpp files: those of the build dir, plus any
# .cpp of src/ tests/ benchmarks/ fuzz/ it does not compile (the fuzz targets), with the command
# of a library file.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$here" "$db" "$work/compile_commands.json" <<'EOF'
import json, os, sys
root, src_db, out = sys.argv[1], sys.argv[2], sys.argv[3]
dirs = ("src", "tests", "benchmarks", "fuzz")
entries = json.load(open(src_db))
mine = [os.path.join(root, d) + os.sep for d in dirs]
def own(path):
    return any(path.startswith(m) for m in mine)
kept = {}
for e in entries:
    f = os.path.normpath(os.path.join(e["directory"], e["file"]))
    if own(f) and f.endswith(".cpp") and f not in kept:
        kept[f] = e
template = next((e for f, e in sorted(kept.items()) if f.startswith(os.path.join(root, "src"))), None)
if template is None:
    sys.exit("tidy: no file of src/ in " + src_db)
for d in dirs:
    for base, _, files in os.walk(os.path.join(root, d)):
        for name in sorted(files):
            f = os.path.join(base, name)
            if name.endswith(".cpp") and f not in kept:
                e = dict(template)
                old = os.path.normpath(os.path.join(template["directory"], template["file"]))
                if "arguments" in e:
                    e["arguments"] = [f if a in (template["file"], old) else a for a in e["arguments"]]
                    e["arguments"] = [a for i, a in enumerate(e["arguments"])
                                      if a != "-o" and (i == 0 or e["arguments"][i - 1] != "-o")]
                else:
                    e["command"] = e["command"].replace(template["file"], f).split(" -o ")[0] + \
                        " -c " + f
                e["file"] = f
                kept[f] = e
json.dump(list(kept.values()), open(out, "w"), indent=1)
print(len(kept))
EOF
files=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))))" "$work/compile_commands.json")

# Diagnostics of the project's own headers too (the .clang-tidy filter covers include/ only).
log="$build/tidy.log"
status=0
# run-clang-tidy 14 always passes --use-color: the escapes are dropped from the log.
run-clang-tidy -p "$work" -j 2 -quiet \
  -header-filter "^$here/(include|src|tests|benchmarks|fuzz)/" >"$work/raw.log" 2>&1 || status=$?
sed 's/\x1b\[[0-9;]*m//g' "$work/raw.log" >"$log"

# One warning per place and check (a header's warning is reported once per translation unit).
summary=$(python3 - "$here" "$log" <<'EOF'
import collections, os, re, sys
root, log = sys.argv[1], sys.argv[2]
pat = re.compile(r"^(" + re.escape(root) + r"/(?:src|include|tests|benchmarks|fuzz)/[^:]+):(\d+):(\d+): "
                 r"(?:warning|error): .*\[([^\]]+)\]$")
seen = set()
for line in open(log, errors="replace"):
    m = pat.match(line.rstrip("\n"))
    if m:
        seen.add((os.path.normpath(m.group(1)), int(m.group(2)), int(m.group(3)), m.group(4)))
by = collections.Counter(c for *_, c in seen)
print(len(seen), " ".join(f"{c}={n}" for c, n in sorted(by.items())))
EOF
)
warnings=${summary%% *}
counts=${summary#* }
secs=$(( $(date +%s) - start ))
if [ "$warnings" -gt 0 ]; then
  echo "tidy: $files files, $warnings warnings ($counts) in $secs s; details in $log"
  exit 1
fi
if [ "$status" -ne 0 ] && ! grep -q "warning:" "$log"; then
  echo "tidy: run-clang-tidy failed (exit $status) without a project warning; see $log" >&2
  exit 2
fi
echo "tidy: $files files, 0 warnings in $secs s"
