"""How the slabs look: the ``ShowSlabs`` modes and the colour of a slab by its stretch density
(shared by the view provider that draws them and the task panel's legend)."""

#: ``ShowSlabs`` values, in the order SAR_ToggleSlabs cycles through them.
SLAB_MODES = ("None", "X", "Y", "Z", "All")
#: The stretch-density scale: a slab that keeps its size (0), one that stretches like naive
#: scaling of its axis (1, the slab colour, yellow by default), and one that takes
#: ``DENSITY_HIGH`` times that or more (red).
DENSITY_KEEPS = (0.45, 0.72, 1.0)
DENSITY_HIGH_COLOR = (0.86, 0.12, 0.1)
DENSITY_HIGH = 3.0


def density_color(density, naive=(1.0, 0.82, 0.0)):
    """The colour of a slab that stretches ``density`` times as much as naive scaling would.

    Parameters
    ----------
    density : float
        ratio * extent / length (:func:`SARWorkbench.freecad.display.stretch_density`).
    naive : (3,) float
        The colour at density 1 (the SlabColor).

    Returns
    -------
    (3,) float
        DENSITY_KEEPS at 0, ``naive`` at 1, DENSITY_HIGH_COLOR at DENSITY_HIGH and beyond,
        linear in between.
    """
    d = max(0.0, float(density))
    if d <= 1.0:
        a, b, t = DENSITY_KEEPS, naive, d
    else:
        a, b, t = naive, DENSITY_HIGH_COLOR, min(1.0, (d - 1.0) / (DENSITY_HIGH - 1.0))
    return tuple(x + (y - x) * t for x, y in zip(a, b))
