#!/usr/bin/env bash
# Borelli's ScaleTool against OpenSim 4.6 on gait2354 and Hamner, in one run: Borelli's written
# models reloaded in OpenSim (markers in ground at the default and the static pose, against
# OpenSim's own models), and both tools timed (bench/opensim_scale.py). The venv with
# `pip install opensim==4.6` is made by bench/opensim_ik.py's helper when missing.
#
#     bench/opensim_scale.sh [REPEATS]    # default 3
set -euo pipefail
cd "$(dirname "$0")/.."
python3 bench/opensim_scale.py --repeats "${1:-3}"
