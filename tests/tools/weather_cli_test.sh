#!/usr/bin/env bash
# Checks `rtr weather attenuation` as a user runs it: the table of docs/method.md §8.4 on stdout
# (one JSON object with --json), exit 1 for an out-of-range frequency, 2 for usage errors; and
# `rtr weather scans`: a picture with one row per weather, fog turning returns into fog returns and
# snow adding flake returns, and messages naming the option and the item for bad input.
# Arguments: rtr binary, shared data folder (unused).
set -u
rtr=$1
. "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"

out=$("$rtr" weather attenuation); check "attenuation" 0 $?
# The table as docs/method.md §8.4 prints it (76.5 GHz, 5 C, 100 m).
has "fog 30 m row" "| fog, visibility 30 m (0.66 g/m^3) | 2.18 | 0.437 | 86.7 |" "$out"
has "rain row" "| rain 10 mm/h | 5.89 | 1.18 | - |" "$out"
has "snow row" "| dry snow 2.5 mm/h | 0.655 | 0.131 | - |" "$out"
out=$("$rtr" weather attenuation --json --range 50); check "attenuation --json" 0 $?
python3 -c 'import json,sys; j=json.loads(sys.argv[1]); r=j["rows"][2];
sys.exit(0 if j["range_m"] == 50 and abs(r["radar_two_way_db"] - r["radar_dbpkm"] / 10) < 1e-12 else 1)' \
  "$out"; check "json rows" 0 $?
err=$("$rtr" weather attenuation --frequency 0.1 2>&1); check "frequency out of range" 1 $?
has "frequency message" "--frequency must be in [1, 1000] GHz" "$err"
"$rtr" weather attenuation --no-such-option >/dev/null 2>&1; check "unknown option" 2 $?

world="$(dirname "${BASH_SOURCE[0]}")/../../scenarios/worlds/parking_loop.yaml"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
out=$("$rtr" weather scans "$world" --pose=-20,-35,0 -o "$tmp/scans.png"); check "scans" 0 $?
echo "$out"
# Rows: label, points, medium returns, particle returns (the counts of the printed lines).
python3 - "$out" "$tmp/scans.png" <<'PY'; check "scans rows and picture" 0 $?
import re, struct, sys
rows = [tuple(int(n) for n in re.findall(r"(\d+) (?:LiDAR points|from)", line))
        for line in sys.argv[1].splitlines()]
fail = []
if len(rows) != 3: fail.append(f"{len(rows)} rows, expected clear, fog 30 m and snow")
else:
    (c, c_med, c_par), (f, f_med, f_par), (s, s_med, s_par) = rows
    if c_med or c_par: fail.append("clear weather has weather returns")
    if not f_med > f // 2: fail.append(f"fog 30 m: only {f_med} of {f} points from the fog")
    if not s_par > 0 or s_med: fail.append(f"snow: {s_par} flake and {s_med} medium returns")
png = open(sys.argv[2], "rb").read(24)
width, height = struct.unpack(">II", png[16:24])  # the PNG's IHDR chunk
if png[:8] != b"\x89PNG\r\n\x1a\n" or height < 3 * width // 2:
    fail.append(f"picture {width} x {height}: not a PNG of three rows")
print("FAIL: " + "; ".join(fail) if fail else "ok")
sys.exit(1 if fail else 0)
PY
err=$("$rtr" weather scans "$world" --weather fog:3x -o "$tmp/x.png" 2>&1); check "bad number" 1 $?
has "bad number message" "--weather: 'fog:3x': '3x' is not a number" "$err"
err=$("$rtr" weather scans "$world" --weather hail:3 -o "$tmp/x.png" 2>&1); check "bad kind" 1 $?
has "bad kind message" "--weather: 'hail:3': unknown kind 'hail'" "$err"
err=$("$rtr" weather scans "$world" --weather ground:mud -o "$tmp/x.png" 2>&1)
check "bad ground" 1 $?
has "bad ground message" "unknown ground state 'mud' (dry, wet or snow)" "$err"
err=$("$rtr" weather scans "$world" --weather fog:2 -o "$tmp/x.png" 2>&1); check "fog range" 1 $?
has "fog range message" "--weather.fog.visibility_m: the visibility" "$err"
err=$("$rtr" weather scans "$world" --pose 1,2 -o "$tmp/x.png" 2>&1); check "bad pose" 1 $?
has "bad pose message" "--pose: expected x,y,yaw" "$err"
[[ ! -e $tmp/x.png ]]; check "no picture after an error" 0 $?
exit $fail
