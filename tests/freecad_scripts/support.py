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


def gui_session(script, tmp_path_factory, name, timeout=600, env=None):
    """Run a session script in a real FreeCAD window (the checkout installed in a temporary HOME)
    and return (its JSON result, its output folder); fails with what FreeCAD said when the
    script wrote no result or one that is not ok."""
    import json

    home = install_workbench(tmp_path_factory.mktemp("home"))
    out = tmp_path_factory.mktemp(name)
    result = out / "result.json"
    run = run_freecad([str(SCRIPTS / script)], home, timeout=timeout, gui=True,
                      env={"SAR_OUT": str(out), "SAR_RESULT": str(result), **(env or {})})
    assert result.exists(), f"the GUI session wrote no result: {run.stdout[-2000:]} {run.stderr[-2000:]}"
    data = json.loads(result.read_text(encoding="utf-8"))
    assert data["ok"], data.get("error")
    return data, out


def pixels(path):
    """A screenshot as an (h, w, 3) int array."""
    import numpy as np
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def share_not_white(image):
    return float((image.min(axis=2) < 235).mean())


def share_yellow(image):
    """Share of slab-coloured pixels: yellow (stretching like naive scaling) to orange (more)."""
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return float(((r > 180) & (g > 110) & (b < 110) & (r - b > 100)).mean())
