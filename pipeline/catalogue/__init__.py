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

The package, by concern: :mod:`.sets` (parameter sets, formats, folder names), :mod:`.plan` (every
set checked up front), :mod:`.bases` (the models resized), :mod:`.variant` (one variant made),
:mod:`.run` (resume, temporaries, the manifest), :mod:`.pool` and :mod:`.cluster` (where variants
are made), :mod:`.index` (the page), :mod:`.names` (the files, formats and statuses).
"""

from .bases import prepare_bases
from .cluster import SchedulerError
from .index import index_html
from .names import CATALOGUE_VERSION, DEFAULT_FORMATS, INDEX_NAME, MADE, MANIFEST_NAME, RECORD_NAME, TRUTH_SAMPLE_SIZE
from .plan import plan_catalogue
from .pool import WorkerLost, available_cores
from .run import run_catalogue
from .sets import CatalogueError, parse_formats, read_parameter_sets, slugify
from .variant import make_variant, rebuilt_truth

__all__ = ["CATALOGUE_VERSION", "CatalogueError", "DEFAULT_FORMATS", "INDEX_NAME", "MADE", "MANIFEST_NAME",
           "RECORD_NAME", "SchedulerError", "TRUTH_SAMPLE_SIZE", "WorkerLost", "available_cores",
           "index_html", "make_variant", "parse_formats", "plan_catalogue", "prepare_bases",
           "read_parameter_sets", "rebuilt_truth", "run_catalogue", "slugify"]
