"""What the FreeCAD tests share: FreeCAD imported into the venv, or a clear skip (fail in CI)."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent.parent
SCRIPTS = Path(__file__).resolve().parent


def require_freecad():
    """Import FreeCAD into this Python, or skip the module (fail under CI, where it must be)."""
    from SARWorkbench.brep.freecad_env import import_freecad

    try:
        return import_freecad()
    except ImportError as error:
        if os.environ.get("CI"):
            pytest.fail(f"FreeCAD is required in CI: {error}")
        pytest.skip(f"{error}; `make setup` installs Debian's FreeCAD", allow_module_level=True)


def require_program(name):
    path = shutil.which(name)
    if path is None:
        message = f"{name} is not installed (`make setup` installs it)"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return path


def install_workbench(home):
    """A temporary HOME whose FreeCAD Mod folder (~/.local/share/FreeCAD/Mod, FreeCAD 0.20 and
    1.0 on Linux) holds this checkout as SARWorkbench, as a user installs it."""
    home = Path(home)
    mod = home / ".local" / "share" / "FreeCAD" / "Mod"
    mod.mkdir(parents=True, exist_ok=True)
    link = mod / "SARWorkbench"
    if not link.exists():
        link.symlink_to(ROOT, target_is_directory=True)
    return home


def run_freecad(args, home, timeout, gui=False, env=None):
    """Run freecadcmd (or the GUI under Xvfb) with a temporary HOME; returns CompletedProcess."""
    env = dict(os.environ, HOME=str(home), QTWEBENGINE_DISABLE_SANDBOX="1", **(env or {}))
    env.pop("PYTHONPATH", None)
    env.pop("VIRTUAL_ENV", None)
    if gui:
        command = [require_program("xvfb-run"), "-a", "-s", "-screen 0 1600x1000x24",
                   require_program("freecad")] + list(args)
    else:
        command = [require_program("freecadcmd")] + list(args)
    # FreeCAD modules imported into this process set the C locale: decode as UTF-8 whatever it says
    return subprocess.run(command, env=env, capture_output=True, encoding="utf-8", errors="replace",
                          timeout=timeout, stdin=subprocess.DEVNULL)
