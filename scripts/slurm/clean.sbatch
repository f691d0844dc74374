#!/usr/bin/env bash
# `dor clean` on a Slurm cluster: each task of an array job cleans one shard, and a job that
# depends on the array merges the shards into the map and the report.
#
#   jid=$(sbatch --parsable --array=0-7 scripts/slurm/clean.sbatch --kitti SEQ --out OUT)
#   sbatch --dependency=afterok:$jid scripts/slurm/clean.sbatch --merge OUT
#
# (scripts/slurm/submit.sh does both.) The array's tasks are the shards: task K of N runs
# `dor clean ARGS --shard K/N`. DOR names the dor binary (default: dor on the PATH); sbatch
# passes the environment on, so `DOR=$PWD/build/bin/dor sbatch ...` works. Relative paths are
# taken from the folder sbatch was run in.
#SBATCH --job-name=dor-clean
#SBATCH --output=dor-clean-%A_%a.out
set -euo pipefail

dor=${DOR:-dor}
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  shard=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
  exec "$dor" clean "$@" --shard "$shard/$SLURM_ARRAY_TASK_COUNT"
fi
exec "$dor" clean "$@"
