#!/usr/bin/env bash
# The self-play sweep on a SLURM cluster: one array task per shard, then a
# merge job that runs once every shard has succeeded.
#   tools/slurm/submit_sweep.sh OUT SHARDS [sorts experiments run options ...] [-- sbatch options ...]
# e.g. tools/slurm/submit_sweep.sh /shared/sweep 24 --episodes 100 --chunk 25 -- --partition=cpu
# OUT must be on a file system every node sees; so must this (built) checkout.
# Prints the two job ids. Environment: SORTS_WORKERS (jobs per shard, default 1),
# SORTS_BASE_PORT (first ROS master port, default 20000).
set -euo pipefail
usage() { echo "usage: $0 OUT SHARDS [sweep options ...] [-- sbatch options ...]" >&2; exit 2; }
[[ $# -ge 2 ]] || usage
out=$1 shards=$2
shift 2
[[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "$0: SHARDS must be a positive integer, not '$shards'" >&2; exit 2; }
sweep_args=() sbatch_args=()
while [[ $# -gt 0 ]]; do
  if [[ $1 == -- ]]; then shift; sbatch_args=("$@"); break; fi
  case $1 in
    --out|--out=*|--shard|--shard=*|--base-port|--base-port=*|--workers|--workers=*)
      echo "$0: ${1%%=*} is set per shard; do not pass it" >&2; exit 2 ;;
  esac
  sweep_args+=("$1"); shift
done
workers=${SORTS_WORKERS:-1}
# Each shard has 100 ports (its workers' masters at +10 each): at most 10 workers.
[[ $workers =~ ^[1-9]$|^10$ ]] || { echo "$0: SORTS_WORKERS must be 1..10, not '$workers'" >&2; exit 2; }
command -v sbatch > /dev/null || { echo "$0: sbatch not found (is this a SLURM submit host?)" >&2; exit 1; }
root=$(cd "$(dirname "$0")/../.." && pwd)
[[ -f $root/install/setup.bash ]] || { echo "$0: $root is not built (run make build)" >&2; exit 1; }
mkdir -p "$out"
out=$(cd "$out" && pwd)
export SORTS_ROOT=$root SORTS_SWEEP_OUT=$out SORTS_WORKERS=$workers
# ${a[@]+"${a[@]}"}: an empty array is no error under set -u on any bash.
shard_job=$(sbatch --parsable --array=0-$((shards - 1)) --chdir="$out" ${sbatch_args[@]+"${sbatch_args[@]}"} \
  "$root/tools/slurm/sweep_shard.sbatch" ${sweep_args[@]+"${sweep_args[@]}"})
merge_job=$(sbatch --parsable --dependency=afterok:"${shard_job%%;*}" --chdir="$out" \
  ${sbatch_args[@]+"${sbatch_args[@]}"} "$root/tools/slurm/sweep_merge.sbatch")
echo "shards: job ${shard_job%%;*} (array 0-$((shards - 1))), merge: job ${merge_job%%;*} -> $out/report.md"
