#!/usr/bin/env bash
# rtr world show|export|stats on a field route: outputs exist and are well-formed, errors exit 1
# with the located message.
set -u
rtr=$1
world=scenarios/worlds/grassy_loop.yaml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
. "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"
json=$("$rtr" world stats "$world" --json); check "world stats --json" 0 $?
for key in route_length_m structure_m2_per_m gps_blocked_fraction mesh_triangles content_hash; do
  grep -q "\"$key\"" <<<"$json" || { echo "FAIL: stats JSON lacks $key: $json"; fail=1; }
done
"$rtr" world stats "$world" | grep -q "^route_length_m *175" || { echo "FAIL: stats text"; fail=1; }
"$rtr" world show "$world" -o "$out/map.png" 2>/dev/null; check "world show" 0 $?
[[ $(head -c 8 "$out/map.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || { echo "FAIL: not a PNG"; fail=1; }
# The georeference matches the picture: PNG width and height are big-endian at bytes 16..23.
"$rtr" world show "$world" -o "$out/map2.png" --georef "$out/map.json" 2>/dev/null; check "world show --georef" 0 $?
size=$(od -An -tu1 -j16 -N8 "$out/map2.png" | awk '{print $3*256+$4, $7*256+$8}')
keys=$(grep -o '"[a-z_]*"' "$out/map.json" | tr -d '"' | tr '\n' ' ')
[[ $keys == "x_min_m y_max_m px_per_m width_px height_px " ]] || { echo "FAIL: georef keys '$keys'"; fail=1; }
grep -q "\"width_px\": ${size% *}," "$out/map.json" && grep -q "\"height_px\": ${size#* }$" "$out/map.json" \
  || { echo "FAIL: georef size vs PNG $size: $(cat "$out/map.json")"; fail=1; }
"$rtr" world show "$world" -o "$out/bare.png" --no-route --no-legend 2>/dev/null; check "world show --no-route" 0 $?
! cmp -s "$out/map.png" "$out/bare.png" || { echo "FAIL: --no-route drew the same picture"; fail=1; }
"$rtr" world export "$world" -o "$out/w.obj" --terrain-step 8 2>/dev/null; check "world export" 0 $?
grep -q "^mtllib w.mtl" "$out/w.obj" && grep -q "^o grass/tall_grass" "$out/w.obj" && grep -q "^newmtl tall_grass" "$out/w.mtl" \
  || { echo "FAIL: OBJ/MTL content"; fail=1; }
printf 'route:\n  points: [[0, 0], [10, 0], [10, 10]]\n' >"$out/bad.yaml"
err=$("$rtr" world stats "$out/bad.yaml" 2>&1 >/dev/null); check "bad world" 1 $?
grep -q "bad.yaml:2:3: route.points: a closed route needs at least 4 control points" <<<"$err" || { echo "FAIL: message was '$err'"; fail=1; }
exit $fail
