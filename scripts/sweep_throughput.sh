#!/usr/bin/env bash
# End-to-end throughput of `vacts sweep` (docs/sweep.md "Figures"), one or several builds side by
# side in one run: by default the 1,000,200-row workload of issue #16 (studies/bench/million.yaml:
# the paper's case study, 10 drum radii x 4 RotZ x 5 mount offsets x 5001 inclinations), run by
# each program with 1 thread and with every core, the programs alternating run by run so that
# they meet the same load. Reports per run: wall time, rows/s (results.csv written and renamed,
# results.json written), MB/s of CSV, CPU time per row (user + system), maximum resident memory,
# and the share of the machine's CPU time the hypervisor stole meanwhile (/proc/stat "steal": on a
# shared virtual machine the wall-clock rate falls with it while the CPU time per row does not),
# with the load average at the start. The tables of the programs are compared with cmp (a
# compressed table, e.g. --args "--compress zstd": its uncompressed bytes; the size of the file
# written is reported; the rows counted are those computed, results.json rows.total, also with
# --filter or --top).
# --callgrind: instead, instructions per row (valgrind --tool=callgrind, whole program, 1 thread)
# on the study with its last axis cut to 101 values (20,200 rows for the default study). Valgrind
# does not emulate AVX-512, so the statics kernel runs its AVX2 variant there (the same values;
# natively, on a machine with AVX-512, it runs half as many vector instructions), and the
# certification (--args --certify) its SSE2 batches (docs/reliability.md: Valgrind cannot run
# GCC's AVX2 batches; before session 20 it ran them, so older figures are not comparable).
# Usage: scripts/sweep_throughput.sh [--study FILE] [--threads "1 2"] [--repeat N]
#                                    [--args "sweep options"] [--callgrind] [VACTS ...]
#   (VACTS defaults to build/vacts; e.g. scripts/sweep_throughput.sh ../old/build/vacts build/vacts)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
study=$here/studies/bench/million.yaml
threads="1 $(nproc)"
repeat=1
extra=""
callgrind=0
programs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --study) study=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --args) extra=$2; shift 2 ;;
    --callgrind) callgrind=1; shift ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) programs+=("$1"); shift ;;
  esac
done
[ ${#programs[@]} -gt 0 ] || programs=("$here/build/vacts")
for p in "${programs[@]}"; do
  [ -x "$p" ] || { echo "sweep_throughput: $p is not built (scripts/build.sh)" >&2; exit 2; }
done
[ -f "$study" ] || { echo "sweep_throughput: no study $study" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/vacts-throughput.XXXXXX")
trap 'rm -rf "$work"' EXIT
cp "$study" "$work/study.yaml"
echo "sweep_throughput: $(basename "$study"), $(uname -m), $(nproc) cores," \
     "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
steal_now() { awk '/^cpu /{print $9, $2+$3+$4+$5+$6+$7+$8+$9}' /proc/stat; }
# The table of an output folder: results.csv, results.csv.gz or results.csv.zst.
table_of() {
  local f
  for f in "$1"/results.csv "$1"/results.csv.gz "$1"/results.csv.zst; do
    [ -f "$f" ] && { echo "$f"; return 0; }
  done
  echo "sweep_throughput: no table in $1" >&2
  return 1
}
# The rows a folder's sweep computed (results.json rows.total).
rows_of() {
  /usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["rows"]["total"])' \
    "$1/results.json"
}
# Whether two tables hold the same bytes once uncompressed (Python's gzip and zstandard modules).
same_table() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import gzip, sys
def text(p):
    data = open(p, "rb").read()
    if p.endswith(".gz"):
        return gzip.decompress(data)
    if p.endswith(".zst"):
        import zstandard
        out = []
        while data:
            d = zstandard.ZstdDecompressor().decompressobj()
            out.append(d.decompress(data))
            data = d.unused_data
        return b"".join(out)
    return data
sys.exit(0 if text(sys.argv[1]) == text(sys.argv[2]) else 1)
PY
}

if [ "$callgrind" = 1 ]; then
  command -v valgrind >/dev/null || { echo "sweep_throughput: valgrind is not installed" >&2; exit 2; }
  # The last axis with `count: N` cut to 101 values (or a list axis left as it is).
  awk '/count: [0-9]+/ { last = NR } { line[NR] = $0 } END {
         for (i = 1; i <= NR; i++) { if (i == last) sub(/count: [0-9]+/, "count: 101", line[i]); print line[i] } }' \
      "$study" > "$work/small.yaml"
  for i in "${!programs[@]}"; do
    p=${programs[$i]}
    rm -rf "$work/out"
    # shellcheck disable=SC2086
    valgrind --tool=callgrind --callgrind-out-file="$work/cg.$i" "$p" sweep "$work/small.yaml" \
      --out "$work/out" --threads 1 --no-progress $extra >/dev/null 2>"$work/vg.$i"
    rows=$(rows_of "$work/out")
    ir=$(awk '/^summary:/ {print $2}' "$work/cg.$i")
    awk -v p="$p" -v r="$rows" -v ir="$ir" 'BEGIN {
      printf "%s: %d rows, %.0f instructions, %.1fk instructions per row (whole program, 1 thread)\n",
             p, r, ir, ir / r / 1000 }'
  done
  exit 0
fi

for rep in $(seq "$repeat"); do
  for t in $threads; do
    for i in "${!programs[@]}"; do
      p=${programs[$i]}
      out=$work/out.$i
      rm -rf "$out"
      load=$(cut -d' ' -f1 /proc/loadavg)
      s0=$(steal_now)
      start=$(date +%s.%N)
      # shellcheck disable=SC2086
      /usr/bin/time -f "%U %S %M" -o "$work/cpu" \
        "$p" sweep "$work/study.yaml" --out "$out" --threads "$t" --no-progress $extra >/dev/null
      end=$(date +%s.%N)
      s1=$(steal_now)
      rows=$(rows_of "$out")
      bytes=$(stat -c %s "$(table_of "$out")")
      read -r user sys rss < "$work/cpu"
      awk -v p="$p" -v r="$rows" -v s="$start" -v e="$end" -v t="$t" -v b="$bytes" -v u="$user" \
          -v y="$sys" -v m="$rss" -v l="$load" -v st="$s0 $s1" 'BEGIN {
        split(st, x, " ");
        printf "%s, threads %d: %d rows in %.2f s, %.0f rows/s, %.1f MB/s written (%d bytes), %.2f us CPU per row, %.1f MB resident, steal %.0f%%, load %s\n",
               p, t, r, e - s, r / (e - s), b / (e - s) / 1e6, b, (u + y) / r * 1e6, m / 1024,
               100 * (x[3] - x[1]) / (x[4] - x[2] + 1e-9), l }'
    done
    for i in "${!programs[@]}"; do
      [ "$i" = 0 ] && continue
      a=$(table_of "$work/out.0") b=$(table_of "$work/out.$i")
      if cmp -s "$a" "$b" || same_table "$a" "$b"; then
        echo "  $(basename "$b") of ${programs[$i]} and ${programs[0]}: identical"
      else
        echo "  $(basename "$b") of ${programs[$i]} and ${programs[0]}: DIFFERENT"
      fi
    done
  done
done
