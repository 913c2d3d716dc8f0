#!/usr/bin/env python3
"""Borelli against OpenSim 4.6 on the gait2354 walk: inverse kinematics, ms per frame, in one run.

    bench/opensim_ik.py [--repeats 3] [--fixtures DIR]

Makes (once) a venv in a temporary folder (`$BORELLI_OPENSIM_VENV`, default
`$TMPDIR/borelli-opensim-venv`) with `pip install opensim==4.6` and re-runs itself there, builds the
`borelli` binary in release, copies the walk's IK setup, model and markers
(../shared/fixtures/opensim/gait2354) into a scratch folder, and times, `--repeats` times each:

- `borelli ik --setup subject01_Setup_IK.xml` three ways: the whole process from Python (its start
  included), in process as the command reports it (`run_ms_per_frame`: reading the files, solving
  every frame, writing the .mot and the marker errors), and the solve alone (`ms_per_frame`);
- OpenSim's `InverseKinematicsTool(setup).run()` on the same setup, in process (`run()` reads the
  model and markers and writes the motion).

Prints the best time per frame of each, the ratios of OpenSim's to Borelli's in process and whole
process, and the largest difference between the two motions, per
coordinate, in degrees (m for translations). Nothing is written in the repository.
"""

import argparse
import contextlib
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
VENV = Path(
    os.environ.get("BORELLI_OPENSIM_VENV", Path(tempfile.gettempdir()) / "borelli-opensim-venv")
)
FILES = ["subject01_Setup_IK.xml", "subject01_simbody.osim", "subject01_walk1.trc"]


def ensure_venv():
    """Re-runs the running script (this one, or another bench script that imports it) inside a
    venv that has OpenSim, making the venv the first time."""
    if os.environ.get("BORELLI_IN_OPENSIM_VENV") == "1":
        return
    python = VENV / "bin" / "python"
    if not python.exists():
        print(f"making a venv with OpenSim 4.6 in {VENV} ...", file=sys.stderr)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run([str(python), "-m", "pip", "install", "-q", "opensim==4.6"], check=True)
    env = dict(os.environ, BORELLI_IN_OPENSIM_VENV="1")
    script = os.path.abspath(sys.argv[0])
    os.execve(str(python), [str(python), script, *sys.argv[1:]], env)


def borelli_binary():
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "borelli-cli"], cwd=REPO, check=True)
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "borelli"


def read_mot(path):
    """Labels and rows of a .mot file (after `endheader`)."""
    lines = Path(path).read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.strip() == "endheader") + 1
    labels = lines[start].split("\t")
    rows = [[float(x) for x in line.split()] for line in lines[start + 1 :] if line.strip()]
    return labels, rows


def time_borelli(binary, folder, out, repeats):
    best_total, best_run, best_solve, frames = float("inf"), float("inf"), float("inf"), 0
    for _ in range(repeats):
        started = time.perf_counter()
        done = subprocess.run(
            [str(binary), "ik", "--setup", str(folder / FILES[0]), "--output", str(out),
             "--format", "json", "--quiet"],
            check=True, capture_output=True, text=True,
        )
        total = time.perf_counter() - started
        report = json.loads(done.stdout)
        frames = report["frame_count"]
        best_total = min(best_total, total)
        best_run = min(best_run, report["run_ms_per_frame"])
        best_solve = min(best_solve, report["ms_per_frame"])
    return frames, 1e3 * best_total / frames, best_run, best_solve


@contextlib.contextmanager
def quiet_stdout():
    """Sends what C++ code prints on stdout (OpenSim's model summary) to /dev/null."""
    sys.stdout.flush()
    saved = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            yield
        finally:
            os.dup2(saved, 1)
            os.close(saved)


def time_opensim(folder, out, repeats):
    import opensim

    opensim.Logger.setLevelString("error")
    # The tool reads the setup's files relative to the working directory.
    os.chdir(folder)
    best = float("inf")
    for _ in range(repeats):
        tool = opensim.InverseKinematicsTool(str(folder / FILES[0]))
        tool.setOutputMotionFileName(str(out))
        tool.setResultsDir(str(folder))
        with quiet_stdout():
            started = time.perf_counter()
            tool.run()
            best = min(best, time.perf_counter() - started)
    _, rows = read_mot(out)
    return 1e3 * best / len(rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument(
        "--fixtures", type=Path, default=REPO.parent / "shared" / "fixtures" / "opensim"
    )
    args = parser.parse_args()
    source = args.fixtures / "gait2354"
    if not source.exists():
        source = REPO.parent.parent / "shared" / "fixtures" / "opensim" / "gait2354"
    ensure_venv()
    binary = borelli_binary()
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        for name in FILES:
            (folder / name).write_bytes((source / name).read_bytes())
        ours, theirs = folder / "borelli_ik.mot", folder / "opensim_ik.mot"
        frames, borelli_ms, run_ms, solve_ms = time_borelli(binary, folder, ours, args.repeats)
        opensim_ms = time_opensim(folder, theirs, args.repeats)
        print(f"gait2354 walk, {frames} frames, best of {args.repeats}")
        print(f"  OpenSim 4.6 IK tool      {opensim_ms:8.3f} ms/frame (tool.run(), in process)")
        print(f"  Borelli in process       {run_ms:8.3f} ms/frame {opensim_ms / run_ms:5.1f}x")
        print(f"  Borelli whole process    {borelli_ms:8.3f} ms/frame {opensim_ms / borelli_ms:5.1f}x")
        print(f"  Borelli solve alone      {solve_ms:8.3f} ms/frame")
        labels_ours, rows_ours = read_mot(ours)
        labels_theirs, rows_theirs = read_mot(theirs)
        print("largest difference per coordinate (deg, m for translations):")
        for k, label in enumerate(labels_ours[1:], start=1):
            j = labels_theirs.index(label)
            worst = max(abs(a[k] - b[j]) for a, b in zip(rows_ours, rows_theirs))
            print(f"  {label:<20} {worst:.4f}")


if __name__ == "__main__":
    main()
