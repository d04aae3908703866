#!/usr/bin/env bash
# MPI sweeps from the command line (tests/cli/sweep_mpi.cmake; docs/sweep.md, section MPI).
# Usage: sweep_mpi.sh SCENARIO MPIEXEC VACTS WORKDIR STUDY [ARGS...]
#
#   identity NP CHUNK [--certify]
#                       mpirun -np NP gives the single-process results.csv byte for byte, and
#                       results.json apart from wall_time_s / threads / ranks; status 1 (error rows);
#                       --certify: both certified, with their certified_<i> columns
#   shard NP SHARD      the same with --shard SHARD
#   reference           the single-process table of STUDY into WORKDIR (for kill and interrupt)
#   kill NP NP2 REF     SIGKILL of mpirun after the first checkpoint with rows, then --resume under
#                       mpirun -np NP2 (it waits for the orphaned ranks' folder lock): the table REF
#   interrupt NP REF    SIGINT to mpirun: the checkpointed rows are kept (no results.csv), mpirun
#                       exits non-zero, then --resume without mpirun completes: the table REF
#   refusal NP          an unfinished sweep without --resume, and an --out that is a file: status 2
#                       from mpirun, exactly one line on stderr, no hang
#
# identity and shard make their single-process reference in WORKDIR/ref-<name>. Every
# mpirun runs under `timeout` (a deadlock fails the test instead of blocking CI), and CTest adds
# its own TIMEOUT. OpenMPI specifics: --oversubscribe (3 ranks on a 2-core CI machine), -q (no
# banners: the test counts stderr lines), OMPI_ALLOW_RUN_AS_ROOT* (CI containers run as root).
set -uo pipefail
scenario=$1 mpiexec=$2 vacts=$3 work=$4 study=$5
shift 5
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$work"
cd "$work" || exit 1

fail() {
  echo "sweep_mpi $scenario: FAIL: $*" >&2
  exit 1
}
mpi() {  # mpi NP ARGS...: vacts under mpirun, killed after 60 s whatever happens
  local np=$1
  shift
  timeout -s KILL 60 "$mpiexec" -q --oversubscribe -np "$np" "$vacts" "$@"
}
reference() {  # reference NAME ARGS...: the single-process table, status 1 (the study has error rows)
  local name=$1
  shift
  rm -rf "ref-$name"
  timeout -s KILL 60 "$vacts" sweep "$study" --out "ref-$name" --threads 2 --no-progress "$@" \
    >/dev/null
  local rc=$?
  [ "$rc" -eq 1 ] || fail "single-process reference exited $rc, expected 1 (error rows)"
}
same_tables() {  # same_tables DIR REF: same CSV bytes; same JSON but for the per-run fields
  cmp "$1/results.csv" "$2/results.csv" || fail "$1/results.csv differs from $2/results.csv"
  /usr/bin/python3 - "$1/results.json" "$2/results.json" <<'PY' || fail "$1/results.json differs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for k in ("wall_time_s", "threads", "ranks", "resumed"):
    a.pop(k, None); b.pop(k, None)
if a != b:
    print("results.json differ in", sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k)))
    sys.exit(1)
PY
}
json_field() {  # json_field FILE KEY
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"
}
# The runs that kill and interrupt pause 20 ms after each 250-row chunk (the fault-injection hook
# VACTS_TEST_CHUNK_DELAY_MS, docs/reliability.md), so that they last about 4 s however fast the
# machine: mpirun passes SIGINT on only a second later. The table is the same as without it.
slow=(-x VACTS_TEST_CHUNK_DELAY_MS=20)
wait_for_rows() {  # wait_for_rows DIR PID: until DIR's checkpoint records rows (PID still running)
  for _ in $(seq 1 600); do
    # grep, not json_field: polled every 20 ms (the checkpoint is replaced atomically)
    if grep -q '"rows_done": [1-9]' "$1/results.checkpoint.json" 2>/dev/null; then return 0; fi
    kill -0 "$2" 2>/dev/null || fail "the sweep ended before its first checkpoint with rows"
    sleep 0.02
  done
  fail "no checkpoint with rows after 12 s"
}

case $scenario in
  reference)
    rm -rf table
    timeout -s KILL 60 "$vacts" sweep "$study" --out table --threads 2 --no-progress >/dev/null
    rc=$?
    [ "$rc" -eq 1 ] || fail "single-process reference exited $rc, expected 1 (error rows)"
    ;;
  identity)
    np=$1 chunk=$2
    shift 2
    reference "np$np" "$@"
    rm -rf "np$np"
    mpi "$np" sweep "$study" --out "np$np" --threads 1 --chunk-rows "$chunk" --no-progress "$@" \
      >/dev/null
    rc=$?
    [ "$rc" -eq 1 ] || fail "mpirun -np $np exited $rc, expected 1 (error rows)"
    same_tables "np$np" "ref-np$np"
    if [ "${1:-}" = --certify ]; then  # the certified_<i> columns travel with the rows
      head -1 "np$np/results.csv" | grep -q ',limit_2,certified_2,' ||
        fail "np$np/results.csv: no certified_<i> columns with --certify"
    fi
    [ "$(json_field "np$np/results.json" ranks)" = "$np" ] || fail "results.json: ranks is not $np"
    ;;
  shard)
    np=$1 shard=$2
    reference shard --shard "$shard"
    rm -rf shard
    mpi "$np" sweep "$study" --out shard --shard "$shard" --threads 1 --chunk-rows 5 --no-progress \
      >/dev/null
    rc=$?
    [ "$rc" -eq 1 ] || fail "mpirun -np $np --shard $shard exited $rc, expected 1"
    same_tables shard ref-shard
    ;;
  kill)
    np=$1 np2=$2 ref=$3
    rm -rf killed
    "$mpiexec" -q --oversubscribe -np "$np" "${slow[@]}" "$vacts" sweep "$study" --out killed \
      --threads 1 --chunk-rows 250 --checkpoint-interval 0.05 --no-progress >/dev/null 2>&1 &
    pid=$!
    wait_for_rows killed $pid
    kill -KILL $pid
    wait $pid 2>/dev/null
    [ ! -f killed/results.csv ] || fail "the sweep completed before it was killed"
    done_rows=$(json_field killed/results.checkpoint.json rows_done)
    echo "killed after $done_rows checkpointed rows"
    mpi "$np2" sweep "$study" --out killed --threads 1 --resume --no-progress >/dev/null
    rc=$?
    [ "$rc" -eq 1 ] || fail "the --resume under mpirun -np $np2 exited $rc, expected 1"
    same_tables killed "$ref"
    [ "$(json_field killed/results.json resumed)" = True ] || fail "results.json: resumed is not true"
    ;;
  interrupt)
    np=$1 ref=$2
    rm -rf interrupted
    "$mpiexec" -q --oversubscribe -np "$np" "${slow[@]}" "$vacts" sweep "$study" --out interrupted \
      --threads 1 --chunk-rows 250 --checkpoint-interval 0.05 --no-progress \
      >/dev/null 2>interrupted.stderr &
    pid=$!
    wait_for_rows interrupted $pid
    kill -INT $pid
    # mpirun sends the ranks SIGCONT, then SIGTERM a second later, then SIGKILL (OpenMPI 4.1);
    # rank 0 checkpoints on SIGTERM and ends the job. A hang is a failure.
    for _ in $(seq 1 300); do
      kill -0 $pid 2>/dev/null || break
      sleep 0.05
    done
    if kill -0 $pid 2>/dev/null; then
      kill -KILL $pid
      fail "mpirun still running 15 s after SIGINT"
    fi
    wait $pid
    rc=$?
    [ "$rc" -ne 0 ] || fail "mpirun exited 0 after SIGINT"
    [ ! -f interrupted/results.csv ] || fail "the sweep completed before it was interrupted"
    done_rows=$(json_field interrupted/results.checkpoint.json rows_done)
    bytes=$(json_field interrupted/results.checkpoint.json bytes)
    [ "$done_rows" -gt 0 ] || fail "no rows kept"
    [ "$(stat -c %s interrupted/results.csv.partial)" -ge "$bytes" ] ||
      fail "the partial table is shorter than its checkpoint"
    echo "interrupted (mpirun status $rc) with $done_rows rows kept; stderr: $(cat interrupted.stderr)"
    timeout -s KILL 60 "$vacts" sweep "$study" --out interrupted --resume --no-progress >/dev/null
    rc=$?
    [ "$rc" -eq 1 ] || fail "the --resume without mpirun exited $rc, expected 1"
    same_tables interrupted "$ref"
    ;;
  refusal)
    np=$1
    rm -rf unfinished afile
    mkdir -p unfinished
    printf 'index\n' >unfinished/results.csv.partial
    printf '{}\n' >unfinished/results.checkpoint.json
    mpi "$np" sweep "$study" --out unfinished --no-progress >/dev/null 2>refusal1.stderr
    rc=$?
    cat refusal1.stderr
    [ "$rc" -eq 2 ] || fail "an unfinished sweep without --resume: mpirun exited $rc, expected 2"
    [ "$(wc -l <refusal1.stderr)" -eq 1 ] || fail "expected one line on stderr"
    grep -q "an unfinished sweep is there" refusal1.stderr || fail "not the refusal message"
    [ "$(cat unfinished/results.csv.partial)" = index ] || fail "the unfinished table was touched"
    : >afile
    mpi "$np" sweep "$study" --out afile/out --no-progress >/dev/null 2>refusal2.stderr
    rc=$?
    cat refusal2.stderr
    [ "$rc" -eq 2 ] || fail "--out under a file: mpirun exited $rc, expected 2"
    [ "$(wc -l <refusal2.stderr)" -eq 1 ] || fail "expected one line on stderr"
    grep -q "cannot write results" refusal2.stderr || fail "not the refusal message"
    ;;
  *)
    fail "unknown scenario"
    ;;
esac
echo "sweep_mpi $scenario: ok"
