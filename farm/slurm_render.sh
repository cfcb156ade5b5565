#!/bin/bash
# Render one chunk of frames per Slurm array task.
#
#   sbatch --array=FIRST-LAST:CHUNK farm/slurm_render.sh SCENE LAST [impasto render options]
#
# Each array task index is the first frame of its chunk; the array step is the chunk
# size, so `--array=1-240:10` runs 24 tasks rendering 1-10, 11-20, ..., 231-240.
# LAST (the range's last frame) clips the final chunk. Options after LAST go to
# `impasto render` (e.g. `--out 'shots/sh010/f.####.exr'`). Set IMPASTO to the binary
# if `impasto` is not on the PATH of the compute nodes.
#
# Frames are independent and written atomically, and `--resume` skips finished frames,
# so a failed or pre-empted task can simply be requeued. Exit codes pass through:
# 2 = bad input (nothing rendered), 1 = a frame failed (named in the log).
#SBATCH --job-name=impasto
#SBATCH --cpus-per-task=1
#SBATCH --output=impasto-%A_%a.log
set -euo pipefail

scene=${1:?usage: sbatch --array=FIRST-LAST:CHUNK slurm_render.sh SCENE LAST [options]}
last=${2:?usage: sbatch --array=FIRST-LAST:CHUNK slurm_render.sh SCENE LAST [options]}
shift 2

first=${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=FIRST-LAST:CHUNK}
chunk=${SLURM_ARRAY_TASK_STEP:-1}
end=$((first + chunk - 1))
if ((end > last)); then end=$last; fi

echo "task ${SLURM_ARRAY_JOB_ID:-?}_${first}: frames ${first}-${end} on $(hostname)"
exec "${IMPASTO:-impasto}" render "$scene" --frames="${first}-${end}" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" --resume "$@"
