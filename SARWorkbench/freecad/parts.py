"""What a Resizable resizes: the parts of its source, each with where it stands.

A source is one object (a solid, a mesh, an App::Part, a group, a Part::Compound, an App::Link
to any of these) or a list of them (a multi-selection). It gives an :class:`Assembly`: the leaf
parts (solids and meshes), each with the placement that takes its own geometry into the
Resizable's frame, the container the Resizable belongs in and the placement it gets there, so
the result stands where the source stands.

Which members of a container are parts: every object holding a solid or a mesh, visible or not
(hiding a part in the view must not drop it), except those another part is made of (the inputs of
a Part::MultiFuse, a Part::Cut's tool, a Draft array's base), which the part made of them stands
for. A part that only shows or copies another (an App::Link, a Part Mirror, a Draft clone) or is
attached to it or reads it in an expression leaves it a part of its own: a bench of one leg and
three links to it has four legs.
"""

import dataclasses
import hashlib

import numpy as np

import FreeCAD

#: Decimals kept when a placement or size goes into a fingerprint: well below any edit (1e-9 mm)
#: and well above float noise of the same placement read back from a file.
FINGERPRINT_DECIMALS = 9


@dataclasses.dataclass
class SourcePart:
    """One part: a leaf object and where its own geometry stands in the Resizable's frame.

    obj : App.DocumentObject
        The object holding the solid or the mesh.
    kind : "solid" or "mesh"
    placement : FreeCAD.Placement
        From the object's own coordinates (its Placement not applied) to the Resizable's.
    via : tuple of App.DocumentObject
        The containers and links between the source and the part (outermost first).
    """

    obj: object
    kind: str
    placement: object
    via: tuple = ()

    @property
    def label(self):
        """The name the designer sees: the innermost link's (Leg001), else the object's."""
        links = [o for o in self.via if is_link(o)]
        return links[-1].Label if links else self.obj.Label

    @property
    def key(self):
        """What tells this part from another showing the same object through other links."""
        return "/".join([o.Name for o in self.via] + [self.obj.Name])

    @property
    def name(self):
        return self.obj.Name


@dataclasses.dataclass
class Assembly:
    """A source resolved into parts.

    parts : list of SourcePart
    parent : App.DocumentObject or None
        The App::Part (or group) the Resizable belongs in; None for the document's top level.
    placement : FreeCAD.Placement
        The Resizable's placement in ``parent``: the result then stands where the source stands.
    is_container : bool
        The source is a container (App::Part, group, or a link to one): its result is a
        container of resized parts with the parts' names, colours and placements.
    label : str
        What to call the result.
    """

    parts: list
    parent: object
    placement: object
    is_container: bool
    label: str

    @property
    def kinds(self):
        return {part.kind for part in self.parts}

    @property
    def is_single(self):
        return len(self.parts) == 1 and not self.is_container


def is_link(obj):
    return obj is not None and obj.isDerivedFrom("App::Link")


def is_container(obj):
    """App::Part and groups: objects whose members are the parts (Part::Compound is a solid)."""
    return obj is not None and (obj.isDerivedFrom("App::Part") or obj.isDerivedFrom("App::DocumentObjectGroup"))


def is_mesh_leaf(obj):
    return obj is not None and obj.isDerivedFrom("Mesh::Feature")


def is_solid_leaf(obj):
    if obj is None or is_mesh_leaf(obj) or is_container(obj) or is_link(obj):
        return False
    shape = getattr(obj, "Shape", None)
    return shape is not None and not shape.isNull() and bool(shape.Solids)


def has_geometry(obj):
    """A solid, a mesh, or a container or link that holds some (what Make resizable accepts)."""
    if is_link(obj):
        return has_geometry(obj.getLinkedObject(True))
    if is_container(obj):
        return any(has_geometry(member) for member in obj.Group)
    return is_mesh_leaf(obj) or is_solid_leaf(obj)


def assembly_of(sources):
    """Resolve a source (an object or a list of them) into its parts.

    Raises
    ------
    ValueError
        When the sources hold no solid and no mesh, or a list's members are in different
        documents; the message names them.
    """
    objects = list(sources) if isinstance(sources, (list, tuple)) else [sources]
    if not objects or any(o is None for o in objects):
        raise ValueError("nothing to resize: no source")
    if len({o.Document.Name for o in objects}) > 1:
        raise ValueError("the parts to resize together must be in one document")
    if len(objects) == 1:
        return _single(objects[0])
    common = _common_parent(objects)
    frame = _global(common).inverse() if common is not None else FreeCAD.Placement()
    parts, seen = [], set()
    for obj in objects:
        for part in _parts(obj, frame.multiply(_global_placement(obj)), ()):
            key = (part.obj.Name, placement_key(part.placement))
            if key not in seen:  # selected itself and inside a selected container: one part
                seen.add(key)
                parts.append(part)
    _check_parts(parts, ", ".join(o.Label for o in objects))
    return Assembly(parts, common, FreeCAD.Placement(), False, f"{objects[0].Label}+{len(objects) - 1}")


def _single(obj):
    parent = parent_of(obj)
    if is_link(obj):
        target, inner = _link_target(obj)
        if is_container(target):
            parts = _members(target, inner, (obj,))
            _check_parts(parts, obj.Label)
            return Assembly(parts, parent, FreeCAD.Placement(obj.Placement), True, obj.Label)
        parts = _parts(target, inner, (obj,))
        _check_parts(parts, obj.Label)
        return Assembly(parts, parent, FreeCAD.Placement(obj.Placement), False, obj.Label)
    if is_container(obj):
        own = FreeCAD.Placement(obj.Placement) if hasattr(obj, "Placement") else FreeCAD.Placement()
        parts = _members(obj, FreeCAD.Placement(), ())
        _check_parts(parts, obj.Label)
        return Assembly(parts, parent, own, True, obj.Label)
    parts = _parts(obj, FreeCAD.Placement(), ())
    _check_parts(parts, obj.Label)
    return Assembly(parts, parent, FreeCAD.Placement(obj.Placement), False, obj.Label)


def _check_parts(parts, what):
    if not parts:
        raise ValueError(f"{what} holds neither a solid nor a mesh to resize")


def _link_target(link):
    """The object a link shows and the placement of its geometry inside the link."""
    target = link.getLinkedObject(True)
    inner = FreeCAD.Placement()
    if getattr(link, "LinkTransform", False) and hasattr(target, "Placement"):
        inner = FreeCAD.Placement(target.Placement)  # the link adds its own on top
    return target, inner


def _parts(obj, placement, via):
    """The parts of one object whose own frame ``placement`` takes into the Resizable's.

    ``placement`` is that of the object's *frame*, i.e. it already holds the object's own
    Placement for a leaf reached directly (see callers); for a leaf its own Placement is
    then not applied again.
    """
    if is_link(obj):
        target, inner = _link_target(obj)
        base = placement.multiply(inner)
        if is_container(target):
            return _members(target, base, via + (obj,))
        return _leaf(target, base, via + (obj,))
    if is_container(obj):
        return _members(obj, placement, via)
    return _leaf(obj, placement, via)


def _leaf(obj, placement, via):
    if is_mesh_leaf(obj):
        return [SourcePart(obj, "mesh", placement, via)]
    if is_solid_leaf(obj):
        return [SourcePart(obj, "solid", placement, via)]
    return []


def _members(container, placement, via):
    """The parts inside a container whose frame stands at ``placement``."""
    members = list(container.Group)
    candidates = {o.Name for o in members if has_geometry(o) and not is_container(o)}
    out = []
    for member in members:
        if is_container(member):
            own = FreeCAD.Placement(member.Placement) if hasattr(member, "Placement") else FreeCAD.Placement()
            out.extend(_members(member, placement.multiply(own), via + (container,)))
            continue
        if member.Name not in candidates or _is_used(member, candidates):
            continue
        own = FreeCAD.Placement(member.Placement) if hasattr(member, "Placement") else FreeCAD.Placement()
        out.extend(_parts(member, placement.multiply(own), via + (container,)))
    return out


#: Properties through which a feature is made of other objects (a boolean's Base and Tool, a
#: MultiFuse's Shapes, a compound's Links, a Refine's or an Offset's Source, a Draft array's Base).
CONSUMING_PROPERTIES = ("Base", "Tool", "Shapes", "Links", "Source", "Objects")
#: Features that show or copy their source and leave it standing on its own: a mirror is a second
#: rail beside the first, a Draft clone a second shelf.
SHOWING_TYPES = ("App::Link", "App::LinkElement", "Part::Mirroring")
SHOWING_PROXIES = ("Clone",)


def _is_used(obj, candidates):
    """Whether another part of the container is made of this object (a boolean's input, a
    Draft array's base): then that part stands for it. A link, a mirror, a clone, an attachment
    or an expression does not make it so."""
    for user in obj.InList:
        if user.Name in candidates and user.Name != obj.Name and not _is_resizable(user) \
                and _consumes(user, obj):
            return True
    return False


def _consumes(user, obj):
    if any(user.isDerivedFrom(kind) for kind in SHOWING_TYPES):
        return False
    if type(getattr(user, "Proxy", None)).__name__ in SHOWING_PROXIES:
        return False
    for name in CONSUMING_PROPERTIES:
        value = getattr(user, name, None) if name in user.PropertiesList else None
        if value is None:
            continue
        linked = value if isinstance(value, (list, tuple)) else [value]
        # LinkSub values are (object, [sub-names]) pairs
        for item in linked:
            target = item[0] if isinstance(item, tuple) else item
            if getattr(target, "Name", None) == obj.Name:
                return True
    return False


def _is_resizable(obj):
    proxy = getattr(obj, "Proxy", None)
    return type(proxy).__name__ in ("Resizable", "ResizedPart")


def parent_of(obj):
    """The App::Part, body or group an object belongs to (None at the top level)."""
    parent = obj.getParentGeoFeatureGroup()
    if parent is not None and parent.isDerivedFrom("PartDesign::Body"):
        parent = parent.getParentGeoFeatureGroup()
    group = obj.getParentGroup() if hasattr(obj, "getParentGroup") else None
    if group is not None and (parent is None or group.isDerivedFrom("App::DocumentObjectGroup")):
        # a plain group inside the container, or a group at the top level: the nearest holder
        if parent is None or parent.Name in {o.Name for o in _ancestors(group)}:
            return group
    return parent


def _ancestors(obj):
    out = []
    parent = obj.getParentGeoFeatureGroup()
    while parent is not None:
        out.append(parent)
        parent = parent.getParentGeoFeatureGroup()
    return out


def _common_parent(objects):
    parents = [parent_of(o) for o in objects]
    names = {p.Name if p is not None else None for p in parents}
    if len(names) == 1:
        return parents[0]
    # different holders: the nearest placed container all of them are inside, else the top level
    chains = [[o] + _ancestors(o) for o in objects]
    shared = set.intersection(*({c.Name for c in chain[1:]} for chain in chains))
    for candidate in chains[0][1:]:
        if candidate.Name in shared:
            return candidate
    return None


def _global(obj):
    """Global placement of a container (groups have none: their holder's)."""
    if obj is None:
        return FreeCAD.Placement()
    if obj.isDerivedFrom("App::DocumentObjectGroup") and not hasattr(obj, "Placement"):
        return _global(obj.getParentGeoFeatureGroup())
    return FreeCAD.Placement(obj.getGlobalPlacement())


def _global_placement(obj):
    if hasattr(obj, "getGlobalPlacement") and hasattr(obj, "Placement"):
        return FreeCAD.Placement(obj.getGlobalPlacement())
    return _global(obj.getParentGeoFeatureGroup())


# -- geometry -----------------------------------------------------------------------------------

def local_shape(obj, copy=True):
    """A solid part's shape in its own coordinates (its Placement not applied): a copy, or with
    ``copy=False`` one that shares the document's geometry (only to be read: a copy of a
    200-face solid costs some 0.1 s)."""
    import Part

    shape = Part.getShape(obj, transform=False)
    if shape.isNull():
        shape = obj.Shape.copy()
        shape.Placement = FreeCAD.Placement()
    return shape.copy() if copy else shape


def placed_shape(part):
    """A solid part's shape in the Resizable's frame."""
    shape = local_shape(part.obj)
    shape.Placement = part.placement.multiply(shape.Placement)
    return shape


def placement_matrix(placement):
    """(3, 3) rotation and (3,) translation of a placement, as numpy arrays."""
    m = placement.toMatrix()
    rotation = np.array([[m.A11, m.A12, m.A13], [m.A21, m.A22, m.A23], [m.A31, m.A32, m.A33]])
    return rotation, np.array([m.A14, m.A24, m.A34])


def placement_key(placement):
    rotation, translation = placement_matrix(placement)
    return tuple(np.round(np.concatenate([rotation.ravel(), translation]), FINGERPRINT_DECIMALS).tolist())


def shape_fingerprint(shape):
    """What identifies a solid's geometry across saving and reopening (hashCode does not: a
    reopened shape is a new one): counts, bounds, the vertices' positions and each edge's curve
    (its type and its middle point; a curve can change between fixed ends), each in any order
    the file gives them. Not the volume or the area: OCC integrates those, some 0.1 s each on a
    200-face solid."""
    box = shape.BoundBox
    points = np.array([tuple(v.Point) for v in shape.Vertexes]).reshape(-1, 3)
    middles = np.array([tuple(_middle(e)) for e in shape.Edges]).reshape(-1, 3)
    curves = sorted(_curve_name(e) for e in shape.Edges)
    digest = hashlib.sha1((_sorted_rows(points) + _sorted_rows(middles) + "|".join(curves).encode()))
    numbers = (box.XMin, box.YMin, box.ZMin, box.XMax, box.YMax, box.ZMax)
    return (len(shape.Solids), len(shape.Faces), len(shape.Edges), len(shape.Vertexes),
            digest.hexdigest()[:16]) + tuple(round(float(v), 6) + 0.0 for v in numbers)


def _sorted_rows(points):
    """The rows rounded to 1e-6 mm, in sorted order, as bytes."""
    points = np.round(points, 6) + 0.0  # + 0.0: -0.0 and 0.0 are one number, not two byte strings
    return np.ascontiguousarray(points[np.lexsort(points.T[::-1])]).tobytes()


def _middle(edge):
    if edge.Degenerated:  # no curve: a point (a sphere's pole)
        return edge.Vertexes[0].Point
    return edge.valueAt(0.5 * (edge.FirstParameter + edge.LastParameter))


def _curve_name(edge):
    if edge.Degenerated:
        return "degenerated"
    try:
        return type(edge.Curve).__name__
    except TypeError:  # a curve FreeCAD has no type for
        return "other"


__all__ = ["Assembly", "SourcePart", "assembly_of", "has_geometry", "is_container", "is_link",
           "is_mesh_leaf", "is_solid_leaf", "local_shape", "parent_of", "placed_shape",
           "placement_key", "placement_matrix", "shape_fingerprint"]
