"""Test furniture built in a FreeCAD document with FreeCAD's own tools, as a designer builds it:
PartDesign bodies (sketches, pads, a pocket, fillets, a chamfer), Part primitives, App::Part
containers, groups, Part::Compound, App::Link and Part::MultiFuse.

Used by the pytest tests (FreeCAD imported into the venv) and by the scripts FreeCAD runs itself
(the GUI session, the benchmark), so it imports nothing but FreeCAD, Part and Sketcher. Sizes
are in mm, x is the width, y the depth, z the height.
"""

import os
import sys

import FreeCAD
import Part
import Sketcher

V = FreeCAD.Vector

#: The PartDesign table: top 1200 x 700 x 30 with its upper edges chamfered 3 mm, four square
#: legs 60 x 60 inset 40 mm with their vertical edges rounded 8 mm, and a round cable hole
#: (a pocket through all) of radius 30 in the top's middle at the back.
TABLE = {"width": 1200.0, "depth": 700.0, "height": 740.0, "top": 30.0, "leg": 60.0,
         "inset": 40.0, "leg_radius": 8.0, "chamfer": 3.0, "hole_radius": 30.0}

#: The PartDesign chair: a seat 450 x 420 x 40 at 420..460 mm with its front edge rounded,
#: four legs 35 x 35 flush with the seat's sides, the back legs rising as posts to 900 mm flush
#: with its back, a backrest board between the posts and a chamfer on the front legs' feet.
CHAIR = {"width": 450.0, "depth": 420.0, "seat_z": 420.0, "seat": 40.0, "leg": 35.0,
         "height": 900.0, "front_radius": 10.0, "board_z": 600.0, "board": 20.0, "foot_chamfer": 2.0}

#: The table of five Part objects: a Part::Box top and four Part::Cylinder legs.
PART_TABLE = {"width": 1400.0, "depth": 800.0, "height": 750.0, "top": 40.0, "leg_radius": 25.0,
              "inset": 70.0}


def ensure_partdesign():
    """Make PartDesign importable in a Python that is not FreeCAD's (the venv), whose sys.path
    lacks FreeCAD's Mod folder; FreeCAD's own Python has it already."""
    mod = os.path.join(FreeCAD.getResourceDir(), "Mod")
    if os.path.isdir(os.path.join(mod, "PartDesign")) and mod not in sys.path:
        sys.path.append(mod)
    for candidate in ("/usr/share/freecad/Mod", "/usr/lib/freecad/Mod"):
        if os.path.isdir(os.path.join(candidate, "PartDesign")) and candidate not in sys.path:
            sys.path.append(candidate)


def _plane(body, role):
    return next(f for f in body.Origin.OriginFeatures if f.Role == role)


def _sketch(body, name, z, rectangles=(), circles=()):
    """A sketch on the body's XY plane lifted to z, of closed rectangles (x0, y0, x1, y1) and
    circles (x, y, r), each rectangle's corners tied with coincident constraints."""
    sketch = body.newObject("Sketcher::SketchObject", name)
    sketch.Support = (_plane(body, "XY_Plane"), [""])
    sketch.MapMode = "FlatFace"
    sketch.AttachmentOffset = FreeCAD.Placement(V(0, 0, z), FreeCAD.Rotation())
    for x0, y0, x1, y1 in rectangles:
        corners = [V(x0, y0, 0), V(x1, y0, 0), V(x1, y1, 0), V(x0, y1, 0)]
        first = sketch.GeometryCount
        for a, b in zip(corners, corners[1:] + corners[:1]):
            sketch.addGeometry(Part.LineSegment(a, b), False)
        for k in range(4):
            sketch.addConstraint(Sketcher.Constraint("Coincident", first + k, 2, first + (k + 1) % 4, 1))
    for x, y, r in circles:
        sketch.addGeometry(Part.Circle(V(x, y, 0), V(0, 0, 1), r), False)
    return sketch


def _pad(body, name, sketch, length):
    pad = body.newObject("PartDesign::Pad", name)
    pad.Profile = sketch
    pad.Length = length
    body.Document.recompute()
    return pad


def _edges(feature, keep):
    """Edge names (Edge1, ...) of a feature's shape whose edge passes the test."""
    return [f"Edge{k + 1}" for k, edge in enumerate(feature.Shape.Edges) if keep(edge)]


def _vertical_line(edge, length):
    box = edge.BoundBox
    return box.XLength < 1e-6 and box.YLength < 1e-6 and box.ZLength > length - 1e-6


def _flat_at(edge, z):
    box = edge.BoundBox
    return abs(box.ZMin - z) < 1e-6 and abs(box.ZMax - z) < 1e-6


def partdesign_table(doc, name="Table", **sizes):
    """A PartDesign body: pads (top, legs), fillets (leg edges), a chamfer (top edges), a pocket
    (the cable hole). Returns the body, recomputed."""
    ensure_partdesign()
    t = dict(TABLE, **sizes)
    w, d, h, top, leg, inset = t["width"], t["depth"], t["height"], t["top"], t["leg"], t["inset"]
    body = doc.addObject("PartDesign::Body", name)
    _pad(body, f"{name}Top", _sketch(body, f"{name}TopSketch", h - top, [(0, 0, w, d)]), top)
    corners = [(x, y, x + leg, y + leg) for x in (inset, w - inset - leg) for y in (inset, d - inset - leg)]
    legs = _pad(body, f"{name}Legs", _sketch(body, f"{name}LegSketch", 0.0, corners), h - top)
    fillet = body.newObject("PartDesign::Fillet", f"{name}LegFillets")
    fillet.Base = (legs, _edges(legs, lambda e: _vertical_line(e, h - top)))
    fillet.Radius = t["leg_radius"]
    doc.recompute()
    chamfer = body.newObject("PartDesign::Chamfer", f"{name}TopChamfer")
    chamfer.Base = (fillet, _edges(fillet, lambda e: _flat_at(e, h) and e.Length > min(w, d) - 1e-6))
    chamfer.Size = t["chamfer"]
    doc.recompute()
    hole = _sketch(body, f"{name}HoleSketch", h, circles=[(w / 2, d - 100.0, t["hole_radius"])])
    pocket = body.newObject("PartDesign::Pocket", f"{name}CableHole")
    pocket.Profile = hole
    pocket.Type = 1  # through all
    doc.recompute()
    _check(body)
    return body


def partdesign_chair(doc, name="Chair", **sizes):
    """A PartDesign chair: pads (seat, legs, posts, backrest), a fillet (the seat's front edge),
    a chamfer (the front feet). Not refined, as PartDesign leaves it: the posts' and legs' faces
    flush with the seat's sides and back stay separate faces. Returns the body."""
    ensure_partdesign()
    c = dict(CHAIR, **sizes)
    w, d, z0, seat, leg, h = c["width"], c["depth"], c["seat_z"], c["seat"], c["leg"], c["height"]
    body = doc.addObject("PartDesign::Body", name)
    seat_pad = _pad(body, f"{name}Seat", _sketch(body, f"{name}SeatSketch", z0, [(0, 0, w, d)]), seat)
    front = body.newObject("PartDesign::Fillet", f"{name}SeatFront")
    front.Base = (seat_pad, _edges(seat_pad, lambda e: _flat_at(e, z0 + seat) and e.BoundBox.YMax < 1e-6))
    front.Radius = c["front_radius"]
    doc.recompute()
    feet = [(x, y, x + leg, y + leg) for x in (0.0, w - leg) for y in (0.0, d - leg)]
    _pad(body, f"{name}Legs", _sketch(body, f"{name}LegSketch", 0.0, feet), z0)
    posts = [(x, d - leg, x + leg, d) for x in (0.0, w - leg)]
    _pad(body, f"{name}Posts", _sketch(body, f"{name}PostSketch", z0 + seat, posts), h - z0 - seat)
    board = [(leg, d - c["board"], w - leg, d)]
    _pad(body, f"{name}Back", _sketch(body, f"{name}BackSketch", c["board_z"], board), h - c["board_z"] - 40.0)
    base = body.Tip
    chamfer = body.newObject("PartDesign::Chamfer", f"{name}Feet")
    chamfer.Base = (base, _edges(base, lambda e: _flat_at(e, 0.0) and e.BoundBox.YMax <= leg + 1e-6))
    chamfer.Size = c["foot_chamfer"]
    doc.recompute()
    _check(body)
    return body


def part_table(doc, prefix="", container=None, **sizes):
    """Five Part objects: a Part::Box top and four Part::Cylinder legs, each with its own
    Placement, added to ``container`` (an App::Part or group) when one is given."""
    t = dict(PART_TABLE, **sizes)
    w, d, h, top, r, inset = t["width"], t["depth"], t["height"], t["top"], t["leg_radius"], t["inset"]
    board = doc.addObject("Part::Box", f"{prefix}Top")
    board.Length, board.Width, board.Height = w, d, top
    board.Placement.Base = V(0, 0, h - top)
    objects = [board]
    for k, (x, y) in enumerate((x, y) for x in (inset, w - inset) for y in (inset, d - inset)):
        leg = doc.addObject("Part::Cylinder", f"{prefix}Leg{k + 1}")
        leg.Radius, leg.Height = r, h - top
        leg.Placement.Base = V(x, y, 0)
        objects.append(leg)
    if container is not None:
        for obj in objects:
            container.addObject(obj)
    doc.recompute()
    return objects


def multifuse_table(doc, prefix="Fused", container=None, **sizes):
    """The five Part objects fused with Part::MultiFuse (the inputs stay in the document,
    hidden, as the GUI's Union leaves them); in ``container`` when given."""
    parts = part_table(doc, prefix, container, **sizes)
    fused = doc.addObject("Part::MultiFuse", f"{prefix}Table")
    fused.Shapes = parts
    if container is not None:
        container.addObject(fused)
    doc.recompute()
    if FreeCAD.GuiUp:
        for obj in parts:
            obj.ViewObject.Visibility = False
    _check(fused)
    return fused


def placed_container(doc, name="Assembly", base=(0.0, 2000.0, 0.0), angle_deg=0.0):
    """An App::Part at a placement (turned about z by ``angle_deg``)."""
    container = doc.addObject("App::Part", name)
    container.Placement = FreeCAD.Placement(V(*base), FreeCAD.Rotation(V(0, 0, 1), angle_deg))
    return container


def _check(obj):
    shape = obj.Shape
    broken = [o.Label for o in [obj] + list(getattr(obj, "Group", [])) if "Invalid" in o.State]
    if broken or shape.isNull() or not shape.isValid() or not shape.Solids:
        raise RuntimeError(f"building {obj.Label} failed: {broken or obj.State}")


#: The PartDesign slatted bench: slats along its width with their top edges rounded, on a frame
#: of rails and four legs with their inner vertical edges rounded; about 200 faces with 14 slats.
BENCH = {"width": 1600.0, "depth": 450.0, "height": 450.0, "slats": 14, "slat": 26.0, "gap": 4.0,
         "slat_thickness": 25.0, "rail": 40.0, "leg": 50.0, "slat_radius": 4.0, "leg_radius": 6.0}


def partdesign_bench(doc, name="Bench", **sizes):
    """A PartDesign body of many faces: legs and rails padded from sketches, slats padded from
    one sketch of many rectangles, fillets on the slats' top edges and the legs' vertical edges.
    Returns the body."""
    ensure_partdesign()
    b = dict(BENCH, **sizes)
    w, d, h, leg, rail = b["width"], b["depth"], b["height"], b["leg"], b["rail"]
    top = h - b["slat_thickness"]
    body = doc.addObject("PartDesign::Body", name)
    # a frame first (PartDesign pads one solid): an outer and an inner rectangle, rails all round
    frame = _sketch(body, f"{name}FrameSketch", top - rail, [(0.0, 0.0, w, d), (rail, rail, w - rail, d - rail)])
    _pad(body, f"{name}Frame", frame, rail)
    feet = [(x, y, x + leg, y + leg) for x in (0.0, w - leg) for y in (0.0, d - leg)]
    legs = _pad(body, f"{name}Legs", _sketch(body, f"{name}LegSketch", 0.0, feet), top - rail)
    rounded = body.newObject("PartDesign::Fillet", f"{name}LegFillets")
    rounded.Base = (legs, _edges(legs, lambda e: _vertical_line(e, top - rail) and e.BoundBox.ZMax < top - rail + 1e-6
                                 and 0.0 < e.BoundBox.XMin < w and 0.0 < e.BoundBox.YMin < d))
    rounded.Radius = b["leg_radius"]
    doc.recompute()
    pitch = b["slat"] + b["gap"]
    count = int(b["slats"])
    start = (d - (count * pitch - b["gap"])) / 2.0
    slats = [(0.0, start + k * pitch, w, start + k * pitch + b["slat"]) for k in range(count)]
    slat_pad = _pad(body, f"{name}Slats", _sketch(body, f"{name}SlatSketch", top, slats), b["slat_thickness"])
    fillet = body.newObject("PartDesign::Fillet", f"{name}SlatEdges")
    fillet.Base = (slat_pad, _edges(slat_pad, lambda e: _flat_at(e, h) and e.BoundBox.XLength > w - 1e-6))
    fillet.Radius = b["slat_radius"]
    doc.recompute()
    _check(body)
    return body


#: The cabinet of Part boxes: two sides 18 mm thick, a top, a bottom and two shelves between
#: them, a 6 mm back across the full width, and four round feet (Part::Cylinder) under the
#: corners. Boards carry a ``Material`` text property, as a workshop's model names its stock.
CABINET = {"width": 800.0, "depth": 400.0, "height": 900.0, "board": 18.0, "back": 6.0,
           "shelf_setback": 20.0, "foot_radius": 15.0, "foot": 40.0, "foot_inset": 40.0}


def part_cabinet(doc, container=None, **sizes):
    """A cabinet of Part::Box boards and Part::Cylinder feet, each with its own Placement, in
    ``container`` (an App::Part) when given. Labels as a designer's copies get them in FreeCAD
    (Shelf, Shelf001). Returns the objects, recomputed."""
    c = dict(CABINET, **sizes)
    w, d, h, t, back = c["width"], c["depth"], c["height"], c["board"], c["back"]
    z0 = c["foot"]
    inner = w - 2 * t
    boards = [("Side", t, d - back, h, (0.0, back, z0), "birch plywood 18"),
              ("Side001", t, d - back, h, (w - t, back, z0), "birch plywood 18"),
              ("Bottom", inner, d - back, t, (t, back, z0), "birch plywood 18"),
              ("Top", inner, d - back, t, (t, back, z0 + h - t), "birch plywood 18"),
              ("Back", w, back, h, (0.0, 0.0, z0), "hardboard 6")]
    gap = (h - 2 * t) / 3.0
    for k in range(2):
        z = z0 + t + (k + 1) * gap - t / 2
        boards.append((f"Shelf{'' if k == 0 else f'{k:03d}'}", inner, d - back - c["shelf_setback"], t,
                       (t, back, z), "birch plywood 18"))
    objects = []
    for label, length, width, height, base, material in boards:
        box = doc.addObject("Part::Box", label)
        box.Label = label
        box.Length, box.Width, box.Height = length, width, height
        box.Placement.Base = V(*base)
        box.addProperty("App::PropertyString", "Material", "Manufacturing", "Stock the part is cut from")
        box.Material = material
        objects.append(box)
    r, inset = c["foot_radius"], c["foot_inset"]
    for k, (x, y) in enumerate((x, y) for x in (inset, w - inset) for y in (back + inset, d - inset)):
        foot = doc.addObject("Part::Cylinder", f"Foot{k + 1}")
        foot.Label = "Foot" if k == 0 else f"Foot{k:03d}"
        foot.Radius, foot.Height = r, z0
        foot.Placement.Base = V(x, y, 0.0)
        objects.append(foot)
    if container is not None:
        for obj in objects:
            container.addObject(obj)
    doc.recompute()
    return objects


#: The linked-leg bench, as a designer draws it in an App::Part: a Part::Box seat, one leg
#: (a Part::Box) and three App::Links to it at the other corners, a front rail between the legs
#: and its Part Mirror at the back.
LINKED_BENCH = {"width": 1400.0, "depth": 400.0, "height": 450.0, "seat": 30.0, "leg": 50.0,
                "inset": 60.0, "rail": 20.0, "rail_height": 60.0, "rail_z": 300.0}


def linked_bench(doc, name="Bench", **sizes):
    """An App::Part of a seat, a leg and three App::Links to it, a rail and its Part Mirror.
    Labels as FreeCAD gives them (the links Leg001.., the mirror Rail (Mirrored)).
    Returns the container, recomputed."""
    b = dict(LINKED_BENCH, **sizes)
    w, d, h, leg, inset = b["width"], b["depth"], b["height"], b["leg"], b["inset"]
    container = doc.addObject("App::Part", name)
    container.Label = name
    seat = doc.addObject("Part::Box", f"{name}Seat")
    seat.Label = "Seat"
    seat.Length, seat.Width, seat.Height = w, d, b["seat"]
    seat.Placement.Base = V(0.0, 0.0, h - b["seat"])
    first = doc.addObject("Part::Box", f"{name}Leg")
    first.Label = "Leg"
    first.Length = first.Width = leg
    first.Height = h - b["seat"]
    corners = [(x, y) for y in (inset, d - inset - leg) for x in (inset, w - inset - leg)]
    first.Placement.Base = V(*corners[0], 0.0)
    members = [seat, first]
    for k, (x, y) in enumerate(corners[1:]):
        link = doc.addObject("App::Link", f"{name}LegLink")
        link.setLink(first)
        link.Label = f"Leg{k + 1:03d}"
        link.Placement = FreeCAD.Placement(V(x, y, 0.0), FreeCAD.Rotation())
        members.append(link)
    rail = doc.addObject("Part::Box", f"{name}Rail")
    rail.Label = "Rail"
    rail.Length, rail.Width, rail.Height = w - 2 * (inset + leg), b["rail"], b["rail_height"]
    rail.Placement.Base = V(inset + leg, inset + (leg - b["rail"]) / 2.0, b["rail_z"])
    mirror = doc.addObject("Part::Mirroring", f"{name}RailMirror")
    mirror.Source = rail
    mirror.Base = V(0.0, d / 2.0, 0.0)
    mirror.Normal = V(0.0, 1.0, 0.0)
    mirror.Label = "Rail (Mirrored)"
    members += [rail, mirror]
    for obj in members:
        container.addObject(obj)
    doc.recompute()
    return container


#: The bookcase of Part boxes in an App::Part: two sides, a top, a bottom and shelves between
#: them at computed heights (the inner height divided evenly, as a spreadsheet or an expression
#: gives them: 409.8, 750.6...), a back across the full width.
BOOKCASE = {"width": 800.0, "depth": 300.0, "height": 1800.0, "board": 18.0, "back": 6.0, "shelves": 4}


def bookcase(doc, name="Bookcase", **sizes):
    """An App::Part of Part::Box boards; shelf k at z = board + k * (height - 2 board) / (n + 1)
    - board / 2, positions with decimals. Returns the container, recomputed."""
    c = dict(BOOKCASE, **sizes)
    w, d, h, t, back, n = c["width"], c["depth"], c["height"], c["board"], c["back"], int(c["shelves"])
    container = doc.addObject("App::Part", name)
    container.Label = name
    pitch = (h - 2 * t) / (n + 1)
    # open at the front (-y, towards the viewer of FreeCAD's front and isometric views)
    boards = [("Side", t, d, h, (0.0, 0.0, 0.0)), ("Side001", t, d, h, (w - t, 0.0, 0.0)),
              ("Bottom", w - 2 * t, d - back, t, (t, 0.0, 0.0)),
              ("Top", w - 2 * t, d - back, t, (t, 0.0, h - t)),
              ("Back", w - 2 * t, back, h - 2 * t, (t, d - back, t))]
    boards += [(f"Shelf{'' if k == 0 else f'{k:03d}'}", w - 2 * t, d - back, t,
                (t, 0.0, t + (k + 1) * pitch - t / 2)) for k in range(n)]
    for label, length, width, height, base in boards:
        box = doc.addObject("Part::Box", f"{name}Board")
        box.Label = label
        box.Length, box.Width, box.Height = length, width, height
        box.Placement.Base = V(*base)
        container.addObject(box)
    doc.recompute()
    return container


#: The side panel with blind holes: a PartDesign pad 720 x 400 x 18 lying flat, two rows of shelf
#: pin holes (radius 2.5, 12 mm deep, 32 mm pitch) 37 mm in from its front and back, pocketed
#: from its top face.
HOLE_PANEL = {"width": 720.0, "depth": 400.0, "thickness": 18.0, "hole_radius": 2.5, "hole_depth": 12.0,
              "pitch": 32.0, "row_inset": 37.0, "holes": 10, "rows": 2}


def hole_panel(doc, name="Panel", **sizes):
    """A PartDesign body: a pad and a pocket of ``rows`` rows of blind holes (``holes`` each
    row), the rows spread evenly from ``row_inset`` to the far side's. Returns the body,
    recomputed. ``holes=19, rows=4`` is a side panel's 76 shelf-pin holes."""
    ensure_partdesign()
    p = dict(HOLE_PANEL, **sizes)
    w, d, t, n, rows = p["width"], p["depth"], p["thickness"], int(p["holes"]), int(p["rows"])
    body = doc.addObject("PartDesign::Body", name)
    _pad(body, f"{name}Board", _sketch(body, f"{name}BoardSketch", 0.0, [(0, 0, w, d)]), t)
    start = (w - (n - 1) * p["pitch"]) / 2.0
    inset = p["row_inset"]
    ys = [inset + r * (d - 2 * inset) / (rows - 1) for r in range(rows)] if rows > 1 else [d / 2.0]
    circles = [(start + k * p["pitch"], y, p["hole_radius"]) for y in ys for k in range(n)]
    pocket = body.newObject("PartDesign::Pocket", f"{name}Holes")
    pocket.Profile = _sketch(body, f"{name}HoleSketch", t, circles=circles)
    pocket.Length = p["hole_depth"]
    doc.recompute()
    _check(body)
    return body


#: The slatted bench of Part boxes and a Draft array in an App::Part: two bearers across the
#: depth, and ten slats 1875 x 80 x 22 along the width at a 100 mm pitch, one Part::Box and a
#: Draft ortho array of it (plain, or of links).
SLAT_BENCH = {"width": 1875.0, "slat": 80.0, "slat_thickness": 22.0, "pitch": 100.0, "slats": 10,
              "bearer": 60.0, "bearer_height": 400.0, "bearer_inset": 150.0}


def slat_bench(doc, name="SlatBench", use_link=False, **sizes):
    """An App::Part of two Part::Box bearers and a Draft array ("Slats") of a Part::Box slat.
    Returns the container, recomputed. Needs Draft (FreeCAD's own Python)."""
    import Draft

    b = dict(SLAT_BENCH, **sizes)
    w, n, pitch = b["width"], int(b["slats"]), b["pitch"]
    depth = (n - 1) * pitch + b["slat"]
    container = doc.addObject("App::Part", name)
    container.Label = name
    members = []
    for k, x in enumerate((b["bearer_inset"], w - b["bearer_inset"] - b["bearer"])):
        bearer = doc.addObject("Part::Box", f"{name}Bearer")
        bearer.Label = "Bearer" if k == 0 else f"Bearer{k:03d}"
        bearer.Length, bearer.Width, bearer.Height = b["bearer"], depth, b["bearer_height"]
        bearer.Placement.Base = V(x, 0.0, 0.0)
        members.append(bearer)
    slat = doc.addObject("Part::Box", f"{name}Slat")
    slat.Label = "Slat"
    slat.Length, slat.Width, slat.Height = w, b["slat"], b["slat_thickness"]
    slat.Placement.Base = V(0.0, 0.0, b["bearer_height"])
    doc.recompute()
    array = Draft.make_ortho_array(slat, v_x=V(0.0, pitch, 0.0), v_y=V(0.0, 0.0, 1.0), v_z=V(1.0, 0.0, 0.0),
                                   n_x=n, n_y=1, n_z=1, use_link=use_link)
    array.Label = "Slats"
    members += [slat, array]
    for obj in members:
        container.addObject(obj)
    doc.recompute()
    return container
