"""The error of the file layer: a file that cannot be read or written as asked."""


class FileError(ValueError):
    """A file that cannot be read or written as asked (bad input: exit code 2).

    Not a :class:`~SARWorkbench.core.ResizeError`: a refusal of a size and a file that cannot
    be read are caught apart, and only the first is "a size the model cannot reach".
    """
