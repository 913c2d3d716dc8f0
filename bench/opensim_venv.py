"""The venv with OpenSim 4.6 that the side-by-side scripts run in: made once in a temporary folder
(`BORELLI_OPENSIM_VENV` to choose another) with `pip install opensim==4.6`."""
import os
import subprocess
import sys
import tempfile
from pathlib import Path

VENV = Path(os.environ.get("BORELLI_OPENSIM_VENV", Path(tempfile.gettempdir()) / "borelli-opensim-venv"))


def ensure_venv(script):
    """Re-runs `script` (its `__file__`) inside the venv, making the venv the first time."""
    if os.environ.get("BORELLI_IN_OPENSIM_VENV") == "1":
        return
    python = VENV / "bin" / "python"
    if not python.exists():
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run([str(python), "-m", "pip", "install", "-q", "opensim==4.6"], check=True)
    env = dict(os.environ, BORELLI_IN_OPENSIM_VENV="1")
    os.execve(str(python), [str(python), str(Path(script).resolve()), *sys.argv[1:]], env)
