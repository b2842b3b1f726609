#!/usr/bin/env bash
# rtr replay on a dataset recorded by rtr dataset (the CI teach, 25 m): the Navigator's teach with
# no simulator in the loop reproduces what rtr odometry reports on the same folder (the same
# benchmark file, byte for byte, and so the same drift), and writes a teach map rtr map info reads.
set -u
rtr=$1
. "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"
field() { grep -o "\"$1\":[^,}]*" <<<"$2"; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/rtr_replay_cli.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

err=$("$rtr" replay "$tmp/none" 2>&1 >/dev/null); check "missing dataset" 1 $?
has "missing dataset message" "$tmp/none: no such folder" "$err"

"$rtr" dataset scenarios/ci/short_teach.yaml -o "$tmp/ds" >/dev/null 2>&1; check "rtr dataset" 0 $?
odo=$("$rtr" odometry "$tmp/ds" -o "$tmp/odometry.txt" --segment-lengths 5,10,20 --json 2>/dev/null)
check "rtr odometry" 0 $?
rep=$("$rtr" replay "$tmp/ds" -o "$tmp/replay" --segment-lengths 5,10,20 --json 2>/dev/null)
check "rtr replay" 0 $?
cmp -s "$tmp/odometry.txt" "$tmp/replay/odometry/ds.txt" && echo "ok: same benchmark file" ||
  { echo "FAIL: the replay's odometry differs from rtr odometry's"; fail=1; }
for key in scans segments translational_drift_pct rotational_drift_deg_per_m; do
  a=$(field "$key" "$odo") b=$(field "$key" "$rep")
  if [[ -n $a && $a == "$b" && $a != *null ]]; then echo "ok: same $a"; else echo "FAIL: $key: odometry '$a', replay '$b'"; fail=1; fi
done
statuses=$(grep -o '"statuses":{[^}]*}' <<<"$odo")
has "same odometry statuses" "$statuses" "$rep"
info=$("$rtr" map info "$tmp/replay/map.sqlite"); check "rtr map info of the teach map" 0 $?
vertices=$(field map_vertices "$rep")
has "map vertices" "vertices:       ${vertices#*:} (" "$info"
[[ ${vertices#*:} -gt 10 ]] || { echo "FAIL: $vertices"; fail=1; }
[[ -f $tmp/replay/replay.json ]] || { echo "FAIL: no replay.json"; fail=1; }
ls -d "$tmp"/replay.partial-* >/dev/null 2>&1 && { echo "FAIL: partial directory left"; fail=1; }

err=$("$rtr" replay "$tmp/ds" -o "$tmp/replay" 2>&1 >/dev/null); check "existing output" 1 $?
has "existing output message" "$tmp/replay: output directory exists (remove it, choose another, or pass --force)" "$err"
err=$("$rtr" replay "$tmp/ds" -o "$tmp/r2" --set autonomy.detector.bfar_bb=1 2>&1 >/dev/null); check "bad --set" 1 $?
has "bad --set message" "--set: autonomy.detector.bfar_bb: unknown key (known here: bfar_a, bfar_b," "$err"
"$rtr" replay "$tmp/ds" -o "$tmp/r3" --set autonomy.detector.bfar_b=600 >/dev/null 2>&1; check "--set" 0 $?
cmp -s "$tmp/odometry.txt" "$tmp/r3/odometry/ds.txt" && { echo "FAIL: --set changed nothing"; fail=1; }
exit $fail
