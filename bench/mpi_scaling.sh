#!/usr/bin/env bash
# bench/mpi_scaling.sh — MPI scaling of `spurdyn map` on this machine (1
# process vs `mpirun -np 2`), the measured cost of one ω–F̄ map point with
# TLE at the default run length, and from it the estimate for a 2000 x 2000
# map on a cluster (docs/CLUSTER.md). Prints a Markdown section; called by
# bench/run.sh, or alone:
#
#   bash bench/mpi_scaling.sh build/spurdyn [REPS]
set -euo pipefail
BIN=${1:-build/spurdyn}
REPS=${2:-${BENCH_REPS:-3}}
MPIRUN=$(command -v mpirun || true)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none

echo "## 3c. MPI scaling and the cost of a map point (bench/mpi_scaling.sh)"
echo
if [ -z "$MPIRUN" ] || ! grep -aq "MPI ranks" "$BIN" 2>/dev/null; then
  echo "(no mpirun, or spurdyn built without MPI: skipped)"
  exit 0
fi

# The ω–F̄ plane of the paper's Figs. 9 and 11 with TLE, default run length
# (solver.transient 500, solver.periods 200 mesh periods per point).
MAP=(map -q --x model.omega:0.5:1.5:24 --y model.load:0.02:0.2:8 --tle)
npts=192
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
secs() { /usr/bin/time -f "%e %U %S" "$@" 2>&1 >/dev/null | tail -1; }
: >"$TMP/w1"; : >"$TMP/w2"; : >"$TMP/c1"; : >"$TMP/c2"
load0=$(cut -d' ' -f1 /proc/loadavg)
for r in $(seq 1 "$REPS"); do
  read -r w u s < <(secs "$BIN" "${MAP[@]}" --threads 1 -o "$TMP/one")
  echo "$w" >>"$TMP/w1"; echo "$u + $s" | bc -l >>"$TMP/c1"
  read -r w u s < <(secs "$MPIRUN" -np 2 --oversubscribe "$BIN" "${MAP[@]}" -o "$TMP/two")
  echo "$w" >>"$TMP/w2"; echo "$u + $s" | bc -l >>"$TMP/c2"
done
load1=$(cut -d' ' -f1 /proc/loadavg)
w1=$(median <"$TMP/w1"); w2=$(median <"$TMP/w2"); c1=$(median <"$TMP/c1")
eff=$(echo "$w1 / (2 * $w2)" | bc -l)
per=$(echo "$c1 / $npts" | bc -l)
same="byte-identical (cmp of map.csv, map.h5)"
cmp -s "$TMP/one/map.csv" "$TMP/two/map.csv" && cmp -s "$TMP/one/map.h5" "$TMP/two/map.h5" || same="DIFFERENT"
echo "Command: \`$BIN ${MAP[*]} --threads 1 -o DIR\` against \`mpirun -np 2 --oversubscribe $BIN ${MAP[*]} -o DIR\`;"
echo "medians of $REPS alternating runs; load average $load0 before, $load1 after (other jobs share the cores)."
echo
printf -- "- 1 process, 1 thread: %.2f s wall, %.2f s CPU (%.1f ms CPU per point with TLE)\n" "$w1" "$c1" \
  "$(echo "1000 * $per" | bc -l)"
printf -- "- mpirun -np 2: %.2f s wall (includes mpirun's start-up, about 0.3-0.5 s here)\n" "$w2"
printf -- "- parallel efficiency T1 / (2 T2): %.2f; outputs %s\n" "$eff" "$same"
echo
# The cluster estimate (docs/CLUSTER.md): 4e6 points at the measured cost.
cpu_h=$(echo "4000000 * $per / 3600" | bc -l)
echo "Estimate for a 2000 x 2000 ω–F̄ map with TLE at the same run length: 4·10^6 points x"
printf "%.1f ms = %.0f CPU-hours; with dynamic hand-out and efficiency e the wall time on R ranks is\n" \
  "$(echo "1000 * $per" | bc -l)" "$cpu_h"
printf "%.0f h / (R e): e.g. %.1f h on 256 ranks, %.0f min on 1024 ranks at e = 0.9.\n" "$cpu_h" \
  "$(echo "$cpu_h / (256 * 0.9)" | bc -l)" "$(echo "60 * $cpu_h / (1024 * 0.9)" | bc -l)"
