"""OpenSCAD's value syntax, as its ``-D name=value`` takes it.

OpenSCAD 2021.01 accepts any expression after ``-D``; what people type there are literals and
a little arithmetic: ``-D width=2100``, ``-D 'width="2100"'``, ``-D width=2000+100``,
``-D show_legs=true``, ``-D 'colour=[0.6, 0.6, 0.65]'``, ``-D width=undef``, often with the
``;`` of a .scad assignment at the end. :func:`parse_value` reads exactly that:

- numbers (``12``, ``-3.5``, ``.5``, ``1e3``), strings in double quotes with OpenSCAD's escapes
  (``\\"``, ``\\\\``, ``\\n``, ``\\t``, ``\\r``, ``\\xNN``, ``\\uNNNN``, ``\\UNNNNNN``), ``true``,
  ``false``, ``undef`` and vectors ``[a, b, ...]`` of any of these;
- ``+ - * / % ^`` and parentheses on numbers, with OpenSCAD's precedence (``^`` binds tightest
  and to the right, then unary signs, then ``* / %``, then ``+ -``);
- an optional trailing ``;``.

Anything else (a variable, a function call, a range, arithmetic on strings) is refused with a
:class:`ValueSyntaxError` that names the character where it went wrong. Values come back as
Python values: float, str, bool, list, or :data:`UNDEF`.
"""

import math
import re

__all__ = ["UNDEF", "ValueSyntaxError", "parse_value", "format_value", "is_identifier"]


class _Undef:
    """OpenSCAD's ``undef``: the parameter is not given (the default applies)."""

    _instance = None

    def __new__(cls):
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self):
        return "undef"

    def __bool__(self):
        return False


#: OpenSCAD's ``undef``.
UNDEF = _Undef()


class ValueSyntaxError(ValueError):
    """A value OpenSCAD's literal syntax does not allow; ``position`` is the 0-based character."""

    def __init__(self, message, text, position):
        self.text = text
        self.position = position
        super().__init__(message)


_NUMBER = re.compile(r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_WORD = re.compile(r"[A-Za-z_$][A-Za-z0-9_]*")
_IDENTIFIER = re.compile(r"\$?[A-Za-z_][A-Za-z0-9_]*\Z")
_ESCAPES = {'"': '"', "\\": "\\", "n": "\n", "t": "\t", "r": "\r"}
_WORDS = {"true": True, "false": False, "undef": UNDEF}
#: Deepest nesting of vectors and parentheses accepted (a value typed on a command line).
MAX_DEPTH = 64


def is_identifier(name):
    """True for a name OpenSCAD takes as a variable (``width``, ``arm_width``, ``$fn``)."""
    return bool(_IDENTIFIER.match(name))


def parse_value(text):
    """The value of an OpenSCAD literal or arithmetic on numbers.

    Parameters
    ----------
    text : str
        What follows ``name=`` in ``-D name=value``.

    Returns
    -------
    float, str, bool, list or UNDEF

    Raises
    ------
    ValueSyntaxError
        Naming the first character OpenSCAD's literal syntax does not allow there.
    """
    return _Parser(text).parse()


def format_value(value):
    """An OpenSCAD literal for a value :func:`parse_value` returns (for messages)."""
    if value is UNDEF:
        return "undef"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "[" + ", ".join(format_value(v) for v in value) + "]"
    return str(value)


class _Parser:
    """Recursive descent over one value; ``self.at`` is the index of the next character."""

    def __init__(self, text):
        self.text = text
        self.at = 0
        self.depth = 0

    # -- the grammar, loosest first: sum := product (('+'|'-') product)*
    def parse(self):
        self.skip()
        if self.at == len(self.text):
            self.fail("no value")
        value, _ = self.sum()
        self.skip()
        if self.peek() == ";":
            self.at += 1
            self.skip()
        if self.at < len(self.text):
            self.fail(f"unexpected {self.text[self.at]!r}")
        return value

    def sum(self):
        value, start = self.product()
        while self.skip_to() in ("+", "-"):
            operator, at = self.text[self.at], self.at
            self.at += 1
            right, right_start = self.product()
            value = self.arithmetic(operator, value, start, right, right_start, at)
        return value, start

    def product(self):
        value, start = self.unary()
        while self.skip_to() in ("*", "/", "%"):
            operator, at = self.text[self.at], self.at
            self.at += 1
            right, right_start = self.unary()
            value = self.arithmetic(operator, value, start, right, right_start, at)
        return value, start

    def unary(self):
        self.skip()
        if self.peek() in ("+", "-"):
            operator, at = self.text[self.at], self.at
            self.at += 1
            self.nest()
            value, start = self.unary()
            self.depth -= 1
            self.number_at(value, start, f"{operator!r} needs a number")
            return (-value if operator == "-" else value), at
        return self.power()

    def power(self):
        base, start = self.atom()
        self.skip()
        if self.peek() == "^":
            at = self.at
            self.at += 1
            self.nest()
            exponent, exponent_start = self.unary()  # right-associative, -2^-2 as OpenSCAD
            self.depth -= 1
            return self.arithmetic("^", base, start, exponent, exponent_start, at), start
        return base, start

    def atom(self):
        self.skip()
        start = self.at
        char = self.peek()
        if char == "":
            self.fail("a value is missing")
        if char == "(":
            self.at += 1
            self.nest()
            value, _ = self.sum()
            self.depth -= 1
            self.skip()
            if self.peek() != ")":
                self.fail("expected ')'" if self.at < len(self.text) else "')' is missing")
            self.at += 1
            return value, start
        if char == "[":
            return self.vector(), start
        if char == '"':
            return self.string(), start
        number = _NUMBER.match(self.text, self.at)
        if number:
            end = number.end()
            if end < len(self.text) and (self.text[end].isalnum() or self.text[end] == "_"):
                self.fail(f"unexpected {self.text[end]!r}", end)
            value = float(number.group())
            if not math.isfinite(value):
                self.fail(f"{number.group()} is too large a number", start)
            self.at = end
            return value, start
        word = _WORD.match(self.text, self.at)
        if word:
            if word.group() in _WORDS:
                self.at = word.end()
                return _WORDS[word.group()], start
            self.fail(f"{word.group()!r} is not a value", hint="use numbers, strings, true, false, "
                      "undef, vectors, and + - * / % ^ on numbers")
        self.fail(f"unexpected {char!r}")

    def vector(self):
        self.at += 1  # "["
        self.nest()
        items = []
        self.skip()
        if self.peek() == "]":
            self.at += 1
            self.depth -= 1
            return items
        while True:
            value, _ = self.sum()
            items.append(value)
            self.skip()
            char = self.peek()
            if char == ",":
                self.at += 1
                continue
            if char == "]":
                self.at += 1
                self.depth -= 1
                return items
            if char == ":":
                self.fail("ranges [a:b] are not values a parameter takes")
            self.fail("expected ',' or ']'" if char else "']' is missing")

    def string(self):
        start = self.at
        self.at += 1  # the opening quote
        out = []
        while True:
            char = self.peek()
            if char == "":
                self.fail("the string is not closed", start)
            self.at += 1
            if char == '"':
                return "".join(out)
            if char != "\\":
                out.append(char)
                continue
            code = self.peek()
            if code in _ESCAPES:
                out.append(_ESCAPES[code])
                self.at += 1
                continue
            digits = {"x": 2, "u": 4, "U": 6}.get(code)
            hex_digits = self.text[self.at + 1:self.at + 1 + (digits or 0)]
            if digits and re.fullmatch(r"[0-9A-Fa-f]+", hex_digits or "-") and len(hex_digits) == digits:
                point = int(hex_digits, 16)
                if point > 0x10FFFF or 0xD800 <= point <= 0xDFFF:
                    self.fail(f"\\{code}{hex_digits} is not a character", self.at - 1)
                out.append(chr(point))
                self.at += 1 + digits
                continue
            self.fail(f"unknown escape \\{code}" if code else "the string is not closed", self.at - 1)

    # -- helpers
    def arithmetic(self, operator, left, left_start, right, right_start, at):
        self.number_at(left, left_start, f"{operator!r} works on numbers")
        self.number_at(right, right_start, f"{operator!r} works on numbers")
        if operator in "/%" and right == 0:
            self.fail("division by zero" if operator == "/" else "modulo by zero", at)
        try:
            if operator == "+":
                value = left + right
            elif operator == "-":
                value = left - right
            elif operator == "*":
                value = left * right
            elif operator == "/":
                value = left / right
            elif operator == "%":
                value = math.fmod(left, right)  # OpenSCAD's % keeps the sign of the left side
            else:
                value = math.pow(left, right)
        except (OverflowError, ValueError):
            value = math.nan
        if not math.isfinite(value):
            self.fail(f"{operator!r} gives no finite number here", at)
        return value

    def number_at(self, value, start, why):
        if isinstance(value, bool) or not isinstance(value, float):
            self.fail(f"{why}, not {_kind(value)}", start)

    def nest(self):
        self.depth += 1
        if self.depth > MAX_DEPTH:
            self.fail(f"nested deeper than {MAX_DEPTH}")

    def peek(self):
        return self.text[self.at] if self.at < len(self.text) else ""

    def skip(self):
        while self.at < len(self.text) and self.text[self.at] in " \t\r\n":
            self.at += 1

    def skip_to(self):
        """Skip white space and return the next character ("" at the end)."""
        self.skip()
        return self.peek()

    def fail(self, why, at=None, hint=None):
        at = self.at if at is None else at
        where = f"at character {at + 1} of the value" if at < len(self.text) else "at the end of the value"
        raise ValueSyntaxError(f"{why} {where}" + (f" ({hint})" if hint else ""), self.text, at)


def _kind(value):
    if value is UNDEF:
        return "undef"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "a vector"
    return type(value).__name__
