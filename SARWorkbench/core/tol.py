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

#: A floor for divisors that may be zero (an extent, an area): any positive length is above it,
#: and 1 / TINY is still a finite float.
TINY = 1e-300

#: Relative tolerance for "the target equals the current size" (resize is then the identity).
SAME_SIZE = 1e-12

#: Parts under this share of an axis never stretch along it (legs, handles, knobs, slats, the
#: arms and side boards of a sofa or a cabinet): their range is protected, or they move rigidly.
SMALL_PART = 0.15

#: Boards inside a part: faces within this of facing the axis (1 - |n . axis|) are its sides,
#: a side must hold this share of its part's area, be this many times wider than the board is
#: thick, and a part's signed volume must reach this share of its box for its normals to say
#: which side of a face the material is on.
BOARD_FACING = 1e-4
BOARD_FACE = 0.01
BOARD_ASPECT = 2.0
BOARD_CLOSED = 0.05

#: Components with fewer triangles are dust (a stray quad, one face of a triangle soup): they
#: follow the surface they lie on rather than count as parts. A box has 12 triangles.
MIN_PART_TRIANGLES = 8

#: Boxes of parts closer than this share of the model's largest extent touch.
TOUCH = 1e-4

#: The most separate parts a model may have (each part's steps are linear or n log n in the
#: parts, and this bounds the memory of the whole analysis under 2 GiB; furniture has
#: hundreds, a whole kitchen some thousands). A model with more is refused as bad input.
MAX_PARTS = 100_000

#: Finding which parts touch sweeps their boxes along the axis where they overlap least; the
#: pairs of overlapping ranges it examines, and the touching pairs it keeps, are bounded (a heap
#: of parts all on top of each other), tested this many at a time (memory: some 100 bytes each).
MAX_PART_CANDIDATES = 500_000_000
MAX_TOUCHING_PAIRS = 20_000_000
PAIR_BLOCK = 4_000_000

#: The "soft" tier stretches runs where no triangle leans more than this on the axis (about
#: 5.7 degrees off it); beyond it a face is a feature whose shape must stay, and the coverage
#: figure requires such triangles to stay rigid (its RIGID_GAMMA).
SOFT_GAMMA = 0.1

#: ... and only where it spreads over at least this share of the axis (the "spread" tier too): a
#: narrower gently curved band (the top of an arch) stretched 10-fold at 1.5x turns into a flat
#: strip.
SOFT_SPREAD = 0.05

#: A separate part that is gently curved or flat along less than this share of its own extent
#: has no run of its own (a cushion, an ornament): it moves rigidly where it can ride along.
FEATURE_FREE = 0.1

#: ... as long as it is under this share of the axis (a blanket or a carved headboard across the
#: whole piece has to stretch with it).
RIGID_FEATURE = 0.5

#: Clean runs that put more than this share of a change into the outer fifths of the axis (both
#: ends together) make the arms, side boards or end posts take it: a graded distribution that
#: does better is preferred.
OUTER_SHARE = 0.9

#: A shrink planned at ``reference_shrink`` leaves every run at least this slope: below it a run
#: is crushed (a quarter of its length) rather than narrowed.
SHRINK_MIN_SLOPE = 0.25

#: Faces leaning more than this on the axis face it (the paper's lambda): even the "spread" tier
#: keeps their range out, so they only translate and their texture keeps its place.
FACING_GAMMA = 0.8

#: A curved run (soft or spread) may shrink to this share of its length and no further: below
#: it a cushion is squashed flat; a clean run is a prism and may shrink away.
CRUSHED = 0.1

#: The "spread" tier leans on the flatter runs only as far as the stretch keeps this share of
#: the length an even spread would cover, and it is used only while its predicted mean normal
#: change at the reference size stays under this (degrees): past it the result is naive scaling
#: with extra steps, and an organic shape is better refused than smeared.
SPREAD_KEEP = 0.5
SPREAD_BUDGET_DEG = 4.0

#: Cells of the grid that cuts an axis into bins for the graded tiers (on top of the exact ends
#: of protected ranges): the distribution's resolution, 1/256 of the extent.
GRID_CELLS = 256

#: A grid point this close (share of the extent) to an exact knot gives way to it.
GRID_SNAP = 1e-3

#: Rounds of keeping the ranges of triangles that would fold out of a graded distribution.
FOLD_ROUNDS = 8

#: Bisection steps of the one-number search in :func:`SARWorkbench.core.distribution.distribute`
#: (over 15 decades of nu: 40 steps resolve it to 1e-11 relative).
DISTRIBUTION_STEPS = 40

#: Mirror symmetry: cells of the area profile compared with its mirror image, and the share of
#: the area that may differ (tessellation noise, a cushion or a foot a little off its mirror
#: place). On the corpus, models whose reflected surface samples land on the surface measure
#: 0.10 at most, visibly asymmetric ones (a chaise on one side, a drawer unit) 0.12 and more.
SYMMETRY_CELLS = 64
SYMMETRY_MISMATCH = 0.11

#: Symmetry is judged on at most about this many triangles (an even sample of a bigger mesh):
#: it is a statistic of where the area lies, and the sample keeps it cheap.
SYMMETRY_SAMPLE = 100_000

#: Neighbouring runs whose stretch densities agree to this share join into one run.
SAME_DENSITY = 1e-9

#: Natural frame: the schedules of vote cones (degrees), each narrowing stage by stage; every
#: schedule starts from the mesh's axes and the best frame wins. The last stages hold only the
#: faces flat to the float precision of a file's coordinates, so the frame lands on them
#: exactly; a stage that would hold under half the area of the one before is not taken.
FRAME_CONES = tuple(start + (0.5, 0.2, 0.05, 0.01, 0.002, 5e-4, 1e-4)
                    for start in ((15.0, 2.0), (5.0, 1.0), (2.5,)))

#: Natural frame: faces within this angle of an axis are the part's flat, square faces (facets
#: of a rounded edge lean a degree or more).
FRAME_EXACT_DEG = 0.05

#: Natural frame: a turn must bring this share more of the area to face an axis exactly.
FRAME_GAIN = 0.01

#: A triangle counts as stretched along an axis when the shares of a change at its corners
#: differ by more than this: below it the corners move together to within float noise of the
#: interpolation in ``AxisAnalysis.share_coordinate``, so the triangle only translates.
UV_STRETCHED = 1e-9

#: Cells of the UV rates along an axis are at most this share of the extent long: a turned or
#: mirrored part of an island more than this far from another part of it gets its own rate.
UV_CELL = 1.0 / 64

#: Gradients that agree to this share of their island's largest gradient are one cluster when
#: the island's rate is chosen. Float32 OBJ/GLB coordinates and UVs give ~1e-6 relative noise in
#: a Jacobian; 1e-5 groups that noise, while a rate this far off moves a stretched triangle's
#: Jacobian by at most ~1.5e-5 relative per unit stretch, under the 1e-4 the figures require.
UV_SAME_GRADIENT = 1e-5

#: Triangles whose Gram determinant |e1|^2 |e2|^2 - (e1.e2)^2 is below this share of
#: (|e1|^2 |e2|^2) are slivers: their Jacobian is float noise and informs no rate.
UV_SLIVER = 1e-12

#: Meshes of at least this many triangles find their parts on a second thread, while the
#: analysis computes normals and ranges (below it the thread costs more than it saves).
BACKGROUND_FACES = 50_000

#: Up to this many knots, the triangles a map's knots cross are found by one comparison per
#: knot (faster than a binary search per triangle); above, by the search.
FEW_KNOTS = 8

#: Two shells of a mesh touch when manifold3d's gap between them is at most this share of the
#: mesh's bounding diagonal: boards that meet face to face are 0 apart up to float32 noise
#: (~1e-7 relative), a real gap in furniture is millimetres on metres (1e-3).
SHELL_CONTACT = 1e-6

#: Shells overlap (rather than touch) when their intersection holds more than this share of the
#: smaller one's volume: touching faces give an empty or sliver intersection, far below it.
SHELL_OVERLAP = 1e-6

# --- functional surfaces (core/function.py): shares of the model's height or footprint, so
# --- they hold in any unit; chosen on the parametric families and checked on the corpus

#: A triangle faces up when its normal's up component exceeds this (within about 25 degrees:
#: a cushion's crown leans that much, a seat's rounded front edge more).
UP_FACING = 0.9

#: Levels: upward area is gathered in this many bins of the height and smoothed over a window
#: of LEVEL_WINDOW of the height on each side (a cushion's top is a few cm of height deep).
LEVEL_BINS = 100
LEVEL_WINDOW = 0.03

#: A level's height is this quantile of its triangles' highest corners: the crown of a
#: cushion, not the odd seam a little above it.
LEVEL_TOP = 0.9

#: A surface's box is between these area quantiles of its triangles (a stray bit at the far
#: side does not stretch it).
BOX_QUANTILE = 0.02

#: A seat: a level holding at least SEAT_AREA of the footprint's area, between SEAT_LOW and
#: SEAT_HIGH of the height (a bar stool's seat is at about 0.75 of its back's height).
SEAT_AREA = 0.1
SEAT_LOW = 0.12
SEAT_HIGH = 0.8

#: Room above a seat: downward-facing area over its middle (from ROOM_GAP of the height above
#: it) at most ROOM_SHARE of the seat's area; a shelf in a cabinet has the next underside there.
ROOM_GAP = 0.05
ROOM_SHARE = 0.25

#: A back: area at least BACK_RISE of the height above the seat, in the seat's outer strip
#: (BACK_STRIP of its span, or beyond) on one side, between its ends across (BACK_MARGIN of its
#: width in from each end, so arms do not count), at least BACK_AREA of the seat's area and
#: BACK_DOMINANCE times what the opposite side holds.
BACK_RISE = 0.1
BACK_STRIP = 0.3
BACK_MARGIN = 0.2
BACK_AREA = 0.2
BACK_DOMINANCE = 3.0

#: A sleeping surface: a seat-like level whose depth away from its headboard is at least
#: BED_DEPTH times its height above the floor and BED_LONG times its width, holding BED_AREA of
#: the footprint (a sofa's seat is about as deep as it is high, and wide).
BED_DEPTH = 2.5
BED_LONG = 0.9
BED_AREA = 0.4

#: Arms: an upward level at least ARM_RISE of the height above the seat, with area on both
#: sides of the seat (the smaller at least ARM_BALANCE of the larger).
ARM_RISE = 0.05
ARM_BALANCE = 0.3
ARM_AREA = 0.02

#: A top: a level within TOP_BAND of the height from the top, holding TOP_AREA of the footprint.
TOP_BAND = 0.1
TOP_AREA = 0.3

#: A top with room under it is a table's, or a stool's or bench's seat when the narrower side
#: of the footprint is under STOOL_SPAN of the height (a stool is taller than wide).
STOOL_SPAN = 0.95

#: A seat or a sleeping surface is at least this share of the height across, each way.
SEAT_SPAN = 0.2

#: A sleeping surface: at least BED_AREA of the footprint, at least BED_SPAN times its height
#: above the floor across each way, and nearly as wide as long (BED_SQUARE): a sofa's seat is
#: long and shallow, a bed's mattress wide and long against its low height.
BED_SPAN = 1.4
BED_SQUARE = 0.55

#: Walls: triangles leaning under SIDE_FACING on the up axis face the sides. Under a top,
#: side-facing area of at least WALLS times the box's wall area 2 (W + D) h is a cabinet's.
SIDE_FACING = 0.3
WALLS = 0.6

#: A sleeping surface is open above: side-facing area above it under BED_OPEN times the wall
#: area of the model's box there (a headboard, a footboard; a cabinet's shelf has sides, a back
#: and doors around it).
BED_OPEN = 0.8

#: A sleeping surface with something rising at one side is at least BED_LONG as long away
#: from it as it is wide (a headboard is at an end); a sofa's back runs along its seat.
BED_LONG = 0.9

#: Above a seat there may be room for part of the reference shrink only (a short back): the
#: graded tiers plan for these shares of it in turn, and the rest of a deeper shrink goes below.
KEPT_SHRINK_FRACTIONS = (0.8, 0.6, 0.45, 0.3, 0.15)

#: A separate part lying above the kept seat, arms or sleeping surface (a stool's back pad, a
#: headboard's rail) keeps at least this share of its height in the first stage of a shrink:
#: taking more would squash a short back flat; the rest goes further down.
KEPT_PART_HEIGHT = 0.6

#: Functional surfaces are read on at most about this many triangles, an even sample of a bigger
#: mesh (each standing for as many): they are statistics of area, and the sample keeps their cost
#: a few per cent of an analysis.
FUNCTION_SAMPLE = 200_000

#: The middle of a surface, where room above or below it is judged: its box shrunk by this share
#: of its span on each side (a seat's rounded edges and the arms beside it stay out).
SURFACE_MIDDLE = 0.25

#: Patterns (:mod:`.patterns`): at least this many congruent elements at one pitch (two are a
#: pair, not a row), whose box sizes, positions across the axis and pitches agree within
#: PATTERN_MATCH of the model's largest extent (1 mm on a 2 m sofa: a tessellated slat's box
#: differs from its neighbour's by far less, a slat of another size by far more).
PATTERN_MIN_COUNT = 3
PATTERN_MATCH = 5e-4

#: The distribution's stretch changes by at most this much between neighbouring grid cells
#: (:mod:`.smooth`; one cell is 1/GRID_CELLS of the extent): a jump of the slope across a
#: curved surface is a crease in it (the normals jump), a point where an outline narrows. 0.5
#: lets a band stretching 2.4-fold beside a fixed range ramp up over three cells (1% of the
#: axis), which reads as a smooth bend, and costs under 1% of the band's reach.
MAX_SLOPE_CHANGE = 0.5

#: Straight members (:func:`.smooth.straight_parts`): at least MEMBER_ASPECT times longer than
#: thick, the centre line in MEMBER_SLICES slices within MEMBER_STRAIGHT of the length of the
#: principal axis (a tessellated round bar's slices scatter by far less; a bent one's by more).
MEMBER_ASPECT = 4.0
MEMBER_SLICES = 16
MEMBER_STRAIGHT = 0.002

#: Accessories (:mod:`.accessories`: pillows, throws, books, vases lying loose on the piece):
#: a part counts when its lowest point is above ACCESSORY_LIFT of the height (it is off the
#: floor: legs and plinths are not), it is at most ACCESSORY_SIZE of the model across each
#: horizontal axis (a bedspread or a seat deck spans the piece: it is structure), and a part
#: touching it stands in a row with it when their bottoms are level to ACCESSORY_LEVEL of the
#: lower one's height and their height ranges share ACCESSORY_BESIDE of it (seat or back
#: cushions in a row stand on one deck; a pillow on a seat shares little of the seat's height,
#: and one leaning on a back cushion stands higher than the cushion's bottom).
ACCESSORY_LIFT = 0.1
ACCESSORY_SIZE = 0.5
ACCESSORY_BESIDE = 0.5
ACCESSORY_LEVEL = 0.1

#: Texture islands that do not tile (:mod:`.islands`): two islands' UV boxes overlap when they
#: share at least ISLAND_OVERLAP of a repeat in u and in v (islands packed edge to edge in an
#: atlas touch, with padding of a texel or so: 1/1000 of a repeat is a texel of a 1k texture);
#: an island lies within one repeat when its UVs do, to ISLAND_OVERLAP; a lone island is a
#: placed print when it fills PRINT_FILL of its repeat in u and in v (a texture drawn once over
#: the whole surface: a bedspread's pattern, a label).
ISLAND_OVERLAP = 1e-3
PRINT_FILL = 0.9

#: Hardware (:mod:`.hardware`: handles, knobs, pulls, hinges): a separate part on a panel's
#: face, within the face across it, standing out of it by under SMALL_PART of the panel's
#: longer side, and under SMALL_PART of the model along its own narrower side across it (a bar
#: handle may be long, a back cushion leaning on a sofa's back is tall: it is no hardware). A plate (a
#: panel that holds rows of holes) is a part whose thickness is at most PLATE_THIN of its
#: second-smallest extent. Features at most CENTRED of their panel off its middle are centred
#: on it: the change goes to both sides alike.
PLATE_THIN = 0.25
CENTRED = 0.01
#: Hardware has a body, every extent at least HARDWARE_BODY of its panel's longer side (a bar's
#: 10 mm on a 1 m front), and spans at most HARDWARE_SPAN of its panel along the face (a
#: decorative strip along a front, or a line drawn as its own part, is no handle).
HARDWARE_BODY = 0.01
HARDWARE_SPAN = 0.5
