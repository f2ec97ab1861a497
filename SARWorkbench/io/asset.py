"""What a model file is once read: its parts in one core Mesh (:class:`Asset`, :class:`Part`), and the
trimesh scene made only when a writer needs it (:class:`LazyScene`)."""

import collections
from dataclasses import dataclass, field
from pathlib import Path
import numpy as np

from ..core import Mesh


@dataclass
class Part:
    """One scene node's geometry inside the combined mesh.

    name : str
        Scene node name.
    geometry : str
        Key of its geometry in the scene.
    vertices, faces : slice
        Its rows in the combined mesh.
    transform : (4, 4) float
        Node to world.
    has_uv : bool
        Whether its vertices carry texture coordinates.
    """

    name: str
    geometry: str
    vertices: slice
    faces: slice
    transform: np.ndarray
    has_uv: bool


@dataclass
class Asset:
    """A loaded file: the combined mesh plus what is needed to write it back.

    mesh : Mesh
        All parts in the world frame, UVs included when any part has them (zeros elsewhere).
    scene : trimesh.Scene or None
        The loaded scene (None for STEP).
    parts : list of Part
    unit : str or None
        The file's unit as the file states it ("millimeters" for STEP, the ``unit`` attribute of
        a 3MF, "meters" for glTF by its specification), None when it states none (OBJ, STL,
        PLY, OFF); :func:`SARWorkbench.io.units.resolve_unit` applies the rule for those.
    warnings : list of str
        What went wrong without stopping the load (e.g. a texture image that is missing, or one
        that is skipped because it lies outside the model's folder).
    kind : str or None
        The file's format (its extension, lower case).
    sources : set of Path
        The input and every file it refers to that exists (resolved): what an output must never
        overwrite.
    """

    path: Path
    mesh: Mesh
    scene: object = None
    parts: list = field(default_factory=list)
    unit: str = None
    warnings: list = field(default_factory=list)
    kind: str = None
    sources: set = field(default_factory=set)
    #: A plain GLB read for a GLB output (:mod:`.glbfile`): written back in place, no scene.
    plain_glb: object = None

    def __post_init__(self):
        if not self.sources and self.path is not None:
            self.sources = {Path(self.path).resolve()}

    @property
    def num_parts(self):
        return len(self.parts)

    def part_masks(self):
        """(n,) int: part index of each vertex of :attr:`mesh`."""
        index = np.zeros(self.mesh.num_vertices, np.int64)  # no parts (a STEP's mesh): one group
        for k, part in enumerate(self.parts):
            index[part.vertices] = k
        return index


class LazyScene:
    """The trimesh scene of a mesh read without trimesh's reader (an STL, an OBJ), made when
    first used (writing another format, a picture, parts): a command that reads an STL or an
    OBJ without materials and writes STL never imports trimesh.

    Behaves as the ``trimesh.Scene`` it stands for, which is what trimesh's reader makes of such
    a file: one node and geometry per part, of the part's rows of the mesh (views, where the
    numbers are the same), its UVs and material as a texture visual (UVs without a material: a
    visual without an image), and the vertex normals the file gave. Pickles as its parts.

    Parameters
    ----------
    mesh : Mesh
    parts : list of Part
    materials : list of (trimesh material or None), optional
        Each part's.
    normals : list of ((n, 3) float or None), optional
        Each part's vertex normals.
    """

    _OWN = ("_mesh", "_parts", "_materials", "_normals", "_scene")

    def __init__(self, mesh, parts, materials=None, normals=None):
        self._mesh, self._parts, self._scene = mesh, list(parts), None
        self._materials = list(materials) if materials is not None else [None] * len(self._parts)
        self._normals = list(normals) if normals is not None else [None] * len(self._parts)

    @property
    def plain_name(self):
        """The name of the one part, when there is one part and it has no material (it writes
        as OBJ without a scene), else None."""
        if len(self._parts) == 1 and self._materials[0] is None:
            return self._parts[0].name
        return None

    def __getattr__(self, attribute):
        if attribute.startswith("__") or attribute in self._OWN:
            raise AttributeError(attribute)
        if self._scene is None:
            self._scene = self._make()
        return getattr(self._scene, attribute)

    def _make(self):
        """The scene, made as trimesh's loader makes it of its reader's parts."""
        import trimesh

        mesh, geometry = self._mesh, {}
        for part, material, normals in zip(self._parts, self._materials, self._normals):
            faces = mesh.faces[part.faces]
            if part.vertices.start:
                faces = faces - part.vertices.start
            uv = mesh.uvs[part.vertices] if part.has_uv else None
            if material is not None:
                visual = trimesh.visual.TextureVisuals(uv=uv, material=material)
            elif uv is not None:
                visual = trimesh.visual.TextureVisuals(uv=uv)
            else:
                visual = None
            geometry[part.geometry] = trimesh.Trimesh(mesh.vertices[part.vertices], faces, visual=visual,
                                                      vertex_normals=normals, process=False)
        scene = trimesh.Scene()
        scene.geometry.update(geometry)
        for part in self._parts:
            scene.graph.update(frame_to=part.name, geometry=part.geometry)
        return scene

    def __getstate__(self):
        return {name: getattr(self, name) for name in self._OWN if name != "_scene"} | {"_scene": None}

    def __setstate__(self, state):
        self.__dict__.update(state)


def _share_arrays(scene, parts, mesh):
    """Let the scene's geometry hold views of the mesh's (read-only) arrays where they are the
    same numbers, instead of copies of its own: a part drawn once, in place (its vertices), and
    the first part (its faces too). The scene is kept for writing the file back, through the
    analysis' peak: a one-part file holds its triangles once instead of twice."""
    drawn = collections.Counter(part.geometry for part in parts)
    for part in parts:
        geometry = scene.geometry[part.geometry]
        if drawn[part.geometry] > 1 or not np.array_equal(part.transform, np.eye(4)):
            continue
        geometry.vertices = mesh.vertices[part.vertices]
        if part.vertices.start == 0:
            geometry.faces = mesh.faces[part.faces]
