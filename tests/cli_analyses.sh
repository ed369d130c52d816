#!/usr/bin/env bash
# tests/cli_analyses.sh — `spurdyn map`, `spurdyn basins` and `spurdyn
# response` end to end: help, output files (provenance, CSV headers,
# shapes), byte-identical output for --threads 1 and 2, the config.ini round
# trip, the known answers (map: period 1 and no disengagement at large load
# without impact; basins: the two coexisting attractors of Fig. 8e without
# impact; response: the linear closed form, the up/down hysteresis), -q and
# the progress bar, one-line exit-2 errors for bad arguments, and exit 3
# with '# INCOMPLETE' on a numerical fault.
#
#   bash tests/cli_analyses.sh path/to/spurdyn        (from the repository root)
#
# One line per check; the last line is "N passed, M failed"; exit status 1
# if any check failed.
set -u

if [ $# -lt 1 ]; then
  echo "usage: bash tests/cli_analyses.sh path/to/spurdyn" >&2
  exit 2
fi
B=$1
case $B in /*) ;; *) B=$PWD/$B ;; esac
T=$(mktemp -d "${TMPDIR:-/tmp}/spurdyn-cli-analyses.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   - $1"; }
bad() { fail=$((fail + 1)); echo "FAIL - $1${2:+: $2}"; }
rows() { grep -v '^#' "$1" | tail -n +2 | wc -l | tr -d ' '; }
header() { grep -v '^#' "$1" | head -1; }
data() { grep -v '^#' "$1" | tail -n +2; }
check() { if eval "$2"; then ok "$1"; else bad "$1" "${3:-}"; fi; }

if [ ! -x "$B" ]; then
  bad "binary $B exists and is executable"
  echo "$pass passed, $fail failed"
  exit 1
fi

# ----- help ------------------------------------------------------------------
for cmd in map basins response; do
  out=$("$B" $cmd --help 2>"$T/err"); rc=$?
  check "$cmd --help: exit 0, usage on stdout" '[ $rc -eq 0 ] && printf "%s" "$out" | grep -q "^usage: spurdyn $cmd" && [ ! -s "$T/err" ]' "rc=$rc"
  check "spurdyn --help lists $cmd" '"$B" --help | grep -q "^  $cmd "'
done

# ----- map -----------------------------------------------------------------------
FAST=(--set solver.transient=200 --set solver.periods=40)
MAP=(map --x model.omega:1.3:1.7:5 --y model.load:0.5:0.8:3 --impact off "${FAST[@]}")
"$B" "${MAP[@]}" --threads 1 -o "$T/m1" >"$T/m1.out" 2>"$T/m1.err"; rc=$?
check "map exits 0, nothing on stderr" '[ $rc -eq 0 ] && [ ! -s "$T/m1.err" ]' "rc=$rc $(head -2 "$T/m1.err")"
check "map writes map.csv, config.ini, map.h5 and the pair's scales.csv, stiffness.csv only" '[ "$(ls "$T/m1" | tr "\n" " ")" = "config.ini map.csv map.h5 scales.csv stiffness.csv " ]' "$(ls "$T/m1")"
check "map: summary line" 'grep -q "map: complete (15 of 15 points, 5 x 3) -> " "$T/m1.out"' "$(cat "$T/m1.out")"
check "map.csv header" '[ "$(header "$T/m1/map.csv")" = "x_value,y_value,period,tle,x_min,x_max,disengaged_fraction,back_contact,tle_error,motion,speed_rpm,mesh_frequency_hz,x_min_um,x_max_um" ]'
l1=$(head -1 "$T/m1/map.csv")
check "map.csv: provenance names the arguments, not --threads" \
  '[ "${l1#\# spurdyn }" != "$l1" ] && case $l1 in *"map: --x model.omega:1.3:1.7:5 --y model.load:0.5:0.8:3 --impact off") true ;; *) false ;; esac' "$l1"
check "map.csv: provenance holds the configuration" 'grep -q "^#   periods = 40$" "$T/m1/map.csv"'
order=$(data "$T/m1/map.csv" | awk -F, '{ printf "%s/%s ", $1, $2 }')
want="1.3/0.5 1.4/0.5 1.5/0.5 1.6/0.5 1.7/0.5 1.3/0.65 1.4/0.65 1.5/0.65 1.6/0.65 1.7/0.65 1.3/0.8 1.4/0.8 1.5/0.8 1.6/0.8 1.7/0.8 "
check "map.csv: row-major, y outer" '[ "$order" = "$want" ]' "$order"
known=$(data "$T/m1/map.csv" | awk -F, 'NF != 14 || $3 != 1 || $4 != "" || $5 <= 1 || $7 != 0 || $8 != 0 || $9 != "" || $10 != "periodic" { print }')
check "map: period 1, no disengagement, no back contact, tle empty, periodic (large load, no impact)" '[ -z "$known" ]' "$known"
"$B" "${MAP[@]}" --threads 2 -o "$T/m2" -q; rc=$?
check "map --threads 1 and 2: byte-identical files" '[ $rc -eq 0 ] && cmp -s "$T/m1/map.csv" "$T/m2/map.csv" && cmp -s "$T/m1/config.ini" "$T/m2/config.ini"'
"$B" map --x model.omega:1.3:1.7:5 --y model.load:0.5:0.8:3 --impact off -c "$T/m1/config.ini" -o "$T/m3" -q; rc=$?
check "map: config.ini round trip gives the same map.csv" '[ $rc -eq 0 ] && cmp -s "$T/m1/map.csv" "$T/m3/map.csv"'
# --points-only: x_min, x_max and their um copies empty, every other field the same.
"$B" "${MAP[@]}" --points-only -o "$T/m4" -q; rc=$?
po=$(paste -d'|' <(data "$T/m1/map.csv") <(data "$T/m4/map.csv") | awk -F'|' '
  { split($1, a, ","); n = split($2, b, ",")
    for (j = 1; j <= n; ++j) { s = j == 5 || j == 6 || j == 13 || j == 14
      if ((s && (b[j] != "" || a[j] == "")) || (!s && a[j] != b[j])) { print "row " NR " column " j; exit } }
    rows++ }
  END { print rows }')
check "map --points-only: x columns empty, the rest identical, in the provenance" '[ $rc -eq 0 ] && [ "$po" = 15 ] && head -1 "$T/m4/map.csv" | grep -q -- "--impact off --points-only$"' "rc=$rc $po"
out=$("$B" map --x model.omega:1.3:1.5:2 --y model.load:0.5:0.5:1 --impact off --tle "${FAST[@]}" -o "$T/m4" -q 2>&1); rc=$?
tle=$(data "$T/m4/map.csv" | awk -F, '!($4 < 0) { print "row " NR ": " $4 } END { print NR }')
check "map --tle: negative TLE in every row; -q silent" '[ $rc -eq 0 ] && [ -z "$out" ] && [ "$tle" = 2 ]' "rc=$rc $tle $out"

# Progress bar on a terminal.
if python3 - "$B" map --x model.omega:1.3:1.5:3 --y model.load:0.5:0.6:2 "${FAST[@]}" -o "$T/p" <<'EOF'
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
sys.exit(0 if os.WEXITSTATUS(st) == 0 and b"ETA" in out and b"map [" in out else 1)
EOF
then ok "map: progress bar with ETA on a terminal"; else bad "map: progress bar with ETA on a terminal"; fi

# ----- basins --------------------------------------------------------------------
E8=(-c examples/fig8e.ini --set impact.enabled=false)
"$B" basins "${E8[@]}" --x0 0:1.5:2 --v0 0:0:1 --threads 1 -o "$T/b1" >"$T/b1.out" 2>"$T/b1.err"; rc=$?
check "basins exits 0, nothing on stderr" '[ $rc -eq 0 ] && [ ! -s "$T/b1.err" ]' "rc=$rc $(head -2 "$T/b1.err")"
check "basins writes basins.csv, attractors.csv, config.ini, basins.h5, scales.csv, stiffness.csv" '[ "$(ls "$T/b1" | tr "\n" " ")" = "attractors.csv basins.csv basins.h5 config.ini scales.csv stiffness.csv " ]' "$(ls "$T/b1")"
check "basins.csv header" '[ "$(header "$T/b1/basins.csv")" = "x0,v0,attractor,period" ]'
check "attractors.csv header" '[ "$(header "$T/b1/attractors.csv")" = "attractor,period,x,v" ]'
cells=$(data "$T/b1/basins.csv" | tr '\n' ' ')
check "Fig. 8e without impact: x0 = 0 -> attractor 1 (period 1), x0 = 1.5 -> attractor 2 (period 2)" \
  '[ "$cells" = "0,0,1,1 1.5,0,2,2 " ]' "$cells"
att=$(data "$T/b1/attractors.csv" | awk -F, '{ printf "%s/%s/%s ", $1, $2, ($3 > 1 ? "contact" : "gap") }')
check "attractors.csv: one point of attractor 1 in contact, two of attractor 2 (one in the gap)" \
  '[ "$att" = "1/1/contact 2/2/gap 2/2/contact " ]' "$att"
check "basins: summary names 2 attractors" 'grep -q "basins: complete (2 of 2 cells, 2 attractors)" "$T/b1.out" && grep -q "attractor 2: period 2" "$T/b1.out"' "$(cat "$T/b1.out")"
"$B" basins "${E8[@]}" --x0 -0.5:2:11 --v0 0:0:1 --threads 1 -o "$T/b2" -q; rc1=$?
"$B" basins "${E8[@]}" --x0 -0.5:2:11 --v0 0:0:1 --threads 2 -o "$T/b3" -q; rc2=$?
check "basins --threads 1 and 2: byte-identical files (11 cells)" \
  '[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && [ "$(rows "$T/b2/basins.csv")" = 11 ] && cmp -s "$T/b2/basins.csv" "$T/b3/basins.csv" && cmp -s "$T/b2/attractors.csv" "$T/b3/attractors.csv"'
first=$(data "$T/b2/basins.csv" | awk -F, '$3 > max { printf "%s ", $3; max = $3 }')
check "basins: attractors numbered by first appearance" '[ "$first" = "1 2 3 " ]' "$first"

# ----- response --------------------------------------------------------------------
LIN=(--set stiffness.model=fourier --set stiffness.harmonics=0 --set friction.model=none --set impact.enabled=false
     --set model.load=0.5 --set model.ste=0.05 --set solver.transient=100 --set solver.periods=20)
"$B" response --param model.omega --from 0.5 --to 1.5 --points 11 "${LIN[@]}" -o "$T/r1" >"$T/r1.out" 2>"$T/r1.err"; rc=$?
check "response exits 0, nothing on stderr" '[ $rc -eq 0 ] && [ ! -s "$T/r1.err" ]' "rc=$rc $(head -2 "$T/r1.err")"
check "response writes response.csv, config.ini, scales.csv and stiffness.csv" '[ "$(ls "$T/r1" | tr "\n" " ")" = "config.ini response.csv scales.csv stiffness.csv " ]'
check "response.csv header" \
  '[ "$(header "$T/r1/response.csv")" = "value,direction,impact,x_rms,x_peak,F_rms,F_peak,F_mean,dynamic_factor,dte_rms,dte_rms_m,F_impact_peak,speed_rpm,mesh_frequency_hz,dte_rms_um,F_rms_N,F_peak_N,F_mean_N" ]'
lin=$(data "$T/r1/response.csv" | awk -F, '{
  w = $1; A = 0.05 * w * w / sqrt((1 - w * w) ^ 2 + 0.04 * w * w); want = A / sqrt(2)
  if (NF != 18 || $2 != "up" || $3 != "off" || ($10 / want - 1) ^ 2 > 1e-12 || ($11 / ($10 * 7.40e-6) - 1) ^ 2 > 1e-16) print "w=" w ": " $10 " vs " want
  if ($10 > best) { best = $10; at = w } }
  END { if (at != 1) print "peak at " at }')
check "response: DTE RMS = closed-form amplitude / sqrt 2 (exactly linear case), peak at w = 1, metres = D_c units" '[ -z "$lin" ]' "$lin"
HYS=(response -c examples/fig8e.ini --param model.omega --from 0.8 --to 1.1 --points 7 --direction both --impact off
     --set solver.transient=200 --set solver.periods=50 -q)
"$B" "${HYS[@]}" --threads 1 -o "$T/r2"; rc1=$?
"$B" "${HYS[@]}" --threads 2 -o "$T/r3"; rc2=$?
check "response --direction both: 14 rows, byte-identical for --threads 1 and 2" \
  '[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && [ "$(rows "$T/r2/response.csv")" = 14 ] && cmp -s "$T/r2/response.csv" "$T/r3/response.csv"'
hys=$(data "$T/r2/response.csv" | awk -F, '{ d[$2 "/" $1] = $10 } END {
  if (!(d["down/0.9"] > 1.5 * d["up/0.9"])) print "0.9: up " d["up/0.9"] " down " d["down/0.9"]
  if ((d["down/1.1"] - d["up/1.1"]) ^ 2 > 1e-18) print "1.1 differs" }')
check "response: hysteresis (down branch larger at w = 0.9, same at 1.1)" '[ -z "$hys" ]' "$hys"

# ----- bad arguments: exit 2, one line naming the argument, no output ----------------
usage() {
  local name=$1 needle=$2 cmd=$3
  shift 3
  rm -rf "$T/u"
  "$B" "$cmd" -o "$T/u" "$@" >"$T/u.out" 2>"$T/u.err"
  local rc=$? lines
  lines=$(wc -l <"$T/u.err" | tr -d ' ')
  if [ $rc -eq 2 ] && [ "$lines" = 1 ] && grep -q -- "$needle" "$T/u.err" && grep -q -e allowed -e 'unknown option' "$T/u.err" \
     && [ ! -e "$T/u" ]; then
    ok "$name: exit 2, one line naming '$needle'"
  else
    bad "$name: exit 2, one line naming '$needle'" "rc=$rc lines=$lines $(head -2 "$T/u.err" | tr '\n' ' ')"
  fi
}
Y=(--y model.load:0.5:0.6:2)
usage "map: missing --x" "--x" map "${Y[@]}"
usage "map: missing --y" "--y" map --x model.omega:1:2:3
usage "map: --x without a value" "--x" map "${Y[@]}" --x
usage "map: --x not KEY:A:B:N" "--x" map --x model.omega:1:2 "${Y[@]}"
usage "map: --x N not an integer" "--x" map --x model.omega:1:2:2.5 "${Y[@]}"
usage "map: unknown key" "model.omgea" map --x model.omgea:1:2:3 "${Y[@]}"
usage "map: integer key" "pinion.teeth" map --x pinion.teeth:20:30:3 "${Y[@]}"
usage "map: same key twice" "--y model.load" map --x model.load:0.1:0.2:2 "${Y[@]}"
usage "map: N = 0" "--x model.omega" map --x model.omega:1:2:0 "${Y[@]}"
usage "map: A == B with N > 1" "--x model.omega" map --x model.omega:1:1:3 "${Y[@]}"
usage "map: value outside the key's range" "--x model.omega 0" map --x model.omega:0:2:3 "${Y[@]}"
usage "map: --impact both" "--impact" map --x model.omega:1:2:3 "${Y[@]}" --impact both
usage "map: --threads 0" "--threads" map --x model.omega:1:2:3 "${Y[@]}" --threads 0
usage "map: unknown option" "--bogus" map --x model.omega:1:2:3 "${Y[@]}" --bogus
usage "map: bad --set" "model.omega" map --x model.load:0.1:0.2:2 --y model.ste:0:0.1:2 --set model.omega=-1
usage "basins: missing --x0" "--x0" basins --v0 0:1:2
usage "basins: missing --v0" "--v0" basins --x0 0:1:2
usage "basins: --x0 not A:B:N" "--x0" basins --x0 0:1 --v0 0:1:2
usage "basins: --v0 N = 0" "--v0" basins --x0 0:1:2 --v0 0:1:0
usage "basins: --v0 A != B with N = 1" "--v0" basins --x0 0:1:2 --v0 0:1:1
usage "basins: --threads x" "--threads" basins --x0 0:1:2 --v0 0:1:2 --threads x
usage "basins: unbuildable pair" "pinion.teeth" basins --x0 0:1:2 --v0 0:1:2 --set pinion.teeth=5
usage "response: missing --param" "--param" response --from 1 --to 2 --points 3
usage "response: missing --points" "--points" response --param model.omega --from 1 --to 2
usage "response: start-state key" "initial.x" response --param initial.x --from 0 --to 1 --points 3
usage "response: --points 1" "--points" response --param model.omega --from 1 --to 2 --points 1
usage "response: --direction sideways" "--direction" response --param model.omega --from 1 --to 2 --points 3 --direction sideways
usage "response: --impact maybe" "--impact" response --param model.omega --from 1 --to 2 --points 3 --impact maybe
usage "response: --from outside the key's range" "model.omega" response --param model.omega --from 0 --to 2 --points 3

# ----- numerical faults: exit 3, partial rows, '# INCOMPLETE' ----------------------
FAR=(--set solver.transient=3 --set solver.periods=3 --set initial.x=1e300 --set initial.v=1e300 --set impact.enabled=false)
"$B" map --x model.omega:1:1.5:2 "${Y[@]}" "${FAR[@]}" -o "$T/f1" -q 2>"$T/f1.err"; rc=$?
check "map fault: exit 3, one line naming the point" \
  '[ $rc -eq 3 ] && [ "$(wc -l <"$T/f1.err" | tr -d " ")" = 1 ] && grep -q "numerical fault at model.omega = 1, model.load = 0.5 (impact as configured)" "$T/f1.err"' \
  "rc=$rc $(head -2 "$T/f1.err")"
check "map fault: map.csv ends with '# INCOMPLETE', no rows" \
  'tail -1 "$T/f1/map.csv" | grep -q "^# INCOMPLETE: model.omega = 1, " && [ "$(rows "$T/f1/map.csv")" = 0 ]'
STORM=(map --x model.omega:2.5:3:2 --y model.ste:0:3:6 --impact on --set solver.transient=30 --set solver.periods=30
       --set solver.max_events_per_period=10 --set model.load=0.02 -q)
"$B" "${STORM[@]}" --threads 1 -o "$T/g1" 2>/dev/null; rc=$?
"$B" "${STORM[@]}" --threads 2 -o "$T/g2" 2>/dev/null
n=$(rows "$T/g1/map.csv")
check "map fault part-way: exit 3, $n rows before the failing point, byte-identical for 1 and 2 threads" \
  '[ $rc -eq 3 ] && [ "$n" -ge 2 ] && [ "$n" -lt 12 ] && tail -1 "$T/g1/map.csv" | grep -q "^# INCOMPLETE: model.omega = " && cmp -s "$T/g1/map.csv" "$T/g2/map.csv"' \
  "rc=$rc rows=$n"
"$B" basins --x0 0:1:2 --v0 1e300:1e300:1 --set solver.transient=3 --set solver.periods=3 -o "$T/f2" -q 2>"$T/f2.err"; rc=$?
check "basins fault: exit 3, '# INCOMPLETE' in both CSVs" \
  '[ $rc -eq 3 ] && grep -q "numerical fault at x0 = 0, v0 = 1e+300" "$T/f2.err" && tail -1 "$T/f2/basins.csv" | grep -q "^# INCOMPLETE: x0 = 0" && tail -1 "$T/f2/attractors.csv" | grep -q "^# INCOMPLETE"' \
  "rc=$rc $(head -2 "$T/f2.err")"
"$B" response --param model.omega --from 1 --to 1.5 --points 3 "${FAR[@]}" -o "$T/f3" -q 2>"$T/f3.err"; rc=$?
check "response fault: exit 3, '# INCOMPLETE', no rows" \
  '[ $rc -eq 3 ] && grep -q "numerical fault at model.omega = 1 (direction up" "$T/f3.err" && tail -1 "$T/f3/response.csv" | grep -q "^# INCOMPLETE: model.omega = 1 " && [ "$(rows "$T/f3/response.csv")" = 0 ]' \
  "rc=$rc $(head -2 "$T/f3.err")"

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
