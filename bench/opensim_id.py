#!/usr/bin/env python3
"""Borelli's `borelli id --setup` against OpenSim 4.6's InverseDynamicsTool on the gait2354 walk.

    bench/opensim_id.py [--repeats 5] [--fixtures DIR]

Makes (once) a venv in a temporary folder with `pip install opensim` and re-runs itself there,
builds `borelli` in release, and runs the same setup (`subject01_Setup_InverseDynamics.xml`, with
`OutputReference/subject01_walk1_ik.mot` as the coordinates, see FORMATS.md section 6) in both,
each writing into a temporary folder. The engines take turns (one OpenSim run, then three of
Borelli's), so that a busy spell of the machine slows both. Prints, per engine, the best time of
the whole run (reading the model and data, filtering, splining, solving, writing) in ms per
frame, and the largest difference between the two outputs as a fraction of each column's range.

OpenSim's tool is timed in process (constructed, model read and run inside the timer, Python's
import of OpenSim outside). Borelli is timed three ways: the whole process from Python (its start
included), in process (the command's own `run_ms_per_frame`, from entering `id` to the output
written: the like-for-like measure), and the solve alone (`ms_per_frame`). The ratio to OpenSim
is printed for the first two.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
# Borelli's runs after each of OpenSim's.
BORELLI_RUNS = 3
VENV = Path(os.environ.get("BORELLI_OPENSIM_VENV", Path(tempfile.gettempdir()) / "borelli-opensim-venv"))


def ensure_venv():
    """Re-runs this script inside a venv that has OpenSim, making the venv the first time."""
    if os.environ.get("BORELLI_IN_OPENSIM_VENV") == "1":
        return
    python = VENV / "bin" / "python"
    if not python.exists():
        print(f"making a venv with OpenSim in {VENV} ...", file=sys.stderr)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run([str(python), "-m", "pip", "install", "-q", "opensim==4.6"], check=True)
    env = dict(os.environ, BORELLI_IN_OPENSIM_VENV="1")
    os.execve(str(python), [str(python), __file__, *sys.argv[1:]], env)


def read_sto(path):
    """Column label -> list of values of a .sto file (time included)."""
    lines = Path(path).read_text().splitlines()
    start = next(i for i, l in enumerate(lines) if l.strip() == "endheader") + 1
    labels = lines[start].split("\t")
    rows = [[float(x) for x in l.split()] for l in lines[start + 1:] if l.strip()]
    return {label: [r[i] for r in rows] for i, label in enumerate(labels)}


def run_borelli(binary, setup, coordinates, output):
    """One run of `borelli id --setup`: (whole process s, in-process ms/frame, solve ms/frame, frames)."""
    t0 = time.perf_counter()
    done = subprocess.run(
        [str(binary), "id", "--setup", str(setup), "--coordinates", str(coordinates),
         "--output", str(output), "--format", "json", "--quiet"],
        check=True, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    report = json.loads(done.stdout)
    return wall, report["run_ms_per_frame"], report["ms_per_frame"], report["frame_count"]


class OpenSimRun:
    """OpenSim's InverseDynamicsTool on the setup, run in this process."""

    def __init__(self, setup, coordinates, out_dir):
        # OpenSim opens opensim.log in the working directory on import: keep it in the temporary
        # folder, out of the repository and the fixtures.
        os.chdir(out_dir)
        import opensim

        opensim.Logger.removeFileSink()
        opensim.Logger.setLevelString("error")
        self.opensim, self.setup, self.coordinates, self.out_dir = opensim, setup, coordinates, out_dir

    def once(self):
        """Seconds for one run: the tool constructed (model read), run and its output written."""
        # The Python tool resolves the setup's relative paths against the working directory.
        os.chdir(self.setup.parent)
        t0 = time.perf_counter()
        tool = self.opensim.InverseDynamicsTool(str(self.setup))
        tool.setCoordinatesFileName(str(self.coordinates))
        tool.setResultsDir(str(self.out_dir))
        tool.setOutputGenForceFileName("opensim_id.sto")
        tool.run()
        seconds = time.perf_counter() - t0
        os.chdir(self.out_dir)
        return seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--fixtures", type=Path, default=REPO.parent / "shared" / "fixtures" / "opensim")
    args = parser.parse_args()
    fixtures = args.fixtures
    if not fixtures.exists():
        fixtures = REPO.parent.parent / "shared" / "fixtures" / "opensim"
    gait = fixtures / "gait2354"
    gait = gait.resolve()
    setup = gait / "subject01_Setup_InverseDynamics.xml"
    coordinates = gait / "OutputReference" / "subject01_walk1_ik.mot"
    if not setup.exists():
        sys.exit(f"no OpenSim fixtures at {gait}")

    ensure_venv()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "borelli-cli"], cwd=REPO, check=True)
    binary = REPO / "target" / "release" / "borelli"

    with tempfile.TemporaryDirectory() as tmp:
        out_dir = Path(tmp)
        b_out, o_out = out_dir / "borelli_id.sto", out_dir / "opensim_id.sto"
        opensim_run = OpenSimRun(setup, coordinates, out_dir)
        # The engines take turns, so that both see the machine as it is at the time: each
        # OpenSim run is followed by BORELLI_RUNS of Borelli's (which are 60 times shorter).
        b_wall = b_run = b_solve = o_wall = float("inf")
        for _ in range(args.repeats):
            o_wall = min(o_wall, opensim_run.once())
            for _ in range(BORELLI_RUNS):
                wall, run_ms, solve_ms, frames = run_borelli(binary, setup, coordinates, b_out)
                b_wall, b_run, b_solve = min(b_wall, wall), min(b_run, run_ms), min(b_solve, solve_ms)
        ours, theirs = read_sto(b_out), read_sto(o_out)
        worst = []
        for label, ref in theirs.items():
            if label == "time":
                continue
            span = (max(ref) - min(ref)) or 1.0
            diff = max(abs(a - b) for a, b in zip(ours[label], ref))
            worst.append((diff / span, label))
        worst.sort(reverse=True)

    print(f"gait2354 walk, {frames} frames, best of {args.repeats} (OpenSim) "
          f"and {args.repeats * BORELLI_RUNS} (Borelli), taking turns")
    o_ms, b_ms = 1e3 * o_wall / frames, 1e3 * b_wall / frames
    print(f"  OpenSim  in process     {o_ms:8.3f} ms per frame  (InverseDynamicsTool constructed and run)")
    print(f"  Borelli  in process     {b_run:8.3f} ms per frame  {o_ms / b_run:5.1f}x  (setup read to output written)")
    print(f"  Borelli  whole process  {b_ms:8.3f} ms per frame  {o_ms / b_ms:5.1f}x  (process start included)")
    print(f"  Borelli  solve alone    {b_solve:8.3f} ms per frame")
    print("  largest differences, % of the column's range:")
    for fraction, label in worst[:5]:
        print(f"    {label:>26} {100 * fraction:.6f} %")


if __name__ == "__main__":
    main()
