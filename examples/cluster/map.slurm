#!/bin/bash
# examples/cluster/map.slurm — a 2000 x 2000 omega-load map with TLE on a
# Slurm cluster (docs/CLUSTER.md). Submit with `sbatch examples/cluster/map.slurm`;
# resubmit the same script after a time-out, a node failure or scancel: it
# resumes from out/map2000/.checkpoint and redoes no finished point.
#SBATCH --job-name=spurdyn-map
#SBATCH --nodes=8
#SBATCH --ntasks-per-node=64          # one rank per core: spurdyn uses 1 thread per rank under MPI
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@120             # SIGTERM 2 min before the limit: ranks finish their point, exit 143
#SBATCH --output=spurdyn-map-%j.log

set -euo pipefail
module load openmpi 2>/dev/null || true   # site-specific; the build must use the same MPI
SPURDYN=${SPURDYN:-$HOME/spurdyn/build/spurdyn}
OUT=${OUT:-$PWD/out/map2000}               # on a shared filesystem: only rank 0 writes it

# -q: no progress bar in a batch log; --resume: a fresh start when there is no checkpoint.
srun "$SPURDYN" map -q --resume \
  --x model.omega:0.5:1.5:2000 --y model.load:0.02:0.2:2000 --tle \
  -c "$PWD/pair.ini" -o "$OUT"
# mpirun works as well: mpirun -np "$SLURM_NTASKS" "$SPURDYN" map ...
