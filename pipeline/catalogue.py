"""The catalogue runner: one base model per form, a table of sizes, every variant out, checked.

>>> sets = read_parameter_sets("sizes.json")             # OpenSCAD's parameter-set format
>>> manifest = run_catalogue("sofa", sets, "out/sofas", formats=("stl", "glb"), jobs=2)

Every variant is the base model resized by the engine (the paper's "one mesh per form"), never
rebuilt. The base is a family's build at its default sizes with the set's other parameters
(one base per distinct form), or a model file. Each variant gets its files, a manifold3d
check, its size, a thumbnail and, for a family, its deviation from the family rebuilt at that
size. ``DIR/manifest.json`` lists them, ``DIR/index.html`` shows them.

Runs are resumable: each variant's folder holds a ``variant.json`` with a hash of everything
that made it and the SHA-256 of each output; a variant whose record matches and whose files
are intact is skipped. Files are written atomically. Work runs in this process, in a pool of
processes (``jobs``) or on a Dask cluster (``scheduler``); only the parent writes files, so
workers on other machines need no shared disk.
"""

import contextlib
import hashlib
import html
import json
import math
import re
import tempfile
import time
import typing
from dataclasses import dataclass, field
from pathlib import Path

from SARWorkbench.core import defaults
from SARWorkbench.io.names import size_names
from SARWorkbench.io.units import unit_label

from . import tol
from .params import SIZE_NAMES, ParameterError

#: Bumped when what a variant's files contain changes for the same inputs (invalidates resumes).
CATALOGUE_VERSION = 2

#: Output formats of variants. Meshes come from the resized base mesh; "step" is the exact
#: solid resize of the base solid (a family's build or a STEP input).
MESH_OUTPUTS = ("stl", "glb", "obj", "3mf", "ply")
OUTPUTS = MESH_OUTPUTS + ("step",)
DEFAULT_FORMATS = ("stl", "glb")

#: How a family catalogue checks variants against the family rebuilt at their size: "sample"
#: (the default) checks :data:`TRUTH_SAMPLE_SIZE` variants of each run, "all" every variant,
#: "none" none. The check rebuilds the family, as costly as the catalogue replaces, so a run
#: checks a few and every variant keeps its own watertight check.
TRUTH_MODES = ("sample", "all", "none")

#: Variants a sampled run checks: the one farthest from its base size for each base, then the
#: next farthest, this many in all (more when there are more bases). Two probe the grown and the
#: shrunk ends of a table of sizes without costing more than a few variants' worth of rebuilding.
TRUTH_SAMPLE_SIZE = 2

RECORD_NAME = "variant.json"
MANIFEST_NAME = "manifest.json"
INDEX_NAME = "index.html"


class CatalogueError(ParameterError):
    """Bad catalogue input (parameter sets, formats, source): one line that says what is wrong."""


# ----------------------------------------------------------------------------- input

def read_parameter_sets(path, name=None):
    """The parameter sets of an OpenSCAD Customizer file.

    Parameters
    ----------
    path : str or Path
        JSON like ``{"fileFormatVersion": "1", "parameterSets": {"name": {"width": "1500"}}}``.
    name : str, optional
        Only this set (OpenSCAD's ``-P``).

    Returns
    -------
    dict of str to dict
        Set name to its parameters (values as in the file: OpenSCAD writes every value as a
        string, others write numbers; a Customizer file's labels, flags and colours come as
        they are and are checked, or ignored, by :func:`plan_catalogue`), in file order.

    Raises
    ------
    CatalogueError
        For a missing or malformed file, or an unknown set name (the message lists the sets).
    """
    path = Path(path)
    if not path.is_file():
        raise CatalogueError(f"no such parameter file: {path}")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise CatalogueError(f"{path.name}: not a text file") from None
    except json.JSONDecodeError as error:
        raise CatalogueError(f"{path.name}: not valid JSON: {error.msg} at line {error.lineno} "
                             f"column {error.colno}") from None
    except RecursionError:
        raise CatalogueError(f"{path.name}: nested too deeply to be parameter sets") from None
    except ValueError:  # Python refuses integers of more than 4300 digits
        raise CatalogueError(f"{path.name}: holds a number too long to be a size (thousands of digits)") from None
    if not isinstance(data, dict) or not isinstance(data.get("parameterSets"), dict):
        raise CatalogueError(f"{path.name}: expected OpenSCAD parameter sets: "
                             '{"fileFormatVersion": "1", "parameterSets": {"name": {...}}}')
    version = data.get("fileFormatVersion", "1")
    if str(version) != "1":
        raise CatalogueError(f"{path.name}: fileFormatVersion {version!r} is not supported (use \"1\")")
    sets = data["parameterSets"]
    if not sets:
        raise CatalogueError(f"{path.name}: parameterSets is empty")
    for set_name, values in sets.items():
        if not isinstance(values, dict):
            raise CatalogueError(f"{path.name}: parameter set {set_name!r} must be an object of "
                                 f"name: value, got {type(values).__name__}")
    if name is not None:
        if name not in sets:
            raise CatalogueError(f"{path.name} has no parameter set {name!r} "
                                 f"(sets: {', '.join(sets)})")
        return {name: sets[name]}
    return dict(sets)


def parse_formats(formats):
    """A tuple of output formats from "stl,glb,step" or a sequence, checked and deduplicated."""
    if isinstance(formats, str):
        formats = [f for f in formats.split(",")]
    out = []
    for fmt in formats:
        fmt = fmt.strip().lower().lstrip(".")
        fmt = "step" if fmt == "stp" else fmt
        if fmt not in OUTPUTS:
            raise CatalogueError(f"unknown output format {fmt or '(empty)'!r} (use {', '.join(OUTPUTS)})")
        if fmt not in out:
            out.append(fmt)
    if not out:
        raise CatalogueError("no output format given")
    return tuple(out)


#: Longest folder and file stem made from a set's name: file names may be 255 bytes, and a
#: variant's files add their extension, a temporary file's prefix and suffix to the stem.
MAX_SLUG_CHARS = 64

#: Names a variant's folder may not take: the run's own files beside the variant folders, and
#: the device names Windows reserves in every folder (with any extension).
RUN_FILES = (MANIFEST_NAME, INDEX_NAME)
WINDOWS_DEVICES = {"con", "prn", "aux", "nul", *(f"com{k}" for k in range(1, 10)),
                   *(f"lpt{k}" for k in range(1, 10))}


def slugify(name):
    """A file-system-safe name for a variant's folder and files, whatever the set's name.

    ASCII letters, digits, ``.``, ``_`` and ``-`` only, never hidden, at most
    :data:`MAX_SLUG_CHARS` (a longer name is cut and ends in 8 hex digits of its hash, so two long
    names stay apart), never one of the run's own files (``manifest.json`` becomes
    ``manifest-json``) or a Windows device name.
    """
    slug = re.sub(r"[^A-Za-z0-9._-]+", "-", str(name)).strip("-.") or "variant"
    if slug.lower() in RUN_FILES:
        slug = slug.replace(".", "-")
    if slug.split(".")[0].lower() in WINDOWS_DEVICES:
        slug = f"{slug}-set"
    if len(slug) > MAX_SLUG_CHARS:
        tag = hashlib.sha256(str(name).encode("utf-8", "surrogatepass")).hexdigest()[:8]
        slug = f"{slug[:MAX_SLUG_CHARS - 9].rstrip('-.')}-{tag}"
    return slug


@dataclass
class Variant:
    """One row of the catalogue, checked and ready to make.

    name : str
        The parameter set's name.
    slug : str
        Folder and file stem (unique in the catalogue).
    parameters : dict
        The set's values as numbers.
    size : tuple of 3 (float or None)
        Target extents along the analysis frame's x, y, z (None keeps an axis).
    values : dict or None
        For a family: every parameter (the truth is the family built with these).
    base_key : str
        Which base model it resizes.
    digest : str
        Hash of everything that makes its outputs.
    truth : bool
        Measured against the family rebuilt at its size (see :data:`TRUTH_MODES`).
    """

    name: str
    slug: str
    parameters: dict
    size: tuple
    values: dict = None
    base_key: str = ""
    digest: str = ""
    truth: bool = False
    approximate: str = None  # why the variant is not quite what its set asked (design options lacking)


@dataclass
class Plan:
    """A checked catalogue: its source, options and variants; nothing built or written yet."""

    kind: str               # "family" or "file"
    source: str             # family name or file path
    formats: tuple
    up: str
    unit: str
    truth: str              # one of TRUTH_MODES
    analysis_options: dict
    variants: list
    forms: dict = field(default_factory=dict)   # base key -> family form parameters
    source_digest: str = ""
    base_errors: dict = field(default_factory=dict)  # base key -> why it could not be built
    given_unit: str = None  # --unit: the unit of a model file that states none
    parts: bool = False     # each variant's parts and cut list too
    ignored: dict = field(default_factory=dict)  # parameter name -> sets that gave it, unused
    rejected: dict = field(default_factory=dict)  # set name -> why it cannot be made (skipped)


#: A variant's status: made as its set asks, made without design options the model lacks, or not.
MADE = ("ok", "approximate")


def plan_catalogue(source, sets, formats=DEFAULT_FORMATS, up=None, truth="sample", analysis_options=None,
                   unit=None, parts=False, strict=False, ignore_unknown=False):
    """Check a catalogue's input completely, before anything is built or written.

    Parameters
    ----------
    source : str or Path
        A family name or a model file (mesh or STEP).
    sets : dict of str to dict
        From :func:`read_parameter_sets`.
    formats : str or sequence of str
    up : "z", "y" or None
        The file's up axis (decides which of y and z is depth and which is height; None: what
        the file's format fixes, else z); families are z-up.
    truth : "sample", "all", "none" or bool
        Which family variants are measured against the family rebuilt at their size
        (:data:`TRUTH_MODES`; True is "all", False "none"). A model file has no truth.
    analysis_options : dict, optional
        ``epsilon``, ``short_run``, ``frame`` for the engine's analysis.
    unit : str, optional
        For a model file that states no unit (OBJ, STL, PLY, OFF): its unit ("mm", "cm", "m",
        "in"; millimetres when omitted). Sizes in the sets are in the file's unit; outputs are
        converted to what their format states (:mod:`SARWorkbench.io.units`).
    parts : bool
        Also write each variant's parts (STL, or 3MF when 3mf is among the formats) and its
        cut list into ``VARIANT/parts/`` (:mod:`SARWorkbench.ops.parts`); the manifest links the
        cut list.
    strict : bool
        Refuse every set with a name the family does not have (for a model file: anything but
        width, depth and height), but ``label`` and OpenSCAD's ``$`` variables.
    ignore_unknown : bool
        Make a set with a misspelt parameter name anyway (without it), instead of refusing it.

    Every set is checked up front. A set with a value out of range or not a number, or a name
    that looks like a misspelt parameter ("widht": did you mean "width"?), is refused:
    ``plan.rejected`` says why, by set, and the other sets are made. A name that is no
    parameter and no misspelling of one is a design option the model lacks (``legs``,
    ``back_panel``): the variant is made without it and marked ``approximate`` with the reason;
    ``plan.ignored`` names them.

    Raises
    ------
    CatalogueError, ParameterError
        Unknown family or format; no set that can be made (the message says why for each);
        STEP output from a mesh.
    """
    from .params import classify_names

    from .build import get_family
    from .families import FAMILIES

    formats = parse_formats(formats)
    truth = truth_mode(truth)
    options = {"epsilon": defaults.EPSILON, "short_run": defaults.SHORT_RUN, "frame": None,
               **(analysis_options or {})}
    if not sets:
        raise CatalogueError("no parameter sets to make")
    if up not in ("z", "y", None):
        raise CatalogueError(f"up must be z or y, got {up!r}")
    if unit is not None:
        from SARWorkbench.io.units import UNITS
        if unit not in UNITS:
            raise CatalogueError(f"unit must be one of {', '.join(UNITS)}, got {unit!r}")
    source = str(source)
    path = Path(source)
    if source in FAMILIES:
        family = get_family(source)
        if up not in ("z", None):
            raise CatalogueError("families are built z-up; --up y is for model files")
        if unit not in ("mm", None):
            raise CatalogueError("families are built in mm; --unit is for model files that state none")
        if "step" in formats:
            _need_step_resize()
        plan = Plan("family", source, formats, "z", "mm", truth, options, [])
        plan.source_digest = _digest({"family": source})
        known = [p.name for p in family.parameters]
        for name, given in sets.items():
            try:
                lacking = classify_names(known, given, family.name, strict, ignore_unknown)
                values = family.resolve(given, where=f"set {name!r}")
            except ParameterError as error:
                plan.rejected[name] = _in_set(name, error)
                continue
            for key in lacking:
                plan.ignored.setdefault(key, []).append(name)
            form = {k: values[k] for k in family.form_names}
            key = _digest({"family": source, "form": form})[:16]
            plan.forms[key] = form
            size = tuple(float(values[n]) for n in SIZE_NAMES)
            parameters = {k: values[k] for k in given if k in values}
            plan.variants.append(Variant(name, "", parameters, size, values, key,
                                         approximate=_lacking_reason(family.name, given, lacking)))
    else:
        if not path.suffix:
            raise CatalogueError(f"unknown family {source!r} (families: {', '.join(FAMILIES)}); "
                                 "or give a model file")
        if not path.is_file():
            raise CatalogueError(f"no such file: {path}")
        from SARWorkbench.io.names import AXIS_OF
        from SARWorkbench.io import READ_FORMATS

        kind = path.suffix.lower().lstrip(".")
        if kind not in READ_FORMATS:
            raise CatalogueError(f"cannot read {path.name}: unknown format .{kind} "
                                 f"(use one of {', '.join(READ_FORMATS)})")
        if "step" in formats:
            if kind not in ("step", "stp"):
                raise CatalogueError("step output needs a STEP input (the exact solid is resized, "
                                     "not a mesh)")
            _need_step_resize()
        from SARWorkbench.io.units import up_of

        up = up_of(kind, up)
        plan = Plan("file", str(path), formats, up, "", "none", options, [])
        plan.given_unit = unit
        plan.source_digest = _digest({"file": _file_digest(path), "up": up, "unit": unit})
        for name, given in sets.items():
            size = [None, None, None]
            parameters = {}
            try:
                lacking = classify_names(SIZE_NAMES, given, "a model file (it takes width, depth and height)",
                                         strict, ignore_unknown)
                for key, value in given.items():
                    if key not in SIZE_NAMES or value is None:  # None: OpenSCAD's undef, the file's size
                        continue
                    number = _positive(value, f"set {name!r}: {key}")
                    parameters[key] = number
                    size[AXIS_OF[up][key]] = number
            except ParameterError as error:
                plan.rejected[name] = _in_set(name, error)
                continue
            for key in lacking:
                plan.ignored.setdefault(key, []).append(name)
            plan.variants.append(Variant(name, "", parameters, tuple(size), None, "file",
                                         approximate=_lacking_reason("the model file", given, lacking)))
    if not plan.variants:
        raise CatalogueError("no parameter set can be made: " + "; ".join(plan.rejected.values()))
    plan.parts = bool(parts)
    if plan.kind == "family":
        _choose_truth(plan, family)
    used = set()
    for variant in plan.variants:
        slug, k = slugify(variant.name), 2
        while slug.lower() in used:
            slug, k = f"{slugify(variant.name)}-{k}", k + 1
        used.add(slug.lower())
        variant.slug = slug
        variant.digest = _digest({
            "version": CATALOGUE_VERSION, "source": plan.source_digest, "base": variant.base_key,
            "parameters": variant.parameters, "size": variant.size, "formats": sorted(formats),
            "truth": variant.truth, "analysis": {k: options[k] for k in sorted(options)},
            **({"parts": True} if plan.parts else {}),
            **({"approximate": variant.approximate} if variant.approximate else {})})
    return plan


def _in_set(name, error):
    """An error about one set, one line that names it."""
    text = str(error).splitlines()[0]
    return text if text.startswith(f"set {name!r}") else f"set {name!r}: {text}"


def _lacking_reason(owner, given, lacking):
    """Why a variant is approximate: the design options its set asks for that the model lacks."""
    if not lacking:
        return None
    from .openscad import format_value

    asked = ", ".join(f"{key} = {format_value(given[key]) if not isinstance(given[key], dict) else '{...}'}"
                      for key in lacking)
    return f"{owner} has no design option {asked}: made without {'it' if len(lacking) == 1 else 'them'}"


def truth_mode(truth):
    """One of :data:`TRUTH_MODES` from a mode's name or a bool (True "all", False "none")."""
    if truth is True or truth is False or truth is None:
        return "all" if truth else "none"
    mode = str(truth).strip().lower()
    if mode not in TRUTH_MODES:
        raise CatalogueError(f"truth must be one of {', '.join(TRUTH_MODES)}, got {truth!r}")
    return mode


def _choose_truth(plan, family):
    """Mark the variants a run measures against the rebuilt family.

    A sampled run takes, for each base, the variant farthest from the base's size (the sum over
    the axes of ``|log(size / base size)|``: the most grown or shrunk), then the next farthest of
    any base, :data:`TRUTH_SAMPLE_SIZE` in all; ties go to the earlier set. The choice depends on
    the sets alone, so a rerun checks the same variants.
    """
    for variant in plan.variants:
        variant.truth = plan.truth == "all"
    if plan.truth != "sample":
        return
    base_sizes = {key: [float(family.resolve(form)[n]) for n in SIZE_NAMES] for key, form in plan.forms.items()}

    def distance(variant):
        base = base_sizes[variant.base_key]
        return sum(abs(math.log(s / b)) for s, b in zip(variant.size, base))

    ranked = sorted(range(len(plan.variants)), key=lambda k: (-distance(plan.variants[k]), k))
    chosen, bases_seen = [], set()
    for k in ranked:  # the farthest of each base first
        if plan.variants[k].base_key not in bases_seen:
            bases_seen.add(plan.variants[k].base_key)
            chosen.append(k)
    for k in ranked:
        if len(chosen) >= TRUTH_SAMPLE_SIZE:
            break
        if k not in chosen:
            chosen.append(k)
    for k in chosen:
        plan.variants[k].truth = True


def _need_step_resize():
    try:
        from SARWorkbench.brep.stepfile import resize_step_file  # noqa: F401
    except ImportError as error:
        raise CatalogueError(f"step output needs the exact solid resize (SARWorkbench.brep with "
                             f"FreeCAD), which cannot be imported here: {error}") from None


def _positive(value, what):
    try:
        if isinstance(value, bool):
            raise TypeError("a boolean is no size")
        number = float(value)
    except (TypeError, ValueError):
        raise CatalogueError(f"{what} must be a number, got {value!r}") from None
    if not math.isfinite(number) or number <= 0:
        raise CatalogueError(f"{what} must be a positive size, got {value!r}")
    return number


def _digest(data):
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()


def _file_digest(path):
    h = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


# ----------------------------------------------------------------------------- bases

@dataclass
class Base:
    """A base model and its analysis, shipped once to every worker.

    mesh : core Mesh
    analysis : core Analysis
    check : dict
        manifold3d's report on the base (see :func:`SARWorkbench.ops.watertight.check_mesh`).
    checker : SARWorkbench.ops.watertight.ResizedMeshChecker
        Checks its variants: manifold3d on each, the base's weld and edge counts reused.
    asset : io Asset or None
        The loaded file, whose materials and textures the variants keep.
    step_bytes : bytes or None
        The base solid as STEP, when step output is asked for.
    family : str or None
    form : dict
        The family parameters other than the sizes.
    """

    key: str
    mesh: object
    analysis: object
    check: dict
    asset: object = None
    step_bytes: bytes = None
    family: str = None
    form: dict = field(default_factory=dict)
    up: str = "z"
    bounds: object = None
    unit: str = "mm"
    part_names: list = None   # (name, material) of an assembly family's parts, in order
    parts: bool = False       # write the variants' parts and cut lists
    checker: object = None
    cutlist_layouts: tuple = ()  # cut-list layouts beside cutlist.csv (SARWorkbench.ops.cutlist.LAYOUTS)

    def summary(self):
        extent = self.analysis.extents.tolist()
        return {"key": self.key, "family": self.family, "parameters": dict(self.form),
                "size": extent, "watertight": self.check["is_watertight"],
                "check": self.check["status"], "triangles": int(self.mesh.num_faces)}


def prepare_bases(plan):
    """Build (or load) and analyse each base model of a plan.

    A family form that fails to build is noted in ``plan.base_errors`` (its variants then fail
    with that message); a model file that cannot be read raises (bad input).

    Returns
    -------
    dict of str to Base
    """
    from SARWorkbench.core import analyze
    from SARWorkbench.ops.watertight import ResizedMeshChecker

    bases = {}
    options = plan.analysis_options
    if plan.kind == "family":
        from .build import build, export, get_family, tessellate

        for key, form in plan.forms.items():
            try:
                solid = build(plan.source, form)
                mesh = tessellate(solid)
                step_bytes = None
                if "step" in plan.formats:
                    with tempfile.TemporaryDirectory(prefix="sar-base-") as folder:
                        step_bytes = export(solid, Path(folder) / "base.step").read_bytes()
                checker = ResizedMeshChecker(mesh)
                bases[key] = Base(key, mesh, analyze(mesh, **options), checker.report, None, step_bytes,
                                  plan.source, dict(form), "z", parts=plan.parts, checker=checker)
                family = get_family(plan.source)
                if family.is_assembly:
                    values = family.resolve(form)
                    bases[key].part_names = [(n, m) for n, m, _ in family.parts(values)]
            except Exception as error:  # this form's variants fail, the other forms go on
                plan.base_errors[key] = (f"the base model could not be built: {type(error).__name__}: "
                                         f"{error}").splitlines()[0]
    else:
        from SARWorkbench.io import load

        from SARWorkbench.io.units import resolve_unit

        asset = load(plan.source)
        step_bytes = Path(plan.source).read_bytes() if "step" in plan.formats else None
        unit = resolve_unit(asset.unit, plan.given_unit)[0]
        checker = ResizedMeshChecker(asset.mesh)
        bases["file"] = Base("file", asset.mesh, analyze(asset.mesh, groups=asset.part_masks(), up=plan.up, **options),
                             checker.report, asset, step_bytes, None, {}, plan.up, unit=unit,
                             parts=plan.parts, checker=checker)
        plan.unit = unit
    _common_bounds(plan, bases)
    return bases


def _common_bounds(plan, bases):
    """One camera box for every variant, big enough for the largest: thumbnails share a scale.

    The resize holds each base's minimum corner (anchor "min"), so the box starts there and
    reaches the largest extent any variant or base has on each axis.
    """
    import numpy as np

    plain = [b for b in bases.values() if b.analysis.frame is None]
    if not plain:
        return  # sizes are in a turned frame: let each picture frame itself
    extent = np.max([b.analysis.extents for b in plain], axis=0)
    for variant in plan.variants:
        if variant.base_key in bases:
            own = bases[variant.base_key].analysis.extents
            extent = np.maximum(extent, [e if s is None else s for e, s in zip(own, variant.size)])
    for base in plain:
        lo = base.mesh.vertices[np.unique(base.mesh.faces)].min(axis=0)
        base.bounds = np.array([lo, lo + extent])


# ----------------------------------------------------------------------------- one variant

def make_variant(base, variant, formats, truth=None, thumbnail=True, rebuilt=None):
    """Resize the base to one variant's size and produce its files and checks.

    ``truth`` (bool) measures it against the family rebuilt at its size; None takes what the
    plan chose for it (``variant.truth``). ``rebuilt`` is that rebuild when the caller made it
    already (:func:`rebuilt_truth`: a worker then needs no cadquery), or the error it raised.

    Never raises for the variant's own problems: they come back as a failed record, so one
    bad row does not stop a catalogue.

    Returns
    -------
    record : dict
        See :func:`run_catalogue`; files are relative to the catalogue folder.
    files : dict of str to bytes
        Relative path to content, for the caller to write.
    """
    from SARWorkbench.core import ResizeError
    from SARWorkbench.io import FileError

    start = time.perf_counter()
    truth = variant.truth if truth is None else bool(truth)
    record = _record(variant)
    try:
        files = _make(base, variant, formats, truth, thumbnail, record, rebuilt)
        record["status"] = "approximate" if variant.approximate else "ok"
        if variant.approximate:
            record["approximate"] = variant.approximate
    except (ResizeError, FileError) as error:
        files = {}
        unreachable = isinstance(error, ResizeError) and error.unreachable
        if unreachable and base.analysis.frame is None:
            error = error.worded(size_names(base.up), unit_label(base.unit))
        record.update(status="failed", error=str(error).splitlines()[0],
                      error_kind="unreachable" if unreachable else "bad-input")
    except MemoryError as error:  # the machine's limit: this variant, not the catalogue
        files = {}
        from SARWorkbench.core.errors import out_of_memory

        record.update(status="failed", error=out_of_memory(error), error_kind="internal")
    except Exception as error:  # one variant's fault is reported, the catalogue goes on
        files = {}
        record.update(status="failed", error=f"internal error: {type(error).__name__}: {error}".splitlines()[0],
                      error_kind="internal")
    if record["status"] not in MADE:
        record.update(files={}, size=None, watertight=None, deviation_mm=None, thumbnail=None)
    record["seconds"] = round(time.perf_counter() - start, 3)
    return record, files


#: The STEP bases this process has read and cut, by base key and content (a few: each holds a
#: solid and its cut pieces).
_STEP_VARIANTS = {}
_STEP_VARIANTS_KEPT = 4


def _step_variants(base):
    """The base solid, read, analysed and cut once in this process, for its STEP variants."""
    from SARWorkbench.brep.stepfile import StepVariants

    key = (base.key, hashlib.sha256(base.step_bytes).hexdigest())
    made = _STEP_VARIANTS.get(key)
    if made is None:
        options = base.analysis.parameters
        with tempfile.TemporaryDirectory(prefix="sar-base-") as scratch:
            source = Path(scratch) / "base.step"
            source.write_bytes(base.step_bytes)
            made = StepVariants(source, epsilon=options["epsilon"], short_run=options["short_run"],
                                frame="natural" if base.analysis.frame is not None else None)
        while len(_STEP_VARIANTS) >= _STEP_VARIANTS_KEPT:
            _STEP_VARIANTS.pop(next(iter(_STEP_VARIANTS)))
        _STEP_VARIANTS[key] = made
    return made


def _used_vertices(base):
    """(k,) int: the base's vertices that triangles use (every variant has the base's triangles)."""
    import numpy as np

    used = getattr(base, "_used", None)
    if used is None:
        used = np.unique(base.mesh.faces)
        base._used = used
    return used


def _refuse_unrepresentable(base, mesh, size, formats):
    """A size the variant's mesh files (and manifold3d's check, in 32-bit floats too) cannot hold
    is unreachable: refused before anything is checked, drawn or written."""
    from SARWorkbench.core import AXES
    from SARWorkbench.io.representable import refuse_unrepresentable
    from SARWorkbench.io.units import output_frame

    for fmt in [f for f in formats if f in MESH_OUTPUTS] or ["stl"]:
        refuse_unrepresentable(base.analysis, base.mesh, mesh, size, fmt,
                               output_frame(fmt, base.unit, base.up)[0], names=AXES)


def _variant_parts(base, mesh, formats, folder, record, variant=None):
    """A variant's parts and cut list under ``VARIANT/parts/``, as files by relative path.

    The part files are the resized mesh's parts. A family's cut list measures the family's own
    parts (an assembly's, a fused family's boards) built at the variant's size: their exact
    solids, with the grain and banding the family defines; other cut lists measure the mesh.
    """
    from SARWorkbench.ops.cutlist import group_parts
    from SARWorkbench.io import Asset
    from SARWorkbench.ops.parts import (CUTLIST_NAME, SHEET_SVG_NAME, cutlist_files, measure_solid, mesh_parts,
                                    part_files)

    asset = base.asset if base.asset is not None else Asset(None, base.mesh, None, [], "millimeters", [], None)
    pieces = mesh_parts(asset, mesh, unit=base.unit, up=base.up, names=base.part_names)
    records, family = None, None
    if base.family is not None and variant is not None and variant.values is not None:
        from .build import get_family

        family = get_family(base.family)
        cut = family.cut_parts(variant.values)
        if cut is not None:
            records = [measure_solid(solid.wrapped, name, material, **family.part_details(name))
                       for name, material, solid in cut]
    fmt = "3mf" if "3mf" in formats else "stl"
    if records is not None and family.is_assembly:
        made, rows = part_files(pieces, fmt, records=records, layouts=base.cutlist_layouts)
    else:
        made, rows = part_files(pieces, fmt, layouts=base.cutlist_layouts)
        if records is not None:  # a fused family: its boards, not the one solid it is
            rows = group_parts(records)
            made.update(cutlist_files(rows, base.cutlist_layouts))
    record["cutlist"] = f"{folder}/parts/{CUTLIST_NAME}"
    record["part_sheet"] = f"{folder}/parts/{SHEET_SVG_NAME}"
    record["num_parts"] = sum(r.quantity for r in rows)
    return {f"{folder}/parts/{name}": data for name, data in made.items()}


def _record(variant):
    return {"name": variant.name, "parameters": dict(variant.parameters), "files": {}, "size": None,
            "watertight": None, "deviation_mm": None, "status": "pending", "error": None,
            "thumbnail": None, "parameter_hash": variant.digest,
            "truth_checked": bool(variant.truth)}


def rebuilt_truth(base, variant):
    """The family rebuilt at a variant's size and tessellated: what its truth check measures
    against (a core Mesh), or the error the rebuild raised (the variant then fails with it)."""
    from .build import build, tessellate

    try:
        return tessellate(build(base.family, variant.values))
    except Exception as error:  # reported on the variant, as when its worker rebuilds it
        return error


def _make(base, variant, formats, truth, thumbnail, record, rebuilt=None):
    import numpy as np

    from SARWorkbench.core import resize
    from SARWorkbench.ops.watertight import check_mesh

    mesh = resize(base.mesh, base.analysis, variant.size, anchor="min")
    _refuse_unrepresentable(base, mesh, variant.size, formats)
    writes_mesh = any(fmt in MESH_OUTPUTS for fmt in formats) or base.parts
    if writes_mesh:  # a STEP-only variant is checked as the solid it is (below)
        check = base.checker.check(mesh) if base.checker is not None else check_mesh(mesh)
        if base.check["is_watertight"] and not check["is_watertight"]:
            raise RuntimeError(f"the resize broke a watertight base ({check['status']})")
        record["watertight"] = check["is_watertight"]
        if not base.check["is_watertight"]:
            same = check["status"] == base.check["status"] and check["num_parts"] == base.check["num_parts"]
            record["note"] = (f"the base is not watertight ({base.check['status']}); the variant is "
                              + ("no worse" if same else f"reported as {check['status']}"))
    points = base.analysis.frame_vertices(mesh.vertices)[_used_vertices(base)]
    record["size"] = [round(float(v), 6) for v in np.ptp(points, axis=0)]
    files = {}
    folder = variant.slug
    with tempfile.TemporaryDirectory(prefix="sar-variant-") as scratch:
        scratch = Path(scratch)
        for fmt in formats:
            target = scratch / f"{variant.slug}.{fmt}"
            if fmt == "step":
                data, report = _step_variants(base).resize(variant.size, variant.slug, anchor="min")
                if not report["is_valid"]:
                    raise RuntimeError(f"the STEP variant is not a valid solid ({report['summary']})")
                record["step_volume_mm3"] = report["volume_after"]
                record["step_report"] = report["summary"]
                if not writes_mesh:  # OCC's check of the solid written: valid, every shell closed
                    record["watertight"] = bool(report["is_valid"] and report["is_closed"])
                target.write_bytes(data)
            elif base.asset is not None and base.asset.scene is not None:
                from SARWorkbench.io import save

                save(base.asset, mesh, target, unit=base.unit, up=base.up)
            else:
                from SARWorkbench.io import write_mesh

                write_mesh(mesh, target)
            record["files"][fmt] = f"{folder}/{target.name}"
        for produced in sorted(scratch.iterdir()):  # OBJ brings its MTL and textures
            files[f"{folder}/{produced.name}"] = produced.read_bytes()
    if base.parts:
        files.update(_variant_parts(base, mesh, formats, folder, record, variant))
    if thumbnail:
        from .thumbnails import thumbnail_png

        name = f"{folder}/{variant.slug}.png"
        files[name] = thumbnail_png(mesh, base.asset, base.up, base.bounds)
        record["thumbnail"] = name
    if truth and base.family is not None:
        from .truth import hausdorff

        if rebuilt is None:
            rebuilt = rebuilt_truth(base, variant)
        if isinstance(rebuilt, Exception):
            raise rebuilt
        if writes_mesh:  # the mesh written (a STEP-only catalogue writes none: its solid is measured)
            record["deviation_mm"] = round(hausdorff(mesh, rebuilt, tol.CATALOGUE_SAMPLES), 6)
        if "step" in formats:
            from SARWorkbench.io.step import load_step

            with tempfile.TemporaryDirectory(prefix="sar-step-") as scratch:
                path = Path(scratch) / "variant.step"
                path.write_bytes(files[record["files"]["step"]])
                # the file as written, read back and meshed as the truth is
                solid = load_step(path, tol.LINEAR_DEFLECTION_MM, tol.ANGULAR_DEFLECTION_RAD).mesh
            record["step_deviation_mm"] = round(hausdorff(solid, rebuilt, tol.CATALOGUE_SAMPLES), 6)
    return files


# ----------------------------------------------------------------------------- running

def run_catalogue(source, sets, out_dir, formats=DEFAULT_FORMATS, jobs=1, scheduler=None, up=None,
                  truth="sample", force=False, analysis_options=None, progress=None, thumbnails=True,
                  keep_others=False, unit=None, parts=False, strict=False, ignore_unknown=False):
    """Make every variant of a catalogue into out_dir, with manifest.json and index.html.

    Parameters
    ----------
    source : str or Path
        A family name or a model file.
    sets : dict of str to dict
        Parameter sets (:func:`read_parameter_sets`).
    out_dir : str or Path
        Created when missing. Existing up-to-date variants are kept (resume).
    formats : str or sequence of str
        Any of stl, glb, obj, 3mf, ply and step.
    jobs : int
        Worker processes (1 runs in this process).
    scheduler : str, optional
        Address of a Dask distributed scheduler ("tcp://host:8786"): run there instead.
    up, truth, analysis_options, unit, parts, strict, ignore_unknown
        See :func:`plan_catalogue`: sets it refuses are skipped and listed in ``rejected``.
    force : bool
        Remake every variant even when its outputs are up to date.
    keep_others : bool
        Keep the previous manifest's variants that are not in ``sets`` (for a run of some of
        the sets, like ``-P NAME``); otherwise the manifest lists exactly ``sets`` and the
        folders of variants an earlier run made for sets no longer there are removed (the
        manifest's ``removed`` names them).
    progress : callable, optional
        ``progress(event, **data)``: "start" with ``total`` and ``skipped``; "stage" with
        ``text`` (what runs now); "variant" with ``record`` and ``skipped`` for each variant as
        it is done.

    Returns
    -------
    dict
        The manifest: ``variants`` (each with ``name``, ``parameters``, ``files``, ``size``,
        ``watertight``, ``deviation_mm``, ``status``, ``error``, ``thumbnail``,
        ``parameter_hash``, ``seconds``), ``bases``, ``source``, ``kind``, ``formats``, ``unit``,
        ``up``, ``num_variants``, ``num_failed``, ``num_skipped`` (up to date, not remade),
        ``num_made``, ``num_approximate``, ``ignored_parameters`` (names in the sets the source
        has no use for), ``rejected`` (sets refused, with why) and ``removed``.

    Raises
    ------
    CatalogueError, ParameterError
        For bad input, before anything is written.
    """
    from SARWorkbench.io import atomic_write

    jobs = int(jobs)
    if jobs < 1:
        raise CatalogueError(f"jobs must be at least 1, got {jobs}")
    jobs = min(jobs, available_cores())  # more processes than cores only add memory and switching
    plan = plan_catalogue(source, sets, formats, up, truth, analysis_options, unit, parts, strict, ignore_unknown)
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise CatalogueError(f"{out_dir} exists and is not a folder")
    protected = _input_files(plan)
    _refuse_overwriting_the_input(plan, out_dir, protected)
    if scheduler:
        _probe(scheduler)  # before any base is built or folder made
    progress = progress or (lambda event, **data: None)

    done, todo = {}, []
    for variant in plan.variants:
        record = None if force else _up_to_date(out_dir, variant)
        if record is not None:
            done[variant.slug] = record
        else:
            todo.append(variant)
    num_made = len(todo)
    progress("start", total=len(plan.variants), skipped=len(done))
    for variant in plan.variants:
        if variant.slug in done:
            progress("variant", record=done[variant.slug], skipped=True)

    def write_manifest(bases, removed=None):
        # after every variant (and before the first): a killed run leaves a manifest that lists
        # what is made, with the variants still to remake as pending, never their old sizes
        manifest = _manifest(plan, out_dir, done, bases, num_made, keep_others)
        manifest["removed"] = removed or []  # the folders of dropped sets go once the run is done
        atomic_write(out_dir / MANIFEST_NAME, _json_bytes(manifest), protect=protected)
        atomic_write(out_dir / INDEX_NAME, index_html(manifest).encode("utf-8"), protect=protected)
        return manifest

    with contextlib.ExitStack() as stack:
        if todo:
            stack.enter_context(run_scratch(out_dir))
        dask = _start_dask(stack, scheduler, plan) if scheduler and todo else None
        bases = _make_variants(plan, todo, done, out_dir, protected, jobs, dask, progress, thumbnails,
                               write_manifest)
    return write_manifest(bases, [] if keep_others else _remove_dropped(out_dir, plan, protected))


#: The output folder's own folder of temporaries: each run's scratch files (the bases it ships
#: to its workers, a variant's files before they are renamed into place, OCC's STEP and lib3mf's
#: 3MF files) live in ``.sar-tmp/run-HOST-PID/``, removed when the run ends however it ends,
#: and by the next run when a kill left it.
SCRATCH_FOLDER = ".sar-tmp"
_RUN_FOLDER = re.compile(r"^run-(?P<host>[0-9a-f]{8})-(?P<pid>\d+)$")


@contextlib.contextmanager
def run_scratch(out_dir):
    """This run's folder of temporaries under ``out_dir`` (:data:`SCRATCH_FOLDER`), where
    :mod:`tempfile` puts everything meanwhile (here and in the workers); the folders of runs
    that were killed are removed first (this host's whose process is gone, any older than a
    day). Nothing is left when it ends: not the folder, and not ``out_dir`` when it made it."""
    import os
    import shutil
    import time

    from SARWorkbench.io import limits
    from SARWorkbench.io.atomic import HOST_TAG, _writer_is_gone, remove_stale_temps

    out_dir = Path(out_dir)
    made_out_dir = not out_dir.exists()
    root = out_dir / SCRATCH_FOLDER
    with contextlib.suppress(OSError):
        for entry in os.scandir(root):
            match = _RUN_FOLDER.match(entry.name)
            if match is None or not entry.is_dir(follow_symlinks=False):
                continue
            pid = int(match["pid"])
            gone = match["host"] == HOST_TAG and pid != os.getpid() and _writer_is_gone(pid)
            if gone or time.time() - entry.stat(follow_symlinks=False).st_mtime > limits.STALE_TEMP_SECONDS:
                shutil.rmtree(entry.path, ignore_errors=True)
    # and what killed writers recorded in the variants' folders (atomic writes' markers)
    with contextlib.suppress(OSError):
        for entry in [out_dir, *(e.path for e in os.scandir(out_dir) if e.is_dir(follow_symlinks=False))]:
            remove_stale_temps(entry)
    own = root / f"run-{HOST_TAG}-{os.getpid()}"
    own.mkdir(parents=True, exist_ok=True)
    previous, tempfile.tempdir = tempfile.tempdir, str(own)
    try:
        yield own
    finally:
        tempfile.tempdir = previous
        shutil.rmtree(own, ignore_errors=True)
        for folder in [root] + ([out_dir] if made_out_dir else []):
            with contextlib.suppress(OSError):
                folder.rmdir()  # only when empty


def _make_variants(plan, todo, done, out_dir, protected, jobs, dask, progress, thumbnails,
                   write_manifest=lambda bases: None):
    """Build the bases and make the variants of ``todo`` into ``out_dir``: here, in ``jobs``
    worker processes or on the cluster of ``dask`` (a :class:`DaskRun` or None), each variant's
    record into ``done`` as it is written, then ``write_manifest(bases)``. Returns the bases
    (key: :class:`Base`)."""
    from SARWorkbench.io import FileError

    bases, pool = {}, None
    use_pool = jobs > 1 and dask is None and len(todo) > 1
    if todo:
        if use_pool:  # the workers start while the bases are built
            pool = _start_pool(min(jobs, len(todo)), plan)
        try:
            progress("stage", text="building the base model" if plan.kind == "family" else "reading the base model")
            needed = {v.base_key for v in todo}
            plan.forms = {k: f for k, f in plan.forms.items() if k in needed}
            bases = prepare_bases(plan)
            out_dir.mkdir(parents=True, exist_ok=True)
        except BaseException:
            if pool is not None:
                _stop_workers(pool)
            raise
    out_dir.mkdir(parents=True, exist_ok=True)

    def finish(variant, record, files):
        try:
            _write_variant(out_dir, variant, record, files, protected)
        except (FileError, OSError) as error:  # this variant cannot be written; the others go on
            record = _record(variant)
            record.update(status="failed", error=f"cannot write its files: {error}".splitlines()[0],
                          error_kind="write", seconds=None, files={}, size=None, watertight=None,
                          deviation_mm=None, thumbnail=None)
            with contextlib.suppress(FileError, OSError):
                _write_variant(out_dir, variant, record, {}, protected)
        done[variant.slug] = record
        with contextlib.suppress(FileError, OSError):  # the final write says what is wrong
            write_manifest(bases)
        progress("variant", record=record, skipped=False)

    for variant in [v for v in todo if v.base_key in plan.base_errors]:
        record = _record(variant)
        record.update(status="failed", error=plan.base_errors[variant.base_key], error_kind="internal")
        finish(variant, record, {})
    todo = [v for v in todo if v.base_key in bases]
    if todo:
        write_manifest(bases)
    progress("stage", text="resizing")
    run = _run_dask if dask is not None else _run_pool if pool is not None else _run_here
    if todo:
        run(todo, bases, plan, finish, pool=pool, dask=dask, thumbnails=thumbnails)
    elif pool is not None:
        pool.shutdown(wait=True)
    return bases


def _manifest(plan, out_dir, done, bases, num_made, keep_others):
    """manifest.json's content: this run's records (``done``), with the earlier manifest's
    variants and bases that ``keep_others`` keeps (see :func:`run_catalogue`)."""
    variants = [_public(done.get(v.slug) or _record(v)) for v in plan.variants]  # pending: not made yet
    previous = _previous_manifest(out_dir)
    if keep_others:  # the earlier manifest's order, this run's records where they are new
        fresh = {v["name"]: v for v in variants}
        kept = [fresh.pop(v.get("name"), v) for v in previous.get("variants", [])]
        variants = kept + [v for v in variants if v["name"] in fresh]
    summaries = [b.summary() for b in bases.values()]
    kept = {b["key"] for b in summaries}
    summaries += [b for b in previous.get("bases", []) if b.get("key") not in kept
                  and any(v.base_key == b.get("key") for v in plan.variants)]
    unit = plan.unit or (previous.get("unit") if plan.kind == "file" else None)
    return {
        "source": plan.source, "kind": plan.kind, "formats": list(plan.formats), "unit": unit or None,
        "up": plan.up, "analysis": plan.analysis_options,
        "bases": summaries,
        "num_variants": len(variants),
        "num_failed": sum(v["status"] not in (*MADE, "pending") for v in variants),
        "num_approximate": sum(v["status"] == "approximate" for v in variants),
        "num_pending": sum(v["status"] == "pending" for v in variants),
        "rejected": [{"name": name, "error": error} for name, error in plan.rejected.items()],
        "num_skipped": len(plan.variants) - num_made,
        "num_made": num_made,
        "ignored_parameters": sorted(plan.ignored),
        "truth": _truth_summary(plan),
        "variants": variants,
    }


def _remove_dropped(out_dir, plan, protected):
    """Remove the variant folders an earlier run made for sets that are gone from the sets.

    A variant folder is one holding a ``variant.json``; a set refused this run keeps its
    earlier folder (it is still in the sets), a folder holding an input file is kept.

    Returns
    -------
    list of str
        The folders removed, by name.
    """
    import shutil

    current = {v.slug.lower() for v in plan.variants} | {slugify(name).lower() for name in plan.rejected}
    inputs = [Path(p).resolve() for p in protected]
    removed = []
    for folder in sorted(out_dir.iterdir()):
        if (not folder.is_dir() or folder.is_symlink() or folder.name.lower() in current
                or not (folder / RECORD_NAME).is_file()):
            continue
        inside = folder.resolve()
        if any(inside == p or inside in p.parents for p in inputs):
            continue
        shutil.rmtree(folder)
        removed.append(folder.name)
    return removed


def _truth_summary(plan):
    """What the manifest says of the truth check: the mode, the rule and the sets it chose."""
    rules = {"sample": f"the set farthest from its base size for each base, then the next farthest, "
                       f"{TRUTH_SAMPLE_SIZE} in all (sum over the axes of |log(size / base size)|)",
             "all": "every set", "none": "none" if plan.kind == "family" else "none (a model file has no truth)"}
    return {"mode": plan.truth, "rule": rules[plan.truth],
            "checked": [v.name for v in plan.variants if v.truth]}


def available_cores():
    """How many processors this process may run on (its affinity, where the system has one)."""
    import os

    with contextlib.suppress(AttributeError, OSError):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def _write_variant(out_dir, variant, record, files, protected):
    """A variant's files, all or none, then its record (which marks it made)."""
    from SARWorkbench.io import atomic_write_all

    targets = {out_dir / name: data for name, data in files.items()}
    for folder in sorted({t.parent for t in targets} | {out_dir / variant.slug}):
        folder.mkdir(parents=True, exist_ok=True)
    atomic_write_all(targets, protect=protected)
    record["outputs"] = {name: hashlib.sha256(data).hexdigest() for name, data in files.items()}
    atomic_write_all({out_dir / variant.slug / RECORD_NAME: _json_bytes(record)}, protect=protected)


def _input_files(plan):
    """The base model's file and every file it uses, for a model-file catalogue."""
    if plan.kind != "file":
        return set()
    from SARWorkbench.io.referenced import input_files

    return input_files(plan.source)


def _refuse_overwriting_the_input(plan, out_dir, protected):
    """Refuse, before anything is made, a run whose files would land on the base model's files
    (a set named like the base, written into the base's own folder)."""
    from SARWorkbench.io.atomic import file_identities

    identities = file_identities(protected)
    if not identities:
        return
    own = [out_dir / MANIFEST_NAME, out_dir / INDEX_NAME]
    for variant in plan.variants:
        folder = out_dir / variant.slug
        names = [f"{variant.slug}.{fmt}" for fmt in plan.formats] + [f"{variant.slug}.png", RECORD_NAME]
        if "obj" in plan.formats:
            names.append(f"{variant.slug}.mtl")
        for path in [folder / n for n in names] + own:
            if file_identities([path]) & identities:
                raise CatalogueError(f"set {variant.name!r} would write {path}, a file of the base model "
                                     f"{Path(plan.source).name}: choose another output folder")


def _previous_manifest(out_dir):
    try:
        data = json.loads((out_dir / MANIFEST_NAME).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _public(record):
    return {k: v for k, v in record.items() if k != "outputs"}


def _json_bytes(data):
    return (json.dumps(data, indent=2, allow_nan=False) + "\n").encode("utf-8")


def _up_to_date(out_dir, variant):
    """The stored record of a variant whose outputs are intact and made from the same inputs."""
    path = out_dir / variant.slug / RECORD_NAME
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if record.get("status") not in MADE or record.get("parameter_hash") != variant.digest:
        return None
    outputs = record.get("outputs") or {}
    if not outputs:
        return None
    for name, digest in outputs.items():
        target = out_dir / name
        if not target.is_file() or _file_digest(target) != digest:
            return None
    return record


def _run_here(todo, bases, plan, finish, thumbnails=True, **_):
    for variant in todo:
        record, files = make_variant(bases[variant.base_key], variant, plan.formats, None, thumbnails)
        finish(variant, record, files)


#: Bases of the catalogue in a worker process, read once from the file the parent wrote.
_WORKER_BASES = {}


def _init_worker(parent_pid=None, scratch=None):
    import logging
    import warnings

    if parent_pid is not None:
        die_with_parent(parent_pid)
    if scratch is not None:  # the run's own folder of temporaries (run_scratch)
        tempfile.tempdir = scratch
    # a worker shares the run's terminal: what goes wrong comes back in its record, not as
    # library warnings printed between the run's lines
    warnings.simplefilter("ignore")
    logging.getLogger().addHandler(logging.NullHandler())


def _warm_up(formats, truth):
    """Import what the variants will need, while the parent builds the bases (a worker's start)."""
    import os

    import SARWorkbench.core  # noqa: F401
    import SARWorkbench.io  # noqa: F401
    import SARWorkbench.ops.watertight  # noqa: F401
    from . import thumbnails  # noqa: F401

    with contextlib.suppress(Exception):  # the first picture starts EGL and Mesa: not in a variant
        from SARWorkbench.core import Mesh

        tetrahedron = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
        thumbnails.thumbnail_png(tetrahedron, size=(16, 16))
        SARWorkbench.ops.watertight.check_mesh(tetrahedron)
    if "step" in formats:
        import SARWorkbench.brep.stepfile  # noqa: F401
    if truth:  # the parent rebuilds the truth with cadquery (rebuilt_truth); workers measure
        from . import truth as truth_module  # noqa: F401
        if "step" in formats:  # a STEP variant is read back and meshed as the truth was (OCC)
            import OCP.BRepMesh  # noqa: F401
            import OCP.STEPControl  # noqa: F401
    return os.getpid()


def _worker_bases(path):
    """The bases the parent pickled to ``path``, read once per worker process."""
    import pickle

    bases = _WORKER_BASES.get(path)
    if bases is None:
        with open(path, "rb") as stream:
            bases = pickle.load(stream)
        _WORKER_BASES.clear()
        _WORKER_BASES[path] = bases
    return bases


#: How often a worker looks whether its parent is still there, where the system cannot tell it.
PARENT_CHECK_SECONDS = 1.0


def die_with_parent(parent_pid):
    """Make this (worker) process end when its parent does, however the parent ends.

    On Linux the kernel sends SIGKILL when the parent exits (``prctl(PR_SET_PDEATHSIG)``), kill -9
    included; everywhere a daemon thread also checks the parent every second. A worker is then
    never left computing for a run nobody waits for.
    """
    import ctypes
    import os
    import signal
    import sys
    import threading

    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            PR_SET_PDEATHSIG = 1
            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() != parent_pid:  # the parent went before the line above took effect
        os._exit(1)

    def watch():
        while True:
            time.sleep(PARENT_CHECK_SECONDS)
            if os.getppid() != parent_pid:
                os._exit(1)

    threading.Thread(target=watch, name="sar-parent-watch", daemon=True).start()


def _run_in_worker(bases_path, variant, formats, truth, thumbnails, rebuilt=None):
    import os

    # which set this worker makes, for the parent to name should the worker be killed
    making = Path(bases_path).with_name(f"making-{os.getpid()}")
    making.write_text(variant.name, encoding="utf-8")
    try:
        return make_variant(_worker_bases(bases_path)[variant.base_key], variant, formats, truth, thumbnails,
                            rebuilt)
    finally:
        making.unlink()


class WorkerLost(RuntimeError):
    """A worker process of a ``jobs`` run ended abruptly (killed, or out of memory): the run
    stops, the variants made are kept; the message is one line (exit code 1)."""


def _worker_lost(processes, folder, num_made, num_todo):
    """The one-line message of a pool whose worker ended abruptly: which of its ``processes``
    (multiprocessing.Process), how, the set it was making, and what to do."""
    import signal
    import time

    def exitcode(process):
        with contextlib.suppress(ValueError):  # closed
            return process.exitcode

    # the pool saw a worker's pipe close: its exit may come a moment later, and the pool's own
    # thread may be reaping it as we ask (then we see None until that thread has noted it)
    deadline = time.monotonic() + 2
    while any(exitcode(p) is None for p in processes) and time.monotonic() < deadline:
        time.sleep(0.02)
    dead = [p for p in processes if exitcode(p) not in (None, 0)]
    # the pool ends the others with SIGTERM once one has gone: name one that went otherwise first
    dead.sort(key=lambda p: exitcode(p) == -signal.SIGTERM)
    what = "a worker process ended abruptly"
    if dead:
        process = dead[0]
        what = f"worker process {process.pid} ended abruptly"
        code = exitcode(process)
        if code < 0:
            with contextlib.suppress(ValueError):
                what += f" (killed by {signal.Signals(-code).name})"
        else:
            what += f" (exit code {code})"
        with contextlib.suppress(OSError):
            what += f" while making set {(Path(folder) / f'making-{process.pid}').read_text(encoding='utf-8')!r}"
    return (f"{what}; {num_made} of {num_todo} variant(s) were made and are kept: run again to make the "
            "rest (with fewer --jobs if the machine ran out of memory)")


#: The environment of worker processes, where the user set none: one job per core, so one thread
#: each for the libraries that would start a thread per core in every worker (numpy's BLAS,
#: OpenMP, Mesa's rasteriser for the thumbnails) and whose threads then wait spinning for cores
#: the other workers hold. Dask's nanny sets the same for its workers.
WORKER_ENVIRONMENT = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
                      "LP_NUM_THREADS": "1"}


def _start_pool(jobs, plan):
    """Worker processes, started and importing what they need before the bases exist (so their
    start-up runs while the parent builds and analyses the bases)."""
    import multiprocessing
    import os
    from concurrent.futures import ProcessPoolExecutor

    # spawn: OpenCASCADE, VTK and FreeCAD do not survive a fork of a process that loaded them
    context = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=context, initializer=_init_worker,
                               initargs=(os.getpid(), tempfile.tempdir))
    truth = any(v.truth for v in plan.variants)
    saved = {name: os.environ.get(name) for name in WORKER_ENVIRONMENT}
    # Ctrl-C reaches every process of the terminal: the workers take SIGINT blocked from their
    # first instruction (a blocked signal stays blocked across exec) and are ended by this one,
    # which gets the signal when it unblocks it below (it is held, not lost)
    blocked = _block_interrupts()
    try:
        # a spawned worker takes this process' environment when it starts, below
        os.environ.update({k: v for k, v in WORKER_ENVIRONMENT.items() if saved[k] is None})
        for _ in range(jobs):  # one task each: every worker starts now, not at the first variant
            pool.submit(_warm_up, plan.formats, truth)
    except BaseException:
        _stop_workers(pool)
        raise
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
        _unblock_interrupts(blocked)
    return pool


def _block_interrupts():
    import signal

    with contextlib.suppress(AttributeError, ValueError, OSError):  # no such call here, or not the main thread
        return signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    return None


def _unblock_interrupts(previous):
    import signal

    if previous is not None and signal.SIGINT not in previous:
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


def _run_pool(todo, bases, plan, finish, pool=None, thumbnails=True, **_):
    import pickle
    from concurrent.futures import as_completed
    from concurrent.futures.process import BrokenProcessPool

    try:
        with tempfile.TemporaryDirectory(prefix="sar-bases-") as folder:
            # the bases go to each worker once, as one file it reads (not with every variant)
            path = str(Path(folder) / "bases.pickle")
            with open(path, "wb") as stream:
                pickle.dump(bases, stream, protocol=pickle.HIGHEST_PROTOCOL)
            futures = {pool.submit(_run_in_worker, path, v, plan.formats, None, thumbnails): v
                       for v in todo if not v.truth}
            # the truth-checked variants once this process, idle otherwise, has rebuilt their truth
            for v in [v for v in todo if v.truth]:
                rebuilt = rebuilt_truth(bases[v.base_key], v)
                futures[pool.submit(_run_in_worker, path, v, plan.formats, None, thumbnails, rebuilt)] = v
            # the pool forgets its processes once one has died: keep them to name it
            processes, num_made = list((getattr(pool, "_processes", None) or {}).values()), 0
            try:
                for future in as_completed(futures):
                    variant = futures[future]
                    try:
                        record, files = future.result()
                    except BrokenProcessPool:
                        raise
                    except Exception as error:  # its result did not come back: report the variant, go on
                        record, files = _lost(variant, error), {}
                    finish(variant, record, files)
                    num_made += 1
            except BrokenProcessPool:  # a worker was killed: the pool's other work is lost with it
                raise WorkerLost(_worker_lost(processes, folder, num_made, len(todo))) from None
    except BaseException:  # interrupted or terminated: stop the workers now, not after their work
        _stop_workers(pool)
        raise
    pool.shutdown(wait=True)


def _stop_workers(pool):
    # ProcessPoolExecutor has no public way to end its workers before Python 3.14's
    # terminate_workers(); its process table is the one place that lists them
    processes = getattr(pool, "_processes", None) or {}
    for process in list(processes.values()):
        with contextlib.suppress(Exception):
            process.kill()
    pool.shutdown(wait=False, cancel_futures=True)


#: How long to try reaching a Dask scheduler before saying it cannot be reached (seconds).
DASK_CONNECT_SECONDS = 10

#: How long a variant whose result did not come back waits to see whether the scheduler is
#: gone (seconds).
DASK_LOST_SECONDS = 3

#: How long the variants wait for the Dask workers' warm-up at the most (seconds).
DASK_WARM_UP_SECONDS = 120

#: Times the scheduler runs a variant again after it raised (beyond the reruns it does by itself
#: for a worker lost while running it).
DASK_RETRIES = 2


class SchedulerError(RuntimeError):
    """The Dask scheduler cannot be reached (``unreachable``: a bad address, exit code 2) or went
    away during the run (exit code 1); the message is one line."""

    def __init__(self, message, unreachable=False):
        super().__init__(message)
        self.unreachable = unreachable


@contextlib.contextmanager
def _dask_quiet():
    """distributed logs connection trouble to stderr itself (tracebacks included); the run reports
    what matters in one line instead, so its loggers stay quiet while it runs."""
    import logging

    loggers = [logging.getLogger(name) for name in ("distributed", "tornado", "asyncio")]
    levels = [logger.level for logger in loggers]
    for logger in loggers:
        logger.setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for logger, level in zip(loggers, levels):
            logger.setLevel(level)


def _dask_client(scheduler):
    from distributed import Client

    class RunClient(Client):
        # a client whose start failed would close itself when collected, at exit: 20 s of waiting
        # for an answer that will not come, then a traceback; ours are closed by the run instead
        def __del__(self):
            pass

    try:
        return RunClient(scheduler, set_as_default=False, timeout=DASK_CONNECT_SECONDS)
    except (OSError, TimeoutError, ValueError, TypeError) as error:
        reason = " ".join(str(error).split()) or type(error).__name__
        raise SchedulerError(f"cannot reach the Dask scheduler at {scheduler}: {reason}",
                             unreachable=True) from None
    except Exception as error:  # what answers there speaks another protocol (a proxy, a web server)
        raise SchedulerError(f"cannot reach the Dask scheduler at {scheduler}: what answers there is "
                             f"not a Dask scheduler ({type(error).__name__})", unreachable=True) from None


def _probe(scheduler):
    """Fail at once on a TCP address nothing listens at (distributed would retry until its
    timeout, then say only that it timed out)."""
    import socket
    from urllib.parse import urlsplit

    try:
        parts = urlsplit(str(scheduler) if "://" in str(scheduler) else f"tcp://{scheduler}")
        host, port = parts.hostname, parts.port
    except ValueError as error:
        raise SchedulerError(f"not a scheduler address: {scheduler} ({error})", unreachable=True) from None
    if parts.scheme != "tcp" or not host or port is None:
        return  # tls://, ucx://, inproc://: distributed knows how to reach those
    try:
        socket.create_connection((host, port), timeout=DASK_CONNECT_SECONDS).close()
    except OSError as error:
        reason = error.strerror or type(error).__name__
        if isinstance(error, TimeoutError):
            reason = f"no answer within {DASK_CONNECT_SECONDS} s"
        raise SchedulerError(f"cannot reach the Dask scheduler at {scheduler}: {reason}",
                             unreachable=True) from None


def _base_on_worker(base):
    return base


def _start_dask(stack, scheduler, plan):
    """A :class:`DaskRun` on the cluster at ``scheduler`` (:func:`_probe` has found it
    listening), closed with ``stack`` (a contextlib.ExitStack). Its workers start importing what
    the variants need now, while this process builds the bases (as ``--jobs`` workers do)."""
    stack.enter_context(_dask_quiet())
    client = stack.enter_context(_dask_client(scheduler))
    truth = any(v.truth for v in plan.variants)
    try:
        workers = list(client.scheduler_info().get("workers", {}))
    except Exception:  # no warm-up is no loss: the variants import what they need
        workers = []
    # allowed elsewhere: a warm-up whose worker is lost runs on another instead of waiting forever
    warm_ups = [client.submit(_warm_up, plan.formats, truth, workers=[w], allow_other_workers=True, pure=False)
                for w in workers]
    return DaskRun(client, scheduler, warm_ups)


class DaskRun(typing.NamedTuple):
    """A catalogue's Dask client, the scheduler's address as the user gave it, and the warm-up
    tasks sent to its workers (kept: a future let go of is a task cancelled)."""

    client: object
    address: str
    warm_ups: list


def _run_dask(todo, bases, plan, finish, dask=None, thumbnails=True, **_):
    """Variants on a Dask cluster, through ``dask`` (:func:`_start_dask`)."""
    from concurrent.futures import CancelledError

    from distributed import as_completed

    client, scheduler = dask.client, dask.address
    # a worker unpickles a task's arguments (our classes) in its event loop while its warm-up may
    # still be importing their modules in its task thread: the two imports race (KeyError in
    # importlib, the worker ends). So nothing of ours is sent before the warm-ups are done (one
    # that failed is no loss); the variants could not start any sooner
    deadline = time.monotonic() + DASK_WARM_UP_SECONDS
    for warm_up in dask.warm_ups:
        with contextlib.suppress(Exception):
            warm_up.result(timeout=max(0.0, deadline - time.monotonic()))
    # each base is a task whose spec holds it, not scattered data: when every worker holding
    # it is lost the scheduler runs that task again on a live worker, so work survives churn
    shipped = {}
    for key, base in bases.items():
        tag = _digest({"source": plan.source_digest, "base": key, "analysis": plan.analysis_options,
                       "parts": plan.parts, "step": "step" in plan.formats})[:24]
        shipped[key] = client.submit(_base_on_worker, base, key=f"sar-base-{tag}", pure=False)
    futures = {}
    # the truth-checked variants last, once this process has rebuilt their truth (cadquery
    # here, not on every worker)
    for variant in sorted(todo, key=lambda v: v.truth):
        rebuilt = rebuilt_truth(bases[variant.base_key], variant) if variant.truth else None
        future = client.submit(make_variant, shipped[variant.base_key], variant, plan.formats,
                               None, thumbnails, rebuilt, pure=False, retries=DASK_RETRIES,
                               key=f"sar-variant-{variant.digest[:24]}")
        futures[future] = variant
    made = 0
    for future in as_completed(futures, loop=client.loop):
        variant = futures[future]
        try:
            record, files = future.result()
        except (CancelledError, OSError) as error:
            if _scheduler_lost(client, scheduler, error):
                raise SchedulerError(f"lost the Dask scheduler at {scheduler} after {made} of "
                                     f"{len(todo)} variant(s) (those are kept: run again to "
                                     "make the rest)") from None
            record, files = _lost(variant, error), {}
        except Exception as error:
            record, files = _lost(variant, error), {}
        finish(variant, record, files)
        made += 1


def _scheduler_lost(client, scheduler, error):
    """Whether a variant's result did not come back because the scheduler is gone, not its worker:
    the client may not have noticed yet (its result fetch from the scheduler failed first), and
    a scheduler going down may still accept connections for a moment: both are asked for up to
    :data:`DASK_LOST_SECONDS`."""
    if "connection-lost" in str(error):
        return True
    deadline = time.monotonic() + DASK_LOST_SECONDS
    while True:
        if client.status != "running":
            return True
        try:
            _probe(scheduler)
        except SchedulerError:
            return True
        if time.monotonic() > deadline:
            return False
        time.sleep(0.1)


def _lost(variant, error):
    record = _record(variant)
    record.update(status="failed", error=f"worker failed: {type(error).__name__}: {error}".splitlines()[0],
                  error_kind="internal", seconds=None)
    return record


# ----------------------------------------------------------------------------- index page

def index_html(manifest):
    """A self-contained page with one card per variant (thumbnail, size, checks, files)."""
    unit = manifest.get("unit") or ""
    cards = []
    for v in manifest["variants"]:
        esc = html.escape
        if v["status"] in MADE:
            picture = (f'<img src="{esc(v["thumbnail"])}" alt="{esc(v["name"])}" width="320" height="240">'
                       if v.get("thumbnail") else '<div class="none">no picture</div>')
            size = " &times; ".join(f"{x:.6g}" for x in v["size"]) + (f" {esc(unit)}" if unit else "")
            checks = [f'<span class="{"ok" if v["watertight"] else "bad"}">'
                      f'{"watertight" if v["watertight"] else "not watertight"}</span>']
            if v.get("deviation_mm") is not None:
                good = v["deviation_mm"] <= tol.TRUTH_TOLERANCE_MM
                checks.append(f'<span class="{"ok" if good else "bad"}">deviation from the rebuilt '
                              f'truth {v["deviation_mm"]:.4f} mm</span>')
            if v.get("step_deviation_mm") is not None:
                good = v["step_deviation_mm"] <= tol.TRUTH_TOLERANCE_MM
                checks.append(f'<span class="{"ok" if good else "bad"}">STEP: deviation '
                              f'{v["step_deviation_mm"]:.4f} mm</span>')
            if v.get("note"):
                checks.append(f'<span class="bad">{esc(v["note"])}</span>')
            if v.get("approximate"):
                checks.append(f'<span class="bad">approximate: {esc(v["approximate"])}</span>')
            links = " ".join(f'<a href="{esc(path)}">{esc(fmt.upper())}</a>' for fmt, path in v["files"].items())
            if v.get("cutlist"):
                links += f' <a href="{esc(v["cutlist"])}">cut list</a>'
            if v.get("part_sheet"):
                links += f' <a href="{esc(v["part_sheet"])}">part sheet</a>'

            body = (f"{picture}<p class='size'>{size}</p><p>{'<br>'.join(checks)}</p><p>{links}</p>")
        else:
            body = f'<div class="none">failed</div><p class="bad">{esc(v.get("error") or "")}</p>'
        params = ", ".join(f"{esc(k)} {_num(val)}" for k, val in v["parameters"].items()) or "base size"
        cards.append(f'<div class="card"><h2>{esc(v["name"])}</h2><p class="params">{params}</p>{body}</div>')
    failed, refused = manifest["num_failed"], manifest.get("rejected") or []
    summary = (f"{manifest['num_variants']} variant(s) of {html.escape(str(manifest['source']))}"
               + (f", {failed} failed" if failed else "") + (f", {len(refused)} set(s) refused" if refused else ""))
    refusals = "".join(f"<li>{html.escape(r['error'])}</li>" for r in refused)
    refusals = f'<ul class="bad">{refusals}</ul>' if refusals else ""
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>Catalogue: {html.escape(Path(str(manifest['source'])).name)}</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em; background: #f4f4f2; color: #222; }}
.grid {{ display: flex; flex-wrap: wrap; gap: 1em; }}
.card {{ background: #fff; border-radius: 6px; padding: 0.8em; width: 330px; box-shadow: 0 1px 3px #0002; }}
.card h2 {{ font-size: 1.05em; margin: 0 0 0.3em; }}
.card img {{ display: block; background: #fff; }}
.params {{ color: #555; font-size: 0.85em; }}
.size {{ font-weight: bold; }}
.ok {{ color: #17692d; }} .bad {{ color: #a3201b; }}
.none {{ width: 320px; height: 240px; display: flex; align-items: center; justify-content: center;
  background: #eee; color: #888; }}
</style></head><body>
<h1>{summary}</h1>
{refusals}<p>Formats: {html.escape(", ".join(manifest["formats"]))}. Every variant is the base model resized
by structure-aware resizing; see manifest.json for the numbers.</p>
<div class="grid">
{chr(10).join(cards)}
</div></body></html>
"""


def _num(value):
    return f"{value:g}" if isinstance(value, float) else str(value)
