#!/usr/bin/env bash
# scripts/compare-outputs.sh — the gear outputs compared file by file with a
# checksum manifest made by the code before the analyses moved onto the
# family engine (issue 10): `spurdyn paper --points 200 --set
# solver.periods=200` and a few small runs of sweep (chunks, overlap,
# both directions and impacts, TLE, a rebuilt-pair key), map (TLE, a
# rebuilt-pair key), basins and response. Version lines and wall-clock times
# are masked before hashing (they are the only things allowed to change).
#
#   bash scripts/compare-outputs.sh SPURDYN [MANIFEST]          compare (exit 1 on a difference)
#   bash scripts/compare-outputs.sh SPURDYN MANIFEST --write    (re)write the manifest
#
# MANIFEST defaults to tests/data/outputs.sha256. No network, no reference
# build: the manifest is the reference.
#
# History: made by 389f824 (+ the layers move) before the analyses moved onto
# the family engine, which left all 260 files identical. Rewritten with
# --write after changes meant to change outputs, each stated in its commit:
# the solver.method = auto default (dop853), the TLE continuing the
# classified trajectory, dop853's event state off its dense output, and the pair's tables (scales.csv, stiffness.csv)
# beside every config.ini with the sweep's length_um column; the inline sine of the excitation and dop853's
# eighth root (docs/MODEL.md §9.2b); x_rms without the window's last sample (which repeats its first's phase:
# summary.json and the sweep tables' x_rms, x_rms_um columns only); the stiffness.mean key (0.2.0), which every
# embedded configuration now lists (config.ini, the provenance headers, summary.json's config, the HDF5
# attributes; checked against the previous binary: no data column moved).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
B=$1
case $B in /*) ;; *) B=$PWD/$B ;; esac
M=${2:-$ROOT/tests/data/outputs.sha256}
WRITE=${3:-}
T=$(mktemp -d "${TMPDIR:-/tmp}/spurdyn-compare.XXXXXX")
trap 'rm -rf "$T"' EXIT
cd "$T"
run() { "$B" "$@" -q >/dev/null 2>"$T/err" || { echo "FAIL: spurdyn $*: $(tail -1 "$T/err")"; exit 1; }; }
run paper --points 200 --set solver.periods=200 -o out/paper --threads 2
S="--set solver.transient=40 --set solver.periods=30"
run sweep --param model.omega --from 0.6 --to 1.4 --points 24 --direction both --impact both --tle \
    --chunks 3 --overlap 2 --threads 2 $S -o out/sweep_chunks
run sweep --param model.load --from 0.05 --to 0.3 --points 8 --direction down $S -o out/sweep_load
run sweep --param pair.module --from 4 --to 6 --points 5 $S -o out/sweep_module
run map --x model.omega:0.6:1.4:6 --y model.load:0.05:0.3:4 --tle --impact on --threads 2 $S -o out/map
run map --x model.omega:0.8:1.2:3 --y pair.module:4:6:3 $S -o out/map_module
run basins --x0 -1:1:5 --v0 -1:1:4 --threads 2 --set model.omega=1.1 $S -o out/basins
# continue seeds from a family sweep (--start-sweep) or one steady run
cont() { "$B" continue -q "$@" >/dev/null 2>"$T/err"; r=$?; [ $r -eq 0 ] || [ $r -eq 3 ] || { echo "FAIL: continue $*: $(tail -1 "$T/err")"; exit 1; }; }
cont --param model.omega --from 0.7 --to 0.9 --start-sweep --sweep-points 11 --pd-depth 1 $S -o out/continue_sweep
cont --param model.omega --from 0.8 --to 0.9 $S -o out/continue
run response --param model.omega --from 0.6 --to 1.4 --points 10 --direction both --impact both $S -o out/response
# Masked: "spurdyn X.Y.Z" in headers and attributes, "version": "X.Y.Z" and
# wall_seconds in JSON. HDF5 files and PNGs are left out (their bytes hold
# the version and library internals); their CSV twins are compared.
find out -type f \( -name '*.csv' -o -name '*.ini' -o -name '*.json' -o -name '*.md' -o -name '*.txt' \) | LC_ALL=C sort |
  while read -r f; do
    printf '%s  %s\n' "$(sed -E -e 's/spurdyn [0-9]+\.[0-9]+\.[0-9]+[^ ]*/spurdyn VERSION/g' \
        -e 's/"version": "[^"]*"/"version": "VERSION"/' -e 's/"wall_seconds": [0-9.eE+-]+/"wall_seconds": 0/' "$f" |
        sha256sum | cut -d' ' -f1)" "$f"
  done >"$T/now"
if [ "$WRITE" = --write ]; then
  cp "$T/now" "$M"
  echo "wrote $M ($(wc -l <"$M") files)"
  exit 0
fi
if diff -u "$M" "$T/now" >"$T/diff"; then
  echo "ok: $(wc -l <"$M") files identical to the manifest"
else
  echo "FAIL: outputs differ from $M:"
  grep '^[-+][^-+]' "$T/diff" | head -40
  exit 1
fi
