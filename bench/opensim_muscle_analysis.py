#!/usr/bin/env python3
"""Borelli against OpenSim 4.6 on the gait2354 walk: muscle lengths and moment arms, one AnalyzeTool setup.

    bench/opensim_muscle_analysis.py [--fixtures DIR]

Makes (once) the OpenSim venv of `opensim_ik.py` and re-runs itself there, builds `borelli` in
release, writes in a scratch folder an AnalyzeTool setup with a MuscleAnalysis of every muscle
about every coordinate along OpenSim's reference IK of the walk (0.5 s to 1.5 s, coordinates
low-pass filtered at 6 Hz), and runs it twice:

- `borelli muscle analyze --setup Setup_Analyze.xml --output borelli`;
- OpenSim's `AnalyzeTool(setup).run()`, into `opensim`.

Prints, per muscle group (the muscle's name without its side and number: `glut_med`, `bifemlh`),
the largest difference in muscle–tendon length (mm) and in moment arm about any coordinate (mm),
and the largest of all, with what each group's path has (fixed, conditional or moving points).
Nothing is written in the repository.
"""

import argparse
import re
import subprocess
import tempfile
from pathlib import Path

from opensim_ik import REPO, borelli_binary, ensure_venv, quiet_stdout, read_mot

SETUP = """<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
    <AnalyzeTool name="walk">
        <model_file>{model}</model_file>
        <replace_force_set>false</replace_force_set>
        <results_directory>{results}</results_directory>
        <initial_time>0.5</initial_time>
        <final_time>1.5</final_time>
        <solve_for_equilibrium_for_auxiliary_states>true</solve_for_equilibrium_for_auxiliary_states>
        <AnalysisSet name="Analyses">
            <objects>
                <MuscleAnalysis name="MuscleAnalysis">
                    <on>true</on>
                    <start_time>0.5</start_time>
                    <end_time>1.5</end_time>
                    <step_interval>1</step_interval>
                    <in_degrees>true</in_degrees>
                    <muscle_list> all</muscle_list>
                    <moment_arm_coordinate_list> all</moment_arm_coordinate_list>
                    <compute_moments>true</compute_moments>
                </MuscleAnalysis>
            </objects>
        </AnalysisSet>
        <coordinates_file>{motion}</coordinates_file>
        <lowpass_cutoff_frequency_for_coordinates>6</lowpass_cutoff_frequency_for_coordinates>
    </AnalyzeTool>
</OpenSimDocument>
"""


def table(path):
    """Column name -> (times, values) of a .sto."""
    labels, rows = read_mot(path)
    labels = [label.strip() for label in labels]
    times = [row[0] for row in rows]
    return {label: (times, [row[k] for row in rows]) for k, label in enumerate(labels) if k > 0}


def at_times(times, values, wanted):
    """`values` at the rows nearest each time of `wanted` (both tools sample the motion's stamps)."""
    out = []
    for t in wanted:
        k = min(range(len(times)), key=lambda i: abs(times[i] - t))
        out.append(values[k])
    return out


def group(muscle):
    return re.sub(r"\d*_[rl]$", "", muscle)


def path_kinds(model):
    """Muscle group -> what its paths have besides fixed points (conditional or moving points,
    wrap objects), read from the .osim."""
    import xml.etree.ElementTree as ET

    kinds = {}
    for muscle in ET.parse(model).getroot().iter():
        if not muscle.tag.endswith("Muscle") or "name" not in muscle.attrib:
            continue
        found = {
            {"ConditionalPathPoint": "conditional", "MovingPathPoint": "moving",
             "PathWrap": "wrap"}[e.tag]
            for e in muscle.iter()
            if e.tag in ("ConditionalPathPoint", "MovingPathPoint", "PathWrap")
        }
        kinds.setdefault(group(muscle.attrib["name"]), set()).update(found)
    return kinds


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--fixtures", type=Path, default=REPO.parent / "shared" / "fixtures" / "opensim"
    )
    args = parser.parse_args()
    source = args.fixtures / "gait2354"
    if not source.exists():
        source = REPO.parent.parent / "shared" / "fixtures" / "opensim" / "gait2354"
    ensure_venv()
    binary = borelli_binary()
    import opensim

    opensim.Logger.setLevelString("error")
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        model = source / "subject01_simbody.osim"
        motion = source / "OutputReference" / "subject01_walk1_ik.mot"
        setup = folder / "Setup_Analyze.xml"
        setup.write_text(SETUP.format(model=model, motion=motion, results=folder / "opensim"))
        subprocess.run(
            [str(binary), "muscle", "analyze", "--setup", str(setup), "--output",
             str(folder / "borelli"), "--format", "json", "--quiet"],
            check=True, capture_output=True,
        )
        with quiet_stdout():
            opensim.AnalyzeTool(str(setup)).run()
        name = "walk_MuscleAnalysis_"
        ours, theirs = folder / "borelli", folder / "opensim"
        length_ours, length_theirs = table(ours / f"{name}Length.sto"), table(theirs / f"{name}Length.sto")
        groups = {}
        for muscle, (times, values) in length_ours.items():
            other = at_times(*length_theirs[muscle], times)
            worst = max(abs(a - b) for a, b in zip(values, other))
            groups.setdefault(group(muscle), [0.0, 0.0, ""])
            g = groups[group(muscle)]
            g[0] = max(g[0], worst)
        for path in sorted(ours.glob(f"{name}MomentArm_*.sto")):
            coordinate = path.stem[len(name) + len("MomentArm_"):]
            other_path = theirs / path.name
            if not other_path.exists():
                continue
            arms_ours, arms_theirs = table(path), table(other_path)
            for muscle, (times, values) in arms_ours.items():
                other = at_times(*arms_theirs[muscle], times)
                worst = max(abs(a - b) for a, b in zip(values, other))
                g = groups[group(muscle)]
                if worst > g[1]:
                    g[1], g[2] = worst, coordinate
        print("gait2354 walk, 0.5-1.5 s, 6 Hz: Borelli against OpenSim 4.6's MuscleAnalysis")
        kinds = path_kinds(model)
        print(f"  {'muscle group':<12} {'length (mm)':>12} {'moment arm (mm)':>16}  {'about':<16} path")
        for key in sorted(groups, key=lambda k: -max(groups[k][:2])):
            length, arm, coordinate = groups[key]
            path = ", ".join(sorted(kinds.get(key, ()))) or "fixed points"
            print(f"  {key:<12} {1e3 * length:12.4f} {1e3 * arm:16.4f}  {coordinate:<16} {path}")
        print(f"largest length difference {1e3 * max(g[0] for g in groups.values()):.4f} mm, "
              f"largest moment-arm difference {1e3 * max(g[1] for g in groups.values()):.4f} mm")


if __name__ == "__main__":
    main()
