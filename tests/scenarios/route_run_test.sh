#!/usr/bin/env bash
# One field route closed loop (label long): `rtr run` completes 1 teach + the scenario's repeats and
# meets the issue's bar: 100% autonomy, no interventions, ground-truth lateral RMSE under 0.15 m,
# the T&R-estimated RMSE smaller than the GPS-measured one where RTK has a fix.
set -u
rtr=$1 scenario=$2
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
"$rtr" run "$scenario" -o "$out/run" --quiet || { echo "FAIL: rtr run exited $?"; exit 1; }
cat "$out/run/table.md"
python3 - "$out/run/metrics.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))["summary"]
fail = []
if s["autonomy_rate"] < 1.0: fail.append(f"autonomy_rate {s['autonomy_rate']}")
if s["interventions"] != 0: fail.append(f"interventions {s['interventions']}")
if not s["gt_lateral_rmse_m"] < 0.15: fail.append(f"gt_lateral_rmse_m {s['gt_lateral_rmse_m']}")
if s["gps_lateral_rmse_m"] is not None and not s["est_lateral_rmse_m"] < s["gps_lateral_rmse_m"]:
    fail.append("est_lateral_rmse_m not below gps_lateral_rmse_m")
print("FAIL: " + "; ".join(fail) if fail else "ok")
sys.exit(1 if fail else 0)
PY
