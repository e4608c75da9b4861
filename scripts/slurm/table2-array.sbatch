#!/usr/bin/env bash
# One shard of Table II per array task. Submit with --array=0-(N-1); task I runs
# `experiment table2 --shard I/N` into OUT/shard-I. A task that Slurm requeues (preemption,
# node failure) finds its journal and resumes it instead of redoing finished trials.
#
#   sbatch --array=0-3 scripts/slurm/table2-array.sbatch OUT [table2 flags...]
#
# Every task must get the same flags (they are in the journal header; merge checks them).
# TOOL_MANIP names the binary (default: tool-manip on PATH).
#SBATCH --job-name=table2-shard
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
out=${1:?usage: sbatch --array=0-N-1 table2-array.sbatch OUT [table2 flags...]}
shift
: "${SLURM_ARRAY_TASK_ID:?run me as a job array: sbatch --array=0-N-1}"
count=${SLURM_ARRAY_TASK_COUNT:?}
if [ "${SLURM_ARRAY_TASK_MIN:-0}" -ne 0 ] || [ "${SLURM_ARRAY_TASK_MAX:-0}" -ne $((count - 1)) ]; then
  echo "table2-array: the array must be 0-$((count - 1)) (got ${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX})" >&2
  exit 2
fi
bin=${TOOL_MANIP:-tool-manip}
dir="$out/shard-$SLURM_ARRAY_TASK_ID"
resume=()
[ -e "$dir.journal.jsonl" ] && resume=(--resume)
mkdir -p "$out"
exec "$bin" experiment table2 "$@" --workers "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$SLURM_ARRAY_TASK_ID/$count" --out "$dir" "${resume[@]}"
