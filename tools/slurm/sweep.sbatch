#!/usr/bin/env bash
# A sweep as a Slurm job array: each array task runs one shard of the sweep (runs whose index % N
# == I), --jobs runs at a time on the task's CPUs, all writing into one sweep directory on a shared
# file system. Resumable: resubmitting skips the runs that finished.
#
#   sbatch --array=0-15 --cpus-per-task=4 tools/slurm/sweep.sbatch SWEEP.yaml SWEEP_DIR [rtr sweep args]
#   rtr sweep merge SWEEP_DIR            # when the array has finished (or, chained:
#   sbatch --dependency=afterany:<array job id> --wrap "build/rtr sweep merge SWEEP_DIR")
#
# The number of array tasks is the number of shards. RTR selects the binary (default: build/rtr of
# the directory sbatch was called from).
#SBATCH --job-name=rtr-sweep
#SBATCH --array=0-3
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: sbatch [--array=0-N] tools/slurm/sweep.sbatch SWEEP.yaml SWEEP_DIR [rtr sweep args]" >&2
  exit 2
fi
sweep=$1 dir=$2
shift 2
rtr=${RTR:-${SLURM_SUBMIT_DIR:-.}/build/rtr}
: "${SLURM_ARRAY_TASK_ID:?not an array task (submit with sbatch --array=0-N)}"
# Shard I of N; an array that does not start at 0 (--array=1-4) still gives shards 0..N-1.
shard=$(((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}) / ${SLURM_ARRAY_TASK_STEP:-1}))
echo "rtr sweep shard $shard/$SLURM_ARRAY_TASK_COUNT on $(hostname): $rtr sweep $sweep -o $dir" >&2
exec "$rtr" sweep "$sweep" -o "$dir" --shard "$shard/$SLURM_ARRAY_TASK_COUNT" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" "$@"
