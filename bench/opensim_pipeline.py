"""The whole gait2354 pipeline — scale, marker IK, ID, static optimization, joint reactions — by
Borelli and by OpenSim 4.6, each on its own copy of the fixture folder, timed end to end.

Each copy runs the repository's setups unchanged, except that the static optimization and the
joint reaction read the IK motion the pipeline itself just wrote (the fixture setups read the
reference one). Borelli runs as five `borelli` processes, OpenSim as its five tools from Python.
Makes (once) a venv with `pip install opensim`, as bench/opensim_id.py does.

    python3 bench/opensim_pipeline.py [--borelli-only]
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
G = ROOT.parent / "shared" / "fixtures" / "opensim" / "gait2354"
sys.path.insert(0, str(Path(__file__).resolve().parent))
from opensim_venv import ensure_venv  # noqa: E402

STEPS = [
    ("scale", "subject01_Setup_Scale.xml"),
    ("ik", "subject01_Setup_IK.xml"),
    ("id", "subject01_Setup_InverseDynamics.xml"),
    ("analyze", "subject01_Setup_StaticOptimization.xml"),
    ("analyze", "subject01_Setup_JointReaction.xml"),
]


def trial_folder(name):
    """A copy of the fixture folder whose analyses read the pipeline's own IK motion."""
    folder = Path(tempfile.mkdtemp(prefix=f"borelli-pipeline-{name}-"))
    for f in G.iterdir():
        if f.is_file():
            shutil.copy(f, folder / f.name)
    # The pipeline makes these itself.
    (folder / "subject01_simbody.osim").unlink()
    for setup in ["subject01_Setup_StaticOptimization.xml", "subject01_Setup_JointReaction.xml"]:
        text = (folder / setup).read_text()
        (folder / setup).write_text(text.replace("OutputReference/subject01_walk1_ik.mot", "subject01_walk1_ik.mot"))
    return folder


def borelli(binary):
    folder = trial_folder("borelli")
    started = time.perf_counter()
    for command, setup in STEPS:
        subprocess.run([str(binary), "--quiet", command, "--setup", setup], cwd=folder, check=True,
                       stdout=subprocess.DEVNULL)
    return time.perf_counter() - started, folder


def opensim():
    import opensim as osim
    folder = trial_folder("opensim")
    cwd = os.getcwd()
    os.chdir(folder)
    started = time.perf_counter()
    osim.ScaleTool("subject01_Setup_Scale.xml").run()
    osim.InverseKinematicsTool("subject01_Setup_IK.xml").run()
    osim.InverseDynamicsTool("subject01_Setup_InverseDynamics.xml").run()
    osim.AnalyzeTool("subject01_Setup_StaticOptimization.xml").run()
    osim.AnalyzeTool("subject01_Setup_JointReaction.xml").run()
    seconds = time.perf_counter() - started
    os.chdir(cwd)
    return seconds, folder


def read(path):
    lines = Path(path).read_text().splitlines()
    start = next(k for k, l in enumerate(lines) if l.strip() == "endheader")
    labels = lines[start + 1].split("\t")
    rows = [[float(x) for x in l.split()] for l in lines[start + 2:] if l.strip()]
    return labels, rows


def compare(ours, theirs, relative):
    """The largest difference of any column (as a share of its range when `relative`), rows by order."""
    (la, ra), (lb, rb) = read(ours), read(theirs)
    worst = (0.0, "")
    for j, label in enumerate(lb[1:], start=1):
        if label not in la:
            continue
        i = la.index(label)
        column = [r[j] for r in rb]
        spread = max(column) - min(column) if relative else 1.0
        d = max(abs(x[i] - y[j]) for x, y in zip(ra, rb))
        if relative and d < 1e-6:
            continue
        value = d / spread if spread > 0 else 0.0
        if value > worst[0]:
            worst = (value, label)
    return worst


def main():
    only_borelli = "--borelli-only" in sys.argv
    if not only_borelli:
        ensure_venv(__file__)
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "borelli-cli"], cwd=ROOT, check=True)
    seconds, borelli_folder = borelli(ROOT / "target" / "release" / "borelli")
    print(f"Borelli, scale → IK → ID → static optimization → joint reactions: {seconds:.2f} s ({borelli_folder})")
    if not only_borelli:
        theirs, folder = opensim()
        print(f"OpenSim 4.6, the same five tools: {theirs:.2f} s ({folder}); {theirs / seconds:.0f}× Borelli's time")
        for name, file, relative in [
            ("IK motion (deg or m)", "subject01_walk1_ik.mot", False),
            ("static optimization activations", "ResultsStaticOptimization/subject01_walk1_StaticOptimization_activation.sto", False),
            ("joint reactions (share of each column's range)", "ResultsJointReaction/subject01_walk1_JointReaction_ReactionLoads.sto", True),
        ]:
            print(f"  {name}: largest difference {compare(borelli_folder / file, folder / file, relative)}")


if __name__ == "__main__":
    main()
