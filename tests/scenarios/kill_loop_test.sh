#!/usr/bin/env bash
# Nothing lost on a crash (issue 12, item 5): `rtr run` or `rtr dataset` SIGKILLed at seeded random
# moments, ITERATIONS times. After every kill:
#   - DIR exists only if the process got as far as the final rename, and then it is complete
#     (run: metrics.json that parses, table.md, scenario.yaml, map.sqlite; dataset: metadata.yaml,
#     one radar PNG per line of applanix/radar_poses.csv); nothing else is left beside it;
#   - otherwise at most DIR.partial-<pid> is left: its name marks it incomplete (a dataset's has no
#     metadata.yaml either; a run's may hold metrics.json, which the report reads before the
#     rename, so only the name tells);
#   - run: a map.sqlite left in the partial directory opens (`rtr map info --json`) and holds at
#     least every vertex a reader saw committed while the process was still running.
# The first iteration runs to the end (no kill) to measure the wall time T; the kill moments are
# uniform in [0.2 s, 1.1 T] (a few land after the end: the run completes and must be whole).
# Usage: kill_loop_test.sh RTR run|dataset SCENARIO [ITERATIONS] [SEED]
set -u
rtr=$1 mode=$2 scenario=$3 iterations=${4:-50} seed=${5:-12}
case $mode in run | dataset) ;; *) echo "usage: $0 RTR run|dataset SCENARIO [ITERATIONS] [SEED]"; exit 2 ;; esac
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
failure() { echo "FAIL (iteration $1): $2"; fail=1; }

start() { # out_dir
  if [[ $mode == run ]]; then
    "$rtr" run "$scenario" -o "$1" --no-report --quiet >/dev/null 2>"$1.stderr" &
  else
    "$rtr" dataset "$scenario" -o "$1" --quiet >/dev/null 2>"$1.stderr" &
  fi
  pid=$!
}

# Vertices of the map a reader sees now (empty when it cannot open it yet).
vertices() {
  "$rtr" map info "$1" --json 2>/dev/null | python3 -c 'import json,sys; print(json.load(sys.stdin)["vertices"])' 2>/dev/null
}

check_complete() { # iteration dir
  local i=$1 d=$2
  if [[ $mode == run ]]; then
    for f in metrics.json table.md scenario.yaml map.sqlite; do
      [[ -s $d/$f ]] || failure "$i" "complete run without $f"
    done
    python3 -c 'import json,sys; json.load(open(sys.argv[1]))["summary"]' "$d/metrics.json" 2>/dev/null ||
      failure "$i" "metrics.json of the complete run does not parse"
    [[ -n $(vertices "$d/map.sqlite") ]] || failure "$i" "map.sqlite of the complete run does not open"
  else
    [[ -s $d/metadata.yaml ]] || failure "$i" "complete dataset without metadata.yaml"
    local poses pngs
    poses=$(($(wc -l <"$d/applanix/radar_poses.csv") - 1))
    pngs=$(find "$d/radar" -name '*.png' | wc -l)
    ((poses > 0 && poses == pngs)) || failure "$i" "complete dataset has $pngs radar PNGs for $poses poses"
  fi
}

check_partial() { # iteration dir pid seen_vertices
  local i=$1 d=$2 p=$3 seen=$4
  [[ -d $d.partial-$p ]] || return 0  # killed before the directory was made
  if [[ $mode == run ]]; then
    if [[ -e $d.partial-$p/map.sqlite ]]; then
      local n
      n=$(vertices "$d.partial-$p/map.sqlite")
      if [[ -z $n ]]; then
        failure "$i" "map.sqlite of the killed run does not open: $("$rtr" map info "$d.partial-$p/map.sqlite" 2>&1 | tail -1)"
      elif ((n < seen)); then
        failure "$i" "map.sqlite of the killed run has $n vertices, a reader saw $seen committed"
      fi
      last_vertices=$n
    fi
  else
    [[ -e $d.partial-$p/metadata.yaml ]] && failure "$i" "partial dataset has metadata.yaml"
  fi
}

# Iteration 0: to the end, for T.
now_ms() { echo $(($(date +%s%N) / 1000000)); }
t0=$(now_ms)
start "$tmp/full"
wait $pid || { echo "FAIL: the uninterrupted $mode exited $?: $(tail -3 "$tmp/full.stderr")"; exit 1; }
T_ms=$(($(now_ms) - t0))
check_complete 0 "$tmp/full"
echo "uninterrupted $mode: $T_ms ms"
rm -rf "$tmp/full"

RANDOM=$seed
completed=0 killed=0 partial_maps=0
for i in $(seq 1 "$iterations"); do
  # Seeded kill moment in [0.2, 1.1 T] s, in ms.
  delay_ms=$((200 + (RANDOM * 32768 + RANDOM) % (T_ms * 11 / 10 - 200 + 1)))
  out=$tmp/k$i
  start "$out"
  seen=0 last_vertices=""
  deadline=$(($(now_ms) + delay_ms))
  while kill -0 $pid 2>/dev/null && (($(now_ms) < deadline)); do
    if [[ $mode == run && -e $out.partial-$pid/map.sqlite ]]; then
      n=$(vertices "$out.partial-$pid/map.sqlite")
      [[ -n $n ]] && ((n > seen)) && seen=$n
    fi
    sleep 0.2
  done
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  code=$?
  leftovers=$(cd "$tmp" && ls -d "k$i" "k$i".* 2>/dev/null | grep -v "^k$i.stderr$" | tr '\n' ' ')
  if [[ -e $out ]]; then
    # 137: killed after the final rename, while exiting (the directory must still be whole).
    ((code == 0 || code == 137)) || failure "$i" "$out exists but $mode exited $code"
    check_complete "$i" "$out"
    [[ $leftovers == "k$i " ]] || failure "$i" "beside the complete directory: $leftovers"
    completed=$((completed + 1))
    state="complete (exit $code)"
  else
    ((code == 137)) || failure "$i" "no directory but exit code $code: $(tail -2 "$out.stderr")"
    [[ -z $leftovers || $leftovers == "k$i.partial-$pid " ]] || failure "$i" "left: $leftovers"
    check_partial "$i" "$out" $pid $seen
    killed=$((killed + 1))
    [[ -n $last_vertices ]] && partial_maps=$((partial_maps + 1))
    state="killed, left ${leftovers:-nothing}${last_vertices:+(map: $last_vertices vertices, $seen seen before the kill)}"
  fi
  echo "iteration $i: kill at ${delay_ms} ms: $state"
  rm -rf "$out" "$out".*
done
echo "$iterations iterations: $killed killed ($partial_maps with a partial map checked), $completed completed"
((fail == 0)) && echo "ok" || echo "FAILED"
exit $fail
