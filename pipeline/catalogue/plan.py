"""A catalogue's plan: every set checked up front and turned into a variant (its size, its base, whether
its truth is measured), before anything is built or written."""

import math
from dataclasses import dataclass, field
from pathlib import Path

from SARWorkbench.core import defaults
from ..params import SIZE_NAMES, ParameterError
from .bases import _digest, _file_digest
from .names import CATALOGUE_VERSION, DEFAULT_FORMATS, TRUTH_MODES, TRUTH_SAMPLE_SIZE
from .sets import CatalogueError, parse_formats, slugify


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
    from ..params import classify_names

    from ..build import get_family
    from ..families import FAMILIES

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
    from ..openscad import format_value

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
