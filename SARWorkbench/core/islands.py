"""Texture islands that do not tile: atlas regions and placed prints.

The UV correction (:mod:`.uv`) re-tiles a stretched island: its texture repeats at its density.
That is right for a texture made to repeat (wood, fabric) and wrong for one that is not: an
island that uses a sub-rectangle of an atlas shared with other islands would reach into its
neighbours' regions (a white band, a second lock), and a print laid once over a surface would
repeat and gain a stripe. Such islands keep their UVs (the texture stretches, as naive scaling
draws it), so their UVs never leave their own region (``docs/texture.md``).

With B_i = [u_lo, u_hi] x [v_lo, v_hi] the UV box of island i and g_i its group (a file part:
the OBJ reader makes one per material, so one group is one texture):

- *within one repeat*: floor(u_lo + o) = floor(u_hi - o) and the same for v (o =
  ``ISLAND_OVERLAP``): an island whose UVs run past a repeat's edge tiles;
- *atlas*: its box lies in the unit square [0, 1]^2 (to o) and overlaps no other island's box
  of its group by o in both u and v, its group holding two islands or more, every one of them
  in the unit square (islands on one repeating texture lie over each other in UV space, or
  wherever the world puts them; an atlas lays them side by side in the texture's one image);
- *print*: within one repeat, alone in its group, and filling ``PRINT_FILL`` of the repeat in
  u and in v.

Islands whose UVs are all one point (a colour) are neither: a resize cannot move their texture.
"""

from dataclasses import dataclass

import numpy as np

from . import tol
from .components import group_range
from .parts import touching_pairs


@dataclass(frozen=True)
class TextureIslands:
    """The UV islands of a mesh and which of them do not tile.

    group : (k,) int64
        Each island's group (the file part of its first vertex; 0 without groups).
    lo, hi : (k, 2) float
        Each island's UV box.
    atlas, print : (k,) bool
        Islands in a region of an atlas, islands holding a placed print.
    """

    group: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    atlas: np.ndarray
    print: np.ndarray

    @property
    def count(self):
        return len(self.group)

    @property
    def fixed(self):
        """(k,) bool: islands whose UVs a resize keeps (atlas regions and prints)."""
        return self.atlas | self.print

    def to_dict(self):
        return {"islands": int(self.count), "atlas": int(self.atlas.sum()), "print": int(self.print.sum()),
                "kept": [int(i) for i in np.flatnonzero(self.fixed)][:100]}


def texture_islands(uvs, islands, groups=None, used=None):
    """Find the islands that do not tile (see the module docstring).

    Parameters
    ----------
    uvs : (n, 2) float
    islands : (n,) int
        Island of each vertex, 0..k-1, every label used (:func:`.uv.uv_islands`).
    groups : (n,) int, optional
        Group of each vertex (the file's parts); None is one group.
    used : (n,) bool, optional
        Vertices some triangle uses (the others are left out of the boxes; an island of unused
        vertices only tiles).

    Returns
    -------
    TextureIslands
    """
    uvs = np.asarray(uvs, dtype=np.float64)
    islands = np.asarray(islands, dtype=np.int64)
    if uvs.shape != (len(islands), 2):
        raise ValueError(f"uvs must be (n, 2) for the n = {len(islands)} vertices, got {uvs.shape}")
    k = int(islands.max()) + 1 if len(islands) else 0
    if not k:
        empty = np.zeros(0, bool)
        return TextureIslands(np.zeros(0, np.int64), np.zeros((0, 2)), np.zeros((0, 2)), empty, empty)
    lo, hi = group_range(uvs, islands)
    first = np.full(k, len(islands), np.int64)
    np.minimum.at(first, islands, np.arange(len(islands)))
    group = np.zeros(k, np.int64) if groups is None else np.asarray(groups, dtype=np.int64)[first]
    real = np.ones(k, bool)
    if used is not None:
        real = np.bincount(islands[np.asarray(used, bool)], minlength=k) > 0
    margin = tol.ISLAND_OVERLAP
    within = np.all(np.floor(lo + margin) == np.floor(hi - margin), axis=1) & real
    unit = np.all((lo >= -margin) & (hi <= 1.0 + margin), axis=1) & real
    point = np.all(hi - lo <= margin, axis=1)
    # boxes of one group overlap when they share the margin in u and in v: a third coordinate
    # puts each group two units from the next, so boxes of two groups never meet
    third = 3.0 * group[real]
    box_lo = np.column_stack([lo[real], third])
    box_hi = np.column_stack([hi[real], third + 1.0])
    index = np.flatnonzero(real)
    pairs = index[touching_pairs(box_lo, box_hi, -margin)] if len(index) > 1 else np.zeros((0, 2), np.int64)
    overlapped = np.bincount(pairs.ravel(), minlength=k) > 0
    # per group: its islands, and those that leave the unit square (points aside)
    names, inverse = np.unique(group, return_inverse=True)
    size = np.bincount(inverse, weights=real, minlength=len(names))[inverse]
    astray = np.bincount(inverse, weights=real & ~unit & ~point, minlength=len(names))[inverse]
    atlas = unit & ~point & ~overlapped & (size >= 2) & (astray == 0)
    filled = np.all(hi - lo >= tol.PRINT_FILL, axis=1)
    printed = within & (size == 1) & filled & ~point
    return TextureIslands(group, lo, hi, atlas, printed)
