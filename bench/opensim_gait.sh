#!/usr/bin/env bash
# Borelli against OpenSim 4.6 on the gait2354 walk, in one run: marker inverse kinematics
# (bench/opensim_ik.py) and inverse dynamics (bench/opensim_id.py), each timed in ms per frame for
# both engines, with how far apart their outputs are. The venv with `pip install opensim==4.6` is
# made by the first of them when missing.
#
#     bench/opensim_gait.sh [REPEATS]    # default 5
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-5}
echo "== marker inverse kinematics =="
python3 bench/opensim_ik.py --repeats "$repeats"
echo
echo "== inverse dynamics =="
python3 bench/opensim_id.py --repeats "$repeats"
