"""A catalogue's run: what is made and what resumes, its temporaries, the manifest after every variant."""

import contextlib
import hashlib
import json
import re
import tempfile
import time
from pathlib import Path

from .bases import _file_digest, prepare_bases
from .cluster import _probe, _run_dask, _start_dask
from .index import index_html
from .names import DEFAULT_FORMATS, INDEX_NAME, MADE, MANIFEST_NAME, RECORD_NAME, TRUTH_SAMPLE_SIZE
from .plan import plan_catalogue
from .pool import _run_here, _run_pool, _start_pool, _stop_workers, available_cores
from .sets import CatalogueError, slugify
from .variant import _record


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

    from SARWorkbench.io import limits
    from SARWorkbench.io.atomic import HOST_TAG, writer_is_gone, remove_stale_temps

    out_dir = Path(out_dir)
    made_out_dir = not out_dir.exists()
    root = out_dir / SCRATCH_FOLDER
    with contextlib.suppress(OSError):
        for entry in os.scandir(root):
            match = _RUN_FOLDER.match(entry.name)
            if match is None or not entry.is_dir(follow_symlinks=False):
                continue
            pid = int(match["pid"])
            gone = match["host"] == HOST_TAG and pid != os.getpid() and writer_is_gone(pid)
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
    # same inputs are not enough: "y/1" and "y-1" share a folder name, and one set's folder
    # may hold the other's variant from a run that listed them the other way round
    if (record.get("status") not in MADE or record.get("parameter_hash") != variant.digest
            or record.get("name") != variant.name):
        return None
    outputs = record.get("outputs") or {}
    if not outputs:
        return None
    for name, digest in outputs.items():
        target = out_dir / name
        if not target.is_file() or _file_digest(target) != digest:
            return None
    return record
