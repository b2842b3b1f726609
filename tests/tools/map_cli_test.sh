#!/usr/bin/env bash
# Checks `rtr map info` and `rtr map show` on the committed format-version-1 map
# (tests/data/mapping/small_loop_map.sqlite, a 70 m planar teach) and on bad files.
set -u
rtr=$1
. "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp tests/data/mapping/small_loop_map.sqlite "$tmp/map.sqlite"
out=$("$rtr" map info "$tmp/map.sqlite" --json); check "map info --json" 0 $?
grep -q '"vertices":142' <<<"$out" || { echo "FAIL: map info printed '$out'"; fail=1; }
grep -q '"format_version":1' <<<"$out" || { echo "FAIL: no format version in '$out'"; fail=1; }
grep -q '"bytes_per_km":' <<<"$out" || { echo "FAIL: no bytes_per_km in '$out'"; fail=1; }
out=$("$rtr" map info "$tmp/map.sqlite"); check "map info" 0 $?
grep -q "teach length:   70.2 m" <<<"$out" || { echo "FAIL: map info printed '$out'"; fail=1; }
"$rtr" map show "$tmp/map.sqlite" -o "$tmp/map.png" 2>/dev/null; check "map show" 0 $?
[[ $(head -c 8 "$tmp/map.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || { echo "FAIL: map show wrote no PNG"; fail=1; }
echo "not a map" >"$tmp/bad.sqlite"
err=$("$rtr" map info "$tmp/bad.sqlite" 2>&1 >/dev/null); check "corrupt map" 1 $?
grep -q "$tmp/bad.sqlite: not a readable map file" <<<"$err" || { echo "FAIL: message was '$err'"; fail=1; }
err=$("$rtr" map show "$tmp/missing.sqlite" -o "$tmp/x.png" 2>&1 >/dev/null); check "missing map" 1 $?
grep -q "$tmp/missing.sqlite: map file not found" <<<"$err" || { echo "FAIL: message was '$err'"; fail=1; }
"$rtr" map show "$tmp/map.sqlite" >/dev/null 2>&1; check "map show without -o" 2 $?
exit $fail
