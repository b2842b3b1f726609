#!/usr/bin/env bash
# A real single-node Slurm on localhost (munged, slurmctld, slurmd from Debian's slurm-wlm and
# munge, configured in a temporary folder: no cgroups, proctrack/linuxproc, select/cons_tres),
# running tools/slurm/sweep.sbatch as a 4-task job array over a sweep of 4 short runs (2 BFAR
# offsets x 2 MPC position weights, 12 m teach, 1 repeat), then `rtr sweep merge`.
# Exit 77 (ctest: skipped) with the reason on stdout when Slurm is not installed or cannot start.
# Run from the source root: bash tests/tools/slurm/slurm_sweep_test.sh build/rtr
set -u
rtr=$(realpath "$1")
root=$PWD
tmp=$(mktemp -d "${TMPDIR:-/tmp}/rtr_slurm.XXXXXX")
chmod 755 "$tmp"  # munge wants its socket's folders searchable by everyone
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  [[ -f $tmp/munged.pid ]] && kill "$(cat "$tmp/munged.pid")" 2>/dev/null
  wait 2>/dev/null
  if [[ -n ${RTR_KEEP_SLURM_DIR:-} ]]; then echo "kept $tmp"; else rm -rf "$tmp"; fi
}
trap cleanup EXIT
skip() {
  echo "SKIP: $*"
  for log in "$tmp"/*.log; do [[ -f $log ]] && { echo "--- $log"; tail -n 5 "$log"; }; done
  exit 77
}
fail() {
  echo "FAIL: $*"
  exit 1
}

for tool in munged mungekey slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null ||
    skip "$tool not found: Slurm is not installed (apt-get install slurm-wlm munge, see tools/deps/debian.txt)"
done
[[ $(id -u) == 0 ]] || skip "slurmd has to run as root to start jobs"

# Two free TCP ports, from a range derived from this process's id.
port_free() { ! (echo >"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
ports=()
for ((p = 20000 + ($$ % 1000) * 20; ${#ports[@]} < 2 && p < 65000; ++p)); do
  port_free "$p" && ports+=("$p")
done
host=$(hostname -s)

mungekey --create --keyfile="$tmp/munge.key" || skip "mungekey failed"
munged --force --key-file="$tmp/munge.key" --socket="$tmp/munge.sock" --pid-file="$tmp/munged.pid" \
  --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed" || skip "munged did not start"

mkdir -p "$tmp/state" "$tmp/spool"
: >"$tmp/plugstack.conf"
cat >"$tmp/slurm.conf" <<CONF
ClusterName=rtrtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
PlugStackConfig=$tmp/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=rtr Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -D -f "$SLURM_CONF" >"$tmp/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" >"$tmp/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 60); do
  state=$(sinfo -h -o %T 2>/dev/null)
  [[ $state == idle ]] && break
  sleep 1
done
[[ $state == idle ]] || skip "Slurm did not start (node state '$state' after 60 s)"
echo "ok: Slurm is up ($host, ports ${ports[*]})"

cat >"$tmp/sweep.yaml" <<YAML
name: slurm_tiny
scenarios: [$root/scenarios/ci/short_repeat.yaml]
repeats: 1
set:
  phases[0].pilot.distance_m: 12
grid:
  autonomy.detector.bfar_b: [250, 400]
  autonomy.mpc.weights.position: [5, 20]
YAML
start=$(date +%s)
RTR=$rtr timeout 3000 sbatch --wait --parsable --array=0-3 --cpus-per-task=1 \
  --output="$tmp/slurm-%A_%a.out" "$root/tools/slurm/sweep.sbatch" "$tmp/sweep.yaml" "$tmp/sweep" \
  >"$tmp/sbatch.out" 2>&1
rc=$?
echo "array job finished in $(($(date +%s) - start)) s (exit $rc)"
for out in "$tmp"/slurm-*.out; do echo "--- $(basename "$out")"; cat "$out"; done
[[ $rc == 0 ]] || fail "sbatch --wait exited $rc: $(cat "$tmp/sbatch.out")"
for i in 0 1 2 3; do
  grep -q "shard $i/4 (--shard): 1 runs" "$tmp"/slurm-*_"$i".out || fail "task $i did not run shard $i/4"
done

out=$("$rtr" sweep merge "$tmp/sweep" 2>"$tmp/merge.err") || fail "merge: $(cat "$tmp/merge.err")"
echo "$out"
grep -q "4 of 4 runs complete" "$tmp/merge.err" || fail "merge: $(cat "$tmp/merge.err")"
[[ $(grep -c '^| [1-4] |' <<<"$out") == 4 ]] || fail "the ranking does not have 4 parameter sets"
grep -q 'Best parameter set: `--set autonomy.detector.bfar_b=' <<<"$out" || fail "no best parameter set"
[[ $(wc -l <"$tmp/sweep/results.csv") == 5 ]] || fail "results.csv does not have 4 runs"
echo "ok: 4 runs in a 4-task array, merged and ranked"
