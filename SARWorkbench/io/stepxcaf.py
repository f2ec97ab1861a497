"""STEP with its product structure: each solid a named product with its colour and material
(OCC's XCAF, through cadquery's assembly), read and written so that names, colours and
materials survive a resize and ``sar parts``.

Runs where cadquery (and its OCP) is installed: the command line and the catalogue. FreeCAD's
own Python has neither; there a STEP is written as one shape.
"""

import numpy as np

from ..core.components import connected_components
from .scratch import written_bytes
from .step import _fingerprint, read_step_solids
from .topology import welded

#: Two solids are the same solid read twice when their volumes and centres of mass agree to
#: this share of the volume, and of the box's diagonal: two OCC versions (FreeCAD's, cadquery's)
#: compute them to ~1e-10; a resize moves a part by millimetres.
SAME_SOLID = 1e-7


def available():
    """True when cadquery (OCC's XCAF) can be imported here."""
    try:
        import cadquery  # noqa: F401
    except ImportError:
        return False
    return True


def fingerprint(volume, centre):
    """(4,) float: a solid's volume and centre of mass, to match it across readers."""
    return np.array([float(volume), *(float(c) for c in centre)])


def read_products(path):
    """The named solids of a STEP's product structure, with their colours and materials.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    list of (name, rgba or None, material, fingerprint)
        rgba a tuple of 4 floats in 0..1; material its name ("" when none); fingerprint as
        :func:`fingerprint` (mm). Empty when the file has no product structure, or cadquery is
        not here.
    """
    if not available():
        return []
    import cadquery as cq

    try:
        assembly = cq.Assembly.importStep(str(path))
    except Exception:  # no product structure, or a reader that refuses it: nothing to keep
        return []
    out = []
    for name, child in assembly.traverse():
        if child.obj is None or not hasattr(child.obj, "Solids"):
            continue
        color = tuple(child.color.toTuple()) if child.color is not None else None
        material = getattr(getattr(child, "material", None), "name", None) or ""
        for solid in child.obj.Solids():
            placed = solid.moved(child.loc) if child.loc is not None else solid
            out.append((name, color, material, fingerprint(placed.Volume(), placed.Center())))
    return out


def match_products(products, keys, diagonal):
    """The product of each solid, by its fingerprint.

    Parameters
    ----------
    products : list of (name, rgba, material, fingerprint)
        From :func:`read_products`.
    keys : (k, 4) float
        The solids' fingerprints, in the order they are written.
    diagonal : float
        The shape's box diagonal (mm), the scale of the centres.

    Returns
    -------
    list of (name, rgba, material) or None
        None when a solid matches no product (its names are then not known).
    """
    if not products:
        return None
    out = []
    for key in np.asarray(keys, dtype=np.float64).reshape(-1, 4):
        scale = np.array([abs(key[0]), diagonal, diagonal, diagonal]) * SAME_SOLID + SAME_SOLID
        found = [(n, c, m) for n, c, m, f in products if np.all(np.abs(f - key) <= scale)]
        if not found:
            return None
        out.append(found[0])
    return out


def step_bytes(parts, assembly_name=None):
    """Solids as the bytes of a STEP file with a product per solid, named, coloured and with
    its material.

    Parameters
    ----------
    parts : list of (name, rgba or None, material, OCP TopoDS_Shape)
        In mm; colours as 0..1 (r, g, b) or (r, g, b, a); material "" for none. A name given
        twice is told apart ("door", "door 2"): an assembly's products are told apart by name.
    assembly_name : str, optional
        The root product holding them (a part's own name for one part): cadquery's reader,
        and so :func:`read_products`, wants the root.

    Returns
    -------
    bytes
    """
    import cadquery as cq

    assembly = cq.Assembly(name=assembly_name or (f"{parts[0][0]} (part)" if len(parts) == 1 else "assembly"))
    for name, color, material, shape in _unique_names(parts):
        assembly.add(cq.Shape.cast(shape), name=name,
                     color=None if color is None else cq.Color(*[float(c) for c in color]),
                     **({"material": cq.Material(str(material))} if material else {}))
    return written_bytes(lambda path: assembly.export(path, exportType="STEP"), "assembly.step",
                         prefix="sar-step-")


def _unique_names(parts):
    """Product names told apart where two parts share one: "door", "door 2"."""
    seen, out = {}, []
    for name, *rest in parts:
        seen[name] = seen.get(name, 0) + 1
        out.append((name if seen[name] == 1 else f"{name} {seen[name]}", *rest))
    return out


def part_meshes(path, vertices, faces):
    """A STEP's tessellation split into its solids, each with its product's name, colour and
    material: what a mesh output writes as one object per part.

    Parameters
    ----------
    path : str or Path
        The STEP file the mesh was read from (:func:`SARWorkbench.io.step.load_step`).
    vertices : (n, 3) float
        Its tessellation's vertices (moved by a resize, converted to the output's frame).
    faces : (m, 3) int

    Returns
    -------
    list of dict or None
        ``name``, ``vertices``, ``faces``, ``color`` ((4,) uint8 or None), ``material_name``,
        in the file's order; None when the solids cannot be told apart (no product
        structure, a solid in several pieces, or cadquery is not here).
    """
    products = read_products(path)
    if not products:
        return None
    solids = read_step_solids(path)
    keys = [_fingerprint(shape) for _, _, shape in solids]
    diagonal = float(np.linalg.norm(np.ptp(np.array(keys)[:, 1:], axis=0))) or 1.0
    matched = match_products(products, keys, diagonal)
    points, welded_faces, _ = welded(vertices, faces)
    labels = connected_components(welded_faces, len(points))
    face_label = labels[welded_faces[:, 0]]
    _, first = np.unique(face_label, return_index=True)
    order = face_label[np.sort(first)]  # components in the order of their first triangle
    if matched is None or len(order) != len(solids):
        return None
    out = []
    faces = np.asarray(faces, dtype=np.int64)
    for label, (name, color, material) in zip(order, matched):
        own = faces[face_label == label]
        used = np.unique(own)
        renumber = np.full(len(vertices), -1, dtype=np.int64)
        renumber[used] = np.arange(len(used))
        rgba = None if color is None else np.round(np.clip(color, 0, 1) * 255).astype(np.uint8)
        out.append({"name": name, "vertices": np.asarray(vertices, dtype=np.float64)[used], "faces": renumber[own],
                    "color": rgba, "material_name": material or None})
    return out
