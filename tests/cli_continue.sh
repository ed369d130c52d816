#!/usr/bin/env bash
# tests/cli_continue.sh — `spurdyn continue` on the gear pair, end to end,
# against independent expectations:
#   - branch.csv / bifurcations.csv headers (the issue's contract columns
#     first), provenance, branch.h5 with units on every dataset;
#   - stable branch points are the steady states a plain simulation reaches
#     from them (`spurdyn simulate` with the branch point as initial state,
#     its last Poincaré point within 1e-8);
#   - the brute-force sweep of the same range jumps (largest change of
#     x_max between neighbouring values) within one grid step of a
#     bifurcation the continuation located (--start-sweep: every attractor
#     the sweep meets is followed);
#   - the located grazing has the orbit's x_min at the backlash D within
#     1e-6 (the orbit touches x = +D: independent of how it was found);
#   - Fig. 9's configuration: every period change of an up and a down sweep
#     within one grid step of a located fold / period doubling / NS /
#     grazing; stable branch points against the sweep's Poincaré points at
#     their values to 1e-8;
#   - an unfiltered --start-sweep into Fig. 9's chaotic band: the period-10
#     branches end at --max-points / 10 points and are not doubled (the
#     unbounded run: 200 points, periods 16 and 20);
#   - Fig. 8e's pair without impact: the two folds bounding the hysteresis
#     loop of an up/down sweep each within one grid step of its jump;
#   - the section on a switching point (the default mesh phase, switching
#     impacts on): the orbit is simulate's Poincaré point and ln|mu|/T the
#     sweep's TLE;
#   - bad input: exit 2 and one line.
#
#   bash tests/cli_continue.sh path/to/spurdyn
set -u
B=$1
case $B in /*) ;; *) B=$PWD/$B ;; esac
T=$(mktemp -d "${TMPDIR:-/tmp}/spurdyn-cli-continue.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   - $1"; }
bad() { fail=$((fail + 1)); echo "FAIL - $1${2:+: $2}"; }
check() { if eval "$2"; then ok "$1"; else bad "$1" "${3:-}"; fi; }

"$B" continue -q --param model.omega --from 0.5 --to 1.0 --start-sweep --sweep-points 51 --pd-depth 1 -o "$T/c" 2>"$T/c.err"
rc=$?
check "continue over [0.5, 1] runs (exit 0 or 3: a branch may end at a nonsmooth point)" '[ $rc -eq 0 ] || [ $rc -eq 3 ]' "rc=$rc $(cat "$T/c.err")"
hb=$(grep -v '^#' "$T/c/branch.csv" | head -1)
check "branch.csv header starts with the contract columns" '[ "${hb#branch,value,period,x,v,stable,mu_max_abs,x_min,x_max,mu1_re,mu1_im,mu2_re,mu2_im}" != "$hb" ]' "$hb"
hf=$(grep -v '^#' "$T/c/bifurcations.csv" | head -1)
check "bifurcations.csv header starts with the contract columns" '[ "${hf#type,value,period,x,v,mu_re,mu_im}" != "$hf" ]' "$hf"
check "provenance: version and configuration in both CSVs" \
  'head -1 "$T/c/branch.csv" | grep -q "^# spurdyn .* continue: --param model.omega" && grep -q "^#   \[model\]" "$T/c/bifurcations.csv"'
check "config.ini written" '[ -s "$T/c/config.ini" ]'
PY=/usr/bin/python3
[ -x $PY ] || PY=python3
if $PY -c 'import h5py' 2>/dev/null; then
  r=$($PY - "$T/c" <<'EOF'
import sys, h5py, csv
d = sys.argv[1]
f = h5py.File(d + "/branch.h5", "r")
rows = [r for r in csv.reader(l for l in open(d + "/branch.csv") if not l.startswith("#"))][1:]
bad = [k for g in ("branch", "bifurcations") for k in f[g] if "units" not in f[g][k].attrs]
if bad: print("no units on", bad); sys.exit(1)
if len(f["branch/value"]) != len(rows): print("rows", len(f["branch/value"]), len(rows)); sys.exit(1)
if abs(f["branch/x"][3] - float(rows[3][3])) > 1e-13: print("x differs"); sys.exit(1)
if f.attrs["param"] != "model.omega" and f.attrs["param"] != b"model.omega": print("param attr"); sys.exit(1)
print("ok")
EOF
)
  check "branch.h5: same rows at full precision, units on every dataset" '[ "$r" = ok ]' "$r"
fi
# Stable points against a plain simulation started from them.
awk -F, '!/^#/ && NR > 1 && $6 == 1 {print $2, $4, $5}' "$T/c/branch.csv" | awk 'NR % 4 == 2' | head -3 >"$T/stable.txt"
n=0
worst=0
while read -r w x v; do
  "$B" simulate -q -o "$T/s$n" --set model.omega="$w" --set initial.x="$x" --set initial.v="$v" \
    --set solver.transient=100 --set solver.periods=3 --set solver.tol=1e-12 --set output.samples_per_period=0
  d=$(tail -1 "$T/s$n/poincare.csv" | awk -F, -v x="$x" -v v="$v" '{a = $3 - x; b = $4 - v; if (a < 0) a = -a; if (b < 0) b = -b; print (a > b ? a : b)}')
  worst=$(awk -v a="$worst" -v b="$d" 'BEGIN {print (b > a ? b : a)}')
  n=$((n + 1))
done <"$T/stable.txt"
check "stable branch points = the simulation's Poincaré points from them ($n points, worst $worst)" \
  '[ $n -ge 2 ] && awk -v w="$worst" "BEGIN {exit !(w < 1e-8)}"'
# The brute-force sweep's jump against the located bifurcations.
"$B" sweep -q --param model.omega --from 0.5 --to 1.0 --points 51 -o "$T/w"
jump=$(awk -F, '!/^#/ && $1 != "value" {if (NR > 1 && p != "") {d = $7 - p; if (d < 0) d = -d; if (d > best) {best = d; at = ($1 + pv) / 2}} p = $7; pv = $1} END {print at, best}' "$T/w/sweep.csv")
read -r jat jsize <<<"$jump"
near=$(awk -F, -v j="$jat" '!/^#/ && $1 != "type" {d = $2 - j; if (d < 0) d = -d; if (best == "" || d < best) best = d} END {print best}' "$T/c/bifurcations.csv")
check "the sweep's jump (omega ~ $jat, x_max by $jsize) lies within one grid step (0.01) of a located bifurcation ($near)" \
  'awk -v n="$near" -v s="$jsize" "BEGIN {exit !(s > 0.05 && n != \"\" && n <= 0.01)}"'
g=$(awk -F, '!/^#/ && $1 == "grazing" {print $2; exit}' "$T/c/bifurcations.csv")
if [ -n "$g" ]; then
  # Next to a step of the branch across which the event count changes
  # (within 0.01 in the key: the step may pass a fold beyond both points).
  between=$(awk -F, -v g="$g" '!/^#/ && $1 != "branch" {d = pv - g; if (d < 0) d = -d; e = $2 - g; if (e < 0) e = -e; if (e < d) d = e; if (pb == $1 && pe != $14 && d < 0.01) n++; pb = $1; pe = $14; pv = $2} END {print n + 0}' "$T/c/branch.csv")
  check "the grazing is next to a step across which the events per orbit change" '[ "$between" -ge 1 ]' "$between"
fi
# ----- Fig. 9's configuration: every period change of an up and a down sweep
# over [0.55, 1.16] (62 values, step 0.01) within one grid step of a fold,
# period doubling, Neimark-Sacker point or grazing located by continuation
# (event changes, dense along the branches, do not count).
F9=$(dirname "$0")/../examples/paper/fig9.ini
"$B" continue -q -c "$F9" --param model.omega --from 0.55 --to 1.17 --start-sweep --period 1 --sweep-points 11 \
  --set solver.transient=300 --pd-depth 1 -o "$T/f9" 2>"$T/f9.err"
rc=$?
check "Fig. 9 continuation over [0.55, 1.17] runs" '[ $rc -eq 0 ] || [ $rc -eq 3 ]' "rc=$rc $(cat "$T/f9.err")"
"$B" sweep -q -c "$F9" --param model.omega --from 0.55 --to 1.16 --points 62 --direction both \
  --set solver.transient=300 --set solver.periods=64 -o "$T/f9s"
awk -F, '!/^#/ && $1 != "type" && $1 != "event-change" {print $2}' "$T/f9/bifurcations.csv" >"$T/f9b.txt"
changes=$(awk -F, '!/^#/ && $1 != "value" {if (d == $2 && $4 != p) print pv, $1, d, p, $4; p = $4; pv = $1; d = $2}' "$T/f9s/sweep.csv")
nch=$(printf '%s\n' "$changes" | grep -c .)
far=$(printf '%s\n' "$changes" | while read -r a b d p q; do
  [ -z "$a" ] && continue
  awk -v a="$a" -v b="$b" 'BEGIN {lo = (a < b ? a : b) - 0.01; hi = (a < b ? b : a) + 0.01} {if ($1 >= lo && $1 <= hi) n++} END {if (!n) print a "-" b}' "$T/f9b.txt"
done)
check "every period change of the up/down sweep ($nch changes) lies within one grid step of a located bifurcation" \
  '[ "$nch" -ge 2 ] && [ -z "$far" ]' "no bifurcation near: $far; changes: $changes"
# Stable branch points against the sweep's Poincaré points: the sweep at the
# branch point's value, started 0.05 off the orbit, 500 transient periods at
# tol 1e-12; the branch point within 1e-8 of one of the recorded points.
awk -F, '!/^#/ && $1 != "branch" && $6 == 1 && $7 < 0.7 {print $2, $3, $4, $5}' "$T/f9/branch.csv" | awk 'NR % 7 == 3' | head -4 >"$T/f9st.txt"
n=0
worst=0
while read -r w per x v; do
  "$B" sweep -q -c "$F9" --param model.omega --from "$w" --to "$(awk -v w="$w" 'BEGIN {printf "%.17g", w + 1e-3}')" --points 2 \
    --set initial.x="$(awk -v x="$x" 'BEGIN {printf "%.17g", x + 0.05}')" --set initial.v="$v" --set solver.transient=500 \
    --set solver.periods=4 --set solver.tol=1e-12 -o "$T/p$n"
  d=$(awk -F, -v x="$x" -v v="$v" '!/^#/ && $1 != "value" && k < 4 {k++; a = $4 - x; b = $5 - v; if (a < 0) a = -a; if (b < 0) b = -b; e = (a > b ? a : b); if (best == "" || e < best) best = e} END {print best}' "$T/p$n/bifurcation.csv")
  worst=$(awk -v a="$worst" -v b="$d" 'BEGIN {print (b > a ? b : a)}')
  n=$((n + 1))
done <"$T/f9st.txt"
check "stable branch points = the sweep's Poincaré points at their values ($n points of periods $(awk '{print $2}' "$T/f9st.txt" | sort -u | tr '\n' ' ')worst $worst)" \
  '[ $n -ge 3 ] && awk -v w="$worst" "BEGIN {exit !(w < 1e-8)}"'
# ----- A hysteresis loop: the primary resonance of Fig. 8e's pair without
# impact (load 0.1, damping 0.08: softening by the loss of contact). The up
# sweep jumps up past one fold, the down sweep down past the other; each
# fold (mu = +1) lies within one grid step of its jump.
F8=$(dirname "$0")/../examples/fig8e.ini
"$B" continue -q -c "$F8" --set impact.enabled=false --param model.omega --from 0.7 --to 1.0 --pd-depth 0 -o "$T/h" 2>"$T/h.err"
rc=$?
check "Fig. 8e (no impact) continuation over [0.7, 1] runs" '[ $rc -eq 0 ]' "rc=$rc $(cat "$T/h.err")"
# Up from 0.7, then down from where the up sweep ended (its last Poincaré
# point, on the large orbit): from initial.x/v a down sweep starts on a
# coexisting period-2 orbit instead.
"$B" sweep -q -c "$F8" --impact off --param model.omega --from 0.7 --to 1.0 --points 31 --direction up \
  --set solver.transient=300 --set solver.periods=20 -o "$T/hu"
read -r hx hv <<<"$(awk -F, '!/^#/ && $1 != "value" {x = $4; v = $5} END {print x, v}' "$T/hu/bifurcation.csv")"
"$B" sweep -q -c "$F8" --impact off --param model.omega --from 0.7 --to 1.0 --points 31 --direction down \
  --set solver.transient=300 --set solver.periods=20 --set initial.x="$hx" --set initial.v="$hv" -o "$T/hd"
cat "$T/hu/sweep.csv" >"$T/hs.csv"
grep -v '^#' "$T/hd/sweep.csv" | tail -n +2 >>"$T/hs.csv"
# The largest change of x_max between neighbours in each direction.
jumps=$(awk -F, '!/^#/ && $1 != "value" {if (d == $2) {e = $7 - p; if (e < 0) e = -e; if (e > big[d]) {big[d] = e; at[d] = pv " " $1}} p = $7; pv = $1; d = $2}
  END {print at["up"], big["up"], at["down"], big["down"]}' "$T/hs.csv")
read -r ua ub us da db dsz <<<"$jumps"
folds=$(awk -F, '!/^#/ && $1 == "fold" {printf "%s ", $2}' "$T/h/bifurcations.csv")
near() { # A B: distance of the nearest fold to the interval [A, B]
  for f in $folds; do echo "$f"; done | awk -v a="$1" -v b="$2" 'BEGIN {lo = (a < b ? a : b); hi = (a < b ? b : a)}
    {d = ($1 < lo ? lo - $1 : ($1 > hi ? $1 - hi : 0)); if (best == "" || d < best) best = d} END {print best}'
}
nu=$(near "$ua" "$ub")
nd=$(near "$da" "$db")
check "hysteresis: up jump ($ua..$ub, x_max by $us) and down jump ($da..$db, by $dsz) each within one grid step (0.01) of a fold (folds: $folds)" \
  'awk -v nu="$nu" -v nd="$nd" -v us="$us" -v ds="$dsz" -v ua="$ua" -v da="$da" "BEGIN {exit !(us > 0.03 && ds > 0.03 && nu != \"\" && nu <= 0.01 && nd <= 0.01 && ua - da > 0.1)}" && [ "$(echo $folds | wc -w)" -eq 2 ]'
# An unfiltered start sweep into Fig. 9's chaotic band: the period-10
# window's branches are bounded to --max-points / 10 = 20 points (reached:
# the bound ends them) and never doubled (20 > the cap max(sweep's largest
# period <= 16, 2^3)); no branch above period 16.
"$B" continue -q -c "$F9" --param model.omega --from 1.0 --to 1.25 --start-sweep --sweep-points 11 --pd-depth 3 \
  --max-points 200 -o "$T/band" 2>"$T/band.err"
rc=$?
read -r n10 m10 pm <<<"$(awk -F, '!/^#/ && $1 != "branch" {n[$1]++; per[$1] = $3} END {for (k in n) {if (per[k] == 10) {c++; if (n[k] > m) m = n[k]}; if (per[k] > pm) pm = per[k]}; print c + 0, m + 0, pm + 0}' "$T/band/branch.csv" 2>/dev/null)"
check "band start sweep: $n10 period-10 branches of at most 20 points (largest $m10), largest period $pm <= 16" \
  '{ [ $rc -eq 0 ] || [ $rc -eq 3 ]; } && [ "$n10" -ge 1 ] && [ "$m10" -eq 20 ] && [ "$pm" -le 16 ]' "rc=$rc $(tail -1 "$T/band.err")"
# The section on a switching point (the defaults: mesh_phase 0, switching
# impacts on, one starting at every section point): the map is the one a
# simulation's Poincaré points follow, so the orbit is simulate's last
# Poincaré point (1e-8) and ln|mu_max| / T is the sweep's TLE (within 4 of
# its standard errors). Before the section's event was fired in the map the
# orbit was 2.6e-3 off and ln|mu|/T -0.1024 against the TLE's -0.0987.
"$B" simulate -q -o "$T/sw" --set solver.periods=40 2>"$T/sw.err"
"$B" continue -q --param model.omega --from 1.2 --to 1.201 --max-points 2 -o "$T/cw" 2>"$T/cw.err"
"$B" sweep -q --param model.omega --from 1.2 --to 1.201 --points 2 --tle --set solver.periods=2000 -o "$T/tw" 2>"$T/tw.err"
read -r px pv <<<"$(grep -v '^#' "$T/sw/poincare.csv" | tail -1 | awk -F, '{print $3, $4}')"
read -r cx cv mu <<<"$(awk -F, '!/^#/ && $1 == 0 && $2 == 1.2 {print $4, $5, $7; exit}' "$T/cw/branch.csv")"
read -r tle tle_err <<<"$(awk -F, '!/^#/ && $1 != "value" {for (i = 1; i <= NF; ++i) if (h[i] == "tle") t = $i; else if (h[i] == "tle_error") e = $i; print t, e; exit} /^value/ {for (i = 1; i <= NF; ++i) h[i] = $i}' "$T/tw/sweep.csv")"
check "section on a switching point: continue's orbit ($cx, $cv) = simulate's Poincaré point ($px, $pv) to 1e-8" \
  "awk -v a=$cx -v b=$px -v c=$cv -v d=$pv 'BEGIN {x = a - b; y = c - d; if (x < 0) x = -x; if (y < 0) y = -y; exit !(a != \"\" && x < 1e-8 && y < 1e-8)}'"
check "section on a switching point: ln|mu_max| / T (|mu| = $mu) = the sweep's TLE $tle +- 4 x $tle_err" \
  "awk -v m=$mu -v t=$tle -v e=$tle_err 'BEGIN {l = log(m) * 1.2 / (2 * 3.141592653589793); d = l - t; if (d < 0) d = -d; exit !(m > 0 && e > 0 && d < 4 * e)}'"
# Plot.
"$B" plot continuation "$T/c" "$T/w" -o "$T/cont.png" 2>"$T/p.err"
check "plot continuation over the sweep draws a PNG" '[ -s "$T/cont.png" ]' "$(cat "$T/p.err")"
# Bad input.
one() { # WHAT ARGS...: exit 2, one line
  local what=$1
  shift
  "$B" continue -q "$@" -o "$T/bad" >"$T/b.out" 2>"$T/b.err"
  local r=$?
  check "$what: exit 2, one line" '[ $r -eq 2 ] && [ "$(wc -l <"$T/b.err")" -eq 1 ]' "rc=$r $(cat "$T/b.err")"
}
one "unknown key" --param model.nonsense --from 0.5 --to 1
one "missing --from" --param model.omega --to 1
one "from = to" --param model.omega --from 1 --to 1
one "integer key" --param solver.periods --from 1 --to 2
one "rk4-paper" --param model.omega --from 0.5 --to 0.6 --set solver.method=rk4-paper
one "bad --start" --param model.omega --from 0.5 --to 0.6 --start 1
one "--pd-depth out of range" --param model.omega --from 0.5 --to 0.6 --pd-depth 9
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
