#!/usr/bin/env bash
# Static optimization of the gait2354 walk by OpenSim 4.6 (at its setup's convergence and at 1e-8)
# and by Borelli, timed and compared in one run (bench/opensim_static_optimization.py).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 bench/opensim_static_optimization.py
