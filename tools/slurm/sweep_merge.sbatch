#!/usr/bin/env bash
# The sweep's last job (submitted by tools/slurm/submit_sweep.sh after every
# shard succeeded): joins the shards and writes the paper's table.
#SBATCH --job-name=sorts-sweep-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%x-%j.out
set -euo pipefail
: "${SORTS_ROOT:?set by submit_sweep.sh}" "${SORTS_SWEEP_OUT:?set by submit_sweep.sh}"
cd "$SORTS_ROOT"
set +u; source install/setup.bash; set -u
export PATH="$SORTS_ROOT/.venv/bin:$PATH"
sorts experiments merge "$SORTS_SWEEP_OUT"/shard_* --out "$SORTS_SWEEP_OUT/merged"
sorts report "$SORTS_SWEEP_OUT/merged" --out "$SORTS_SWEEP_OUT/report.md"
echo "[slurm] table: $SORTS_SWEEP_OUT/report.md"
