"""Static optimization of the gait2354 walk by OpenSim 4.6 and by Borelli, side by side.

Runs OpenSim's AnalyzeTool on `subject01_Setup_StaticOptimization.xml` as written (convergence 1e-4,
at most 100 optimizer iterations), with 2000 iterations, and at 1e-8, then `borelli analyze
--setup` on the same setup;
prints each one's time per frame and the largest differences of activations and actuator forces
between Borelli and each OpenSim run. Makes (once) a venv with `pip install opensim` and re-runs
itself there, as bench/opensim_id.py does.

    python3 bench/opensim_static_optimization.py
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from opensim_venv import ensure_venv  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
G = ROOT.parent / "shared" / "fixtures" / "opensim" / "gait2354"


def read(path):
    lines = Path(path).read_text().splitlines()
    start = next(k for k, l in enumerate(lines) if l.strip() == "endheader")
    labels = lines[start + 1].split("\t")
    rows = [[float(x) for x in l.split()] for l in lines[start + 2:] if l.strip()]
    return labels, rows


def largest(a, b, columns):
    la, ra = a
    lb, rb = b
    worst = (0.0, "")
    for name in columns:
        i, j = la.index(name), lb.index(name)
        for x, y in zip(ra, rb):
            d = abs(x[i] - y[j])
            if d > worst[0]:
                worst = (d, name)
    return worst


def opensim_run(folder, convergence, iterations):
    import opensim
    setup = Path(folder) / "setup.xml"
    text = (G / "subject01_Setup_StaticOptimization.xml").read_text()
    text = re.sub(r"<optimizer_convergence_criterion>[^<]*<", f"<optimizer_convergence_criterion>{convergence}<", text)
    text = re.sub(r"<optimizer_max_iterations>[^<]*<", f"<optimizer_max_iterations>{iterations}<", text)
    setup.write_text(text)
    cwd = os.getcwd()
    os.chdir(folder)
    started = time.perf_counter()
    opensim.AnalyzeTool(str(setup)).run()
    seconds = time.perf_counter() - started
    os.chdir(cwd)
    return seconds, Path(folder) / "ResultsStaticOptimization"


def main():
    ensure_venv(__file__)
    work = Path(tempfile.mkdtemp(prefix="borelli-so-"))
    for name in ["subject01_simbody.osim", "gait2354_CMC_Actuators.xml", "subject01_walk1_grf.xml", "subject01_walk1_grf.mot"]:
        shutil.copy(G / name, work / name)
    (work / "OutputReference").mkdir()
    shutil.copy(G / "OutputReference" / "subject01_walk1_ik.mot", work / "OutputReference")
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "borelli-cli"], cwd=ROOT, check=True)
    borelli = ROOT / "target" / "release" / "borelli"
    started = time.perf_counter()
    subprocess.run([str(borelli), "--quiet", "analyze", "--setup", str(G / "subject01_Setup_StaticOptimization.xml"),
                    "--output", str(work / "borelli")], check=True, stdout=subprocess.DEVNULL)
    borelli_seconds = time.perf_counter() - started
    ours_a = read(work / "borelli" / "subject01_walk1_StaticOptimization_activation.sto")
    ours_f = read(work / "borelli" / "subject01_walk1_StaticOptimization_force.sto")
    frames = len(ours_a[1])
    print(f"Borelli: {1e3 * borelli_seconds / frames:.2f} ms per frame (whole process, {frames} frames)")
    # As the setup says (1e-4, at most 100 iterations), then with room to converge.
    for convergence, iterations in [("0.0001", 100), ("0.0001", 2000), ("1e-8", 2000)]:
        folder = work / f"opensim_{convergence}_{iterations}"
        folder.mkdir()
        for f in work.iterdir():
            if f.is_file():
                shutil.copy(f, folder / f.name)
        shutil.copytree(work / "OutputReference", folder / "OutputReference")
        seconds, results = opensim_run(folder, convergence, iterations)
        theirs_a = read(results / "subject01_walk1_StaticOptimization_activation.sto")
        theirs_f = read(results / "subject01_walk1_StaticOptimization_force.sto")
        muscles = [l for l in ours_a[0][1:] if not (l.endswith("_reserve") or l in ("FX", "FY", "FZ", "MX", "MY", "MZ"))]
        actuators = [l for l in ours_a[0][1:] if l not in muscles]
        print(f"OpenSim 4.6 at convergence {convergence}, at most {iterations} iterations: {1e3 * seconds / frames:.1f} ms per frame "
              f"({seconds / borelli_seconds:.0f}x Borelli's time); largest differences from Borelli: "
              f"activation {largest(ours_a, theirs_a, muscles)}, actuator force {largest(ours_f, theirs_f, actuators)}")


if __name__ == "__main__":
    main()
