#!/usr/bin/env python3
"""Borelli against OpenSim 4.6: gait2354's and arm26's muscle-tendon lengths and moment arms over sweeps of poses.

    bench/opensim_muscle_paths.py [--fixtures DIR] [--write-reference]

Re-runs itself in the OpenSim venv of `opensim_ik.py` (`ensure_venv`), then, for every muscle of
gait2354 (`subject01_simbody.osim`, whose paths have conditional and moving points), evaluates at
each pose of a sweep over the hip, knee and ankle coordinates of both legs

- with OpenSim: `Muscle.getLength` and `Muscle.computeMomentArm` about each of those coordinates;
- with Borelli: the `muscle_paths` example of borelli-io (`muscle_length`, `moment_arms`);

and prints the largest difference of each. The same for arm26 (`arm26.osim`, whose paths wrap
over cylinders and ellipsoids) over elbow flexion from 0 to 130° in 5° steps, moment arms about the
elbow and shoulder. With `--write-reference` it also writes OpenSim's
numbers for the first 10 poses and the muscles with conditional or moving points to
`crates/borelli-io/tests/data/gait2354_path_reference.json`, which `tests/opensim_muscle_paths.rs`
checks Borelli against.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from opensim_ik import REPO, ensure_venv, quiet_stdout  # noqa: E402

REFERENCE = REPO / "crates" / "borelli-io" / "tests" / "data" / "gait2354_path_reference.json"
SIDES = ["r", "l"]
COORDINATES = [
    f"{c}_{s}" for s in SIDES
    for c in ["hip_flexion", "hip_adduction", "hip_rotation", "knee_angle", "ankle_angle"]
]
# Muscles with a ConditionalPathPoint or a MovingPathPoint (FORMATS.md §3.5).
REFERENCE_MUSCLES = [
    f"{m}_{s}" for s in SIDES for m in ["grac", "iliacus", "psoas", "rect_fem", "vas_int", "med_gas"]
]
REFERENCE_POSES = 10


def poses():
    """Hip flexion, adduction, rotation, knee and ankle angles (rad) of each leg, chosen on both
    sides of the conditional points' switches (knee −0.436, −0.785, −1.42, −1.46; hip flexion
    0.785) and at least 0.05 rad from them."""
    right = [
        (0.0, 0.0, 0.0, 0.0, 0.0),
        (0.3, -0.1, 0.1, -0.3, 0.2),
        (0.6, 0.1, -0.2, -0.6, -0.3),
        (1.0, 0.05, 0.3, -1.0, 0.1),
        (1.3, -0.2, -0.1, -1.6, 0.35),
        (-0.3, 0.15, 0.2, -2.0, -0.5),
        (0.9, -0.3, 0.0, -0.2, 0.4),
        (-0.5, 0.0, -0.4, -1.2, -0.2),
        (0.5, 0.25, 0.15, -1.7, 0.0),
        (1.5, 0.1, -0.3, -0.9, 0.3),
    ]
    # More poses for the comparison only: every knee angle from 0.1 to −2.0 with the hip and
    # ankle moving too, the switches at least 0.05 rad away.
    extra = []
    for k in range(20):
        knee = 0.1 - 2.1 * k / 19
        if any(abs(knee - edge) < 0.05 for edge in [-0.436332, -0.785398, -1.42, -1.45997]):
            knee -= 0.06
        hip = -0.4 + 1.9 * ((7 * k) % 20) / 19
        if abs(hip - 0.785398) < 0.05:
            hip += 0.06
        extra.append((hip, 0.2 * ((k % 5) - 2) / 2, 0.1 * ((k % 3) - 1), knee, 0.5 * ((k % 7) - 3) / 3))
    out = []
    for i, r in enumerate(right + extra):
        l = (right + extra)[-1 - i]
        pose = {}
        for side, values in [("r", r), ("l", l)]:
            for name, v in zip(["hip_flexion", "hip_adduction", "hip_rotation", "knee_angle",
                                "ankle_angle"], values):
                pose[f"{name}_{side}"] = v
        out.append(pose)
    return out


def opensim_paths(model_path, sweep, about=COORDINATES):
    import opensim

    opensim.Logger.setLevelString("error")
    with quiet_stdout():
        model = opensim.Model(str(model_path))
        state = model.initSystem()
    coordinates = model.getCoordinateSet()
    muscles = model.getMuscles()
    out = {muscles.get(i).getName(): {"length": [], "moment_arms": {c: [] for c in about}}
           for i in range(muscles.getSize())}
    for pose in sweep:
        for name, value in pose.items():
            coordinates.get(name).setValue(state, value, False)
        model.realizePosition(state)
        for i in range(muscles.getSize()):
            muscle = muscles.get(i)
            entry = out[muscle.getName()]
            entry["length"].append(muscle.getLength(state))
            for c in about:
                entry["moment_arms"][c].append(muscle.computeMomentArm(state, coordinates.get(c)))
    return out


def borelli_paths(model_path, sweep, scratch, about=COORDINATES):
    request = Path(scratch) / "poses.json"
    request.write_text(json.dumps({"coordinates": about, "poses": sweep}))
    done = subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "borelli-io", "--example", "muscle_paths", "--",
         str(model_path), str(request)],
        cwd=REPO, check=True, capture_output=True, text=True,
    )
    return json.loads(done.stdout)["muscles"]


def largest_differences(theirs, ours):
    """The largest length and moment-arm differences, each with where it is."""
    worst_length, worst_arm = (0.0, ""), (0.0, "")
    for name, entry in theirs.items():
        for k, value in enumerate(entry["length"]):
            d = abs(ours[name]["length"][k] - value)
            if d > worst_length[0]:
                worst_length = (d, f"{name}, pose {k}")
        for c, series in entry["moment_arms"].items():
            for k, value in enumerate(series):
                d = abs(ours[name]["moment_arms"][c][k] - value)
                if d > worst_arm[0]:
                    worst_arm = (d, f"{name} about {c}, pose {k}")
    return worst_length, worst_arm


def report(worst_length, worst_arm):
    print(f"  largest length difference      {worst_length[0]:.3e} m ({worst_length[1]})")
    print(f"  largest moment-arm difference  {worst_arm[0]:.3e} m ({worst_arm[1]})")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--fixtures", type=Path, default=REPO.parent / "shared" / "fixtures" / "opensim"
    )
    parser.add_argument("--write-reference", action="store_true")
    args = parser.parse_args()
    fixtures = args.fixtures
    if not (fixtures / "gait2354").exists():
        fixtures = REPO.parent.parent / "shared" / "fixtures" / "opensim"
    model_path = fixtures / "gait2354" / "subject01_simbody.osim"
    arm_path = fixtures / "arm26" / "arm26.osim"
    ensure_venv()
    sweep = poses()
    elbow = [{"r_elbow_flex": math.radians(5 * k)} for k in range(27)]
    arm_about = ["r_shoulder_elev", "r_elbow_flex"]
    with tempfile.TemporaryDirectory() as scratch:
        # OpenSim opens opensim.log in the working directory: keep it in the scratch folder.
        os.chdir(scratch)
        theirs = opensim_paths(model_path, sweep)
        ours = borelli_paths(model_path, sweep, scratch)
        arm_theirs = opensim_paths(arm_path, elbow, arm_about)
        arm_ours = borelli_paths(arm_path, elbow, scratch, arm_about)
    print(f"gait2354: {len(theirs)} muscles, {len(sweep)} poses, moment arms about "
          f"{len(COORDINATES)} coordinates")
    report(*largest_differences(theirs, ours))
    print(f"arm26: {len(arm_theirs)} muscles (wrapping), elbow flexion 0 to 130 deg in 5 deg steps, "
          "moment arms about the shoulder and elbow")
    report(*largest_differences(arm_theirs, arm_ours))
    for name in arm_theirs:
        length = max(abs(a - b) for a, b in zip(arm_theirs[name]["length"], arm_ours[name]["length"]))
        arm = max(abs(a - b) for c in arm_about for a, b in
                  zip(arm_theirs[name]["moment_arms"][c], arm_ours[name]["moment_arms"][c]))
        print(f"    {name:8} length {length:.2e} m, moment arm {arm:.2e} m")
    if args.write_reference:
        reference = {
            "source": "OpenSim 4.6 Muscle.getLength and Muscle.computeMomentArm, "
                      "written by bench/opensim_muscle_paths.py",
            "credit": "OpenSim gait2354, Delp et al. 1990; CC BY 3.0",
            "model": "gait2354/subject01_simbody.osim",
            "units": "rad for coordinates, m for lengths and moment arms",
            "coordinates": COORDINATES,
            "poses": sweep[:REFERENCE_POSES],
            "muscles": {
                name: {
                    "length": theirs[name]["length"][:REFERENCE_POSES],
                    "moment_arms": {c: s[:REFERENCE_POSES]
                                    for c, s in theirs[name]["moment_arms"].items()
                                    if any(abs(x) > 1e-12 for x in s)},
                }
                for name in REFERENCE_MUSCLES
            },
        }
        REFERENCE.parent.mkdir(parents=True, exist_ok=True)
        REFERENCE.write_text(json.dumps(reference, indent=1) + "\n")
        print(f"  wrote {REFERENCE.relative_to(REPO)}")


if __name__ == "__main__":
    main()
