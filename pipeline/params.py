"""Parameters declared the way OpenSCAD's Customizer declares them, and their checking.

A :class:`Parameter` has a name, a default, a unit, a range and a one-line description; a
:class:`Family` is a named list of them with a build function. Values come from the command
line (``-D width=1500``, in OpenSCAD's syntax: :mod:`pipeline.openscad`) or from an OpenSCAD
parameter set, so they arrive as strings, numbers or other OpenSCAD values; :func:`resolve`
turns them into checked numbers with the defaults filled in. Names a family does not have
(a Customizer file's labels, flags and colours) are ignored, as OpenSCAD ignores them, unless
the caller is strict.
"""

import math
import re
from dataclasses import dataclass, field

from .openscad import UNDEF, ValueSyntaxError, format_value, is_identifier, parse_value

#: The parameters every family has: overall extents along x, y and z in mm (DESIGN.md), the
#: ones a catalogue resizes. The others describe the form (leg size, number of shelves...).
SIZE_NAMES = ("width", "depth", "height")


#: The way a part's side faces, as an outward unit normal (x = width, y = depth with the front at
#: y = 0, z = up), and the axes for grain directions.
FACING = {"front": (0.0, -1.0, 0.0), "back": (0.0, 1.0, 0.0), "left": (-1.0, 0.0, 0.0),
          "right": (1.0, 0.0, 0.0), "bottom": (0.0, 0.0, -1.0), "top": (0.0, 0.0, 1.0),
          "+x": (1.0, 0.0, 0.0), "+y": (0.0, 1.0, 0.0), "+z": (0.0, 0.0, 1.0)}


class ParameterError(ValueError):
    """A family, parameter or value the caller got wrong; the message says what is allowed."""


@dataclass(frozen=True)
class Parameter:
    """One Customizer parameter.

    name : str
    default : float
    min, max : float
        Allowed range, inclusive.
    description : str
        One line, shown by ``sar families``.
    unit : str
        "mm" for lengths, "count" for whole numbers of things.
    """

    name: str
    default: float
    min: float
    max: float
    description: str
    unit: str = "mm"

    def __post_init__(self):
        if not self.min <= self.default <= self.max:
            raise ValueError(f"parameter {self.name}: default {self.default} outside {self.min}..{self.max}")

    @property
    def is_integer(self):
        return self.unit == "count"

    def range_text(self):
        unit = "" if self.is_integer else f" {self.unit}"
        return f"{_num(self.min)}..{_num(self.max)}{unit}"

    def parse(self, value, family="family"):
        """A checked number from a string or a number.

        Raises
        ------
        ParameterError
            For a value that is not a number, not whole where it must be, or out of range.
        """
        if isinstance(value, (bool, list, dict)):
            shown = format_value(value) if not isinstance(value, dict) else "an object"
            raise ParameterError(f"{family}: {self.name} must be a number, got {shown}")
        if isinstance(value, str):
            try:
                number = float(value.strip())
            except ValueError:
                hint = ""
                if not self.is_integer and re.fullmatch(r"\s*[-+0-9.eE]+\s*[a-zA-Z]+\s*", value):
                    hint = f" (write the number alone: {self.name} is in {self.unit})"
                raise ParameterError(f"{family}: {self.name} must be a number, got {value!r}{hint}") from None
        elif isinstance(value, (int, float)):
            number = float(value)
        else:
            raise ParameterError(f"{family}: {self.name} must be a number, got {value!r}")
        if not math.isfinite(number):
            raise ParameterError(f"{family}: {self.name} must be a finite number, got {value!r}")
        if self.is_integer:
            if number != round(number):
                raise ParameterError(f"{family}: {self.name} must be a whole number, got {_num(number)}")
            number = int(round(number))
        if not self.min <= number <= self.max:
            raise ParameterError(f"{family}: {self.name} {_num(number)} is out of range: "
                                 f"allowed {self.range_text()}")
        return number

    def to_dict(self):
        data = {"default": self.default, "unit": self.unit, "min": self.min, "max": self.max,
                "description": self.description}
        if self.is_integer:
            data["step"] = 1
        return data


@dataclass(frozen=True)
class Family:
    """A parametric piece of furniture.

    name : str
    description : str
        One line.
    parameters : tuple of Parameter
        The first three are width, depth and height (overall extents along x, y, z, mm).
    build : callable
        ``build(values) -> cadquery.Solid`` with every parameter given (see :func:`resolve`);
        the solid's bounding box has its minimum corner at the origin and its size is exactly
        (width, depth, height).
    scaling : str
        What a change of width, depth and height changes and what keeps its size: the rule that
        makes the rebuilt family the ground truth for a resize.
    parts : callable or None
        For furniture made of separate parts (boards): ``parts(values) -> [(name, material,
        cadquery.Solid), ...]`` in a fixed order; ``build`` then returns their compound, not one
        fused solid.
    boards : callable or None
        For a fused family: the boards a workshop cuts for it, as ``parts`` gives them (for its
        cut list; ``build`` fuses them with overlaps and rounded edges).
    grain : dict of str to str
        A part's grain direction by its name ("x", "y" or "z"): a door's grain runs up ("z")
        however wide it gets. A name without its side word ("door" for "door L") matches too.
    banding : dict of str to tuple of str
        A part's edges that are banded, by the way they face: "front", "back", "left",
        "right", "top", "bottom".
    colors : dict of str to tuple
        A material's colour (r, g, b in 0..1), for the STEP's products and the part files.
    """

    name: str
    description: str
    parameters: tuple
    build: object = field(repr=False, compare=False)
    scaling: str = ""
    parts: object = field(default=None, repr=False, compare=False)
    boards: object = field(default=None, repr=False, compare=False)
    grain: dict = field(default_factory=dict, repr=False, compare=False)
    banding: dict = field(default_factory=dict, repr=False, compare=False)
    colors: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def is_assembly(self):
        """True when the family is made of separate parts (see ``parts``)."""
        return self.parts is not None

    def __post_init__(self):
        names = [p.name for p in self.parameters]
        if tuple(names[:3]) != SIZE_NAMES:
            raise ValueError(f"family {self.name}: the first parameters must be {', '.join(SIZE_NAMES)}")
        if len(set(names)) != len(names):
            raise ValueError(f"family {self.name}: duplicate parameter names")

    def cut_parts(self, values):
        """The parts a cut list lists, ``(name, material, cadquery.Solid)``: an assembly's
        parts, a fused family's boards, or None for a family that has neither."""
        make = self.parts or self.boards
        return None if make is None else make(values)

    def part_details(self, name):
        """``grain`` and ``banded`` of a part by its name, for the cut list
        (:func:`SARWorkbench.ops.parts.measure_solid`): unit vectors in the family's frame."""
        from SARWorkbench.ops.cutlist import SIDE_WORDS

        base = re.sub(SIDE_WORDS, "", name)
        grain = self.grain.get(name, self.grain.get(base))
        sides = self.banding.get(name, self.banding.get(base, ()))
        return {"grain": None if grain is None else FACING[f"+{grain}"],
                "banded": [FACING[side] for side in sides] or None}

    def parameter(self, name):
        for p in self.parameters:
            if p.name == name:
                return p
        raise ParameterError(f"{self.name} has no parameter {name!r} "
                             f"(parameters: {', '.join(p.name for p in self.parameters)})")

    @property
    def defaults(self):
        return {p.name: p.default for p in self.parameters}

    @property
    def form_names(self):
        """Names of the parameters that describe the form, not the overall size."""
        return tuple(p.name for p in self.parameters if p.name not in SIZE_NAMES)

    def resolve(self, values=None, strict=False, where=None):
        """Every parameter, checked: the given values (strings or numbers) over the defaults.
        ``where`` starts the messages (default the family's name; a catalogue names the set)."""
        return resolve(self, values, strict, where)

    def unknown_names(self, values):
        """The names in values this family has no parameter for, in their order."""
        known = {p.name for p in self.parameters}
        return [name for name in values or () if name not in known]

    def to_dict(self):
        return {"description": self.description,
                "parameters": {p.name: p.to_dict() for p in self.parameters},
                "scaling": self.scaling}


def resolve(family, values=None, strict=False, where=None):
    """Checked parameter values of a family, defaults filled in.

    Parameters
    ----------
    family : Family
    values : dict of str to (str or number), optional
        ``None`` or :data:`~pipeline.openscad.UNDEF` (OpenSCAD's ``undef``) keeps the default.
    strict : bool
        Refuse names the family has no parameter for; otherwise they are ignored (as OpenSCAD
        ignores them; :meth:`Family.unknown_names` lists them for a warning).

    Returns
    -------
    dict of str to float or int
        In the family's parameter order.

    Raises
    ------
    ParameterError
        Unknown parameter (when strict), not a number, not whole, or out of range (the message
        gives the allowed range).
    """
    values = dict(values or {})
    if strict:
        for name in values:
            family.parameter(name)  # raises for unknown names
    given = {name: value for name, value in values.items() if value is not None and value is not UNDEF}
    return {p.name: p.parse(given[p.name], where or family.name) if p.name in given else p.default
            for p in family.parameters}


#: Names a parameter set may carry that are no parameter and no design option: the set's
#: label, and OpenSCAD's special variables ($fn, $fa, $fs... start with $).
NOT_PARAMETERS = ("label",)

#: A name this close to a parameter's (difflib's ratio) is taken for a misspelling of it
#: ("widht", "heigth", "shelfs"), not for a design option the model lacks ("legs", "back_panel").
MISSPELLING_RATIO = 0.75


def classify_names(known, values, owner, strict=False, ignore_unknown=False):
    """Sort the names of a parameter set the model has no parameter for.

    Parameters
    ----------
    known : sequence of str
        The model's parameter names.
    values : dict
        The set.
    owner : str
        Who lacks them, for messages ("sofa", "a model file").
    strict : bool
        Refuse every unknown name (not ``label`` or a ``$`` variable).
    ignore_unknown : bool
        Take a misspelt name as a design option instead of refusing it.

    Returns
    -------
    list of str
        Design options the model lacks (the set is then made ``approximate``): names that are
        no misspelling of a parameter, or any unknown name with ``ignore_unknown``.

    Raises
    ------
    ParameterError
        For a name that looks like a misspelt parameter (with the parameter it resembles), or
        any unknown name when strict.
    """
    import difflib

    lacking = []
    for name in values or ():
        if name in known or name in NOT_PARAMETERS or str(name).startswith("$"):
            continue
        if strict:
            raise ParameterError(f"{owner} has no parameter {name!r} (parameters: {', '.join(known)})")
        close = difflib.get_close_matches(str(name), list(known), n=1, cutoff=MISSPELLING_RATIO)
        if close and not ignore_unknown:
            raise ParameterError(f"unknown parameter {name!r}: did you mean {close[0]!r}? "
                                 "(--ignore-unknown makes it anyway, without it)")
        lacking.append(name)
    return lacking


def parse_assignments(items):
    """The command line's ``-D`` in OpenSCAD's syntax, as a dict of values.

    ``["width=1500", "height=400+50", 'label="Sofa"', "legs=true;"]`` gives
    ``{"width": 1500.0, "height": 450.0, "label": "Sofa", "legs": True}``: numbers, strings,
    booleans, vectors (lists), ``undef`` (:data:`~pipeline.openscad.UNDEF`) and arithmetic on
    numbers, as :func:`pipeline.openscad.parse_value` reads them.

    Raises
    ------
    ParameterError
        For an item without ``name=value``, a name given twice or a value OpenSCAD's literal
        syntax does not allow (the message names the character).
    """
    out = {}
    for item in items or ():
        name, sep, text = item.partition("=")
        name, text = name.strip(), text.strip()
        if not sep or not name or not text:
            raise ParameterError(f"-D wants name=value, got {item!r}")
        if not is_identifier(name):
            raise ParameterError(f"-D {item}: {name!r} is not a parameter name (letters, digits and _)")
        if name in out:
            raise ParameterError(f"{name} is given twice")
        try:
            out[name] = parse_value(text)
        except ValueSyntaxError as error:
            raise ParameterError(f"-D {name}={text}: {error}") from None
    return out


def _num(value):
    return f"{value:g}" if isinstance(value, float) else str(value)
