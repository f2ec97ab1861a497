"""Cut lists: each part of a piece of furniture, its sorted dimensions, volume and whether it is a
board, with identical parts counted.

Library functions for every front end: ``sar parts``, the catalogue's ``--parts`` and the
FreeCAD Export (which measures its solids with :func:`measure_part` on their tessellation, or
passes exact figures to :class:`PartRecord` directly). numpy only, plus the csv module.
"""

import csv
import io as _stdio
import re
from dataclasses import dataclass, field

import numpy as np

#: A part is a board when it fills its box to at least this share: a board with its edges
#: rounded or chamfered by a few mm still fills 99% of an 18 mm thick box, a turned foot (a
#: cylinder fills pi/4 of its box) or a knob far less.
BOARD_FILL = 0.98

#: Parts whose sorted dimensions agree to this (mm) and whose volumes agree to
#: :data:`SAME_VOLUME` are counted as one row: far above float noise of a resize, far below
#: what a saw cuts to.
SAME_SIZE_MM = 0.01
SAME_VOLUME = 1e-4

#: The columns of cutlist.csv, in order.
COLUMNS = ("name", "material", "quantity", "length_mm", "width_mm", "thickness_mm", "volume_mm3",
           "is_board", "files")


@dataclass
class PartRecord:
    """One part as measured.

    name : str
    material : str
        "" when the file names none.
    dimensions_mm : (3,) float
        Length, width, thickness: the part's box edges, longest first.
    volume_mm3 : float
    is_board : bool
    file : str
        Where the part was written ("" when it was not).
    """

    name: str
    material: str
    dimensions_mm: tuple
    volume_mm3: float
    is_board: bool
    file: str = ""


@dataclass
class CutListRow:
    """One distinct part and how many of it there are."""

    name: str
    material: str
    quantity: int
    dimensions_mm: tuple
    volume_mm3: float
    is_board: bool
    files: list = field(default_factory=list)
    members: list = field(default_factory=list)  # indices of its parts in the records given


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


def measure_part(vertices, faces, name="part", material="", volume_mm3=None):
    """Measure one closed part (mm).

    Parameters
    ----------
    vertices : (n, 3) float
        In mm.
    faces : (m, 3) int
    name, material : str
    volume_mm3 : float, optional
        The exact volume when the caller has it (a B-rep's); else the mesh's.

    Returns
    -------
    PartRecord
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    frame = box_frame(v, f)
    extents = np.ptp(v[np.unique(f)] @ frame.T, axis=0)
    dimensions = tuple(float(d) for d in sorted(extents, reverse=True))
    volume = float(volume_mm3) if volume_mm3 is not None else abs(mesh_volume(v, f))
    box = float(np.prod(extents))
    is_board = bool(box > 0 and volume / box >= BOARD_FILL)
    return PartRecord(str(name), str(material or ""), dimensions, volume, is_board)


def group_parts(records):
    """Identical parts counted once: same material, dimensions and volume, board or not.

    Parameters
    ----------
    records : list of PartRecord

    Returns
    -------
    list of CutListRow
        In order of each distinct part's first appearance. The row's name is its parts' common
        name, or their distinct names joined with " / ".
    """
    rows, members = [], []
    for index, record in enumerate(records):
        for row, names in zip(rows, members):
            if (row.material == record.material and row.is_board == record.is_board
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
                                   record.volume_mm3, record.is_board, [record.file], [index]))
            members.append([record.name])
    for row, names in zip(rows, members):
        # "door", "door 2": copies numbered apart are one name in the list; so are identical
        # parts numbered without a space, as FreeCAD numbers copies ("Shelf", "Shelf001",
        # "Leg1", "Leg2"; a part alone keeps its number: "Panel600")
        bases = [re.sub(r"\s+\d+$", "", n) or n for n in names]
        if len(names) > 1:
            bases = [re.sub(r"(?<=\D)\d+$", "", n) for n in bases]
        bases = list(dict.fromkeys(bases))
        row.name = " / ".join(bases)
        row.files = [f for f in row.files if f]
    return rows


def cutlist_csv(rows):
    """The cut list as CSV text (:data:`COLUMNS`; mm to 0.01, volumes to 1 mm^3)."""
    out = _stdio.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(COLUMNS)
    for row in rows:
        length, width, thickness = row.dimensions_mm
        writer.writerow([row.name, row.material, row.quantity, f"{length:.2f}", f"{width:.2f}",
                         f"{thickness:.2f}", f"{row.volume_mm3:.0f}", "yes" if row.is_board else "no",
                         " ".join(row.files)])
    return out.getvalue()


def read_cutlist(text):
    """Rows of a cutlist.csv as dicts with numbers (for tests and scripts)."""
    rows = []
    for raw in csv.DictReader(_stdio.StringIO(text)):
        rows.append({"name": raw["name"], "material": raw["material"], "quantity": int(raw["quantity"]),
                     "dimensions_mm": (float(raw["length_mm"]), float(raw["width_mm"]), float(raw["thickness_mm"])),
                     "volume_mm3": float(raw["volume_mm3"]), "is_board": raw["is_board"] == "yes",
                     "files": raw["files"].split()})
    return rows
