"""The product's defaults: what a user gets without choosing, in one place.

Every signature, command-line option, FreeCAD property and catalogue column that has one of
these as its default takes it from here. (Tolerances, which a user never chooses, are in
:mod:`.tol`.)
"""

#: A triangle whose normal leans more than this on an axis (|n . a| > EPSILON, about 1.1 degrees)
#: is a feature that keeps its shape: the paper's epsilon.
EPSILON = 0.02

#: Runs shorter than this share of the longest on their axis keep their size (0: the paper's
#: rule, every run stretches).
SHORT_RUN = 0.2

#: Faces with |n . a| at least this keep their texture coordinates: the paper's lambda.
UV_LAMBDA = 0.8

#: The texture correction: "gradient" (per UV island), "paper" (the paper's rule) or "off".
UV_MODE = "gradient"

#: What stays put on a resized axis.
ANCHOR = "min"

#: Tessellation of exact solids for the analysis: chord deviation (mm) and angle between
#: neighbouring facets along a curve (degrees). Fine enough that a 1 mm fillet gets facets.
LINEAR_DEFLECTION_MM = 0.1
ANGULAR_DEFLECTION_DEG = 10.0
#: The angle (radians) of STEP solids tessellated with OCP (``sar`` on a STEP, ``sar parts``,
#: FreeCAD's cut list, which must give ``sar parts``' rows for the same solid): 0.2 rad, 11.5
#: degrees, a little coarser than the analysis' facets in FreeCAD. Every mesh written from a
#: STEP is made with it, so a change changes those files.
STEP_ANGULAR_DEFLECTION_RAD = 0.2

#: Rows of congruent elements at one pitch (:mod:`.patterns`): "regular" keeps them whole with
#: equal gaps, "pitch" keeps their spacing and adds or removes elements (meshes), "stretch"
#: stretches them with the rest of the axis (the paper's rule).
PATTERN_MODES = ("regular", "pitch", "stretch")
PATTERNS = "regular"
