#!/usr/bin/env python3
"""Does Borelli's bounded IK ever fit worse than OpenSim 4.6's, on full-body trials far from the
default pose?

    bench/opensim_ik_bounds.py [--frames 60] [--random 6] [--only NAME ...] [--fixtures DIR]

Makes (once) the venv of `bench/opensim_ik.py` (`pip install opensim==4.6`) and re-runs itself
there. `cargo run --release --example ik_bounds_trials` writes synthetic trials of the Hamner
model (`../shared/fixtures/opensim/hamner/outputReference/subject02_registered.osim`): poses far
from the default (arms raised and turned, elbows at 60–120°, forearms pronated, trunk, hip and knee
motion; the first `--random` random designs and those that once stopped on range bounds),
markers from the model's forward kinematics, each trial once exact and once with 3 mm of seeded
noise. Each trial gets the Hamner IK setup (`subject02_Setup_IK_opensim46.xml`: its marker
weights) at accuracy 1e-7, solved by OpenSim's InverseKinematicsTool and by `borelli ik --setup`.

Every frame's weighted squared marker error `Σ wᵢ‖eᵢ‖² / Σ wᵢ` (OpenSim's IK objective) is then
evaluated with OpenSim's own kinematics for three motions: the one the markers were made from
(which bounds the optimum from above), OpenSim's and Borelli's. Prints per trial the worst frame of
Borelli − OpenSim and of each engine − the generating pose, the time per frame of both, and
exits 1 when a frame of Borelli's is worse than OpenSim's by more than `--tolerance` (1e-9 m²).
Nothing is written in the repository.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from opensim_ik import REPO, borelli_binary, ensure_venv, quiet_stdout, read_mot  # noqa: E402

SETUP = "subject02_Setup_IK_opensim46.xml"
MODEL = "outputReference/subject02_registered.osim"


def write_trials(out, frames, random):
    for noisy in (False, True):
        cmd = ["cargo", "run", "--release", "-q", "-p", "borelli-io", "--example",
               "ik_bounds_trials", "--", "--out", str(out), "--frames", str(frames),
               "--random", str(random)]
        if noisy:
            cmd.append("--noisy")
        subprocess.run(cmd, cwd=REPO, check=True, stdout=subprocess.DEVNULL)
    return sorted(p.stem for p in out.glob("*.trc"))


def setup_for(hamner, folder, trial, frames):
    """The Hamner IK setup with the trial's markers, model, times and outputs, at accuracy 1e-7."""
    text = (hamner / SETUP).read_text()
    last = (frames - 1) / 60.0
    replacements = {
        r'<InverseKinematicsTool name="[^"]*">': f'<InverseKinematicsTool name="{trial}">',
        r"<results_directory>.*?</results_directory>":
            f"<results_directory>{folder}</results_directory>",
        r"<model_file>.*?</model_file>": f"<model_file>{hamner / MODEL}</model_file>",
        r"<accuracy>.*?</accuracy>": "<accuracy>1e-7</accuracy>",
        r"<marker_file>.*?</marker_file>": f"<marker_file>{folder / trial}.trc</marker_file>",
        r"<time_range>.*?</time_range>": f"<time_range>0 {last:.6f}</time_range>",
        r"<output_motion_file>.*?</output_motion_file>":
            f"<output_motion_file>{folder / trial}_opensim.mot</output_motion_file>",
        r"<report_marker_locations>.*?</report_marker_locations>":
            "<report_marker_locations>false</report_marker_locations>",
    }
    for pattern, value in replacements.items():
        text, n = re.subn(pattern, value, text, count=1, flags=re.S)
        assert n == 1, f"{pattern} not in {SETUP}"
    path = folder / f"{trial}_Setup_IK.xml"
    path.write_text(text)
    return path


def weights_of(setup):
    text = Path(setup).read_text()
    weights = {}
    for m in re.finditer(r'<IKMarkerTask name="([^"]*)">(.*?)</IKMarkerTask>', text, re.S):
        apply = re.search(r"<apply>(.*?)</apply>", m.group(2)).group(1).strip() == "true"
        weight = float(re.search(r"<weight>(.*?)</weight>", m.group(2)).group(1))
        if apply and weight > 0:
            weights[m.group(1)] = weight
    return weights


def read_trc(path):
    """Marker name → list of (x, y, z) in metres (the trials are written in mm)."""
    lines = Path(path).read_text().splitlines()
    names = [n for n in lines[3].split("\t")[2:] if n]
    rows = [line.split("\t") for line in lines[6:] if line.strip()]
    return {
        name: [tuple(float(r[2 + 3 * k + a]) / 1000.0 for a in range(3)) for r in rows]
        for k, name in enumerate(names)
    }


class Evaluator:
    """The weighted squared marker error of a motion's frames, by OpenSim's kinematics."""

    def __init__(self, opensim, model_path, weights, markers):
        self.opensim = opensim
        self.model = opensim.Model(str(model_path))
        self.state = self.model.initSystem()
        self.weights = {n: w for n, w in weights.items() if n in markers}
        self.markers = markers
        coordinates = self.model.getCoordinateSet()
        self.coordinates = {coordinates.get(i).getName(): coordinates.get(i)
                            for i in range(coordinates.getSize())}

    def errors(self, mot):
        labels, rows = read_mot(mot)
        out = []
        total_weight = sum(self.weights.values())
        for frame, row in enumerate(rows):
            for label, value in zip(labels[1:], row[1:]):
                c = self.coordinates[label]
                rotational = c.getMotionType() == 1
                c.setValue(self.state, value * 3.141592653589793 / 180.0 if rotational else value,
                           False)
            self.model.realizePosition(self.state)
            total = 0.0
            for name, w in self.weights.items():
                p = self.model.getMarkerSet().get(name).getLocationInGround(self.state)
                x = self.markers[name][frame]
                total += w * sum((p.get(a) - x[a]) ** 2 for a in range(3))
            out.append(total / total_weight)
        return out


def run_opensim(opensim, setup, folder):
    os.chdir(folder)
    tool = opensim.InverseKinematicsTool(str(setup))
    with quiet_stdout():
        started = time.perf_counter()
        tool.run()
    return time.perf_counter() - started


def run_borelli(binary, setup, out):
    """The solve's ms per frame, as `borelli ik` reports it."""
    done = subprocess.run([str(binary), "ik", "--setup", str(setup), "--output", str(out),
                           "--format", "json", "--quiet"], check=True, capture_output=True,
                          text=True)
    return json.loads(done.stdout)["ms_per_frame"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=60)
    parser.add_argument("--random", type=int, default=6)
    parser.add_argument("--only", nargs="*", default=None, help="trial names to run")
    parser.add_argument("--tolerance", type=float, default=1e-9)
    parser.add_argument("--keep", type=Path, default=None,
                        help="write the trials and both motions here instead of a scratch folder")
    parser.add_argument("--reuse", action="store_true",
                        help="with --keep: reuse OpenSim's motions already there")
    parser.add_argument("--write-reference", type=Path, default=None,
                        help="write OpenSim's and the generating pose's weighted error per frame "
                             "of every trial run as JSON (tests/opensim_ik_bounds.rs reads "
                             "crates/borelli-io/tests/data/hamner_ik_bounds_opensim.json)")
    parser.add_argument(
        "--fixtures", type=Path, default=REPO.parent / "shared" / "fixtures" / "opensim"
    )
    args = parser.parse_args()
    hamner = args.fixtures / "hamner"
    if not hamner.exists():
        hamner = REPO.parent.parent / "shared" / "fixtures" / "opensim" / "hamner"
    ensure_venv()
    import opensim

    opensim.Logger.setLevelString("error")
    binary = borelli_binary()
    worst_gap, failures, reference = float("-inf"), [], {}
    with tempfile.TemporaryDirectory() as scratch:
        folder = args.keep.resolve() if args.keep else Path(scratch)
        folder.mkdir(parents=True, exist_ok=True)
        trials = write_trials(folder, args.frames, args.random)
        if args.only:
            trials = [t for t in trials if t in args.only]
        print(f"Hamner model, {args.frames} frames per trial at 60 Hz, accuracy 1e-7; weighted "
              "squared marker error Σwe²/Σw, m²")
        print(f"{'trial':<24} {'Borelli−OpenSim':>16} {'OpenSim−made':>13} {'Borelli−made':>13}"
              f" {'OpenSim ms':>11} {'Borelli ms':>11}")
        for trial in trials:
            setup = setup_for(hamner, folder, trial, args.frames)
            if args.reuse and (folder / f"{trial}_opensim.mot").exists():
                opensim_s = float("nan")
            else:
                opensim_s = run_opensim(opensim, setup, folder)
            borelli_ms = run_borelli(binary, setup, folder / f"{trial}_borelli.mot")
            markers = read_trc(folder / f"{trial}.trc")
            evaluate = Evaluator(opensim, hamner / MODEL, weights_of(setup), markers)
            made = evaluate.errors(folder / f"{trial}_generating.mot")
            theirs = evaluate.errors(folder / f"{trial}_opensim.mot")
            ours = evaluate.errors(folder / f"{trial}_borelli.mot")
            reference[trial] = {"opensim": theirs, "generating": made}
            gap = max(o - t for o, t in zip(ours, theirs))
            worst_gap = max(worst_gap, gap)
            over = [f for f, (o, t) in enumerate(zip(ours, theirs)) if o > t + args.tolerance]
            if over:
                failures.append(f"{trial}: frames {over}")
            print(f"{trial:<24} {gap:16.3e} {max(t - m for t, m in zip(theirs, made)):13.3e} "
                  f"{max(o - m for o, m in zip(ours, made)):13.3e} "
                  f"{1e3 * opensim_s / len(made):11.2f} {borelli_ms:11.3f}")
    print(f"worst frame, Borelli − OpenSim: {worst_gap:.3e} m²")
    if args.write_reference:
        document = {
            "what": "weighted squared marker error sum(w e^2)/sum(w) per frame, m^2, evaluated with "
                    "OpenSim's kinematics, of OpenSim's IK at accuracy 1e-7 and of the pose the "
                    "markers were made from, on synthetic Hamner trials "
                    "(crates/borelli-io/tests/shared/synthetic_ik.rs)",
            "written_by": "bench/opensim_ik_bounds.py --write-reference",
            "opensim_version": opensim.GetVersionAndDate(),
            "frames": args.frames,
            "trials": reference,
        }
        args.write_reference.write_text(json.dumps(document, indent=1) + "\n")
        print(f"wrote {args.write_reference}")
    if failures:
        print(f"Borelli fits worse than OpenSim by more than {args.tolerance:g} m²:")
        for failure in failures:
            print(f"  {failure}")
        sys.exit(1)


if __name__ == "__main__":
    main()
