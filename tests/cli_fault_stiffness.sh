#!/usr/bin/env bash
# tests/cli_fault_stiffness.sh — a cracked pinion tooth over one revolution,
# from the revolution.csv that `spurdyn simulate` writes for
# `spurdyn plot stiffness` (healthy against faulty), against expectations
# that do not come from the stiffness code:
#   - the crack only removes stiffness: k_faulty <= k_healthy everywhere;
#   - it acts exactly while the cracked tooth is in mesh: the phases where
#     the two differ span the contact ratio eps (from scales.csv) in mesh
#     cycles, to within two samples;
#   - crack depth 0 gives the healthy curve bit for bit, and a deeper crack
#     a deeper dip;
#   - a pit (fault.pit_*) builds, only removes stiffness, and acts while the
#     pitted tooth is in mesh;
#   - the figure is drawn.
#
#   bash tests/cli_fault_stiffness.sh path/to/spurdyn
set -u
B=$1
case $B in /*) ;; *) B=$PWD/$B ;; esac
T=$(mktemp -d "${TMPDIR:-/tmp}/spurdyn-fault-k.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1 ${3:-}"; fi; }
S="--set fault.gear=pinion --set solver.transient=1 --set solver.periods=1"
for q in 0 1 2; do
    "$B" simulate -q $S --set fault.crack_depth=$q -o "$T/q$q" 2>"$T/e$q"
    rc=$?
    check "simulate with crack depth $q mm exits 0" '[ $rc -eq 0 ] && [ -s "$T/q$q/revolution.csv" ]' "$(tail -n 1 "$T/e$q")"
done
# column indices by name
col() { awk -F, -v n="$2" '!/^#/ {for (i = 1; i <= NF; ++i) if ($i == n) {print i; exit}}' "$1"; }
R="$T/q2/revolution.csv"
cs=$(col "$R" s); cf=$(col "$R" k_faulty_N_per_um); ch=$(col "$R" k_healthy_N_per_um)
eps=$(awk -F, -v c="$(col "$T/q2/scales.csv" contact_ratio)" '!/^#/ && NR > 1 && $c != "" && $c+0 == $c {print $c; exit}' "$T/q2/scales.csv")
check "scales.csv gives the contact ratio ($eps)" '[ -n "$eps" ]'
stats() { awk -F, -v s="$cs" -v f="$cf" -v h="$ch" '!/^#/ && $1 == "revolution" {
    n++; d = $h - $f; if (d < -1e-9 * $h) above++; if (d > 1e-9 * $h) {if (lo == "") lo = $s; hi = $s; m = d > m ? d : m}
    if (n == 2) step = $s - prev; prev = $s}
    END {printf "%d %d %s %s %.17g %.17g\n", n, above + 0, lo == "" ? "none" : lo, hi == "" ? "none" : hi, m + 0, step}' "$1"; }
read -r n above lo hi dip2 step <<<"$(stats "$R")"
check "k_faulty <= k_healthy at all $n phases" '[ "$above" -eq 0 ]'
check "the crack acts over eps mesh cycles: [$lo, $hi] against eps = $eps (sample $step)" \
    "awk -v lo=$lo -v hi=$hi -v e=$eps -v st=$step 'BEGIN {d = hi - lo - e; exit !(lo != \"none\" && (d < 0 ? -d : d) <= 2 * st)}'"
read -r _ _ lo0 _ dip0 _ <<<"$(stats "$T/q0/revolution.csv")"
check "crack depth 0: the faulty curve is the healthy one (no difference anywhere: $lo0)" '[ "$lo0" = none ]'
check "crack depth 0: columns identical" \
    "awk -F, -v f=$cf -v h=$ch '!/^#/ && \$1 == \"revolution\" && \$f != \$h {bad = 1} END {exit bad}' \"$T/q0/revolution.csv\""
read -r _ _ _ _ dip1 _ <<<"$(stats "$T/q1/revolution.csv")"
check "a deeper crack, a deeper dip (1 mm: $dip1, 2 mm: $dip2 N/um)" "awk -v a=$dip1 -v b=$dip2 'BEGIN {exit !(a > 0 && b > a)}'"
# A pit: the pair's stiffness jumps at the pit's edges (contact width
# lost), which the revolution table must break at to be built at all.
"$B" simulate -q $S --set fault.pit_length=2 --set fault.pit_width=10 --set fault.pit_depth=0.5 -o "$T/pit" 2>"$T/ep"
rc=$?
check "simulate with a pit exits 0" '[ $rc -eq 0 ] && [ -s "$T/pit/revolution.csv" ]' "$(tail -n 1 "$T/ep")"
read -r n above lo hi dipp _ <<<"$(stats "$T/pit/revolution.csv")"
check "a pit only removes stiffness ($n phases)" '[ "$above" -eq 0 ]'
check "a pit: a dip ($dipp N/um) while the pitted tooth is in mesh ([$lo, $hi], eps = $eps)" \
    "awk -v lo=$lo -v hi=$hi -v e=$eps -v m=$dipp -v st=$step 'BEGIN {exit !(lo != \"none\" && m > 0 && hi - lo <= e + 2 * st)}'"
"$B" plot stiffness "$T/q2" -o "$T/k.png" >/dev/null 2>"$T/pe"
check "plot stiffness draws the revolution figure" '[ -s "$T/k.png" ]' "$(tail -n 1 "$T/pe")"
echo "cli_fault_stiffness: $pass passed, $fail failed"
[ $fail -eq 0 ]
