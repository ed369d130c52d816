#!/usr/bin/env bash
# tests/cli_sweep.sh — `spurdyn sweep` end to end: help, the three output
# files (provenance, CSV headers and shapes, empty tle column without --tle,
# numeric with it), --points-only (the same points and rows, the sampled
# columns empty), byte-identical output for --threads 1 and 2, the
# config.ini round trip, -q, the progress bar on a terminal, one-line exit-2
# errors for bad arguments, and exit 3 with '# INCOMPLETE' and the partial
# rows on a numerical fault.
#
#   bash tests/cli_sweep.sh path/to/spurdyn        (from the repository root)
#
# One line per check; the last line is "N passed, M failed"; exit status 1
# if any check failed.
set -u

if [ $# -lt 1 ]; then
  echo "usage: bash tests/cli_sweep.sh path/to/spurdyn" >&2
  exit 2
fi
B=$1
case $B in /*) ;; *) B=$PWD/$B ;; esac
T=$(mktemp -d "${TMPDIR:-/tmp}/spurdyn-cli-sweep.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   - $1"; }
bad() { fail=$((fail + 1)); echo "FAIL - $1${2:+: $2}"; }
# data rows of a CSV (no '#' comments, no header)
rows() { grep -v '^#' "$1" | tail -n +2 | wc -l | tr -d ' '; }
header() { grep -v '^#' "$1" | head -1; }

if [ ! -x "$B" ]; then
  bad "binary $B exists and is executable"
  echo "$pass passed, $fail failed"
  exit 1
fi
FAST=(--set solver.transient=20 --set solver.periods=20)
SWEEP=(sweep --param model.omega --from 1 --to 1.6 --points 4 --direction both --impact both "${FAST[@]}")

# ----- help ------------------------------------------------------------------
out=$("$B" sweep --help 2>"$T/err"); rc=$?
if [ $rc -eq 0 ] && printf '%s' "$out" | grep -q '^usage: spurdyn sweep' && [ ! -s "$T/err" ]; then
  ok "sweep --help: exit 0, usage on stdout"
else
  bad "sweep --help: exit 0, usage on stdout" "rc=$rc"
fi
if "$B" --help | grep -q '^  sweep '; then ok "spurdyn --help lists sweep"; else bad "spurdyn --help lists sweep"; fi

# ----- a run -----------------------------------------------------------------
"$B" "${SWEEP[@]}" --threads 1 -o "$T/a" >"$T/a.out" 2>"$T/a.err"; rc=$?
if [ $rc -eq 0 ] && [ ! -s "$T/a.err" ]; then ok "sweep exits 0, nothing on stderr"; else bad "sweep exits 0" "rc=$rc $(head -2 "$T/a.err")"; fi
for f in sweep.csv bifurcation.csv config.ini; do
  if [ -s "$T/a/$f" ]; then ok "writes $f"; else bad "writes $f"; fi
done
if grep -q 'complete (16 of 16 values, 4 segments' "$T/a.out"; then ok "summary line on stdout"; else bad "summary line on stdout" "$(cat "$T/a.out")"; fi
if ls "$T/a" | grep -qv -e '^sweep.csv$' -e '^bifurcation.csv$' -e '^config.ini$' -e '^sweep.h5$' -e '^scales.csv$' -e '^stiffness.csv$'; then
  bad "no temporary files left" "$(ls "$T/a")"
else
  ok "no temporary files left"
fi

h=$(header "$T/a/sweep.csv")
if [ "$h" = "value,direction,impact,period,tle,x_min,x_max,x_rms,F_max,disengaged_fraction,back_contact,tle_error,motion,speed_rpm,mesh_frequency_hz,x_min_um,x_max_um,x_rms_um,F_max_N,length_um" ]; then
  ok "sweep.csv header"
else
  bad "sweep.csv header" "$h"
fi
h=$(header "$T/a/bifurcation.csv")
if [ "$h" = "value,direction,impact,x,v" ]; then ok "bifurcation.csv header"; else bad "bifurcation.csv header" "$h"; fi
n=$(rows "$T/a/sweep.csv")
if [ "$n" = 16 ]; then ok "sweep.csv: 4 values x 2 directions x 2 impact settings = 16 rows"; else bad "sweep.csv rows" "$n"; fi
n=$(rows "$T/a/bifurcation.csv")
if [ "$n" = $((16 * 21)) ]; then ok "bifurcation.csv: periods + 1 points per row"; else bad "bifurcation.csv rows" "$n"; fi
for f in sweep.csv bifurcation.csv; do
  l1=$(head -1 "$T/a/$f")
  case $l1 in
    "# spurdyn "*" sweep "*": --param model.omega --from 1 --to 1.6 --points 4 --direction both --impact both")
      ok "$f: provenance names the sweep arguments" ;;
    *) bad "$f: provenance names the sweep arguments" "$l1" ;;
  esac
  if grep -q '^#   \[model\]$' "$T/a/$f" && grep -q '^#   periods = 20$' "$T/a/$f"; then
    ok "$f: provenance holds the effective configuration"
  else
    bad "$f: provenance holds the effective configuration"
  fi
  if grep -q -- '--threads' "$T/a/$f"; then bad "$f: --threads is not in the provenance"; else ok "$f: --threads is not in the provenance"; fi
done
shape=$(grep -v '^#' "$T/a/sweep.csv" | tail -n +2 | awk -F, '
  NF != 20 { print "fields " NF; exit }
  $5 != "" { print "tle not empty: " $5; exit }
  $12 != "" { print "tle_error not empty: " $12; exit }
  ($4 > 0 && $13 != "periodic") || ($4 == 0 && $13 != "unresolved") { print "motion " $13 " with period " $4; exit }
  $2 != "up" && $2 != "down" { print "direction " $2; exit }
  $3 != "on" && $3 != "off" { print "impact " $3; exit }
  $11 != 0 && $11 != 1 { print "back_contact " $11; exit }
  $10 < 0 || $10 > 1 { print "disengaged_fraction " $10; exit }
  { order = order $2 "/" $3 ":" $1 " " }
  END { print order }')
want="up/on:1 up/on:1.2 up/on:1.4 up/on:1.6 down/on:1.6 down/on:1.4 down/on:1.2 down/on:1 up/off:1 up/off:1.2 up/off:1.4 up/off:1.6 down/off:1.6 down/off:1.4 down/off:1.2 down/off:1 "
if [ "$shape" = "$want" ]; then ok "sweep.csv: 13 fields, tle and tle_error empty, motion periodic where a period was found (else unresolved), rows in the fixed order"; else bad "sweep.csv fields and order" "$shape"; fi

# ----- determinism over thread counts ---------------------------------------
"$B" "${SWEEP[@]}" --threads 2 -o "$T/b" -q; rc=$?
same=1
for f in sweep.csv bifurcation.csv config.ini; do cmp -s "$T/a/$f" "$T/b/$f" || same=0; done
if [ $rc -eq 0 ] && [ $same = 1 ]; then ok "--threads 1 and 2: byte-identical files"; else bad "--threads 1 and 2: byte-identical files" "rc=$rc"; fi
"$B" "${SWEEP[@]}" -o "$T/c" -q; rc=$?
same=1
for f in sweep.csv bifurcation.csv config.ini; do cmp -s "$T/a/$f" "$T/c/$f" || same=0; done
if [ $rc -eq 0 ] && [ $same = 1 ]; then ok "default --threads: byte-identical files"; else bad "default --threads: byte-identical files" "rc=$rc"; fi

# --points-only: the same Poincare points and the same rows but for the
# sampled columns (x_min, x_max, x_rms, F_max and their um/N copies), which
# are empty; the flag is in the provenance (a checkpoint's identity).
"$B" "${SWEEP[@]}" --points-only -o "$T/po" -q; rc=$?
po=$(paste -d'|' <(grep -v '^#' "$T/a/sweep.csv") <(grep -v '^#' "$T/po/sweep.csv") | tail -n +2 | awk -F'|' '
  { split($1, a, ","); n = split($2, b, ",")
    if (n != 20) { print "fields " n; exit }
    for (j = 1; j <= 20; ++j) {
      sampled = (j >= 6 && j <= 9) || (j >= 16 && j <= 19)
      if (sampled && b[j] != "") { print "row " NR " column " j " not empty: " b[j]; exit }
      if (sampled && a[j] == "") { print "row " NR " column " j " empty without --points-only"; exit }
      if (!sampled && a[j] != b[j]) { print "row " NR " column " j ": " a[j] " vs " b[j]; exit }
    }
    rows++ }
  END { print rows }')
if [ $rc -eq 0 ] && [ "$po" = 16 ] && cmp -s <(grep -v '^#' "$T/a/bifurcation.csv") <(grep -v '^#' "$T/po/bifurcation.csv"); then
  ok "--points-only: the same Poincare points and rows, the sampled columns empty"
else
  bad "--points-only: the same Poincare points and rows, the sampled columns empty" "rc=$rc $po"
fi
if head -1 "$T/po/sweep.csv" | grep -q -- '--impact both --points-only$'; then ok "--points-only in the provenance"; else bad "--points-only in the provenance" "$(head -1 "$T/po/sweep.csv")"; fi

# config.ini reads back to the same sweep.
"$B" sweep --param model.omega --from 1 --to 1.6 --points 4 --direction both --impact both -c "$T/a/config.ini" -o "$T/d" -q; rc=$?
if [ $rc -eq 0 ] && cmp -s "$T/a/sweep.csv" "$T/d/sweep.csv"; then ok "config.ini round trip: same sweep.csv"; else bad "config.ini round trip" "rc=$rc"; fi

out=$("$B" "${SWEEP[@]}" -o "$T/e" -q 2>&1)
if [ -z "$out" ]; then ok "-q: silent"; else bad "-q: silent" "$out"; fi

# --tle: a number in every row (negative for the stable period-1 motion in
# permanent contact).
"$B" sweep --param model.omega --from 0.9 --to 1.3 --points 3 --impact off --tle -q -o "$T/t" \
  --set solver.transient=60 --set solver.periods=60 --set model.load=0.5; rc=$?
tle=$(grep -v '^#' "$T/t/sweep.csv" | tail -n +2 | awk -F, '!($5 < 0 && $5 > -0.2) { print "row " NR ": " $5 } END { print NR }')
if [ $rc -eq 0 ] && [ "$tle" = 3 ]; then ok "--tle: negative TLE in every row"; else bad "--tle column" "rc=$rc $tle"; fi
if head -1 "$T/t/sweep.csv" | grep -q -- '--impact off --tle$'; then ok "--tle in the provenance"; else bad "--tle in the provenance" "$(head -1 "$T/t/sweep.csv")"; fi

# Progress bar with ETA on a terminal (stderr a pty).
if python3 - "$B" sweep --param model.omega --from 1 --to 1.6 --points 3 "${FAST[@]}" -o "$T/p" <<'EOF'
import os, pty, sys
pid, fd = pty.fork()
if pid == 0:
    os.execv(sys.argv[1], sys.argv[1:])
out = b""
while True:
    try:
        d = os.read(fd, 4096)
    except OSError:
        break
    if not d:
        break
    out += d
_, st = os.waitpid(pid, 0)
sys.exit(0 if os.WEXITSTATUS(st) == 0 and b"ETA" in out and b"sweep [" in out else 1)
EOF
then ok "progress bar with ETA on a terminal"; else bad "progress bar with ETA on a terminal"; fi
"$B" sweep --param model.omega --from 1 --to 1.6 --points 3 "${FAST[@]}" -o "$T/p2" >/dev/null 2>"$T/p2.err"
if [ ! -s "$T/p2.err" ]; then ok "no progress bar when stderr is not a terminal"; else bad "no progress bar off a terminal"; fi

# ----- bad arguments: exit 2, one line naming the argument ------------------
# usage NAME NEEDLE ARGS...: `spurdyn sweep -o DIR ARGS...` exits 2, exactly one line on stderr containing
# NEEDLE and "allowed" (or "unknown option"), no output directory.
usage() {
  local name=$1 needle=$2
  shift 2
  rm -rf "$T/u"
  "$B" sweep -o "$T/u" "$@" >"$T/u.out" 2>"$T/u.err"
  local rc=$? lines
  lines=$(wc -l <"$T/u.err" | tr -d ' ')
  if [ $rc -eq 2 ] && [ "$lines" = 1 ] && grep -q -- "$needle" "$T/u.err" && grep -q -e allowed -e 'unknown option' "$T/u.err" \
     && [ ! -e "$T/u" ]; then
    ok "$name: exit 2, one line naming '$needle'"
  else
    bad "$name: exit 2, one line naming '$needle'" "rc=$rc lines=$lines $(head -2 "$T/u.err" | tr '\n' ' ')"
  fi
}
P=(--from 1 --to 2 --points 3)
usage "missing --param" "--param" "${P[@]}"
usage "missing --points" "--points" --param model.omega --from 1 --to 2
usage "missing --from" "--from" --param model.omega --to 2 --points 3
usage "unknown key" "model.omgea" --param model.omgea "${P[@]}"
usage "integer key" "pinion.teeth" --param pinion.teeth "${P[@]}"
usage "enum key" "solver.method" --param solver.method "${P[@]}"
usage "start-state key" "initial.x" --param initial.x "${P[@]}"
usage "--points 1" "--points" --param model.omega --from 1 --to 2 --points 1
usage "--points abc" "--points" --param model.omega --from 1 --to 2 --points abc
usage "--from == --to" "from != to" --param model.omega --from 1 --to 1 --points 3
usage "--from not a number" "--from" --param model.omega --from x1 --to 2 --points 3
usage "--to nan" "--to" --param model.omega --from 1 --to nan --points 3
usage "--from outside the key's range" "model.omega" --param model.omega --from 0 --to 2 --points 3
usage "--direction sideways" "--direction" --param model.omega "${P[@]}" --direction sideways
usage "--impact maybe" "--impact" --param model.omega "${P[@]}" --impact maybe
usage "--threads 0" "--threads" --param model.omega "${P[@]}" --threads 0
usage "--threads without a value" "--threads" --param model.omega "${P[@]}" --threads
usage "unknown option" "--bogus" --param model.omega "${P[@]}" --bogus
usage "bad --set" "model.omega" --param model.omega "${P[@]}" --set model.omega=-1

# ----- numerical faults: exit 3, partial rows, '# INCOMPLETE' ----------------
"$B" sweep --param model.omega --from 1 --to 1.5 --points 3 --impact off -o "$T/f" -q \
  --set solver.transient=3 --set solver.periods=3 --set initial.x=1e300 --set initial.v=1e300 2>"$T/f.err"; rc=$?
if [ $rc -eq 3 ] && [ "$(wc -l <"$T/f.err" | tr -d ' ')" = 1 ] && grep -q 'numerical fault at model.omega = 1 (direction up' "$T/f.err"; then
  ok "fault at the first value: exit 3, one line naming the value"
else
  bad "fault at the first value: exit 3" "rc=$rc $(head -2 "$T/f.err" | tr '\n' ' ')"
fi
for f in sweep.csv bifurcation.csv; do
  if [ -f "$T/f/$f" ] && tail -1 "$T/f/$f" | grep -q '^# INCOMPLETE: model.omega = 1 ' && [ "$(rows "$T/f/$f")" = 0 ]; then
    ok "fault: $f ends with '# INCOMPLETE', no rows"
  else
    bad "fault: $f ends with '# INCOMPLETE'" "$(tail -1 "$T/f/$f" 2>&1)"
  fi
done
# Rattling under strong excitation trips the event cap part-way up.
STORM=(sweep --param model.ste --from 0 --to 3 --points 6 --impact on --direction both --set solver.transient=30
       --set solver.periods=30 --set solver.max_events_per_period=10 --set model.omega=3 --set model.load=0.02 -q)
"$B" "${STORM[@]}" --threads 1 -o "$T/g1" 2>"$T/g.err"; rc=$?
"$B" "${STORM[@]}" --threads 2 -o "$T/g2" 2>/dev/null
n=$(rows "$T/g1/sweep.csv")
if [ $rc -eq 3 ] && [ "$n" -ge 1 ] && [ "$n" -lt 12 ] && tail -1 "$T/g1/sweep.csv" | grep -q '^# INCOMPLETE: model.ste = '; then
  ok "fault part-way: exit 3, $n good rows kept, '# INCOMPLETE' names the value"
else
  bad "fault part-way" "rc=$rc rows=$n $(tail -1 "$T/g1/sweep.csv")"
fi
if cmp -s "$T/g1/sweep.csv" "$T/g2/sweep.csv" && cmp -s "$T/g1/bifurcation.csv" "$T/g2/bifurcation.csv"; then
  ok "fault part-way: byte-identical for --threads 1 and 2"
else
  bad "fault part-way: byte-identical for --threads 1 and 2"
fi

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
