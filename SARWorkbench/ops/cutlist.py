"""Cut lists a workshop imports: each distinct part once with its quantity, its length along the
grain, width and thickness, material, grain (or free to rotate), edge banding per side and label,
boards and hardware apart.

Library functions for every front end: ``sar parts``, the catalogue's ``--parts`` and the
FreeCAD Export (which measures its solids with :func:`measure_part` on their tessellation, or
passes exact figures to :class:`PartRecord` directly). numpy only, plus the csv module.

A board's three dimensions are its box edges in its own frame: thickness the shortest, length
the face edge along the grain, width the other face edge. The grain comes from the caller (a
family's definition, a FreeCAD property) as a direction; without one it runs along the longest
face edge. Materials without grain (:data:`GRAINLESS`) may be turned on the sheet. Edge banding
is per side of the board: ``L1``/``L2`` the two long edges (running along the length), ``W1``/
``W2`` the two short ones, as cut-list optimisers name them.
"""

import csv
import io as _stdio
import re
from dataclasses import dataclass, field
from xml.sax.saxutils import escape

import numpy as np

from ..core.patterns import part_patterns
from ..io.names import CUTLIST_LAYOUTS

#: A part is a board when it fills its box to at least this share: a board with its edges
#: rounded or chamfered by a few mm still fills 99% of an 18 mm thick box, a turned foot (a
#: cylinder fills pi/4 of its box) or a knob far less.
BOARD_FILL = 0.98

#: Parts whose dimensions agree to this (mm) and whose volumes agree to
#: :data:`SAME_VOLUME` are counted as one row: far above float noise of a resize, far below
#: what a saw cuts to.
SAME_SIZE_MM = 0.01
SAME_VOLUME = 1e-4

#: Two directions are the same axis when their unit vectors' dot product is within this of 1:
#: a board's axes and a banded side's outward normal are both exact axes of its box, a grain
#: direction typed as (0, 0, 1) too; 1e-6 is a turn of 0.08 degrees.
SAME_AXIS = 1e-6

#: Words in a material's name that mean it has no grain (fibre and particle boards, plastics,
#: metals, glass): its parts may be turned on the sheet.
GRAINLESS = ("mdf", "hdf", "hardboard", "fibreboard", "fiberboard", "chipboard", "particle", "melamine",
             "osb", "acrylic", "plastic", "glass", "steel", "aluminium", "aluminum", "brass", "foam")

#: A board's sides, as cut-list optimisers name them: the long edges, then the short ones.
SIDES = ("L1", "L2", "W1", "W2")

#: The sections of a cut list: boards (cut from sheets) first, then hardware (bought or turned).
SECTIONS = ("board", "hardware")

#: The columns of cutlist.csv, in order; lengths in mm as the names say.
COLUMNS = ("section", "name", "label", "material", "quantity", "length_mm", "width_mm", "thickness_mm",
           "grain", "can_rotate", "band_L1", "band_L2", "band_W1", "band_W2", "volume_mm3", "is_board",
           "files")

#: The layouts :func:`cutlist_csv` writes: ours, and the CSV imports of two cut-list optimisers
#: (their columns in :data:`LAYOUT_COLUMNS`).
LAYOUTS = CUTLIST_LAYOUTS

#: The columns of the optimisers' imports, boards only (hardware is not cut from sheets).
#: CutList Optimizer (cutlistoptimizer.com) imports ``Length,Width,Qty,Material,Label,Enabled``
#: with the length along the grain when the stock has grain; OpenCutList's importer (the
#: SketchUp extension) maps ``name, count, length, width, thickness, material, tags`` (tags a
#: comma-separated list): we put the grain, rotation and banded sides there.
LAYOUT_COLUMNS = {
    "cutlistoptimizer": ("Length", "Width", "Qty", "Material", "Label", "Enabled"),
    "opencutlist": ("Name", "Count", "Length", "Width", "Thickness", "Material", "Tags"),
}


@dataclass
class PartRecord:
    """One part as measured.

    name : str
    material : str
        "" when the file names none.
    dimensions_mm : (3,) float
        Length (along the grain), width, thickness; a part that is no board: its box edges,
        longest first.
    volume_mm3 : float
    is_board : bool
    file : str
        Where the part was written ("" when it was not).
    has_grain : bool
        False for a grainless material (:data:`GRAINLESS`) or no board: it may be turned.
    banding : tuple of str
        The banded sides (of :data:`SIDES`).
    axes : (3, 3) float or None
        The directions of the length, the width and the thickness in the part's coordinates
        (rows, a right-handed frame): what lays the part flat (:func:`flat_vertices`).
    """

    name: str
    material: str
    dimensions_mm: tuple
    volume_mm3: float
    is_board: bool
    file: str = ""
    has_grain: bool = True
    banding: tuple = ()
    axes: object = None

    @property
    def section(self):
        return SECTIONS[0] if self.is_board else SECTIONS[1]


@dataclass
class CutListRow:
    """One distinct part and how many of it there are.

    label : str
        The names of its parts as the model gives them, without counters ("door L / door R";
        "foot" for "foot 1" ... "foot 4"); ``name`` is what they have in common ("door").
    """

    name: str
    material: str
    quantity: int
    dimensions_mm: tuple
    volume_mm3: float
    is_board: bool
    files: list = field(default_factory=list)
    members: list = field(default_factory=list)  # indices of its parts in the records given
    label: str = ""
    has_grain: bool = True
    banding: tuple = ()

    @property
    def section(self):
        return SECTIONS[0] if self.is_board else SECTIONS[1]

    @property
    def can_rotate(self):
        """True when the part may be turned on the sheet (no grain to follow)."""
        return not (self.is_board and self.has_grain)


def has_grain(material):
    """False when the material's name says it has no grain (:data:`GRAINLESS`), else True."""
    words = re.findall(r"[a-z]+", str(material or "").lower())
    return not any(word.startswith(g) for word in words for g in GRAINLESS)


def mesh_volume(vertices, faces):
    """Volume enclosed by a closed, outward-oriented triangle mesh (cube of its unit).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    if not len(f):
        return 0.0
    centre = v[np.unique(f)].mean(axis=0)  # about the centre: less cancellation far from 0
    a, b, c = v[f[:, 0]] - centre, v[f[:, 1]] - centre, v[f[:, 2]] - centre
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def box_frame(vertices, faces):
    """Axes of the part's box: the file's own when they give the tightest box, else the
    directions of its largest flat faces (a board turned in the file, a slanted back panel).

    Returns
    -------
    (3, 3) float
        Rows are the box's axes (orthonormal).
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    candidates = [np.eye(3)]
    e1, e2 = v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]
    normals = np.cross(e1, e2)
    areas = np.linalg.norm(normals, axis=1)
    keep = areas > 0
    if keep.any():
        normals, areas = normals[keep] / areas[keep, None], areas[keep]
        first = normals[np.argmax(areas)]
        # the largest face's normal, then the largest face at right angles to it
        across = np.abs(normals @ first) < 1e-6
        if across.any():
            second = normals[across][np.argmax(areas[across])]
            second = second - (second @ first) * first
            second /= np.linalg.norm(second)
            candidates.append(np.array([first, second, np.cross(first, second)]))
    used = v[np.unique(f)]
    volumes = [np.prod(np.ptp(used @ frame.T, axis=0)) for frame in candidates]
    return candidates[int(np.argmin(volumes))]


def measure_part(vertices, faces, name="part", material="", volume_mm3=None, *, grain=None, banded=None,
                 extents_mm=None, frame=None):
    """Measure one closed part (mm).

    Parameters
    ----------
    vertices : (n, 3) float
        In mm.
    faces : (m, 3) int
    name, material : str
    volume_mm3 : float, optional
        The exact volume when the caller has it (a B-rep's); else the mesh's.
    grain : (3,) float, optional
        The grain's direction in the part's coordinates (a family's definition, a FreeCAD
        property): the board's length is its face edge closest to it. By default the longest
        face edge.
    banded : (k, 3) float, optional
        Outward normals of the board's banded edge faces, in the part's coordinates.
    extents_mm : (3,) float, optional
        The box's edges along ``frame``'s axes from the exact solid (never a tessellation, which
        falls short of a curved face); else from the vertices.
    frame : (3, 3) float, optional
        The box's axes as rows (:func:`box_frame` of the vertices by default).

    Returns
    -------
    PartRecord
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    frame = box_frame(v, f) if frame is None else np.asarray(frame, dtype=np.float64).reshape(3, 3)
    if extents_mm is None:
        extents = np.ptp(v[np.unique(f)] @ frame.T, axis=0)
    else:
        extents = np.asarray(extents_mm, dtype=np.float64).reshape(3)
    volume = float(volume_mm3) if volume_mm3 is not None else abs(mesh_volume(v, f))
    box = float(np.prod(extents))
    is_board = bool(box > 0 and volume / box >= BOARD_FILL)
    order = np.argsort(-extents, kind="stable")  # longest first
    if not is_board:
        dimensions = tuple(float(extents[k]) for k in order)
        return PartRecord(str(name), str(material or ""), dimensions, volume, False, has_grain=False,
                          axes=_right_handed(frame[order]))
    length_axis, width_axis, thickness_axis = (int(k) for k in order)
    if grain is not None:
        direction = _unit(grain)
        if abs(frame[width_axis] @ direction) > abs(frame[length_axis] @ direction) + SAME_AXIS:
            length_axis, width_axis = width_axis, length_axis
    dimensions = (float(extents[length_axis]), float(extents[width_axis]), float(extents[thickness_axis]))
    axes = _right_handed(frame[[length_axis, width_axis, thickness_axis]])
    return PartRecord(str(name), str(material or ""), dimensions, volume, True,
                      has_grain=has_grain(material), banding=banded_sides(axes, banded), axes=axes)


def banded_sides(axes, normals):
    """The sides (of :data:`SIDES`) a board's banded edges are, from their outward normals.

    Parameters
    ----------
    axes : (3, 3) float
        :attr:`PartRecord.axes`: length, width, thickness directions.
    normals : (k, 3) float or None

    Returns
    -------
    tuple of str
    """
    sides = set()
    for normal in np.asarray(normals if normals is not None else np.empty((0, 3)), dtype=np.float64).reshape(-1, 3):
        normal = _unit(normal)
        along, across = axes[0] @ normal, axes[1] @ normal
        if abs(abs(across) - 1.0) <= SAME_AXIS:      # a long edge: its face looks across the width
            sides.add("L1" if across < 0 else "L2")
        elif abs(abs(along) - 1.0) <= SAME_AXIS:     # a short edge, at an end of the length
            sides.add("W1" if along < 0 else "W2")
    return tuple(side for side in SIDES if side in sides)


def _right_handed(axes):
    """(3, 3) float: the rows as given, the third turned round if they make a left-handed frame
    (laying a part flat turns it, never mirrors it)."""
    axes = np.array(axes, dtype=np.float64)
    if np.linalg.det(axes) < 0:
        axes[2] = -axes[2]
    return axes


def flat_vertices(vertices, axes):
    """A part laid flat for nesting: its length along x, width along y, thickness along z, its
    box's minimum corner at the origin (mm).

    Parameters
    ----------
    vertices : (n, 3) float
        The part where it stands (mm).
    axes : (3, 3) float
        :attr:`PartRecord.axes`.

    Returns
    -------
    (n, 3) float
    """
    flat = np.asarray(vertices, dtype=np.float64) @ np.asarray(axes, dtype=np.float64).T
    return flat - flat.min(axis=0)


def _unit(vector):
    v = np.asarray(vector, dtype=np.float64).reshape(3)
    length = np.linalg.norm(v)
    if not length > 0:
        raise ValueError(f"a direction needs a nonzero vector, got {v.tolist()}")
    return v / length


#: Words that tell copies of one part apart by where they sit or a number ("door L", "door R", "door 2"):
#: the cut list's name leaves them out, its label keeps them.
SIDE_WORDS = r"\s+(?:L|R|left|right|\d+)$"


def group_parts(records):
    """Identical parts counted once: same material, dimensions, volume, grain and banding.

    Parameters
    ----------
    records : list of PartRecord

    Returns
    -------
    list of CutListRow
        Boards, then hardware, each in order of its first appearance. The row's name is its
        parts' common name, or their distinct names joined with " / "; its label lists the
        parts' own names ("door L / door R").
    """
    rows, members = [], []
    for index, record in enumerate(records):
        for row, names in zip(rows, members):
            if (row.material == record.material and row.is_board == record.is_board
                    and row.has_grain == record.has_grain and tuple(row.banding) == tuple(record.banding)
                    and np.allclose(row.dimensions_mm, record.dimensions_mm, rtol=0, atol=SAME_SIZE_MM)
                    and abs(row.volume_mm3 - record.volume_mm3) <= SAME_VOLUME * max(row.volume_mm3, 1.0)):
                row.quantity += 1
                row.files.append(record.file)
                row.members.append(index)
                if record.name not in names:
                    names.append(record.name)
                break
        else:
            rows.append(CutListRow(record.name, record.material, 1, record.dimensions_mm,
                                   record.volume_mm3, record.is_board, [record.file], [index],
                                   has_grain=record.has_grain, banding=tuple(record.banding)))
            members.append([record.name])
    for row, names in zip(rows, members):
        # "door", "door 2", "door L": copies told apart by a number or a side are one name in
        # the list; so are identical parts numbered without a space, as FreeCAD numbers copies
        # ("Shelf", "Shelf001", "Leg1", "Leg2"; a part alone keeps its number: "Panel600")
        bases = [re.sub(SIDE_WORDS, "", n) or n for n in names]
        if len(names) > 1:
            bases = [re.sub(r"(?<=\D)\d+$", "", n) for n in bases]
        bases = list(dict.fromkeys(bases))
        row.name = " / ".join(bases)
        # the label tells copies apart where the model does by side ("door L / door R"), not
        # by a counter ("foot 1" ... "foot 4", FreeCAD's "Leg1" ... "Leg4" are "foot", "Leg")
        labels = [re.sub(r"\s+\d+$", "", n) or n for n in names]
        if len(names) > 1:
            labels = [re.sub(r"(?<=\D)\d+$", "", n) or n for n in labels]
        row.label = " / ".join(dict.fromkeys(labels))
        row.files = [f for f in row.files if f]
    return sorted(rows, key=lambda row: SECTIONS.index(row.section))


def cutlist_csv(rows, layout="sar"):
    """The cut list as CSV text.

    Parameters
    ----------
    rows : list of CutListRow
    layout : str
        "sar" (:data:`COLUMNS`: boards then hardware, mm to 0.01, volumes to 1 mm^3), or the
        import of a cut-list optimiser (:data:`LAYOUT_COLUMNS`, boards only, mm).
    """
    if layout not in LAYOUTS:
        raise ValueError(f"cut list layout must be one of {', '.join(LAYOUTS)}, got {layout!r}")
    out = _stdio.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(COLUMNS if layout == "sar" else LAYOUT_COLUMNS[layout])
    for row in rows:
        length, width, thickness = (f"{d:.2f}" for d in row.dimensions_mm)
        if layout == "sar":
            grain = "" if not row.is_board else ("length" if row.has_grain else "none")
            bands = ["yes" if side in row.banding else "no" for side in SIDES]
            writer.writerow([row.section, row.name, row.label, row.material, row.quantity, length, width,
                             thickness, grain, "yes" if row.can_rotate else "no", *bands,
                             f"{row.volume_mm3:.0f}", "yes" if row.is_board else "no", " ".join(row.files)])
        elif not row.is_board:
            continue
        elif layout == "cutlistoptimizer":
            writer.writerow([length, width, row.quantity, row.material, row.label or row.name, "true"])
        else:
            tags = ["grain" if row.has_grain else "can-rotate", *(f"band-{side}" for side in row.banding)]
            writer.writerow([row.label or row.name, row.quantity, length, width, thickness, row.material,
                             ",".join(tags)])
    return out.getvalue()


def read_cutlist(text):
    """Rows of a cutlist.csv (:data:`COLUMNS`) as dicts with numbers (for tests and scripts)."""
    rows = []
    for raw in csv.DictReader(_stdio.StringIO(text)):
        rows.append({"section": raw["section"], "name": raw["name"], "label": raw["label"],
                     "material": raw["material"], "quantity": int(raw["quantity"]),
                     "dimensions_mm": (float(raw["length_mm"]), float(raw["width_mm"]), float(raw["thickness_mm"])),
                     "grain": raw["grain"], "can_rotate": raw["can_rotate"] == "yes",
                     "banding": tuple(side for side in SIDES if raw[f"band_{side}"] == "yes"),
                     "volume_mm3": float(raw["volume_mm3"]), "is_board": raw["is_board"] == "yes",
                     "files": raw["files"].split()})
    return rows


#: The part sheet's drawing: a cell per board this wide (px) with room for its labels, the
#: longest board this long in it, and the banded edges drawn this thick (px).
SHEET_CELL_PX = (380, 120)
SHEET_LONGEST_PX = 300
SHEET_BAND_PX = 5


def part_sheet_svg(rows, title="Part sheet", columns=3):
    """The part sheet as SVG text: each distinct board drawn to one scale with its length and
    width, thickness, quantity, label, material, grain and banded edges; the hardware listed
    below. Lengths in mm, as the sheet says.

    Parameters
    ----------
    rows : list of CutListRow
    title : str
    columns : int

    Returns
    -------
    str
    """
    boards = [r for r in rows if r.is_board]
    hardware = [r for r in rows if not r.is_board]
    width_px, labels_px = SHEET_CELL_PX
    longest = max([r.dimensions_mm[0] for r in boards] + [r.dimensions_mm[1] for r in boards] + [1.0])
    scale = SHEET_LONGEST_PX / longest  # px per mm, the same for every board
    cell_h = labels_px + scale * max([r.dimensions_mm[1] for r in boards] + [0.0])
    num_rows = -(-len(boards) // columns) if boards else 0
    top = 70
    height = top + num_rows * cell_h + 40 + 22 * (len(hardware) + 1)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{columns * width_px}" height="{height}" '
           f'viewBox="0 0 {columns * width_px} {height}" font-family="sans-serif" font-size="13">',
           '<rect width="100%" height="100%" fill="white"/>',
           f'<text x="10" y="24" font-size="18" font-weight="bold">{escape(title)}</text>',
           f'<text x="10" y="46" class="units">all lengths in mm; boards drawn to one scale '
           f'(1 mm = {scale:.3g} px); length runs along the grain; banded edges drawn thick</text>']
    for k, row in enumerate(boards):
        x0, y0 = (k % columns) * width_px + 60, top + (k // columns) * cell_h + 20
        length, width, thickness = row.dimensions_mm
        w, h = length * scale, width * scale
        out.append(f'<g class="board" data-name="{escape(row.name)}">')
        out.append(f'<text x="{x0}" y="{y0}" font-weight="bold">{row.quantity} × {escape(row.name)}</text>')
        out.append(f'<text x="{x0}" y="{y0 + 16}">{escape(row.label)}</text>')
        rx, ry = x0, y0 + 30
        out.append(f'<rect x="{rx:.1f}" y="{ry:.1f}" width="{w:.1f}" height="{h:.1f}" fill="#f3e6d0" '
                   'stroke="#333" stroke-width="1"/>')
        sides = {"L1": (rx, ry + h, rx + w, ry + h), "L2": (rx, ry, rx + w, ry),
                 "W1": (rx, ry, rx, ry + h), "W2": (rx + w, ry, rx + w, ry + h)}
        for side in row.banding:
            ax, ay, bx, by = sides[side]
            out.append(f'<line class="band" data-side="{side}" x1="{ax:.1f}" y1="{ay:.1f}" x2="{bx:.1f}" '
                       f'y2="{by:.1f}" stroke="#c8641e" stroke-width="{SHEET_BAND_PX}"/>')
        if row.has_grain:
            gy = ry + h / 2
            out.append(f'<line class="grain" x1="{rx + 0.15 * w:.1f}" y1="{gy:.1f}" x2="{rx + 0.85 * w:.1f}" '
                       f'y2="{gy:.1f}" stroke="#8a6a3a" stroke-width="1.5"/>')
            out.append(f'<path d="M {rx + 0.85 * w:.1f} {gy:.1f} l -8 -4 l 0 8 z" fill="#8a6a3a"/>')
        out.append(f'<text x="{rx + w / 2:.1f}" y="{ry + h + 18:.1f}" text-anchor="middle">'
                   f'{length:.1f}</text>')
        out.append(f'<text x="{rx - 6:.1f}" y="{ry + h / 2:.1f}" text-anchor="end">{width:.1f}</text>')
        grain = "grain along the length" if row.has_grain else "no grain: may turn"
        bands = " ".join(row.banding) or "none"
        for line, text in enumerate((f"{length:.1f} × {width:.1f} × {thickness:.1f} mm",
                                     f"{row.material or 'material not given'}", f"{grain}; banding: {bands}")):
            out.append(f'<text x="{x0}" y="{ry + h + 36 + 16 * line:.1f}">{escape(text)}</text>')
        out.append("</g>")
    y = top + num_rows * cell_h + 30
    out.append(f'<text x="10" y="{y}" font-weight="bold">Hardware</text>')
    for k, row in enumerate(hardware):
        length, width, thickness = row.dimensions_mm
        text = (f"{row.quantity} × {row.name} ({row.material or 'material not given'}): "
                f"{length:.1f} × {width:.1f} × {thickness:.1f} mm")
        out.append(f'<text class="hardware" x="20" y="{y + 22 * (k + 1)}">{escape(text)}</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


#: A board's edge is hidden when other parts cover at least this share of it (a shelf's end
#: against a side, a side's top under the top board); an edge less covered shows and is banded.
HIDDEN_SHARE = 0.5


def visible_edges(lows, highs, axes, is_board, touch_mm=SAME_SIZE_MM):
    """Banding where no family says: the edges of each board that show in the assembly.

    An edge (a narrow face of a board, at an end of its length or its width) is hidden when
    other parts touch or cross it over :data:`HIDDEN_SHARE` of its area, or when it lies on the
    assembly's back (largest y: against the wall) or its underside (smallest z); the others show.
    Boards turned off the axes get none. The boards of one row (congruent, at one pitch along an
    axis: a bench's slats) band alike, every edge that shows on any of them, so that the cut
    list counts them as one row.

    Parameters
    ----------
    lows, highs : (k, 3) float
        Each part's box in the assembly (mm, x width, y depth with the front at the smallest y,
        z up).
    axes : list of (3, 3) float
        :attr:`PartRecord.axes` of each part.
    is_board : (k,) bool
    touch_mm : float
        Faces this close are touching.

    Returns
    -------
    list of (m, 3) float
        Per part, the outward normals of its edges that show (empty for hardware).
    """
    lows, highs = np.asarray(lows, dtype=np.float64), np.asarray(highs, dtype=np.float64)
    out = _own_visible_edges(lows, highs, axes, is_board, touch_mm)
    return _rows_band_alike(out, lows, highs, is_board)


def _rows_band_alike(shown, lows, highs, is_board):
    """The boards of one row (congruent boards at one pitch along an axis: slats, shelves) band
    alike, each every edge that shows on any of them: they are cut as one row of the cut list,
    interchangeable (the back slat of a bench banded as the front one)."""
    boards = np.flatnonzero(np.asarray(is_board, bool))
    if len(boards) < 3:
        return shown
    scale = float((highs.max(axis=0) - lows.min(axis=0)).max())
    out = list(shown)
    for axis in range(3):
        for run in part_patterns(lows[boards], highs[boards], np.zeros(len(boards)), axis, scale):
            members = boards[run]
            union = np.unique(np.round(np.vstack([shown[k] for k in members]), 9), axis=0)
            for k in members:
                out[k] = union
    return out


def _own_visible_edges(lows, highs, axes, is_board, touch_mm):
    """:func:`visible_edges` of each board by itself."""
    back, floor = highs[:, 1].max(), lows[:, 2].min()
    out = []
    for k in range(len(lows)):
        shown = []
        frame = np.asarray(axes[k], dtype=np.float64)
        aligned = np.all(np.isclose(np.abs(frame).max(axis=1), 1.0, rtol=0, atol=SAME_AXIS))
        if not is_board[k] or not aligned:
            out.append(np.empty((0, 3)))
            continue
        for direction in frame[:2]:  # the length's ends, the width's sides
            axis = int(np.argmax(np.abs(direction)))
            others = [a for a in range(3) if a != axis]
            for sign in (1.0, -1.0):
                plane = highs[k, axis] if sign > 0 else lows[k, axis]
                if (axis == 1 and sign > 0 and abs(plane - back) <= touch_mm) or \
                        (axis == 2 and sign < 0 and abs(plane - floor) <= touch_mm):
                    continue
                # parts whose box reaches the face's plane from outside (touching) or across it
                reach = ((lows[:, axis] <= plane + touch_mm) & (highs[:, axis] >= plane - touch_mm))
                reach[k] = False
                lo = np.maximum(lows[reach][:, others], lows[k, others])
                hi = np.minimum(highs[reach][:, others], highs[k, others])
                covered = np.clip(hi - lo, 0.0, None).prod(axis=1).sum()
                area = np.prod(highs[k, others] - lows[k, others])
                if covered < HIDDEN_SHARE * area:
                    normal = np.zeros(3)
                    normal[axis] = sign
                    shown.append(normal)
        out.append(np.array(shown).reshape(-1, 3))
    return out
