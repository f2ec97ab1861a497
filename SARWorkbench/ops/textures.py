"""Test textures drawn with PIL: a checkerboard with marks that show orientation and mirroring,
and a wood grain, for pictures and tests of the texture correction."""

import numpy as np


def checker_image(size=512, squares=8, colors=((235, 235, 230), (40, 90, 160)), marks=True):
    """A test texture: a checkerboard with a small arrow-like mark in each square.

    The marks show orientation and mirroring, which a plain checker hides.

    Returns
    -------
    PIL.Image
        RGB, ``size`` x ``size``.
    """
    from PIL import Image, ImageDraw

    cell = size // squares
    y, x = np.mgrid[0:size, 0:size]
    board = ((x // cell + y // cell) % 2).astype(np.uint8)
    palette = np.array(colors, dtype=np.uint8)
    image = Image.fromarray(palette[board])
    if marks:
        draw = ImageDraw.Draw(image)
        for row in range(squares):
            for col in range(squares):
                x0, y0 = col * cell, row * cell
                ink = tuple(int(c) for c in palette[1 - (row + col) % 2])
                # an "L": a vertical bar and a foot to the right, so u and v directions show
                draw.rectangle([x0 + cell * 0.25, y0 + cell * 0.2, x0 + cell * 0.38, y0 + cell * 0.75],
                               fill=ink)
                draw.rectangle([x0 + cell * 0.25, y0 + cell * 0.62, x0 + cell * 0.7, y0 + cell * 0.75],
                               fill=ink)
    return image


def wood_image(size=512, rings=7, knots=3, seed=1):
    """A generated wood-grain texture, RGB ``size`` x ``size``, tiling seamlessly.

    The grain runs along u with a slow wobble, fine streaks and a few dark knots, so that a
    smeared copy (knots drawn out into long ellipses, grain gone flat) is easy to tell apart.
    """
    from PIL import Image

    rng = np.random.default_rng(seed)
    v, u = np.mgrid[0:size, 0:size] / size
    # whole numbers of periods along u and v keep the tile seamless
    wobble = sum(a * np.sin(2 * np.pi * (k * u + rng.random())) for k, a in ((1, 0.05), (3, 0.02), (7, 0.006)))
    phase = v + wobble
    for _ in range(knots):
        cu, cv = rng.random(2)
        du = (u - cu + 0.5) % 1.0 - 0.5
        dv = (v - cv + 0.5) % 1.0 - 0.5
        r2 = (du / 0.06) ** 2 + (dv / 0.035) ** 2
        phase = phase + 0.05 * np.exp(-r2)  # rings bend around the knot
    grain = 0.5 + 0.5 * np.sin(2 * np.pi * rings * phase)
    streaks = np.sin(2 * np.pi * (rings * 9) * (v + 0.3 * wobble)) * 0.5 + 0.5
    t = 0.65 * grain ** 2.5 + 0.15 * streaks ** 4
    for _ in range(knots):
        cu, cv = rng.random(2)
        du = (u - cu + 0.5) % 1.0 - 0.5
        dv = (v - cv + 0.5) % 1.0 - 0.5
        r2 = (du / 0.04) ** 2 + (dv / 0.028) ** 2
        t = np.maximum(t, 0.95 * np.exp(-r2 ** 1.5))
    t = np.clip(t, 0, 1)[..., None]
    light, dark = np.array([222, 178, 122]), np.array([118, 70, 34])
    return Image.fromarray((light * (1 - t) + dark * t).astype(np.uint8))


# --------------------------------------------------------------------------------------------
# internals
