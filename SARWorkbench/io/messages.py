"""A reader's failure in the user's words: what trimesh, lxml, PIL or numpy say, translated (the
forbidden phrasings are tested)."""

import re

from . import referenced


#: What readers (Python, numpy, trimesh, lxml) say that speaks of their own internals, each with
#: what it means for the file, in the user's words. Checked in order; a test runs hostile files
#: of every format and finds none of the left-hand phrasings in what `sar` prints.
INTERNAL_PHRASINGS = (
    ("not enough values to unpack", "a line or record holds fewer values than it needs"),
    ("too many values to unpack", "a line or record holds more values than it may"),
    ("invalid literal for int()", "it holds text where a whole number belongs"),
    ("could not convert string to float", "it holds text where a number belongs"),
    ("could not be read to its end due to unmatched data", "it holds text where a number belongs"),
    ("cannot reshape array", "its data is shorter or longer than its header says"),
    ("is unexpected length", "its data is shorter or longer than its header says"),
    ("buffer is smaller than requested size", "its data is shorter than its header says"),
    ("object has no attribute", "its structure is not that of the format (a value of the wrong kind where "
                                "a table belongs)"),
    ("indices must be integers", "its structure is not that of the format (a list where a table belongs, or "
                                 "the other way round)"),
    ("object is not subscriptable", "its structure is not that of the format (a value where a list or table "
                                    "belongs)"),
    ("object is not iterable", "its structure is not that of the format (a value where a list belongs)"),
    ("XML_PARSE_HUGE", "its XML nests too deeply or holds a text too long to be a model"),
    ("is out of bounds for axis", "a face or triangle names a vertex the file does not hold"),
    ("codec can't decode", "it holds bytes that are not text where text belongs"),
    ("unpack requires a buffer", "it ends before the data its header announces"),
)


def plain_reason(text, kind):
    """``text`` unless it speaks a reader's internals (:data:`INTERNAL_PHRASINGS`), else what
    that means for a ``kind`` file."""
    lowered = text.lower()
    for phrase, meaning in INTERNAL_PHRASINGS:
        if phrase.lower() in lowered:
            return f"it is not a valid {kind.upper()} file: {meaning}"
    return text


def reader_reason(error, kind):
    """One line for a person from what a reader raised: never a bare exception name, a bare file
    name, or advice meant for a programmer."""
    text = " ".join(str(error).split())
    if isinstance(error, referenced.ReferencedFileError):
        return text
    if isinstance(error, RecursionError):
        return "its structure is nested too deeply to be a model"
    if type(error).__name__ == "XMLSyntaxError":  # lxml's, which says where
        where = re.search(r"line (\d+), column (\d+)", text)
        problem = plain_reason(text, kind)
        if problem != text:
            return problem
        return ("its model part is not well-formed XML" + (f" (line {where[1]}, column {where[2]})" if where else ""))
    if isinstance(error, (KeyError, FileNotFoundError)) and text:
        name = text.strip("'\"")
        if re.search(r"[/\\]|\.\w{1,5}$", name):  # a file's name
            return f"it names {name}, which it does not hold or which cannot be found"
        return f"it is not a valid {kind.upper()} file (it lacks {name}, which it needs)"
    if "FilePathResolver" in text or "escapes resolver root" in text:
        return "it names a file outside its own folder"
    if not text or isinstance(error, AssertionError) or text.lower() in ("none", type(error).__name__.lower()):
        return f"it is not a valid {kind.upper()} file (its data contradicts itself)"
    return plain_reason(text, kind)
