#!/usr/bin/env bash
# Weather in a scenario (scenarios/ci/short_fog.yaml; label cli, as it runs the rtr binary): `rtr
# run` completes the teach and both repeats in their weather; metrics.json records each repeat's
# weather as set (the fog, the ground state and the ground materials it changed), the clear teach
# records none, and table.md notes the weather of every drive; the run directory has the weather
# picture (weather_scans.png) and report.html shows it.
set -u
rtr=$1 scenario=$2
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
"$rtr" run "$scenario" -o "$out/run" --quiet || { echo "FAIL: rtr run exited $?"; exit 1; }
cat "$out/run/table.md"
grep -q "^Weather: teach clear; repeat 1 (fog 30 m) fog 30 m" "$out/run/table.md" ||
  { echo "FAIL: table.md does not note the weather"; exit 1; }
[[ -s $out/run/weather_scans.png ]] || { echo "FAIL: no weather_scans.png"; exit 1; }
grep -q 'src="figures/weather_scans_short_fog.png"' "$out/run/report.html" ||
  { echo "FAIL: report.html does not show the weather scans"; exit 1; }
python3 - "$out/run/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
s, r = m["summary"], m["repeats"]
fail = []
if s["repeats"] != 2: fail.append(f"repeats {s['repeats']}")
if not all(x["completed"] for x in r): fail.append("a repeat did not complete")
if "weather" in m["teach"]: fail.append("the clear teach records weather")
w1, w2 = r[0].get("weather"), r[1].get("weather")
if not w1 or w1["fog"]["visibility_m"] != 30 or w1["ground"] != "dry":
    fail.append(f"repeat 1 weather {w1}")
if not w2 or w2["fog"]["visibility_m"] != 60 or w2["ground"] != "wet" \
        or w2["ground_materials_changed"] < 1:
    fail.append(f"repeat 2 weather {w2}")
print("FAIL: " + "; ".join(fail) if fail else "ok")
sys.exit(1 if fail else 0)
PY
