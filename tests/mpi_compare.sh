#!/usr/bin/env bash
# tests/mpi_compare.sh — distributed runs (`mpirun -np 2 spurdyn map|sweep|
# basins`, src/cli/dist.h) give output files byte-identical to the serial
# run's, with the work really shared (both ranks computed items); an MPI run
# stopped by SIGTERM keeps its checkpoint and resumes identically on 2 ranks
# and serially; a lost worker rank (kill -9) aborts the job and the resume
# does not redo the finished points; bad input exits 2 with one spurdyn line;
# an error of rank 0 alone (a mismatched --resume) exits 2 without hanging;
# SIGTERM to one worker alone stops the whole job (143) and resumes identically.
#
#   bash tests/mpi_compare.sh path/to/spurdyn path/to/mpirun
#
# One line per check; the last line is "N passed, M failed"; exit status 1
# if any check failed.
set -u

if [ $# -lt 2 ]; then
  echo "usage: bash tests/mpi_compare.sh path/to/spurdyn path/to/mpirun" >&2
  exit 2
fi
B=$1
MPIRUN=$2
case $B in /*) ;; *) B=$PWD/$B ;; esac
T=$(mktemp -d "${TMPDIR:-/tmp}/spurdyn-mpi.XXXXXX")
trap 'rm -rf "$T"' EXIT
cd "$T" || exit 1

# CI containers run as root, which OpenMPI refuses unless told; the CMA
# single-copy mechanism needs ptrace rights containers often lack.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_rmaps_base_oversubscribe=1
MPI=(timeout 300 "$MPIRUN" -np 2 --oversubscribe)

pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   - $1"; }
bad() { fail=$((fail + 1)); echo "FAIL - $1${2:+: $2}"; }
check() { if eval "$2"; then ok "$1"; else bad "$1" "${3:-}"; fi; }
same() { # same DIR1 DIR2 FILES...
  local a=$1 b=$2 f
  shift 2
  for f in "$@"; do cmp -s "$a/$f" "$b/$f" || return 1; done
}
records() { if [ -f "$1/.checkpoint" ]; then grep -c '^R ' "$1/.checkpoint" || true; else echo 0; fi; }
# mpirun may return before its ranks have finished the point they were on
settle() { for _ in $(seq 1 300); do pgrep -f "spurdyn .* -o $1\$" >/dev/null || pgrep -f "spurdyn .* -o $1 " >/dev/null || return 0; sleep 0.1; done; }
# "(... computed per rank: a b)": both counts positive
shared() { grep -Eq 'computed per rank: [1-9][0-9]* [1-9][0-9]*\)' "$1"; }

# Run lengths sized for the work to be shared: rank 1 starts late on a loaded
# machine, and rank 0 alone finished the 150-period transients of before
# once dop853's event handling and the static HDF5 made a run ~2x cheaper
# (map, 30 points: 0.5 s serial).
FAST=(--set solver.transient=1500 --set solver.periods=60)
MAP=(map --x model.omega:0.8:1.6:10 --y model.load:0.06:0.14:3 --tle "${FAST[@]}")
SWEEP=(sweep --param model.omega --from 0.9 --to 1.5 --points 12 --direction both --impact both --tle "${FAST[@]}")
BASINS=(basins --x0 -1.5:1.5:7 --v0 -1:1:4 "${FAST[@]}")
MAP_FILES="map.csv config.ini map.h5"
SWEEP_FILES="sweep.csv bifurcation.csv config.ini sweep.h5"
BASINS_FILES="basins.csv attractors.csv config.ini basins.h5"

# ---- identical results, work shared ----
"$B" "${MAP[@]}" --threads 1 -q -o map1
"${MPI[@]}" "$B" "${MAP[@]}" -o map2 >map2.out 2>map2.err
st=$?
check "map: 2 ranks exit 0 (got $st) and report completion" "[ $st -eq 0 ] && grep -q complete map2.out" \
  "$(cat map2.err)"
check "map: 2 ranks give byte-identical map.csv, config.ini, map.h5" "same map1 map2 $MAP_FILES"
check "map: both ranks computed points" "shared map2.out" "$(cat map2.out)"
check "map: no checkpoint left" "[ ! -e map2/.checkpoint ]"

"$B" "${SWEEP[@]}" --threads 1 -q -o sweep1
"${MPI[@]}" "$B" "${SWEEP[@]}" -o sweep2 >sweep2.out 2>sweep2.err
check "sweep: 2 ranks give byte-identical sweep.csv, bifurcation.csv, config.ini, sweep.h5" \
  "same sweep1 sweep2 $SWEEP_FILES" "$(cat sweep2.err)"
check "sweep: both ranks computed values" "shared sweep2.out" "$(cat sweep2.out)"

CHUNKED=(sweep --param model.omega --from 0.9 --to 1.5 --points 12 --chunks 3 --overlap 2 "${FAST[@]}")
"$B" "${CHUNKED[@]}" --threads 1 -q -o chunk1
"${MPI[@]}" "$B" "${CHUNKED[@]}" -o chunk2 >chunk2.out 2>chunk2.err
check "sweep --chunks 3: 2 ranks give byte-identical files (3 chunks shared out)" "same chunk1 chunk2 $SWEEP_FILES" \
  "$(cat chunk2.err)"
check "sweep --chunks 3: both ranks computed values" "shared chunk2.out" "$(cat chunk2.out)"

"$B" "${BASINS[@]}" --threads 1 -q -o basins1
"${MPI[@]}" "$B" "${BASINS[@]}" -o basins2 >basins2.out 2>basins2.err
check "basins: 2 ranks give byte-identical basins.csv, attractors.csv, config.ini, basins.h5" \
  "same basins1 basins2 $BASINS_FILES" "$(cat basins2.err)"
check "basins: both ranks computed cells" "shared basins2.out" "$(cat basins2.out)"

# ---- stopped by SIGTERM, resumed on 2 ranks and serially ----
# ~1 s a point (RelWithDebInfo, one core): a signal sent once 3 points are
# checkpointed finds the run going even when mpirun forwards it late on a
# loaded machine. 30000 periods (0.28 s a point after the sixth session's
# speed-ups) once let both ranks finish all 12 points before the signal landed.
SLOW=(map --x model.omega:0.8:1.6:6 --y model.load:0.06:0.14:2 --set solver.transient=100000
      --set solver.periods=60)
"$B" "${SLOW[@]}" --threads 1 -q -o slow1
for how in mpi serial; do
  d=stop_$how
  "${MPI[@]}" "$B" "${SLOW[@]}" -q -o $d >/dev/null 2>$d.err &
  pid=$!
  for _ in $(seq 1 600); do [ "$(records $d)" -ge 3 ] && break; sleep 0.1; done
  kill -TERM $pid 2>/dev/null
  wait $pid
  st=$?
  settle $d
  n=$(records $d)
  check "SIGTERM ($how resume): the job ends nonzero (status $st) with no map.csv" "[ $st -ne 0 ] && [ ! -e $d/map.csv ]"
  check "SIGTERM ($how resume): the checkpoint keeps $n points (>= 3, < 12)" "[ $n -ge 3 ] && [ $n -lt 12 ]"
  if [ $how = mpi ]; then
    "${MPI[@]}" "$B" "${SLOW[@]}" --resume -o $d >$d.out 2>&1
  else
    "$B" "${SLOW[@]}" --resume --threads 1 -o $d >$d.out 2>&1
  fi
  check "SIGTERM ($how resume): resumed output identical to the uninterrupted serial run" "same slow1 $d $MAP_FILES" \
    "$(cat $d.out)"
  check "SIGTERM ($how resume): the resume took the $n points from the checkpoint" \
    "grep -q '($n points from the checkpoint)' $d.out" "$(cat $d.out)"
done

# rank of a running `spurdyn map ... -o DIR` (its pid), from OMPI_COMM_WORLD_RANK
rank_pid() {
  local p
  for p in $(pgrep -f "spurdyn map .* -o $2" || true); do
    if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$1"; then echo "$p"; return; fi
  done
}

# ---- SIGTERM to one worker only: the whole job stops, exit 143 ----
d=wterm
"${MPI[@]}" "$B" "${SLOW[@]}" -q -o $d >/dev/null 2>$d.err &
pid=$!
for _ in $(seq 1 600); do [ "$(records $d)" -ge 2 ] && break; sleep 0.1; done
w=$(rank_pid 1 $d)
[ -n "$w" ] && kill -TERM "$w"
wait $pid
st=$?
settle $d
n=$(records $d)
check "SIGTERM to rank 1 only: the job stops with 143 (got $st), no map.csv, $n points kept" \
  "[ -n '$w' ] && [ $st -eq 143 ] && [ ! -e $d/map.csv ] && [ $n -ge 2 ] && [ $n -lt 12 ]" "$(cat $d.err)"
check "SIGTERM to rank 1 only: rank 0 says so in one line" "grep -q 'interrupted by SIGTERM' $d.err" "$(cat $d.err)"
"${MPI[@]}" "$B" "${SLOW[@]}" --resume -o $d >$d.out 2>&1
check "SIGTERM to rank 1 only: resumed output identical to the serial run" "same slow1 $d $MAP_FILES" "$(cat $d.out)"

# ---- a lost worker rank (kill -9): the job aborts, the resume redoes no finished point ----
d=lost
"${MPI[@]}" "$B" "${SLOW[@]}" -q -o $d >/dev/null 2>$d.err &
pid=$!
for _ in $(seq 1 600); do [ "$(records $d)" -ge 3 ] && break; sleep 0.1; done
worker=$(rank_pid 1 $d)
if [ -n "$worker" ]; then
  kill -KILL "$worker"
  wait $pid
  st=$?
  settle $d
  n=$(records $d)
  check "lost rank: the job ends nonzero (status $st), no map.csv, $n points checkpointed" \
    "[ $st -ne 0 ] && [ ! -e $d/map.csv ] && [ $n -ge 3 ]"
  "${MPI[@]}" "$B" "${SLOW[@]}" --resume -o $d >$d.out 2>&1
  check "lost rank: resumed output identical to the serial run" "same slow1 $d $MAP_FILES" "$(cat $d.out)"
  check "lost rank: the resume took the $n points from the checkpoint" \
    "grep -q '($n points from the checkpoint)' $d.out" "$(cat $d.out)"
else
  kill -KILL $pid 2>/dev/null
  wait $pid
  bad "lost rank: found the rank-1 process to kill"
fi

# ---- errors ----
"${MPI[@]}" "$B" map --x model.omega:0.8:1.6:4 --y model.bogus:1:2:2 -o err1 >err1.out 2>err1.err
st=$?
check "bad key under mpirun: exit 2 (got $st)" "[ $st -eq 2 ]"
check "bad key under mpirun: one spurdyn line (workers are silent)" \
  "[ \$(grep -c '^spurdyn: map: --y model.bogus' err1.err) -eq 1 ]" "$(cat err1.err)"
# rank 0 alone fails: the checkpoint of stop_mpi was removed by its resume, so
# make one from another run and resume with different arguments
"${MPI[@]}" "$B" "${SLOW[@]}" -q -o mism >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do [ "$(records mism)" -ge 1 ] && break; sleep 0.1; done
kill -TERM $pid 2>/dev/null
wait $pid
settle mism
"${MPI[@]}" "$B" "${SLOW[@]}" --set model.damping=0.05 --resume -o mism >mism.out 2>mism.err
st=$?
check "mismatched --resume under mpirun (rank 0 alone fails): exit 2, no hang (got $st)" "[ $st -eq 2 ]" \
  "$(cat mism.err)"

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
