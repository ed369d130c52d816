#!/usr/bin/env bash
# tests/cli_resume.sh — interrupted sweeps, maps and basins resume bit-identically
# (`--resume`, DIR/.checkpoint, spurdyn/checkpoint.h): a reference run to
# completion; the same run killed with kill -9 after several random delays
# (one during the first value, one near the end, one killed twice), then
# resumed: every output cmp-identical to the reference, and any final file
# present right after the kill already whole; SIGINT and SIGTERM exit
# 130/143 with one line, no final file and the checkpoint kept, and resume
# identically; a mismatched --set (and a checkpoint of another command) is
# refused with exit 2 and one line, the checkpoint untouched; a torn last
# line (truncated mid-line) and a damaged one (bad CRC) are discarded and
# the run resumes identically; --resume without a checkpoint starts afresh;
# --threads may differ on resume; success removes the checkpoint.
#
#   bash tests/cli_resume.sh path/to/spurdyn        (from the repository root)
#
# One line per check; the last line is "N passed, M failed"; exit status 1
# if any check failed.
set -u

if [ $# -lt 1 ]; then
  echo "usage: bash tests/cli_resume.sh path/to/spurdyn" >&2
  exit 2
fi
B=$1
case $B in /*) ;; *) B=$PWD/$B ;; esac
T=$(mktemp -d "${TMPDIR:-/tmp}/spurdyn-cli-resume.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   - $1"; }
bad() { fail=$((fail + 1)); echo "FAIL - $1${2:+: $2}"; }
check() { if eval "$2"; then ok "$1"; else bad "$1" "${3:-}"; fi; }

if [ ! -x "$B" ]; then
  bad "binary $B exists and is executable"
  echo "$pass passed, $fail failed"
  exit 1
fi

FAST=(--set solver.transient=60 --set solver.periods=60)
SWEEP=(sweep --param model.omega --from 1 --to 1.6 --points 40 --direction both "${FAST[@]}" --threads 2)
MAP=(map --x model.omega:1:1.6:12 --y model.load:0.1:0.3:4 "${FAST[@]}" --threads 2)
# few values with a long transient: a kill in the first value is certain
SWEEP1=(sweep --param model.omega --from 1 --to 1.6 --points 3 --direction both --set solver.transient=1500
        --set solver.periods=60 --threads 2)
MAP1=(map --x model.omega:1:1.6:2 --y model.load:0.1:0.3:2 --set solver.transient=1500 --set solver.periods=60
      --threads 2)
# slow variants for the signal tests: the signal is sent once the first value is
# checkpointed, and the run must still be going then, however fast the machine
SWEEPS=(sweep --param model.omega --from 1 --to 1.6 --points 24 --direction both --set solver.transient=2500
        --set solver.periods=60 --threads 2)
MAPS=(map --x model.omega:1:1.6:12 --y model.load:0.1:0.3:4 --set solver.transient=2500 --set solver.periods=60
      --threads 2)
SWEEP_FILES="sweep.csv bifurcation.csv config.ini sweep.h5"
MAP_FILES="map.csv config.ini map.h5"

now() { date +%s.%N; }
# records in a checkpoint (0 when there is none)
records() { if [ -f "$1/.checkpoint" ]; then grep -c '^R ' "$1/.checkpoint"; else echo no; fi; }
# same_files REF DIR FILES: every file identical
same_files() {
  local f
  for f in $3; do cmp -s "$1/$f" "$2/$f" || { echo "$f differs"; return 1; }; done
  return 0
}
# whole_so_far REF DIR FILES: every final file already present is identical
whole_so_far() {
  local f
  for f in $3; do [ ! -e "$2/$f" ] || cmp -s "$1/$f" "$2/$f" || { echo "$f half-written"; return 1; }; done
  return 0
}
# kill9 DELAY DIR CMD...: starts CMD -o DIR, kill -9 after DELAY seconds
# (DELAY "first": as soon as the checkpoint exists, i.e. in the first value;
# "atN": as soon as it holds N records)
kill9() {
  local delay=$1 dir=$2 i
  shift 2
  "$B" "$@" -o "$dir" >/dev/null 2>&1 &
  local pid=$!
  if [ "$delay" = first ]; then
    for i in $(seq 1 400); do [ -e "$dir/.checkpoint" ] && break; sleep 0.005; done
  elif [ "${delay#at}" != "$delay" ]; then
    for i in $(seq 1 1000); do
      [ -e "$dir/.checkpoint" ] && [ "$(grep -c '^R ' "$dir/.checkpoint")" -ge "${delay#at}" ] && break
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.005
    done
  else
    sleep "$delay"
  fi
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
}

# ----- references ------------------------------------------------------------
for kind in sweep map; do
  if [ $kind = sweep ]; then CMD=("${SWEEP[@]}"); FILES=$SWEEP_FILES; else CMD=("${MAP[@]}"); FILES=$MAP_FILES; fi
  t0=$(now)
  "$B" "${CMD[@]}" -o "$T/$kind-ref" >/dev/null 2>"$T/err"; rc=$?
  t1=$(now)
  dur=$(echo "$t1 - $t0" | bc -l)
  eval "DUR_$kind=$dur"
  check "$kind: reference run exits 0 (${dur%????} s)" '[ $rc -eq 0 ] && [ ! -s "$T/err" ]' "rc=$rc $(head -1 "$T/err")"
  check "$kind: a finished run leaves no checkpoint" '[ ! -e "$T/$kind-ref/.checkpoint" ]'
done

# ----- kill -9 at random moments, then --resume --------------------------------
for kind in sweep map; do
  if [ $kind = sweep ]; then CMD=("${SWEEP[@]}"); FILES=$SWEEP_FILES; else CMD=("${MAP[@]}"); FILES=$MAP_FILES; fi
  eval "dur=\$DUR_$kind"
  # during the first value (of a run with a long transient)
  if [ $kind = sweep ]; then CMD1=("${SWEEP1[@]}"); else CMD1=("${MAP1[@]}"); fi
  "$B" "${CMD1[@]}" -o "$T/$kind-ref1" >/dev/null 2>&1
  dir="$T/$kind-k0"
  kill9 first "$dir" "${CMD1[@]}"
  at=$(records "$dir")
  check "$kind: kill -9 in the first value: the checkpoint has its header and no record" '[ "$at" = 0 ]' "$at"
  "$B" "${CMD1[@]}" -o "$dir" --resume >/dev/null 2>"$T/err"; rc=$?
  msg=$(same_files "$T/$kind-ref1" "$dir" "$FILES")
  check "$kind: --resume after kill -9 in the first value: exit 0, outputs identical" \
    '[ $rc -eq 0 ] && [ -z "$msg" ]' "rc=$rc $msg $(head -1 "$T/err")"
  # two random moments, near the end (at 80 % of the values)
  near=at64; [ $kind = map ] && near=at38
  delays="$(echo "$dur * (10 + $RANDOM % 35) / 100" | bc -l) $(echo "$dur * (45 + $RANDOM % 35) / 100" | bc -l) $near"
  n=0
  for d in $delays; do
    n=$((n + 1))
    dir="$T/$kind-k$n"
    kill9 "$d" "$dir" "${CMD[@]}"
    at=$(records "$dir")
    msg=$(whole_so_far "$T/$kind-ref" "$dir" "$FILES"); wrc=$?
    when="${d:0:5} s"; [ "${d#at}" != "$d" ] && when="${d#at} finished values"
    check "$kind: after kill -9 at $when ($at records in the checkpoint) no final file is half-written" '[ $wrc -eq 0 ]' "$msg"
    "$B" "${CMD[@]}" -o "$dir" --resume >/dev/null 2>"$T/err"; rc=$?
    msg=$(same_files "$T/$kind-ref" "$dir" "$FILES")
    check "$kind: --resume after kill -9 at $when: exit 0, outputs identical" \
      '[ $rc -eq 0 ] && [ -z "$msg" ]' "rc=$rc $msg $(head -1 "$T/err")"
    check "$kind: the resumed run removes the checkpoint" '[ ! -e "$dir/.checkpoint" ]'
  done
  # killed twice: once fresh, once while resuming; --threads differs on resume
  dir="$T/$kind-twice"
  kill9 "$(echo "$dur * 0.3" | bc -l)" "$dir" "${CMD[@]}"
  a1=$(records "$dir")
  kill9 "$(echo "$dur * 0.3" | bc -l)" "$dir" "${CMD[@]}" --resume
  a2=$(records "$dir")
  "$B" "${CMD[@]}" --threads 1 -o "$dir" --resume >/dev/null 2>"$T/err"; rc=$?
  msg=$(same_files "$T/$kind-ref" "$dir" "$FILES")
  check "$kind: killed twice ($a1, then $a2 records), resumed with --threads 1: identical" \
    '[ $rc -eq 0 ] && [ -z "$msg" ]' "rc=$rc $msg $(head -1 "$T/err")"
done

# ----- SIGINT, SIGTERM -----------------------------------------------------------
for kind in sweep map; do
  if [ $kind = sweep ]; then CMD=("${SWEEPS[@]}"); FILES=$SWEEP_FILES; unit=values; else CMD=("${MAPS[@]}"); FILES=$MAP_FILES; unit=points; fi
  "$B" "${CMD[@]}" -o "$T/$kind-refs" >/dev/null 2>&1
  for sig in INT TERM; do
    want=130; [ $sig = TERM ] && want=143
    dir="$T/$kind-$sig"
    "$B" "${CMD[@]}" -o "$dir" >/dev/null 2>"$T/err" &
    pid=$!
    for _ in $(seq 2000); do [ "$(records "$dir")" != no ] && [ "$(records "$dir")" -ge 1 ] && break; sleep 0.01; done
    kill -$sig $pid
    wait $pid; rc=$?
    lines=$(wc -l <"$T/err" | tr -d ' ')
    check "$kind: SIG$sig: exit $want" '[ $rc -eq $want ]' "rc=$rc"
    check "$kind: SIG$sig: one line on stderr naming the signal and --resume" \
      '[ "$lines" = 1 ] && grep -q "interrupted by SIG$sig with [0-9]* of [0-9]* $unit done.*--resume" "$T/err"' "$(cat "$T/err")"
    first=${FILES%% *}
    check "$kind: SIG$sig: no final file written, the checkpoint kept" \
      '[ ! -e "$dir/$first" ] && [ -s "$dir/.checkpoint" ] && ! ls -a "$dir" | grep -q "^\.$first\."' "$(ls -a "$dir" | tr '\n' ' ')"
    [ $sig = INT ] && cp "$dir/.checkpoint" "$T/$kind-int.checkpoint"
    "$B" "${CMD[@]}" -o "$dir" --resume >"$T/out" 2>"$T/err"; rc=$?
    msg=$(same_files "$T/$kind-refs" "$dir" "$FILES")
    check "$kind: SIG$sig then --resume: identical" '[ $rc -eq 0 ] && [ -z "$msg" ]' "rc=$rc $msg $(head -1 "$T/err")"
  done

  # ----- refused: another configuration, another command ------------------------
  dir="$T/$kind-mismatch"
  mkdir -p "$dir"
  cp "$T/$kind-int.checkpoint" "$dir/.checkpoint"
  "$B" "${CMD[@]}" --set model.load=0.25 -o "$dir" --resume >/dev/null 2>"$T/err"; rc=$?
  lines=$(wc -l <"$T/err" | tr -d ' ')
  check "$kind: --resume with a different --set: exit 2, one line" \
    '[ $rc -eq 2 ] && [ "$lines" = 1 ] && grep -q -- "--resume: .*different run" "$T/err"' "rc=$rc $(cat "$T/err")"
  check "$kind: the refused resume leaves the checkpoint untouched, writes nothing" \
    'cmp -s "$T/$kind-int.checkpoint" "$dir/.checkpoint" && [ "$(ls "$dir" | wc -l)" = 0 ]'
  other=map; [ $kind = map ] && other=sweep
  if [ $other = sweep ]; then OCMD=("${SWEEP[@]}"); else OCMD=("${MAP[@]}"); fi
  "$B" "${OCMD[@]}" -o "$dir" --resume >/dev/null 2>"$T/err"; rc=$?
  lines=$(wc -l <"$T/err" | tr -d ' ')
  check "$kind: its checkpoint refused by '$other --resume': exit 2, one line" \
    '[ $rc -eq 2 ] && [ "$lines" = 1 ]' "rc=$rc $(cat "$T/err")"

  # ----- torn and damaged last lines --------------------------------------------
  nrec=$(grep -c '^R ' "$T/$kind-int.checkpoint")
  size=$(stat -c %s "$T/$kind-int.checkpoint")
  dir="$T/$kind-torn"
  mkdir -p "$dir"
  cp "$T/$kind-int.checkpoint" "$dir/.checkpoint"
  last=$(tail -1 "$dir/.checkpoint" | wc -c)
  truncate -s $((size - last / 2)) "$dir/.checkpoint"
  "$B" "${CMD[@]}" -o "$dir" --resume >"$T/out" 2>"$T/err"; rc=$?
  msg=$(same_files "$T/$kind-refs" "$dir" "$FILES")
  check "$kind: torn last line ($nrec records, cut mid-line): resumes identically" \
    '[ $rc -eq 0 ] && [ -z "$msg" ] && grep -q "$((nrec - 1)) $unit from the checkpoint" "$T/out"' \
    "rc=$rc $msg $(cat "$T/out") $(head -1 "$T/err")"
  dir="$T/$kind-crc"
  mkdir -p "$dir"
  cp "$T/$kind-int.checkpoint" "$dir/.checkpoint"
  # flip one hex digit of the last record's first double
  pos=$((size - last + 20))
  ch=$(dd if="$dir/.checkpoint" bs=1 skip=$pos count=1 2>/dev/null)
  new=0; [ "$ch" = 0 ] && new=1
  printf '%s' "$new" | dd of="$dir/.checkpoint" bs=1 seek=$pos conv=notrunc 2>/dev/null
  "$B" "${CMD[@]}" -o "$dir" --resume >"$T/out" 2>"$T/err"; rc=$?
  msg=$(same_files "$T/$kind-refs" "$dir" "$FILES")
  check "$kind: damaged last line (bad CRC): discarded, resumes identically" \
    '[ $rc -eq 0 ] && [ -z "$msg" ] && grep -q "$((nrec - 1)) $unit from the checkpoint" "$T/out"' \
    "rc=$rc $msg $(cat "$T/out") $(head -1 "$T/err")"

  # ----- --resume without a checkpoint ---------------------------------------------
  dir="$T/$kind-fresh"
  "$B" "${CMD[@]}" -o "$dir" --resume >/dev/null 2>"$T/err"; rc=$?
  msg=$(same_files "$T/$kind-refs" "$dir" "$FILES")
  check "$kind: --resume without a checkpoint starts afresh: identical" '[ $rc -eq 0 ] && [ -z "$msg" ]' "rc=$rc $msg"
done

# ----- a chunked sweep: kill -9 with chunks partly done, then --resume -------------------
CHUNK=(sweep --param model.omega --from 1 --to 1.6 --points 18 --chunks 3 --overlap 2 --set solver.transient=1500
       --set solver.periods=60 --threads 2)
"$B" "${CHUNK[@]}" -o "$T/chunk-ref" >/dev/null 2>"$T/err"; rc=$?
check "chunked sweep: reference run exits 0" '[ $rc -eq 0 ]' "rc=$rc $(head -1 "$T/err")"
dir="$T/chunk-k"
kill9 at7 "$dir" "${CHUNK[@]}"
at=$(records "$dir")
"$B" "${CHUNK[@]}" --threads 1 -o "$dir" --resume >"$T/out" 2>"$T/err"; rc=$?
msg=$(same_files "$T/chunk-ref" "$dir" "$SWEEP_FILES")
check "chunked sweep: kill -9 after 7 values left a checkpoint ($at records)" '[ "$at" != no ] && [ "$at" -ge 7 ]'
check "chunked sweep: --resume after kill -9 ($at values checkpointed across chunks): identical" \
  '[ $rc -eq 0 ] && [ -z "$msg" ] && grep -q "($at values from the checkpoint)" "$T/out"' "rc=$rc $msg $(cat "$T/out")"
"$B" "sweep" --param model.omega --from 1 --to 1.6 --points 18 --chunks 2 --overlap 2 --set solver.transient=400 \
  --set solver.periods=60 -o "$T/chunk-k2" >/dev/null 2>&1 &
pid=$!
for i in $(seq 1 1000); do [ "$(records "$T/chunk-k2")" != no ] && [ "$(records "$T/chunk-k2")" -ge 2 ] && break; sleep 0.005; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
"$B" "${CHUNK[@]}" -o "$T/chunk-k2" --resume >/dev/null 2>"$T/err"; rc=$?
check "chunked sweep: --resume with another --chunks is refused (exit 2, one line)" \
  '[ $rc -eq 2 ] && [ "$(wc -l <"$T/err")" -eq 1 ] && grep -q -- "--chunks" "$T/err"' "rc=$rc $(cat "$T/err")"

# ----- basins: kill -9 and SIGTERM, then --resume ------------------------------------
BASINS=(basins --x0 -1.5:1.5:6 --v0 -1:1:4 --set solver.transient=2500 --set solver.periods=60 --threads 2)
BASINS_FILES="basins.csv attractors.csv config.ini basins.h5"
"$B" "${BASINS[@]}" -o "$T/basins-ref" >"$T/out" 2>"$T/err"; rc=$?
check "basins: reference run exits 0 and leaves no checkpoint" '[ $rc -eq 0 ] && [ ! -e "$T/basins-ref/.checkpoint" ]' \
  "rc=$rc $(head -1 "$T/err")"
dir="$T/basins-k"
kill9 at5 "$dir" "${BASINS[@]}"
at=$(records "$dir")
check "basins: kill -9 after 5 cells leaves $at records and no half-written file" \
  '[ "$at" != no ] && [ "$at" -ge 5 ] && whole_so_far "$T/basins-ref" "$dir" "$BASINS_FILES" >/dev/null'
"$B" "${BASINS[@]}" --threads 1 -o "$dir" --resume >"$T/out" 2>"$T/err"; rc=$?
msg=$(same_files "$T/basins-ref" "$dir" "$BASINS_FILES")
check "basins: --resume (another thread count) after kill -9: identical, $at cells from the checkpoint" \
  '[ $rc -eq 0 ] && [ -z "$msg" ] && grep -q "($at cells from the checkpoint)" "$T/out"' "rc=$rc $msg $(cat "$T/out")"
check "basins: the resumed run removes the checkpoint" '[ ! -e "$dir/.checkpoint" ]'
dir="$T/basins-term"
"$B" "${BASINS[@]}" -o "$dir" >/dev/null 2>"$T/err" &
pid=$!
for i in $(seq 1 1000); do [ "$(records "$dir")" != no ] && [ "$(records "$dir")" -ge 2 ] && break; sleep 0.005; done
kill -TERM $pid
wait $pid; rc=$?
check "basins: SIGTERM exits 143 with one line, no final file, checkpoint kept" \
  '[ $rc -eq 143 ] && [ "$(wc -l <"$T/err")" -eq 1 ] && [ ! -e "$dir/basins.csv" ] && [ -e "$dir/.checkpoint" ]' \
  "rc=$rc $(cat "$T/err")"
"$B" "${BASINS[@]}" -o "$dir" --resume >/dev/null 2>"$T/err"; rc=$?
msg=$(same_files "$T/basins-ref" "$dir" "$BASINS_FILES")
check "basins: --resume after SIGTERM: identical" '[ $rc -eq 0 ] && [ -z "$msg" ]' "rc=$rc $msg"

# ----- help ------------------------------------------------------------------------
for kind in sweep map basins; do
  check "$kind --help documents --resume" '"$B" $kind --help | grep -q -- "--resume"'
done

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
