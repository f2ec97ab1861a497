"""A picture of what a model is for: its functional surfaces and named dimensions drawn on it.

``sar analyze IN --picture PNG`` writes one::

    from SARWorkbench.ops.function_picture import function_marks, function_png
    function_png(found, "sofa-function.png")      # found: ops.analyze_file's FileAnalysis

Each surface (seat, arms, sleeping surface, top) is a thin translucent slab at its level over
the area its upward triangles cover; each dimension is a measuring rod beside the model along
its axis, one per range (both arms of an arm width), from its low end to its high end; all
labelled with their name and length. Colours: :data:`SURFACE_COLORS`, :data:`DIMENSION_COLORS`.
"""

import numpy as np

from .. import io
from .render import Mark, _box_corners, render_png

#: Colours of the functional surfaces (RGB 0..1), by name.
SURFACE_COLORS = {"seat": (0.93, 0.42, 0.12), "arms": (0.55, 0.3, 0.75), "sleeping": (0.2, 0.45, 0.85),
                  "top": (0.15, 0.6, 0.35)}

#: Colours of the dimensions' rods, in the order the analysis lists them.
DIMENSION_COLORS = ((0.85, 0.15, 0.2), (0.1, 0.45, 0.8), (0.2, 0.6, 0.2), (0.75, 0.35, 0.0),
                    (0.5, 0.25, 0.7), (0.0, 0.55, 0.6), (0.6, 0.45, 0.1), (0.35, 0.35, 0.35),
                    (0.8, 0.2, 0.6))

#: A surface's slab is this share of the model's largest extent thick, a rod this share wide,
#: and rods stand this share apart from the model and from each other.
SURFACE_THICKNESS = 0.012
ROD_WIDTH = 0.012
ROD_GAP = 0.045

SURFACE_OPACITY = 0.3
ROD_OPACITY = 0.9


def function_marks(analysis, up, unit=""):
    """The surfaces and dimensions of an analysis as marks for :func:`.render.render_png`.

    Parameters
    ----------
    analysis : core Analysis
    up : "y" or "z"
        The model's up axis; rods stand in front of the model (the side the picture's camera
        sees: -y for Z up, +z for Y up) and, for height, at its left.
    unit : str
        Written after the lengths in the labels.

    Returns
    -------
    list of Mark
        In the mesh's coordinates (the analysis frame turned back when it has one).
    """
    lo = np.array([a.lo for a in analysis.axes], dtype=np.float64)
    hi = np.array([a.hi for a in analysis.axes], dtype=np.float64)
    size = float((hi - lo).max())
    function = analysis.function
    if function is None:
        return []
    vertical = function.up
    depth = 2 if up == "y" else 1
    # the front is where the camera looks from: low y for Z up, high z for Y up (see render_png)
    front = 1.0 if up == "y" else -1.0
    marks = []
    suffix = f" {unit}" if unit else ""
    for surface in function.surfaces:
        box = np.array(surface.box, dtype=np.float64)
        box[0, vertical] = surface.level - SURFACE_THICKNESS * size
        box[1, vertical] = surface.level
        marks.append(Mark(_turned(box, analysis), SURFACE_COLORS.get(surface.name, (0.5, 0.5, 0.5)),
                          SURFACE_OPACITY, f"{surface.name} at {surface.level:.4g}{suffix}"))
    # rods: height ones at the front left, stepping out to the left; others along the front (or
    # the right side, for depth), stepping out forward (or rightward)
    placed = {}
    for k, dimension in enumerate(function.dimensions):
        i = dimension.axis
        color = DIMENSION_COLORS[k % len(DIMENSION_COLORS)]
        step = placed.get(i, 0) + 1
        placed[i] = step
        for r, (a, b) in enumerate(dimension.ranges):
            box = np.empty((2, 3))
            box[:, i] = (a, b)
            offset = ROD_GAP * size * step
            half = 0.5 * ROD_WIDTH * size
            others = [j for j in range(3) if j != i]
            for j in others:
                if i == vertical:
                    # in front of the left end, stepping out to the left
                    at = lo[j] - offset if j != depth else (hi[j] + 2 * half if front > 0 else lo[j] - 2 * half)
                elif j == vertical:
                    at = lo[j]                      # on the floor
                elif i == depth:
                    at = hi[j] + offset             # along the right side
                else:
                    at = hi[j] + offset if front > 0 else lo[j] - offset   # along the front
                box[:, j] = (at - half, at + half)
            label = f"{dimension.name} {dimension.length:.4g}{suffix}" if r == 0 else None
            # a height's label at the rod's top (the rods start together on the floor)
            at = box.mean(axis=0)
            if i == vertical:
                at[i] = b
            marks.append(Mark(_turned(box, analysis), color, ROD_OPACITY, label, _turned_point(at, analysis)))
    return marks


def _turned(box, analysis):
    """(8, 3) corners of a box given in the analysis frame, in the mesh's coordinates."""
    corners = _box_corners(box)
    return corners @ analysis.frame if analysis.frame is not None else corners


def _turned_point(point, analysis):
    return point @ analysis.frame if analysis.frame is not None else point


def function_png(found, path=None, size=(900, 650)):
    """Render a file's analysis with its surfaces and dimensions (see the module docstring).

    Parameters
    ----------
    found : FileAnalysis
        From :func:`SARWorkbench.ops.analyze_file`.
    path : str or Path, optional
        Where to write the PNG (atomically).
    size : (int, int)

    Returns
    -------
    bytes
        The PNG.

    Raises
    ------
    FileError
        When the folder cannot take it, or ``path`` is the model or a file it uses (nothing is
        written then).
    """
    marks = function_marks(found.analysis, found.up, found.unit)
    data = render_png(found.asset, up=found.up, size=size, marks=marks)
    if path is not None:
        io.atomic_write(path, data, protect=io.referenced.input_files(found.path) | set(found.asset.sources))
    return data
