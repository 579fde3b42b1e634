#!/usr/bin/env bash
# One shard of the self-play sweep per array task (submitted by
# tools/slurm/submit_sweep.sh, which sets the SORTS_* variables and passes the
# sweep's options as this script's arguments):
#   task i of n runs `sorts experiments run --shard i/n OPTIONS` into $SORTS_SWEEP_OUT/shard_i.
# The checkout must be built (`make build`) on a file system every node sees.
#SBATCH --job-name=sorts-sweep
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%x-%A_%a.out
set -euo pipefail
: "${SORTS_ROOT:?set by submit_sweep.sh: the built checkout}"
: "${SORTS_SWEEP_OUT:?set by submit_sweep.sh: the sweep folder}"
: "${SLURM_ARRAY_TASK_ID:?run as an array job (sbatch --array=0-N)}"
i=$SLURM_ARRAY_TASK_ID
n=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX + 1))}
# Array tasks may share a node: each gets its own ROS master ports.
port=$(( ${SORTS_BASE_PORT:-20000} + 100 * (i % 400) ))
cd "$SORTS_ROOT"
set +u; source install/setup.bash; set -u
export PATH="$SORTS_ROOT/.venv/bin:$PATH"
echo "[slurm] shard $i/$n on $(hostname): ROS masters from port $port -> $SORTS_SWEEP_OUT/shard_$i"
exec sorts experiments run --out "$SORTS_SWEEP_OUT/shard_$i" --shard "$i/$n" --base-port "$port" \
  --workers "${SORTS_WORKERS:-1}" "$@"
