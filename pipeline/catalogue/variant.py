"""One variant: the base resized to its size, checked, measured against its truth, drawn, and its files
(made in this process, a worker or on a cluster; the parent writes them)."""

import hashlib
import tempfile
import time
from pathlib import Path

from SARWorkbench.io.names import size_names
from SARWorkbench.io.units import unit_label
from .. import tol
from .names import MADE, MESH_OUTPUTS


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
                                frame="natural" if base.analysis.frame is not None else None,
                                patterns=options.get("patterns", "regular"))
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
        from ..build import get_family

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
    from ..build import build, tessellate

    try:
        return tessellate(build(base.family, variant.values))
    except Exception as error:  # reported on the variant, as when its worker rebuilds it
        return error


def _make(base, variant, formats, truth, thumbnail, record, rebuilt=None):
    import numpy as np

    from SARWorkbench.ops.resize import resized_mesh
    from SARWorkbench.ops.watertight import check_mesh

    # a size its mesh files (and manifold3d's check, in 32-bit floats too) cannot hold is
    # unreachable: refused before anything is checked, drawn or written
    mesh = resized_mesh(base.mesh, base.analysis, variant.size, [f for f in formats if f in MESH_OUTPUTS] or ["stl"],
                        base.unit, base.up, anchor="min")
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
        from ..thumbnails import thumbnail_png

        name = f"{folder}/{variant.slug}.png"
        files[name] = thumbnail_png(mesh, base.asset, base.up, base.bounds)
        record["thumbnail"] = name
    if truth and base.family is not None:
        from ..truth import hausdorff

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


def _lost(variant, error):
    record = _record(variant)
    record.update(status="failed", error=f"worker failed: {type(error).__name__}: {error}".splitlines()[0],
                  error_kind="internal", seconds=None)
    return record
