"""Texture-coordinate correction (the paper's section 4.2): textures repeat, never smear.

Not built yet (issue 3): until then a resize keeps the UVs as they are.
"""

import numpy as np


def correct_uvs(mesh, analysis, displacement, mode="gradient", uv_lambda=0.8):
    """UVs after moving each vertex by ``displacement`` (analysis frame), shape (n, 2)."""
    return np.array(mesh.uvs)
