"""Small offscreen pictures of variants for the catalogue's index page.

A thin wrapper over :func:`SARWorkbench.ops.render.render_png` (VTK, EGL without a display), so
every variant of a catalogue is drawn from the same camera and at the same scale.
"""

#: Thumbnail size in pixels (width, height).
THUMBNAIL_SIZE = (320, 240)


def thumbnail_png(mesh, asset=None, up="z", bounds=None, size=THUMBNAIL_SIZE):
    """PNG bytes of a mesh (drawn with an asset's materials and textures when one is given).

    Parameters
    ----------
    mesh : core Mesh
        What to draw; for an asset, its resized geometry (same vertex order).
    asset : io Asset, optional
    up : "z" or "y"
    bounds : (2, 3) float, optional
        The box the camera frames: give every variant the same one to draw them at one scale.
    size : (int, int)
    """
    from SARWorkbench.ops.render import render_png

    if asset is not None and asset.scene is not None:
        return render_png(asset, mesh=mesh, up=up, bounds=bounds, size=size)
    return render_png(mesh, up=up, bounds=bounds, size=size)
