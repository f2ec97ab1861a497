"""Tolerances of the engine, each with its reason. Lengths are relative to the part's extent."""

#: Relative area below which a triangle counts as degenerate (area < DEGENERATE_AREA * extent**2).
#: Below this the cross product is float noise, so the triangle has no trustworthy normal: it
#: neither protects a range nor counts in distortion figures (it still moves with the map).
DEGENERATE_AREA = 1e-14

#: Relative length below which a gap between protected ranges is not a slab. Gaps this narrow are
#: float noise between features that touch; stretching them would stretch a sliver.
MIN_SLAB = 1e-6

#: Relative height (2 * area / longest edge) below which a triangle may fold over unchecked.
#: Folded, such a sliver is under one pixel wide in a render where the part spans 1000 pixels;
#: slivers that thin are everywhere in exported meshes, and refusing sizes for them would refuse
#: most models.
FOLD_HEIGHT = 1e-3

#: Below this share of an axis' extent in active slabs, the analysis warns: at the reference
#: growth those runs stretch more than 25-fold, which opens gaps between parts or shows bands.
THIN_STRETCH = 0.02

#: An extent below this share of the coordinates' magnitude cannot be resized exactly in double
#: precision (about 1e-16 relative): 1e-9 keeps a resize exact to well under 1e-6 of the extent.
FAR_FROM_ORIGIN = 1e-9

#: Largest coordinate magnitude analysed: areas square lengths, and squares beyond 1e300 overflow.
MAX_COORDINATE = 1e150

#: Largest epsilon the distortion-budget strategy may raise to. Above it a triangle leans more
#: than ~5.7 degrees off the axis; the coverage figure requires such triangles to stay rigid.
MAX_EPSILON = 0.1

#: Relative tolerance for "the target equals the current size" (resize is then the identity).
SAME_SIZE = 1e-12

#: Rigid-part strategy: a separate component is small along an axis when its extent there is at
#: most this share of the whole extent. A quarter takes in what furniture makers keep at its size
#: when a piece grows: knobs, screws, feet, legs, handles, and the arms of a sofa or chair.
RIGID_PART = 0.25

#: Natural frame: normals within this angle of a frame axis vote for it (degrees).
FRAME_VOTE_DEG = 15.0

#: Natural frame, second pass: only faces this close to an axis refine it, so rounded edges
#: (whose facets lean a few degrees either way, unevenly after tessellation) do not bias it.
FRAME_REFINE_DEG = 2.0

#: Natural frame, last pass: faces within this angle of an axis once the frame is refined are
#: the part's flat, square faces (facets of a rounded edge lean a degree or more).
FRAME_EXACT_DEG = 0.05

#: A triangle counts as stretched along an axis when the stretch coordinates of its corners
#: differ by more than this share of the extent: below it the corners move together to within
#: float noise of the clip in ``AxisAnalysis.stretch_coordinate``, so the triangle only translates.
UV_STRETCHED = 1e-9

#: Gradients that agree to this share of their island's largest gradient are one cluster when
#: the island's rate is chosen. Float32 OBJ/GLB coordinates and UVs give ~1e-6 relative noise in
#: a Jacobian; 1e-5 groups that noise, while a rate this far off moves a stretched triangle's
#: Jacobian by at most ~1.5e-5 relative per unit stretch, under the 1e-4 the figures require.
UV_SAME_GRADIENT = 1e-5

#: Triangles whose Gram determinant |e1|^2 |e2|^2 - (e1.e2)^2 is below this share of
#: (|e1|^2 |e2|^2) are slivers: their Jacobian is float noise and informs no rate.
UV_SLIVER = 1e-12
