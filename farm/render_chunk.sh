#!/bin/bash
# Render frames START..END of a scene: the "start end" chunk wrapper that Deadline
# (Command Line plugin, <STARTFRAME> <ENDFRAME>), OpenCue (#FRAME_START# #FRAME_END#)
# and similar managers call once per chunk.
#
#   render_chunk.sh START END SCENE [impasto render options]
#
# Set IMPASTO to the binary if `impasto` is not on the PATH, and IMPASTO_THREADS to the
# cores the manager gives the task (default: all). Finished frames are skipped
# (`--resume`), so a retried chunk only renders what is missing. Exit codes pass
# through: 0 done, 2 bad input (nothing rendered), 1 a frame failed (named on stderr).
set -euo pipefail

usage="usage: render_chunk.sh START END SCENE [impasto render options]"
start=${1:?$usage}
end=${2:?$usage}
scene=${3:?$usage}
shift 3

threads=()
if [[ -n "${IMPASTO_THREADS:-}" ]]; then threads=(--threads "$IMPASTO_THREADS"); fi
exec "${IMPASTO:-impasto}" render "$scene" --frames="${start}-${end}" "${threads[@]}" \
    --resume "$@"
