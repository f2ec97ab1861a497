"""Build a family, tessellate it, export it by file extension.

>>> solid = build("sofa", {"width": 2100})
>>> mesh = tessellate(solid)                 # core Mesh, welded, watertight
>>> export(solid, "sofa.step")               # STEP, BREP, STL, 3MF, OBJ or GLB
"""

from pathlib import Path

from SARWorkbench.io.scratch import written_bytes

from . import tol
from .params import ParameterError

#: Formats by extension. STEP and BREP keep the exact solid; the others are meshes.
SOLID_FORMATS = ("step", "stp", "brep")
MESH_FORMATS = ("stl", "3mf", "obj", "glb")
FORMATS = SOLID_FORMATS + MESH_FORMATS


def get_family(name):
    """The :class:`~pipeline.params.Family` called name.

    Raises
    ------
    ParameterError
        For an unknown name, listing the known ones.
    """
    from .families import FAMILIES

    if isinstance(name, str) and name in FAMILIES:
        return FAMILIES[name]
    if hasattr(name, "build") and hasattr(name, "parameters"):
        return name
    raise ParameterError(f"unknown family {name!r} (families: {', '.join(sorted(FAMILIES))})")


def build(family, values=None):
    """Build a family with some parameters given (strings or numbers), the rest at defaults.

    Returns
    -------
    cadquery.Solid
        One valid solid, minimum corner at the origin, size (width, depth, height) in mm.
    """
    family = get_family(family)
    return family.build(family.resolve(values))


def tessellate(solid, linear_deflection=tol.LINEAR_DEFLECTION_MM,
               angular_deflection=tol.ANGULAR_DEFLECTION_RAD):
    """A welded triangle mesh of a solid (a core Mesh, mm)."""
    from SARWorkbench.core import Mesh
    from SARWorkbench.io.step import tessellate as tessellate_shape

    shape = getattr(solid, "wrapped", solid)
    vertices, faces = tessellate_shape(shape, linear_deflection, angular_deflection)
    return Mesh(vertices, faces)


def output_format(path):
    """The lower-case format of an output path, checked.

    Raises
    ------
    ParameterError
        For an extension that is not one of :data:`FORMATS`.
    """
    kind = Path(path).suffix.lower().lstrip(".")
    if kind not in FORMATS:
        raise ParameterError(f"cannot write {Path(path).name}: unknown format .{kind or 'none'} "
                             f"(use one of {', '.join(FORMATS)})")
    return "step" if kind == "stp" else kind


def export(solid, path, mesh=None, parts=None, colors=None):
    """Write a solid to path, the format from its extension, atomically.

    Parameters
    ----------
    solid : cadquery.Solid
    path : str or Path
        .step/.stp and .brep write the exact solid; .stl, .3mf, .obj and .glb its tessellation.
    mesh : core Mesh, optional
        The tessellation to write for mesh formats (made with :func:`tessellate` when omitted).
    parts : list of (name, material, cadquery.Solid), optional
        An assembly family's parts (``Family.parts``): STEP then carries each part's name and
        material in its product structure.
    colors : dict of str to (r, g, b), optional
        A material's colour (``Family.colors``): STEP then colours each part's product.

    Returns
    -------
    Path
    """
    path = Path(path)
    kind = output_format(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ParameterError(f"cannot write {path}: folder {folder} does not exist")
    if kind in MESH_FORMATS:
        from SARWorkbench.io import write_mesh

        write_mesh(mesh if mesh is not None else tessellate(solid), path)
        return path
    from SARWorkbench.io import atomic_write

    if kind == "step" and parts:  # a product per part, named, coloured, with its material
        from SARWorkbench.io.stepxcaf import step_bytes

        data = step_bytes([(name, (colors or {}).get(material), material, part.wrapped)
                           for name, material, part in parts], assembly_name=path.stem)
    elif kind == "step":
        from SARWorkbench.io.step import step_bytes

        data = step_bytes(solid.wrapped, path.stem)
    else:
        def write(temp):
            if not solid.exportBrep(temp):
                raise OSError(f"OpenCASCADE could not write {path.name}")

        data = written_bytes(write, f"part{path.suffix}", prefix="sar-export-")
    # written beside the target and renamed, with the mode every output gets (0666 less the
    # umask; a temporary file's own is 0600)
    atomic_write(path, data)
    return path
