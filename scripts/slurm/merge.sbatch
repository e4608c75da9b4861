#!/usr/bin/env bash
# Merges the shards of table2-array.sbatch into OUT/table2 (table2.json, table2.md, the
# combined journal): the same bytes an unsharded run writes. Submitted by submit-table2 with
# --dependency=afterok on the array.
#
#   sbatch merge.sbatch OUT
#SBATCH --job-name=table2-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%j.out
set -euo pipefail
out=${1:?usage: sbatch merge.sbatch OUT}
exec "${TOOL_MANIP:-tool-manip}" experiment merge "$out"/shard-* --out "$out/table2"
