"""The layers import downward only, and nothing imports in a circle (read from the source: AST).

    core      numpy only
    io        core
    brep      core, io            (FreeCAD's Part)
    ops       core, io, brep      (the use cases as library functions)
    freecad   core, io, brep, ops (the workbench)
    cli       anything; imported only by SARWorkbench/__main__.py and pipeline/commands.py
    pipeline  core, io, brep, ops; never the CLI (pipeline/commands.py is the CLI's plug-in)
    root      the package itself and _lazy (the standard library only): any layer may import it
"""

import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

#: What each layer may import from the others.
ALLOWED = {
    "core": set(),
    "io": {"core"},
    "brep": {"core", "io"},
    "ops": {"core", "io", "brep"},
    "freecad": {"core", "io", "brep", "ops"},
    "cli": {"core", "io", "brep", "ops", "freecad", "pipeline"},
    "pipeline": {"core", "io", "brep", "ops"},
}

#: Modules at the package's root and the layer they belong to.
ROOT_MODULES = {"SARWorkbench": "root", "SARWorkbench._lazy": "root", "SARWorkbench.__main__": "cli"}

#: What the package's root may import above it: FreeCAD's test runner asks the package itself
#: for its tests (``load_tests``, imported only then).
ROOT_MAY_IMPORT = {"SARWorkbench.freecad.selftest"}

#: The third-party modules the core may import.
CORE_THIRD_PARTY = {"numpy"}


def _sources():
    for top in ("SARWorkbench", "pipeline"):
        for path in sorted((ROOT / top).rglob("*.py")):
            yield path


def _module(path):
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _is_module(name):
    path = ROOT / Path(*name.split("."))
    return path.with_suffix(".py").exists() or (path / "__init__.py").exists()


def imports():
    """(importer, imported module, line) for every import statement of ours, at any depth."""
    found = []
    for path in _sources():
        module = _module(path)
        package = module if path.name == "__init__.py" else module.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            if isinstance(node, ast.Import):
                found += [(module, alias.name, node.lineno) for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[:len(package.split(".")) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module
                for alias in node.names:  # `from .. import io` imports a module
                    name = f"{target}.{alias.name}"
                    found.append((module, name if _is_module(name) else target, node.lineno))
    return found


def layer(module):
    if module in ROOT_MODULES:
        return ROOT_MODULES[module]
    top, _, rest = module.partition(".")
    if top == "pipeline":
        return "cli" if module == "pipeline.commands" else "pipeline"
    if top != "SARWorkbench":
        return None
    return rest.split(".")[0]


def test_every_module_has_a_layer():
    layers = {layer(_module(path)) for path in _sources()}
    assert layers <= set(ALLOWED) | {"root"}, sorted(layers - set(ALLOWED))


def test_layers_import_downward_only():
    wrong = []
    for importer, imported, line in imports():
        a, b = layer(importer), layer(imported)
        if b is None or a == b or b == "root" or (a == "root" and imported in ROOT_MAY_IMPORT):
            continue
        if b not in ALLOWED.get(a, set()):
            wrong.append(f"{importer}:{line} ({a}) imports {imported} ({b})")
    assert not wrong, "\n".join(wrong)


def test_only_the_entry_points_import_the_command_line():
    wrong = [f"{importer}:{line} imports {imported}" for importer, imported, line in imports()
             if layer(imported) == "cli" and layer(importer) != "cli"]
    assert not wrong, "\n".join(wrong)


def test_the_core_imports_numpy_only():
    wrong = []
    for importer, imported, line in imports():
        top = imported.split(".")[0]
        if layer(importer) == "core" and top not in ("SARWorkbench",) and top not in sys.stdlib_module_names \
                and top not in CORE_THIRD_PARTY:
            wrong.append(f"{importer}:{line} imports {imported}")
    assert not wrong, "\n".join(wrong)


def test_no_module_imports_in_a_circle():
    graph = {}
    for importer, imported, _ in imports():
        if layer(imported) is not None and imported != importer and not importer.startswith(imported + "."):
            graph.setdefault(importer, set()).add(imported)
    cycles = []
    state = {}

    def visit(node, stack):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                cycles.append(" -> ".join(stack[stack.index(nxt):] + [nxt]))
            elif nxt not in state:
                visit(nxt, stack)
        stack.pop()
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node, [])
    assert not cycles, "\n".join(cycles)


@pytest.mark.parametrize("module", ["SARWorkbench.core", "SARWorkbench.io", "SARWorkbench.ops"])
def test_the_library_layers_never_start_freecad_on_import(module):
    import subprocess

    code = (f"import sys, importlib; importlib.import_module({module!r}); "
            "print(sorted(m for m in ('FreeCAD', 'Part', 'cadquery') if m in sys.modules))")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 0 and run.stdout.strip() == "[]", run.stderr


#: Modules the library layers import inside functions, none of them needed by most runs: heavy
#: to load (VTK, trimesh, OCP, lib3mf, manifold3d, PIL: 0.1-0.5 s each, paid only by the runs
#: that draw, read or check with them), optional (cadquery is missing from FreeCAD's Python), or
#: FreeCAD itself (only exact solids start it).
LAZY_DEPENDENCIES = {"OCP", "PIL", "cadquery", "trimesh", "lib3mf", "manifold3d", "vtkmodules", "FreeCAD",
                     "Part", "Mesh", "MeshPart", "PySide", "matplotlib"}


def test_library_imports_sit_at_the_top_unless_they_say_why():
    """An import inside a function of core, io, brep or ops is of a heavy or optional
    dependency, or a comment beside it says why it waits."""
    quiet = []
    for layer in ("core", "io", "brep", "ops"):
        for path in sorted((ROOT / "SARWorkbench" / layer).rglob("*.py")):
            lines = path.read_text(encoding="utf-8").splitlines()
            for function in ast.walk(ast.parse("\n".join(lines))):
                if not isinstance(function, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    continue
                for node in ast.walk(function):
                    if not isinstance(node, (ast.Import, ast.ImportFrom)):
                        continue
                    name = node.names[0].name if isinstance(node, ast.Import) else node.module or ""
                    if isinstance(node, ast.ImportFrom) and node.level:
                        name = "." + name
                    said = "#" in lines[node.lineno - 1] or lines[node.lineno - 2].strip().startswith("#")
                    if name.split(".")[0] not in LAZY_DEPENDENCIES and not said:
                        quiet.append(f"{path.relative_to(ROOT)}:{node.lineno} {lines[node.lineno - 1].strip()}")
    assert not quiet, "\n".join(quiet)
