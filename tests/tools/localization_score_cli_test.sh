#!/usr/bin/env bash
# rtr localization score on a hand-made run directory: a 20 m straight teach that ends with the
# robot at rest (truth samples a millimetre apart), and a repeat 0.5 m to its right that runs 1 m
# past the teach's end while the stack believes it is 0.49 m right (1 cm error). The score is 1 cm
# on every scan beside the path; the scans beyond its end (where no lateral error exists) and the
# at-rest jitter of the teach's last samples do not enter it.
set -u
rtr=$1
. "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/rtr_localization_score_cli.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
run=$tmp/run
mkdir -p "$run/teach" "$run/repeat_1"
cat >"$run/scenario.yaml" <<YAML
name: score_check
world: $PWD/scenarios/worlds/parking_loop.yaml
seed: 1
phases:
  - kind: teach
  - kind: repeat
    label: 0.50 m right
    driver: pilot
    pilot: {lateral_offset_m: -0.5}
YAML
awk 'BEGIN { print "t_s,x_m,y_m,z_m,yaw_rad,v_mps";
  for (i = 0; i <= 200; ++i) printf "%.2f,%.4f,0.0000,0,0,1\n", i / 10, i / 10;
  for (k = 1; k <= 10; ++k) printf "%.2f,%.4f,%.4f,0,0,0\n", 20 + k / 10, 20 + 0.001 * (k % 2), 0.002 * ((k % 3) - 1) }' \
  >"$run/teach/truth.csv"
awk 'BEGIN { print "t_s,x_m,y_m,z_m,yaw_rad,v_mps,gt_lateral_m,driver";
  for (i = 0; i <= 210; ++i) printf "%.2f,%.4f,-0.5000,0,0,1,-0.5,pilot\n", i / 10, i / 10 }' >"$run/repeat_1/truth.csv"
awk 'BEGIN { print "t_s,x_m,y_m,yaw_rad,est_lateral_m,localization";
  for (j = 0; j < 84; ++j) { t = 0.125 + 0.25 * j; printf "%.3f,%.4f,-0.4900,0,-0.4900,localized\n", t, t } }' \
  >"$run/repeat_1/estimate.csv"

out=$("$rtr" localization score "$run" --json); check "score --json" 0 $?
has "rmse is the 1 cm error" '"rmse_m":0.0100' "$(sed 's/\("rmse_m":0\.0100\)[0-9]*/\1/g' <<<"$out")"
has "max is the 1 cm error" '"max_m":0.0100' "$(sed 's/\("max_m":0\.0100\)[0-9]*/\1/g' <<<"$out")"
has "the scans beyond the end are counted" '"beyond_path_ends":4' "$out"
out=$("$rtr" localization score "$run"); check "score table" 0 $?
has "table row" "| 1 0.50 m right | pilot | -0.5 | 0.010 / 0.010 (+0.010)" "$out"
err=$("$rtr" localization score "$tmp/none" 2>&1 >/dev/null); check "missing run directory" 2 $?
exit $fail
