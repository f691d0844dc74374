#!/usr/bin/env bash
# Submits `dor clean` to Slurm as N shards (an array job) and the merge after them:
#
#   scripts/slurm/submit.sh N --kitti SEQ --out OUT [other dor clean options]
#
# SBATCH_OPTIONS adds sbatch options to both jobs (e.g. "--partition=cpu --cpus-per-task=8").
# DOR names the dor binary (default: this clone's build/bin/dor, else dor on the PATH).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ $# -lt 2 ] || ! [[ $1 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: scripts/slurm/submit.sh SHARDS --kitti SEQ --out OUT [dor clean options]" >&2
  exit 2
fi
shards=$1
shift
out=
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do
  case ${args[i]} in
    --out) out=${args[i + 1]:-} ;;
    --out=*) out=${args[i]#--out=} ;;
  esac
done
if [ -z "$out" ]; then
  echo "submit.sh: --out OUT is required" >&2
  exit 2
fi
if [ -z "${DOR:-}" ]; then
  DOR=dor
  [ -x "$here/../../build/bin/dor" ] && DOR=$(cd "$here/../../build/bin" && pwd)/dor
fi
export DOR

read -r -a options <<< "${SBATCH_OPTIONS:-}"
array=$(sbatch --parsable "${options[@]}" --array=0-$((shards - 1)) "$here/clean.sbatch" "$@")
array=${array%%;*}  # "jobid;cluster" on federated clusters
merge=$(sbatch --parsable "${options[@]}" --job-name=dor-merge --output="dor-merge-%j.out" \
  --dependency=afterok:"$array" "$here/clean.sbatch" --merge "$out")
echo "submitted: array job $array ($shards shards), merge job ${merge%%;*} after it; outputs in $out"
