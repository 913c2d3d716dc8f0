#!/usr/bin/env bash
# The gait2354 pipeline from the generic model to joint reactions (scale, IK, ID, static
# optimization, joint reaction), Borelli and OpenSim 4.6 each end to end, in one run
# (bench/opensim_pipeline.py; `--borelli-only` times Borelli alone, without OpenSim).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 bench/opensim_pipeline.py "$@"
