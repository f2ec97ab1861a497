"""Bounds of the file layer, each with its reason: what is read, how much, and what a format can
hold. Sizes in bytes; lengths relative where said.

Hostile or broken input must cost a bounded amount of work and memory before it is refused.
"""

#: A file an input refers to (an OBJ's MTL, a texture image, a glTF buffer) is read only up to
#: this size. The largest textures in use (16k x 16k RGBA PNG) are about 1 GiB; anything beyond is
#: not a furniture asset, and reading it would take the machine's memory.
MAX_REFERENCED_BYTES = 1 << 30

#: An MTL file is text with a few lines per material; even a scene with 100 000 materials stays
#: under 64 MiB. A larger "MTL" is not one (a disk image, /dev/zero behind a link).
MAX_MTL_BYTES = 64 << 20

#: A 3MF member (a zip entry) is unpacked only when its declared and its actual size stay under
#: both bounds: an absolute one (a 1 GiB model part holds some 20 million triangles, more than the
#: engine is meant for) and one relative to the file (deflate packs 3MF's XML meshes 3 to 10-fold;
#: a member 200 times larger than the whole file is a zip bomb, not a mesh). Files under
#: MIN_ZIP_BOUND_BYTES / ZIP_RATIO get that absolute floor instead, so small legitimate files with
#: repetitive XML are never refused.
MAX_ZIP_MEMBER_BYTES = 1 << 30
ZIP_RATIO = 200
MIN_ZIP_BOUND_BYTES = 64 << 20

#: A STEP file (ISO 10303-21) starts with this keyword, possibly after a byte-order mark and
#: white space; the standard allows nothing else before it. Checked before OCC parses a byte.
STEP_MAGIC = b"ISO-10303-21;"

#: How far into a file the STEP keyword and its HEADER section are looked for.
STEP_HEADER_BYTES = 4096

#: Mesh formats store 32-bit floats (STL, GLB, 3MF readers, PLY as trimesh writes it), and every
#: mesh output is held to that: a size is refused when, in 32-bit floats, the output's
#: coordinates would move by more than this share of the model's largest extent (features lose
#: their shape) ...
FLOAT32_FEATURE = 1e-5

#: ... or a resized extent would come out more than this share away from the size asked (a size
#: so small beside the coordinates that it collapses, or one that overflows).
FLOAT32_EXTENT = 1e-4

#: A temporary file recorded in a writer's marker (see :mod:`.atomic`) whose writer is gone is
#: removed on the next write into its folder; a marker older than this is cleared whoever wrote
#: it (a writer on another machine, or a process id reused since): no write of ours takes a day.
STALE_TEMP_SECONDS = 24 * 3600

#: Temporary names keep at most this many characters of the final name: a file name may be 255
#: bytes, and the temporary adds about 30 to it.
TEMP_NAME_CHARS = 100

#: The longest file name (bytes) that Linux, macOS and Windows file systems take: a longer output
#: name is refused before anything is written.
MAX_NAME_BYTES = 255

#: A writer's marker lists its temporaries in a folder, a line each (a variant writes a handful):
#: a "marker" larger than this is not one of ours and is not read.
MAX_MARKER_BYTES = 1 << 20

#: A STEP file's parameters nest a few levels (a B-spline's control points are a list of lists
#: inside an entity inside a complex entity); OCC's parser recurses per level and overflowed its
#: stack at 200 000. Deeper nesting is refused before it parses.
MAX_STEP_NESTING = 64

#: Chains of references in a STEP file (a product to its shape, its solid, shell, faces, loops,
#: edges, curves, points) are a few dozen long; OCC's transfer recurses along them. Longer
#: chains, and cycles, are refused.
MAX_STEP_REFERENCE_DEPTH = 10_000

#: A double holds magnitudes up to 1.8e308 (and down to 4.9e-324); a STEP number with an
#: exponent beyond these is no coordinate.
MAX_STEP_EXPONENT = 324

#: The nesting of a STEP file's parentheses is counted this many bytes at a time.
STEP_SCAN_BYTES = 16 << 20

#: A STEP file is read in a child process first (a crash of OCC there is one line here); a read
#: that takes longer than this is refused. Furniture reads in seconds; OCC's reader itself
#: never stopped on a file with a NAN coordinate.
STEP_READ_SECONDS = 300

#: A texture image is decoded only up to this many pixels (8192 x 8192, some 270 MB as RGBA):
#: an image's bytes can be few (a 532 KB PNG of 16000 x 11000 pixels decoded to 5.3 GB), so the
#: pixels its header states are checked before anything decodes it. Larger ones are skipped with
#: a warning, as unreadable textures are; geometry and UVs are still resized.
MAX_TEXTURE_PIXELS = 8192 * 8192

#: Warnings of one kind about one file (textures an MTL names that are missing) are named up to
#: this many, then counted in one line: an MTL of 200 000 map_Kd lines printed 200 000 warnings.
MAX_WARNINGS_A_KIND = 10
