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


def obj_writer(parts, mtl_name=None, header="SARWorkbench"):
    """The OBJ file as a function that writes it, and the files it refers to.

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
    write : callable
        ``write(stream)`` writes the OBJ's bytes to a binary stream, :data:`ROWS` lines at a
        time (the text of a large model is never held whole).
    extras : dict of str to bytes
        The MTL file and the texture images it names, by file name.
    """
    materials, mtl_chunks, extras = {}, [], {}
    names = []
    for part in parts:  # the materials first: the MTL is written before the OBJ
        material = part.get("material") if mtl_name else None
        names.append(None if material is None else _material_name(material, materials, mtl_chunks, extras))
    if mtl_chunks:
        extras[mtl_name] = ("\n".join(mtl_chunks) + "\n").encode()

    def write(stream):
        stream.write(f"# {header}\n".encode())
        if mtl_name:
            stream.write(f"mtllib {mtl_name}\n".encode())
        v_count = vt_count = 0
        for part, material_name in zip(parts, names):
            vertices = np.asarray(part["vertices"], dtype=np.float64)
            faces = np.asarray(part["faces"], dtype=np.int64)
            uv = part.get("uv")
            stream.write(f"o {_clean_name(part['name'])}\n".encode())
            if material_name is not None:
                stream.write(f"usemtl {material_name}\n".encode())
            _write_rows(stream, "v" + f" %.{DIGITS}g" * 3, vertices)
            if uv is not None:
                _write_rows(stream, "vt" + f" %.{DIGITS}g" * 2, np.asarray(uv, dtype=np.float64))
                # corner by corner: position/texture index
                _write_rows(stream, "f" + " %d/%d" * 3, faces, lambda f: np.stack(
                    [f + 1 + v_count, f + 1 + vt_count], axis=2))
                vt_count += len(uv)
            else:
                _write_rows(stream, "f %d %d %d", faces, lambda f: f + 1 + v_count)
            v_count += len(vertices)

    return write, extras


#: The colour of a part that has no material (RGBA, 0-255): a light grey.
DEFAULT_COLOUR = (200, 200, 200, 255)


class PlainColour:
    """An MTL material of one diffuse colour, written as trimesh's ``SimpleMaterial`` writes one
    made with only a name and a diffuse colour (ambient and specular 0.4, Ns 1): the material a
    part without one gets, for a one-part mesh written without a trimesh scene."""

    def __init__(self, name, diffuse=DEFAULT_COLOUR):
        self.name, self.diffuse = name, tuple(int(c) for c in diffuse)

    def to_obj(self, name=None):
        """``({mtl file name: bytes}, material name)``, as ``SimpleMaterial.to_obj`` returns."""
        name = name or self.name
        kd = [c / 255.0 for c in self.diffuse[:3]]
        mtl = [f"newmtl {name}", "Ka {:0.8f} {:0.8f} {:0.8f}".format(0.4, 0.4, 0.4),
               "Kd {:0.8f} {:0.8f} {:0.8f}".format(*kd), "Ks {:0.8f} {:0.8f} {:0.8f}".format(0.4, 0.4, 0.4),
               f"Ns {1.0:0.8f}"]
        return {f"{name}.mtl": "\n".join(mtl).encode("utf-8")}, name


#: Lines formatted at a time: the Python numbers of one block are a few megabytes.
ROWS = 1 << 16


def _write_rows(stream, line, array, transform=None):
    """One printf pattern per row of array, a block of rows at a time (``transform`` turns a
    block into the numbers the pattern takes)."""
    for start in range(0, len(array), ROWS):
        block = array[start: start + ROWS]
        stream.write((_format(line, block if transform is None else transform(block)) + "\n").encode())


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
