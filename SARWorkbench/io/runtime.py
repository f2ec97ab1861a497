"""Run-time resizing: a GLB that carries its own analysis, for web and game-engine configurators.

The paper's processing phase runs "at run-time": a configurator stores one mesh per form and
resizes it on the customer's screen. :func:`export_runtime` writes such a mesh as a GLB:

- node transforms baked into the vertices (every node is the identity), so the file's space is
  the analysis space;
- ``scenes[0].extras.sar``, the *recipe* (:func:`build_recipe`): per axis its extent, its
  ``min_extent`` and the runs that take a growth ``[lo, hi, share]`` (plus, where they differ,
  those of a shrink and of a deep shrink's second stage), which is all a run time needs;
- for each primitive with UVs, ``_SAR_UVSHARE_X/Y/Z`` (VEC2 float): the change of (u, v) per unit
  of growth along each axis, as the texture correction computes it
  (:func:`SARWorkbench.core.uv.uv_shares`), and ``_SAR_UVSHARE_X_SHRINK`` / ``_X_DEEP`` (and for
  y, z) where an axis shrinks on other runs or in two stages;
- where the analysis moves small separate parts rigidly or ran in a natural frame,
  ``_SAR_SAMPLE`` (VEC3 float): the coordinate, in the analysis frame, at which each vertex
  evaluates the map (a rigid part's vertices all take their anchor point's, so the part
  translates without deforming).

``web/sar-runtime.js`` reads the same file and reproduces :func:`SARWorkbench.core.resize`
within float32 precision. Everything here is plain numpy plus trimesh for the scene export; the
GLB container is :mod:`.glb`'s.
"""

import math

import numpy as np

from .. import __version__
from ..core import AXES, ResizeError
from ..core import uv as core_uv
from ..core.defaults import UV_LAMBDA, UV_MODE
from ..core.dimensions import dimension_axis, dimension_limits
from . import writing
from .glb import ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, Appender, read_accessor, read_glb, write_glb

#: Version of the ``extras.sar`` recipe this module writes and ``sar-runtime.js`` reads.
#: 2: a share per run (slopes may differ between runs), shrink and deep-shrink shares; a
#: version 1 recipe (shares in proportion to length) reads as version 2.
RECIPE_VERSION = 2

#: Names of the custom vertex attributes (application-specific semantics start with "_"): the
#: UV share of each axis and direction ("grow" has no suffix).
def uv_share_attribute(axis, direction):
    return f"_SAR_UVSHARE_{axis.upper()}" + ("" if direction == "grow" else f"_{direction.upper()}")


UV_SHARE_ATTRIBUTES = tuple(uv_share_attribute(a, "grow") for a in AXES)
SAMPLE_ATTRIBUTE = "_SAR_SAMPLE"

UV_MODES = ("gradient", "paper", "off")



class RuntimeExportError(ResizeError):
    """A model (or file) the run-time format cannot represent faithfully (bad input: exit 2)."""


# ---------------------------------------------------------------------------------------------
# the recipe


def build_recipe(analysis, up="z", unit=None, uv=None, has_sample=False):
    """The ``extras.sar`` object for an analysis.

    Parameters
    ----------
    analysis : Analysis
    up : "y" or "z"
        The file's up axis: tells a configurator which axis is height.
    unit : str or None
        The file's unit when it states one (added field; the GLB convention of metres is not
        applied: sizes are in the analysed file's unit).
    uv : dict or None
        ``{"mode": ..., "lambda": ..., "attributes": {"x": {"grow": name, ...}, ...}}`` of the
        texture correction the UV shares came from and the attributes that hold them.
    has_sample : bool
        Whether the primitives carry ``_SAR_SAMPLE`` (rigid parts).

    Returns
    -------
    dict
        JSON-ready: ``{"version": 2, "up": up, "axes": {"x": {"lo", "hi", "min_extent",
        "slabs": [[lo, hi, share], ...]}, ...}}`` with the runs that take a growth (shares sum to
        1; inside a run the slope is 1 + delta * share / length), plus, where a shrink goes
        elsewhere, ``shrink`` (its runs the same way), and for a shrink in two stages
        ``deep_from`` (the size change, < 0, where the second stage starts) and ``deep`` (its
        runs); the added fields ``max_extent`` (only where a fold limit exists), ``strategy``,
        and at the top ``frame`` (rows of the analysis frame, only when it is not the file's
        own x, y, z), ``sample``, ``uv``, ``unit`` and ``dimensions`` (the named dimensions,
        :func:`recipe_dimensions`).
    """
    if up not in ("y", "z"):
        raise ResizeError(f"up must be 'y' or 'z', got {up!r}")
    axes = {}
    for axis in analysis.axes:
        entry = {"lo": float(axis.lo), "hi": float(axis.hi), "min_extent": float(axis.min_extent),
                 **_runs_entry(axis), "strategy": axis.strategy}
        if math.isfinite(axis.max_extent):
            entry["max_extent"] = float(axis.max_extent)
        axes[axis.name] = entry
    recipe = {"version": RECIPE_VERSION, "up": up, "axes": axes}
    if analysis.frame is not None:
        recipe["frame"] = np.asarray(analysis.frame, dtype=np.float64).tolist()
    if has_sample:
        recipe["sample"] = SAMPLE_ATTRIBUTE
    if uv is not None:
        recipe["uv"] = dict(uv)
    if unit:
        recipe["unit"] = unit
    dimensions = recipe_dimensions(analysis)
    if dimensions:
        recipe["dimensions"] = dimensions
    return recipe


def recipe_dimensions(analysis):
    """The named dimensions a run time can set: ``[{"name", "axis", "ranges", "length",
    "min_length", "max_length" (only where finite), "slabs", "shrink", "deep_from", "deep"}]``,
    the runs of each dimension's own analysed axis in the form of an axis' (its shares lie
    inside its ranges; :mod:`SARWorkbench.core.dimensions`). A dimension whose runs would move
    parts rigidly at sample points of their own is left out (the file carries one set)."""
    out = []
    for dimension in analysis.dimensions:
        axis = dimension_axis(analysis, dimension)
        if not axis.can_resize or (axis.rigid_vertices is not None and len(axis.rigid_vertices)):
            continue
        low, high = dimension_limits(analysis, dimension)
        entry = {"name": dimension.name, "axis": AXES[dimension.axis],
                 "ranges": [[float(a), float(b)] for a, b in dimension.ranges],
                 "length": float(dimension.length), "min_length": float(low)}
        if math.isfinite(high):
            entry["max_length"] = float(high)
        entry.update(_runs_entry(axis))
        out.append(entry)
    return out


def _runs_entry(axis):
    """An axis' runs as the recipe holds them: ``slabs`` (growing), ``shrink`` where it differs,
    ``deep_from`` and ``deep`` for a shrink in two stages."""
    def runs(direction):
        return [[float(s.lo), float(s.hi), float(s.share(direction))]
                for s in axis.slabs if s.active and s.share(direction) > 0]

    entry = {"slabs": runs("grow")}
    if runs("shrink") != entry["slabs"]:
        entry["shrink"] = runs("shrink")
    if axis.deep_from is not None:
        entry["deep_from"] = float(axis.deep_from)
        entry["deep"] = runs("deep")
    return entry


def sample_coordinates(analysis):
    """Where each vertex evaluates the map, in the analysis frame; None when that is simply
    the file's own coordinates (no rigid parts, no natural frame).

    Returns
    -------
    (n, 3) float64 or None
        :meth:`SARWorkbench.core.Analysis.sample_points`: the vertex's own frame coordinates,
        except that vertices of rigid parts take their part's sample point. With a natural frame
        the frame coordinates are stored too, computed as the analysis computed them, so a vertex
        on a slab end is found on it (the run time matches float32 roundings of slab ends).
    """
    rigid = [a for a in analysis.axes if a.rigid_vertices is not None and len(a.rigid_vertices)]
    if not rigid and analysis.frame is None:
        return None
    return np.array(analysis.sample_points(), dtype=np.float64)


# ---------------------------------------------------------------------------------------------
# the export


def uv_share_directions(analysis):
    """Per axis, the directions whose UV shares a run time needs: "grow" always, "shrink" where
    an axis shrinks on other runs than it grows, "deep" where it shrinks in two stages."""
    out = []
    for axis in analysis.axes:
        directions = ["grow"]
        if any(abs(s.shrink_share - s.ratio) > 0 for s in axis.slabs):
            directions.append("shrink")
        if axis.deep_from is not None:
            directions.append("deep")
        out.append(directions)
    return out


def export_runtime(asset, analysis, up="z", uv=UV_MODE, uv_lambda=UV_LAMBDA):
    """A GLB that carries its own analysis (see the module docstring).

    Parameters
    ----------
    asset : Asset
        The loaded file (:func:`SARWorkbench.io.load`).
    analysis : Analysis
        Of ``asset.mesh``.
    up : "y" or "z"
    uv : "gradient", "paper" or "off"
        The texture correction whose UV shares are stored; "off" stores none.
    uv_lambda : float

    Returns
    -------
    bytes
        The GLB.
    layout : list of dict
        Per part: ``name``, ``mesh`` and ``primitive`` (its place in the GLB), ``vertices``
        (its slice of ``asset.mesh``), ``textured`` (it has UVs) and ``uv_shares`` (it carries
        the ``_SAR_UVSHARE_*`` attributes), for callers that compare against the engine.

    Raises
    ------
    RuntimeExportError
        When the scene export would not hold each part as one primitive in the combined mesh's
        vertex order with identity transforms, so the run time could not match the engine.
    """
    if uv not in UV_MODES:
        raise ResizeError(f"unknown uv mode {uv!r}; use {', '.join(UV_MODES)}")
    if analysis.mesh.num_vertices != asset.mesh.num_vertices:
        raise ResizeError("the analysis is not of this asset's mesh (vertex count differs)")
    mesh = asset.mesh
    scene = writing.scene_with(asset, mesh, bake=True)
    writing.dielectric_materials(scene)
    try:
        data = scene.export(file_type="glb")
    except Exception as error:  # trimesh raises anything from KeyError to struct.error
        raise RuntimeExportError(f"cannot write the scene as GLB: {error}") from None
    tree, binary = read_glb(data)

    parts = asset.parts or [None]
    layout = _layout(tree, parts, mesh.num_vertices)
    _check_layout(tree, binary, layout, mesh)

    for entry in layout:
        entry["textured"] = "TEXCOORD_0" in _primitive(tree, entry)["attributes"]
    wants_shares = uv != "off" and mesh.uvs is not None and any(e["textured"] for e in layout)
    shares = core_uv.uv_shares(mesh, analysis, uv, uv_lambda) if wants_shares else None
    directions = uv_share_directions(analysis)
    sample = sample_coordinates(analysis)

    _set_targets(tree)
    appender = Appender(tree, binary)
    for entry in layout:
        primitive = _primitive(tree, entry)
        rows = entry["vertices"]
        entry["uv_shares"] = shares is not None and entry["textured"]
        if entry["uv_shares"]:
            part = shares[rows].copy()
            part[..., 1] *= -1.0  # glTF's v runs down the image: v_gltf = 1 - v
            for i, axis in enumerate(AXES):
                for direction in directions[i]:
                    k = core_uv.DIRECTIONS.index(direction)
                    primitive["attributes"][uv_share_attribute(axis, direction)] = appender.add(
                        part[:, i, k, :], "VEC2")
        if sample is not None:
            primitive["attributes"][SAMPLE_ATTRIBUTE] = appender.add(sample[rows], "VEC3")
    binary = appender.finish()

    uv_info = None
    if shares is not None:
        uv_info = {"mode": uv, "lambda": float(uv_lambda),
                   "attributes": {axis: {d: uv_share_attribute(axis, d) for d in directions[i]}
                                  for i, axis in enumerate(AXES)}}
    recipe = build_recipe(analysis, up=up, unit=asset.unit, uv=uv_info, has_sample=sample is not None)
    recipe["generator"] = f"SARWorkbench {__version__}"
    tree.setdefault("asset", {"version": "2.0"})["generator"] = recipe["generator"]
    scenes = tree.setdefault("scenes", [{"nodes": []}])
    scenes[0].setdefault("extras", {})["sar"] = recipe
    tree.setdefault("scene", 0)
    return write_glb(tree, binary), layout


def _layout(tree, parts, num_vertices):
    """Which glTF mesh and primitive holds each part, found through the node names."""
    by_name = {}
    for node in tree.get("nodes", []):
        if "mesh" in node:
            by_name.setdefault(node.get("name"), node["mesh"])
    layout = []
    for part in parts:
        name = None if part is None else part.name
        rows = slice(0, num_vertices) if part is None else part.vertices
        if part is None and len(tree.get("meshes", [])) == 1:
            index = 0
        elif name in by_name:
            index = by_name[name]
        else:
            raise RuntimeExportError(f"the GLB export lost part {name!r}: no node carries its mesh")
        if len(tree["meshes"][index]["primitives"]) != 1:
            raise RuntimeExportError(f"part {name!r} was written as several primitives; the run time "
                                     "needs one primitive per part")
        layout.append({"name": name, "mesh": index, "primitive": 0, "vertices": rows})
    return layout


def _set_targets(tree):
    """Mark the buffer views of vertex and index data as such (the validator asks for it)."""
    views, accessors = tree.get("bufferViews", []), tree.get("accessors", [])
    for mesh in tree.get("meshes", []):
        for primitive in mesh["primitives"]:
            uses = [(a, ARRAY_BUFFER) for a in primitive["attributes"].values()]
            if "indices" in primitive:
                uses.append((primitive["indices"], ELEMENT_ARRAY_BUFFER))
            for accessor, target in uses:
                view = accessors[accessor].get("bufferView")
                if view is not None:
                    views[view].setdefault("target", target)


def _primitive(tree, entry):
    return tree["meshes"][entry["mesh"]]["primitives"][entry["primitive"]]


def _check_layout(tree, binary, layout, mesh):
    """Refuse files whose space or vertex order would differ from the analysed mesh."""
    identity = np.eye(4).ravel(order="F").tolist()
    for node in tree.get("nodes", []):
        matrix = node.get("matrix")
        moved = (matrix is not None and not np.allclose(matrix, identity)) or \
            any(not np.allclose(node[k], d) for k, d in
                (("translation", [0, 0, 0]), ("rotation", [0, 0, 0, 1]), ("scale", [1, 1, 1])) if k in node)
        if moved:
            raise RuntimeExportError(f"node {node.get('name')!r} kept a transform; the run time needs "
                                     "every node baked to the identity")
    for entry in layout:
        primitive = _primitive(tree, entry)
        if primitive.get("mode", 4) != 4:
            raise RuntimeExportError(f"part {entry['name']!r} is not a triangle list")
        positions = read_accessor(tree, binary, primitive["attributes"]["POSITION"])
        expected = np.asarray(mesh.vertices[entry["vertices"]], dtype=np.float32)
        if positions.shape != expected.shape or not np.array_equal(positions, expected):
            raise RuntimeExportError(f"part {entry['name']!r} was written with other vertices or "
                                     "another vertex order than it was analysed with")
