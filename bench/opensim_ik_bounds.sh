#!/usr/bin/env bash
# Does Borelli's bounded IK ever fit a frame worse than OpenSim 4.6 run to convergence? Synthetic
# trials of the Hamner full-body model far from its default pose (bench/opensim_ik_bounds.py),
# solved by OpenSim's InverseKinematicsTool and by `borelli ik --setup` at accuracy 1e-7, every
# frame's weighted squared marker error compared. The venv with `pip install opensim==4.6` is made
# by the script when missing (bench/opensim_ik.py's).
#
#     bench/opensim_ik_bounds.sh [FRAMES [RANDOM]]    # default 60 frames, 6 random designs
set -euo pipefail
cd "$(dirname "$0")/.."
python3 bench/opensim_ik_bounds.py --frames "${1:-60}" --random "${2:-6}"
