"""A catalogue's names: the files it writes, the formats it makes, the statuses of its variants,
the version of what a variant's files contain."""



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


#: A variant's status: made as its set asks, made without design options the model lacks, or not.
MADE = ("ok", "approximate")
