"""The base models a catalogue resizes: a family built once per form, or the model file, analysed once."""

import hashlib
import json
import tempfile
from dataclasses import dataclass, field
from pathlib import Path


def _digest(data):
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()


def _file_digest(path):
    h = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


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
        from ..build import build, export, get_family, tessellate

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
