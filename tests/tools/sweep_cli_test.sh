#!/usr/bin/env bash
# rtr sweep / rtr sweep merge as a user runs them, on a tiny real sweep of 2 runs (a 12 m teach of
# the CI scenario and 1 repeat, two BFAR offsets): shards, resume (finished runs are skipped),
# the Slurm environment as the default shard, merge, and the messages of bad input.
set -u
rtr=$1
. "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/rtr_sweep_cli.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
unset SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_COUNT SLURM_ARRAY_TASK_MIN SLURM_ARRAY_TASK_STEP

"$rtr" sweep >/dev/null 2>&1; check "no sweep file" 2 $?
err=$("$rtr" sweep /nonexistent/sweep.yaml 2>&1 >/dev/null); check "missing sweep file" 1 $?
has "missing sweep file message" "/nonexistent/sweep.yaml: sweep file not found" "$err"
printf 'scenarios: [%s/scenarios/ci/short_repeat.yaml]\ngrid:\n  autonomy.detector.bfar_bb: [250]\n' \
  "$PWD" >"$tmp/typo.yaml"
err=$("$rtr" sweep "$tmp/typo.yaml" 2>&1 >/dev/null); check "typo in a parameter" 1 $?
has "typo message" "$tmp/typo.yaml:3:31: grid.autonomy.detector.bfar_bb[0]: scenario $PWD/scenarios/ci/short_repeat.yaml rejects autonomy.detector.bfar_bb=250: unknown key" "$err"
err=$("$rtr" sweep "$tmp/typo.yaml" --shard 2/2 2>&1 >/dev/null); check "bad shard" 1 $?
err=$("$rtr" sweep merge "$tmp" 2>&1 >/dev/null); check "merge of a non-sweep folder" 1 $?
has "merge message" "$tmp/plan.json: no plan.json: not a sweep directory (rtr sweep writes it)" "$err"

cat >"$tmp/tiny.yaml" <<YAML
name: tiny
scenarios: [$PWD/scenarios/ci/short_repeat.yaml]
repeats: 1
set:
  phases[0].pilot.distance_m: 12
grid:
  autonomy.detector.bfar_b: [250, 400]
YAML
out=$("$rtr" sweep "$tmp/tiny.yaml" -o "$tmp/sw" --dry-run); check "dry run" 0 $?
[[ $(wc -l <<<"$out") == 2 ]] || { echo "FAIL: dry run printed: $out"; fail=1; }
has "dry run command" "run $PWD/scenarios/ci/short_repeat.yaml --repeats 1 --set phases[0].pilot.distance_m=12 --set autonomy.detector.bfar_b=400 --no-report -o $tmp/sw/runs/0001-" "$out"

err=$("$rtr" sweep "$tmp/tiny.yaml" -o "$tmp/sw" --shard 1/2 2>&1 >/dev/null); check "shard 1/2" 0 $?
has "shard line" "shard 1/2 (--shard): 1 runs" "$err"
has "shard summary" "1 runs: 1 done, 0 skipped, 0 failed" "$err"
has "merge hint" "when every shard has finished: rtr sweep merge $tmp/sw" "$err"
ls "$tmp"/sw/runs/0001-*/metrics.json >/dev/null 2>&1 || { echo "FAIL: run 1 not complete"; fail=1; }
ls "$tmp"/sw/runs/0000-* >/dev/null 2>&1 && { echo "FAIL: shard 1/2 ran run 0"; fail=1; }

out=$("$rtr" sweep "$tmp/tiny.yaml" -o "$tmp/sw" --jobs 2 2>"$tmp/err"); check "whole sweep (resumed)" 0 $?
err=$(cat "$tmp/err")
has "resume skipped the finished run" "2 runs: 1 done, 1 skipped, 0 failed" "$err"
has "progress line" "rtr sweep: 2/2 runs (1 done, 1 skipped, 0 failed), 0 running" "$err"
has "ranking on stdout" "| Rank | autonomy.detector.bfar_b | Mean gt_lateral_rmse_m |" "$out"
has "best set" "Best parameter set: \`--set autonomy.detector.bfar_b=" "$out"
grep -q "bfar_b: 250" "$tmp"/sw/runs/0000-*/scenario.yaml || { echo "FAIL: run 0 was not given its override"; fail=1; }

before=$(stat -c %Y "$tmp"/sw/runs/*/metrics.json)
err=$(SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 "$rtr" sweep "$tmp/tiny.yaml" -o "$tmp/sw" 2>&1 >/dev/null)
check "Slurm array task as the shard" 0 $?
has "shard from Slurm" "shard 1/2 (SLURM_ARRAY_TASK_ID): 1 runs" "$err"
has "nothing to redo" "1 runs: 0 done, 1 skipped, 0 failed" "$err"
[[ $(stat -c %Y "$tmp"/sw/runs/*/metrics.json) == "$before" ]] || { echo "FAIL: finished runs were rewritten"; fail=1; }

out=$("$rtr" sweep merge "$tmp/sw" -o "$tmp/results.csv" 2>"$tmp/err"); check "merge" 0 $?
has "merge summary" "2 of 2 runs complete -> $tmp/results.csv, $tmp/sw/ranking.md" "$(cat "$tmp/err")"
[[ $(wc -l <"$tmp/results.csv") == 3 ]] || { echo "FAIL: results.csv:"; cat "$tmp/results.csv"; fail=1; }
has "csv header" "run_id,param_set,scenario,scenario_file,seed,autonomy.detector.bfar_b,status," "$(head -1 "$tmp/results.csv")"
has "csv row" ",short_repeat,$PWD/scenarios/ci/short_repeat.yaml,11,400,complete," "$(cat "$tmp/results.csv")"
[[ $(cat "$tmp/sw/ranking.md") == "$out" ]] || { echo "FAIL: ranking.md differs from stdout"; fail=1; }
exit $fail
