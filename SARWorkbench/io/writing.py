"""Write a resized mesh back with its asset's parts, materials, textures and vertex order, or a plain core
Mesh, atomically; in the unit and up axis the format states."""

from pathlib import Path

import numpy as np

from .. import __version__
from . import glbfile, objwrite, stlfile, threemf, topology, units
from .asset import LazyScene
from .atomic import atomic_write, atomic_write_all
from .errors import FileError
from .glb import read_glb, write_glb
from .glbfile import plain_glb_bytes
from .names import WRITE_FORMATS
from .outputs import check_output
from .reading import file_format
from .stepxcaf import part_meshes
from .textures import _texture_bytes_kept


def save(asset, mesh, path, overwrite_input=False, unit=None, up=None):
    """Write a resized mesh with the asset's parts, materials and textures.

    Parameters
    ----------
    asset : Asset
        What ``mesh`` was resized from (same vertex count and order).
    mesh : Mesh
    path : str or Path
        Format from the extension. Written atomically: a temporary file renamed into place, so
        a failure leaves no partial file.
    unit : str, optional
        The unit of the asset's numbers (see :func:`.units.resolve_unit`); by default what the
        file states, else millimetres.
    up : "y" or "z", optional
        The asset's up axis; by default what its format fixes, else z.

    Returns
    -------
    dict
        ``unit`` and ``up`` of the written file and ``matrix``, the (4, 4) similarity applied
        (:func:`.units.output_frame`: the format's unit and up axis).
    """
    path = Path(path)
    kind = file_format(path, WRITE_FORMATS, "write")
    if overwrite_input:
        check_output(path)
    else:
        check_output(path, asset.path, sources=asset.sources)
    if mesh.num_vertices != asset.mesh.num_vertices:
        raise FileError("the mesh does not match the file it came from (vertex count differs)")
    unit = unit or units.resolve_unit(asset.unit)[0]
    up = units.up_of(asset.kind, up)
    matrix, out_unit, out_up = units.output_frame(kind, unit, up)
    protect = None if overwrite_input else asset.sources
    if asset.path is not None and Path(asset.path).suffix.lower() in (".step", ".stp") and kind in ("3mf", "glb", "obj"):
        parts = part_meshes(asset.path, units.apply(matrix, mesh.vertices), mesh.faces)
        if parts is not None:  # one object per solid, named, coloured, with its material
            _write_step_parts(parts, path, kind, out_unit, protect)
            return {"unit": out_unit, "up": out_up, "matrix": matrix}
    if kind == "stl":  # triangles only: no scene needed
        _write_stl(units.apply(matrix, mesh.vertices), mesh.faces, path, protect)
    elif asset.plain_glb is not None:
        if kind != "glb" or not np.array_equal(matrix, np.eye(4)):
            raise ValueError("an asset read for a GLB output writes GLB (or STL) only")
        data = plain_glb_bytes(asset.plain_glb, mesh.vertices, mesh.uvs, _generator())
        atomic_write_all({path: data}, protect)
    elif kind == "obj" and isinstance(asset.scene, LazyScene) and asset.scene.plain_name is not None \
            and mesh.uvs is None:
        # one part without a material or UVs (a plain OBJ's, an STL's): no trimesh scene needed;
        # + 0.0 writes -0 as 0, as the scene's node transform does
        name = asset.scene.plain_name
        part = {"name": name, "vertices": units.apply(matrix, mesh.vertices) + 0.0, "faces": mesh.faces,
                "uv": None, "material": objwrite.PlainColour(f"{name}_colour")}
        _write_parts([part], path, kind, out_unit, protect)
    else:
        _write_scene(scene_with(asset, mesh, convert=matrix), path, kind, out_unit, protect=protect)
    return {"unit": out_unit, "up": out_up, "matrix": matrix}


def _write_stl(vertices, faces, path, protect=None):
    """A binary STL, written atomically a chunk of triangles at a time."""
    writer = stlfile.binary_stl_writer(vertices, faces, header=f"binary STL written by {_generator()}")
    atomic_write_all({path: writer}, protect)


def scene_with(asset, mesh, bake=False, convert=None):
    """The asset's scene with the mesh's coordinates and UVs put back into each part.

    With ``bake`` every node transform becomes the identity and vertices stay in world
    coordinates (what a run time that resizes in file space needs). ``convert``, a (4, 4)
    similarity (scale and turn, :func:`.units.output_frame`), is applied to the world: each
    part's vertices are converted and its node transform conjugated, so transforms stay rigid
    and the vertices are in the new unit and frame.
    """
    import trimesh

    convert = np.eye(4) if convert is None else np.asarray(convert, dtype=np.float64)
    if asset.scene is None:
        return trimesh.Scene(trimesh.Trimesh(units.apply(convert, mesh.vertices), mesh.faces, process=False))
    scene = trimesh.Scene(base_frame=asset.scene.graph.base_frame)
    scene.metadata.update(asset.scene.metadata)
    inverse_convert = np.linalg.inv(convert)
    for part in asset.parts:
        source = asset.scene.geometry[part.geometry]
        world = np.asarray(mesh.vertices[part.vertices])
        if bake:
            local, transform = units.apply(convert, world), np.eye(4)
        else:
            inverse = np.linalg.inv(part.transform)
            local = units.apply(convert, world @ inverse[:3, :3].T + inverse[:3, 3])
            transform = part.transform if convert is None or np.array_equal(convert, np.eye(4)) else \
                convert @ part.transform @ inverse_convert
        geometry = source.copy()
        geometry.vertices = local
        if part.has_uv and mesh.uvs is not None:
            geometry.visual.uv = np.asarray(mesh.uvs[part.vertices])
        # instanced geometry becomes one copy per node: the copies now differ
        name = part.geometry if part.geometry not in scene.geometry else f"{part.geometry}_{part.name}"
        scene.add_geometry(geometry, geom_name=name, node_name=part.name, transform=transform)
    return scene


def write_mesh(mesh, path, unit="mm", up="z", name=None, color=None):
    """Write a plain core Mesh, atomically; format from the extension.

    Parameters
    ----------
    mesh : Mesh
    path : str or Path
    unit : str
        The unit of the mesh's numbers (a family's build is in mm).
    up : "y" or "z"
        The mesh's up axis: written turned to the format's own where it fixes one.
    name : str, optional
        The object's name in formats that keep one (default: the file's stem).
    color : (4,) uint8, optional
        RGBA colour, kept by the formats that hold one (3MF, GLB, OBJ's material).

    Returns
    -------
    dict
        As :func:`save`.
    """
    path = Path(path)
    kind = file_format(path, WRITE_FORMATS, "write")
    check_output(path)
    matrix, out_unit, out_up = units.output_frame(kind, unit, up)
    if kind == "stl":  # an STL holds neither names nor colours
        _write_stl(units.apply(matrix, mesh.vertices), mesh.faces, path)
        return {"unit": out_unit, "up": out_up, "matrix": matrix}
    if kind in ("glb", "3mf"):  # one mesh written by our own code: no trimesh (and scipy) import
        vertices, name = units.apply(matrix, mesh.vertices), name or path.stem
        if kind == "glb":
            data = glbfile.mesh_glb_bytes(vertices, mesh.faces, name, _generator(), color)
        else:
            data = threemf.threemf_bytes([{"name": name, "vertices": vertices, "faces": mesh.faces,
                                           "color": color}], unit=units.unit_name(out_unit),
                                         application=_generator())
        atomic_write(path, data)
        return {"unit": out_unit, "up": out_up, "matrix": matrix}
    import trimesh

    geometry = trimesh.Trimesh(units.apply(matrix, mesh.vertices), mesh.faces, process=False)
    if color is not None:
        geometry.visual.face_colors = np.asarray(color, dtype=np.uint8)
    scene = trimesh.Scene()
    scene.add_geometry(geometry, geom_name=name or path.stem, node_name=name or path.stem)
    _write_scene(scene, path, kind, out_unit)
    return {"unit": out_unit, "up": out_up, "matrix": matrix}


def _write_scene(scene, path, kind, unit="mm", protect=None):
    """Export and rename into place; OBJ also writes its MTL and texture images beside it.

    Nothing is written when any of the files would overwrite one of ``protect``.
    """
    if kind == "obj":
        with _texture_bytes_kept():
            _write_parts(_scene_parts(scene), path, kind, unit, protect)
        return
    try:
        with _texture_bytes_kept():
            if kind == "3mf":
                data = threemf.threemf_bytes(_scene_parts(scene), unit=units.unit_name(unit),
                                             application=_generator())
            elif kind in ("stl", "ply", "off"):
                data = _as_bytes(_shared(scene.to_mesh(), kind).export(file_type=kind))
            else:
                dielectric_materials(scene)
                # normals from the triangles (trimesh's vertex normals, area weighted): a
                # viewer shades what it is given, and the Khronos validator expects them
                data = _glb_with_generator(_as_bytes(scene.export(file_type=kind, include_normals=True)))
    except (FileError, MemoryError):
        raise  # out of memory is the machine's limit, not bad input
    except Exception as error:
        raise FileError(f"cannot write {path.name} as {kind.upper()}: {error}") from None
    atomic_write_all({path: data}, protect)


def _write_parts(parts, path, kind, unit="mm", protect=None):
    """Write the parts of :func:`_scene_parts` as OBJ (with its MTL and textures), atomically."""
    try:
        mtl_name = path.stem + ".mtl"
        data, extras = objwrite.obj_writer(parts, mtl_name=mtl_name, header=f"written by {_generator()}")
        extras = _own_texture_names(extras, mtl_name, path.stem)
    except (FileError, MemoryError):
        raise
    except Exception as error:
        raise FileError(f"cannot write {path.name} as {kind.upper()}: {error}") from None
    files = {path.parent / name: _as_bytes(blob) for name, blob in extras.items()}
    files[path] = data  # textures and MTL first, the main file last
    atomic_write_all(files, protect)


def _write_step_parts(parts, path, kind, unit, protect):
    """A STEP's solids (:func:`.stepxcaf.part_meshes`, in the output's frame) as one object per
    part: 3MF mesh objects, glTF nodes, OBJ groups, each with its name and material."""
    if kind == "3mf":
        data = threemf.threemf_bytes(parts, unit=units.unit_name(unit), application=_generator())
        atomic_write_all({path: data}, protect)
        return
    import trimesh

    scene = trimesh.Scene()
    for part in parts:
        color = part["color"] if part["color"] is not None else objwrite.DEFAULT_COLOUR
        material = trimesh.visual.material.SimpleMaterial(name=part["material_name"] or f"{part['name']}_colour",
                                                          diffuse=color)
        geometry = trimesh.Trimesh(part["vertices"], part["faces"], process=False,
                                   visual=trimesh.visual.TextureVisuals(material=material))
        scene.add_geometry(geometry, node_name=part["name"], geom_name=part["name"])
    _write_scene(scene, path, kind, unit, protect=protect)


def _generator():
    return f"SARWorkbench {__version__}"


def _scene_parts(scene):
    """Each node of a scene as a dict of world-space vertices, faces, UVs, material, colour."""
    import trimesh

    parts = []
    for node in scene.graph.nodes_geometry:
        transform, key = scene.graph[node]
        geometry = scene.geometry[key]
        if not isinstance(geometry, trimesh.Trimesh):
            continue
        vertices = units.apply(np.asarray(transform, dtype=np.float64), geometry.vertices)
        visual = geometry.visual
        uv = getattr(visual, "uv", None)
        uv = np.asarray(uv) if uv is not None and len(uv) == len(vertices) else None
        material = getattr(visual, "material", None)
        color = _main_color(visual)
        if material is None:
            # an OBJ reader keeps the last usemtl for a part that names none: give every part one
            material = trimesh.visual.material.SimpleMaterial(
                name=f"{node}_colour", diffuse=color if color is not None else objwrite.DEFAULT_COLOUR)
        parts.append({"name": node, "vertices": vertices, "faces": np.asarray(geometry.faces),
                      "uv": uv, "material": material, "color": color,
                      "material_name": getattr(material, "name", None)})
    return parts


def _main_color(visual):
    """(4,) uint8 RGBA of a part's surface, or None when it has none of its own."""
    material = getattr(visual, "material", None)
    if material is not None:
        for attribute in ("baseColorFactor", "diffuse", "main_color"):
            value = getattr(material, attribute, None)
            if value is not None:
                value = np.asarray(value, dtype=np.float64).ravel()
                if value.max() <= 1.0 and attribute == "baseColorFactor":
                    value = np.round(value * 255)
                return np.clip(np.r_[value, 255][:4], 0, 255).astype(np.uint8)
        return None
    if getattr(visual, "kind", None) in ("face", "vertex"):
        return np.asarray(visual.main_color, dtype=np.uint8)[:4]
    return None


def _shared(geometry, kind):
    """A mesh with one vertex per position for the indexed formats (PLY, OFF) when it carries
    no texture coordinates, so a triangle soup (an STL's) comes out as one surface."""
    import trimesh

    if kind == "stl" or getattr(geometry.visual, "uv", None) is not None:
        return geometry
    points, faces, ids = topology.welded(geometry.vertices, geometry.faces)
    if len(points) == len(geometry.vertices):
        return geometry
    shared = trimesh.Trimesh(points, faces, process=False)
    if getattr(geometry.visual, "kind", None) == "face":
        shared.visual.face_colors = geometry.visual.face_colors
    return shared


def dielectric_materials(scene):
    """Give the scene's OBJ-style materials their glTF form, as dielectrics, in place.

    trimesh turns such a material (OBJ's Kd, Ns, map_Kd) into a PBR one without a metallic
    factor, and glTF's default for that is 1: every viewer would draw OBJ furniture as
    polished metal. OBJ has no metals, so the factor is 0; the name is kept as well.
    """
    import trimesh

    for geometry in scene.geometry.values():
        material = getattr(geometry.visual, "material", None)
        if isinstance(material, trimesh.visual.material.SimpleMaterial):
            pbr = material.to_pbr()
            pbr.metallicFactor = 0.0
            pbr.name = material.name
            geometry.visual.material = pbr


def _glb_with_generator(data):
    """GLB bytes with ``asset.generator`` naming this project, not the library that packed it."""
    tree, binary = read_glb(data)
    tree.setdefault("asset", {"version": "2.0"})["generator"] = _generator()
    return write_glb(tree, binary)


def _own_texture_names(extras, mtl_name, stem):
    """Texture files named after the output (``stem_name``), references in the MTL to match.

    trimesh names textures after their materials, so two outputs in one folder (a catalogue's
    variants) would overwrite each other's images, or an output beside its input the input's.
    """
    renamed = {name: f"{stem}_{name}" for name in extras if name != mtl_name}
    mtl = _as_bytes(extras.get(mtl_name, b"")).decode("utf-8", errors="replace")
    lines = []
    for line in mtl.splitlines():
        words = line.split()
        if len(words) >= 2 and words[0].lower() != "newmtl" and words[-1] in renamed:
            line = line[: line.rfind(words[-1])] + renamed[words[-1]]
        lines.append(line)
    out = {renamed.get(name, name): blob for name, blob in extras.items() if name != mtl_name}
    if mtl_name in extras:
        out[mtl_name] = ("\n".join(lines) + "\n").encode()
    return out


def _as_bytes(data):
    return data.encode() if isinstance(data, str) else bytes(data)
