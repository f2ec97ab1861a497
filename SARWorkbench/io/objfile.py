"""Wavefront OBJ written with indices that are right for any mix of parts.

trimesh's scene export numbers ``vt`` lines with the ``v`` counter, so once an untextured part
comes before a textured one the faces point past the written ``vt`` lines or at another part's;
it also drops the material of untextured parts. Here every part is an ``o`` object with its own
``usemtl``, positions and texture coordinates are counted separately, and the materials and
their images come from trimesh's MTL export.
"""

import numpy as np

#: Significant digits of coordinates: below a nanometre on a 10 m model in mm.
DIGITS = 12


def obj_text(parts, mtl_name=None, header="SARWorkbench"):
    """The OBJ text and the files it refers to.

    Parameters
    ----------
    parts : list of dict
        Each with ``name`` (str), ``vertices`` ((n, 3) float), ``faces`` ((m, 3) int), ``uv``
        ((n, 2) float or None) and ``material`` (a trimesh material or None).
    mtl_name : str or None
        The MTL file's name (written beside the OBJ); None writes no materials.
    header : str
        The first comment line.

    Returns
    -------
    text : str
    extras : dict of str to bytes
        The MTL file and the texture images it names, by file name.
    """
    lines = [f"# {header}"]
    if mtl_name:
        lines.append(f"mtllib {mtl_name}")
    materials, mtl_chunks, extras = {}, [], {}
    v_count = vt_count = 0
    for part in parts:
        vertices = np.asarray(part["vertices"], dtype=np.float64)
        faces = np.asarray(part["faces"], dtype=np.int64)
        uv = part.get("uv")
        lines.append(f"o {_clean_name(part['name'])}")
        material = part.get("material") if mtl_name else None
        if material is not None:
            name = _material_name(material, materials, mtl_chunks, extras)
            lines.append(f"usemtl {name}")
        lines.append(_rows("v", vertices))
        if uv is not None:
            lines.append(_rows("vt", np.asarray(uv, dtype=np.float64)))
            # corner by corner: position/texture index
            lines.append(_format("f" + " %d/%d" * 3, np.stack([faces + 1 + v_count, faces + 1 + vt_count], axis=2)))
            vt_count += len(uv)
        else:
            lines.append(_format("f %d %d %d", faces + 1 + v_count))
        v_count += len(vertices)
    if mtl_chunks:
        extras[mtl_name] = ("\n".join(mtl_chunks) + "\n").encode()
    return "\n".join(line for line in lines if line) + "\n", extras


def _rows(tag, array):
    return _format(tag + f" %.{DIGITS}g" * array.shape[1], array)


def _format(line, array):
    """Lines of one printf pattern, one per row of array (one % over the whole array: the
    formatting loop runs in C, three times faster than a Python loop over rows)."""
    if not len(array):
        return ""
    return ((line + "\n") * len(array) % tuple(array.ravel().tolist()))[:-1]


def _clean_name(name):
    # an OBJ name runs to the end of its line
    text = " ".join(str(name).split())
    return text or "part"


def _material_name(material, materials, mtl_chunks, extras):
    """The MTL name of a material, adding its MTL block and images the first time it is seen."""
    simple = material.to_simple() if hasattr(material, "to_simple") else material
    key = id(material)
    if key in materials:
        return materials[key]
    taken = set(materials.values())
    base = _clean_name(getattr(simple, "name", None) or "material").replace(" ", "_")
    name, k = base, 1
    while name in taken:
        name, k = f"{base}_{k}", k + 1
    data, written_name = simple.to_obj(name=name)
    for file_name, blob in data.items():
        if file_name.lower().endswith(".mtl"):
            mtl_chunks.append(blob.decode() if isinstance(blob, bytes) else str(blob))
        elif file_name not in extras:
            extras[file_name] = blob
    materials[key] = written_name
    return written_name
