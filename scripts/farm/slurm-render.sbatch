#!/usr/bin/env bash
# slurm-render.sbatch — render a scene's frame sequence as a Slurm job array, one shard per task.
# Every shard writes only its own frames; together they are byte-identical to a single-machine run
# (docs/rendering.md, "Farms"). Submit from the project folder:
#   sbatch --array=0-7 scripts/farm/slurm-render.sbatch scenes/default.json [mobrender render options…]
# Each task uses the CPUs Slurm gives it (--cpus-per-task); output goes where the scene or -o says.
#SBATCH --job-name=mobrender
#SBATCH --cpus-per-task=2
#SBATCH --output=out/slurm-%A_%a.log
set -euo pipefail
scene="$1"; shift
count="${SLURM_ARRAY_TASK_COUNT:?run me with sbatch --array}"
index="${SLURM_ARRAY_TASK_ID:?run me with sbatch --array}"
min="${SLURM_ARRAY_TASK_MIN:-0}"
bin="${MOBRENDER:-build/mobrender}"
exec "$bin" --quiet render "$scene" --shard "$((index - min))/$count" --threads "${SLURM_CPUS_PER_TASK:-0}" "$@"
