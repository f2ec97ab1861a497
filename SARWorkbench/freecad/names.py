"""The names of a Resizable's properties and the values they take: what the object, its view,
its task panel and its variants agree on."""

from ..io.names import MM_PER_UNIT


#: A size within this of the source's extent is the source's size. OCC measures extents of curved
#: solids to ~1e-9 mm and the property editor shows 1e-6 mm at most, so an unchanged Width must
#: not count as a resize (a flat axis, extent 0, is then simply kept).
SAME_SIZE_MM = 1e-6


SIZE_NAMES = ("Width", "Depth", "Height")


MIN_NAMES = ("MinWidth", "MinDepth", "MinHeight")


MAX_NAMES = ("MaxWidth", "MaxDepth", "MaxHeight")


SLAB_NAMES = ("SlabsX", "SlabsY", "SlabsZ")


#: Properties whose change means a new analysis (the size properties do not), besides the
#: sources themselves: the analysis key holds their values, and variants copy them.
ANALYSIS_PROPERTIES = ("Epsilon", "ShortRun", "DisabledSlabs", "Frame", "LinearDeflection",
                       "AngularDeflection", "Up", "SourceUnit", "PartStretch")


#: What a part of a Resizable may do (a ResizedPart's Stretch, a PartStretch line): the analysis
#: decides, it keeps its size (moving with the furniture), or only such parts stretch.
STRETCH_MODES = ("auto", "never", "only")


#: What a slab box's flag says (SlabFlags = axis * 4 + state).
SLAB_ACTIVE, SLAB_SHORT, SLAB_OFF = 0, 1, 2


#: Millimetres per unit of a mesh file's numbers (SourceUnit).
UNITS_MM = MM_PER_UNIT  # the file layer's table: one table of units
