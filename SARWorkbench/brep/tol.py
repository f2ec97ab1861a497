"""Tolerances of the exact (B-rep) resize, each with its reason. Lengths in mm."""

#: Distance below which two cut positions, or a face and a cut plane, coincide. OCC's own
#: confusion tolerance (Precision::Confusion) is 1e-7 mm; ten times it absorbs the float error of
#: slab ends computed from a tessellation without merging planes that are really distinct.
PLANE_MM = 1e-6

#: Slab ends this close to a B-rep vertex are moved onto it: the tessellation puts them there up
#: to float noise, and a cut plane 1e-7 mm beside an edge would leave a sliver piece.
SNAP_MM = 1e-5

#: FreeCAD's tessellation holds float32 coordinates, so a slab end read from it lies off the
#: face it stands for by up to half a float32 step, 2**-24 of the coordinate (2.4e-5 mm at
#: 409.8 mm, where a shelf drawn at a computed height stands). Slab ends within four such steps
#: (2**-22 of the coordinate, never less than SNAP_MM) of a B-rep vertex are moved onto it;
#: distinct planes of furniture are far further apart (1e-4 mm at 400 mm, 4e-3 mm at 16 m).
TESSELLATION_REL = 2.0 ** -22

#: A face is a side of a prism along an axis when |n . axis| stays below this everywhere it is
#: sampled. Planes and cylinders built parallel to an axis give 0 to float precision (~1e-16);
#: 1e-9 rad is far below any drawn draft angle (CAD drafts start around 0.1 degree = 1.7e-3).
PRISM_NORMAL = 1e-9

#: Relative volume mismatch above which a piece between two cut planes is not a prism
#: (volume != cap area * length). OCC's volume integration is accurate to ~1e-10 on analytic
#: surfaces; 1e-7 leaves room for B-spline caps and still catches any visible taper.
PRISM_VOLUME = 1e-7

#: Sample grid per face (n x n parameter points) for the prism test on surfaces that are not
#: planes, cylinders or extrusions, whose side-ness can only be tested at points.
NORMAL_SAMPLES = 5

#: Cut planes extend this share of the part's size beyond its bounding box, so every cut goes
#: clean through the solid.
PLANE_MARGIN = 0.1

#: Natural frame: plane normals and cylinder axes within this (1 - cos, about 1e-3 rad) of a
#: frame axis refine it. The mesh's frame is good to ~1e-8 rad; faces meant to lean are further.
FRAME_SNAP = 5e-7

#: A point this close to an edge lies on it, when the source's seams (edges between faces of one
#: surface) are found again on the resized solid: edge midpoints are computed on lines and
#: circles to ~1e-12 mm, and distinct edges of furniture lie at least microns apart.
SEAM_MM = 1e-6

#: The faces that can hold a side of a shape's exact bounds are those whose padded box reaches
#: within this of the shape's padded box: OCC pads a box by the shapes' tolerances (1e-7 mm) and
#: B-spline boxes by up to ~1e-4 of their size, so both terms leave room for that and no more.
BOUNDS_NEAR_MM = 1e-5
BOUNDS_NEAR = 1e-3

#: The shortest a run (a rebuilt prism) may become: ten times PLANE_MM, below which its two cut
#: faces would count as one plane and the solid as flat. Sizes that leave a run shorter are
#: refused (exit code 3), never written as a sliver OCC calls valid.
MIN_PRISM_MM = 1e-5

#: The largest coordinate of an exact result. Doubles near 1e7 mm are 2e-9 mm apart, fifty
#: times finer than OCC's confusion tolerance (1e-7 mm); much further out OCC's tolerances no
#: longer hold, and STEP readers treat 1e100 as infinite. 10 km is beyond any furniture.
MAX_COORDINATE_MM = 1e7

#: How far apart (mm) the bounds of two faces of rebuilt cells may be and still be the one face
#: two cells share at a cut: both are computed from the same cut plane through the same map, so
#: they agree to rounding (1e-9 mm); faces that are not twins differ by at least
#: :data:`MIN_PRISM_MM` somewhere, a run's shortest length.
TWIN_FACE_MM = 1e-6

#: Two displacements along an axis closer than this are one (the resize on the source's own
#: faces, :mod:`.stretch`): the map's displacements are computed to ~1e-13 mm at furniture sizes,
#: and parts of the solid that move by different amounts move apart by far more (a slab's growth
#: over the parts' separation), so equal ones share one moved copy of the source.
SHIFT_MM = 1e-9

#: A face or edge counts as crossing a slab end only when it reaches this far past it: OCC pads
#: boxes of curved faces by their tolerance (1e-7 mm), ten times PLANE_MM is far above that and
#: far below the shortest run (:data:`MIN_PRISM_MM` is the same length).
SHIFT_RANGE_MM = 1e-5

#: ShapeFix's working precision when it adds the curves of new edges on a cylinder: OCC's own
#: confusion tolerance, the precision of edges the resize builds exactly.
FIX_PRECISION_MM = 1e-7

#: A row of features laid out at its pitch (:mod:`.pitch`): its elements' material in their
#: slabs agrees to this share of the first's volume, or they are not copies of one feature (a
#: copy of a hole differs by float noise of the booleans, a hole of another size by far more).
FEATURE_VOLUME = 1e-6
#: ... and one more element fits when the span falls short of it by at most this (mm): the
#: span's ends come from the slabs' planes, exact to float noise of the map.
FEATURE_FIT_MM = 1e-6
#: An element's slab is cut from the solid with a box this much wider than the solid across the
#: axis (mm): its faces then never coincide with the solid's, which a boolean handles worst.
FEATURE_BOX_MARGIN_MM = 1.0
