"""Tolerances of the pipeline, each with its reason."""

#: Chord deviation (mm) of the tessellation of built solids. Two tessellations of the same
#: surface then differ by well under 0.1 mm, so ground-truth deviations of SAR (which keeps
#: curved features rigid) measure the method, not the mesher.
LINEAR_DEFLECTION_MM = 0.05

#: Angular deflection (radians) of the tessellation. A fillet's first facet then leans about
#: 0.1 rad off its flat neighbour, five times the engine's epsilon of 0.02, so every rounded
#: edge is seen as a feature; a 6 mm fillet gets 8 facets and a sofa stays near 100k triangles.
ANGULAR_DEFLECTION_RAD = 0.2

#: Random surface points per mesh at which the Hausdorff distance probes (on top of every
#: vertex). Each probe's distance to the other surface is exact, so the count only bounds how
#: close the probed maximum gets to the true one; 200k probe a 2 m sofa every 5 mm or so, in
#: about a second.
HAUSDORFF_SAMPLES = 200_000

#: Probes per mesh for a catalogue variant's deviation: a check per variant, so a quarter of
#: the benchmark's probes (a 2 m sofa about every 10 mm; a few tenths of a second).
CATALOGUE_SAMPLES = 50_000

#: Ground truth "near zero" (mm): the deviation SAR must stay under on every family, twice the
#: tessellation's chord deviation (each mesh may be off the true surface by one).
TRUTH_TOLERANCE_MM = 2 * LINEAR_DEFLECTION_MM

#: Edges of a built solid picked by where they lie (``where=lambda c: abs(c.z - h) < ON_PLANE_MM``):
#: OCC places a box's edges on its planes to ~1e-12 mm, and no two planes of a family's part
#: lie closer than a millimetre.
ON_PLANE_MM = 1e-6
