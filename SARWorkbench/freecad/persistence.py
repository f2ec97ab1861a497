"""What a FeaturePython proxy saves in the document: its version only, JSON-able.

FreeCAD 0.20 calls ``__getstate__``/``__setstate__``, 1.0 calls ``dumps``/``loads``; both get the
same. Everything else a proxy needs is in the object's properties, which FreeCAD saves itself.
"""


class VersionedProxy:
    """A proxy whose saved state is ``{"version": VERSION}``; ``self.version`` is what was read
    back (0 for objects saved before versions were kept), for migrations."""

    VERSION = 0

    def dumps(self):
        return {"version": self.VERSION}

    def loads(self, state):
        self.version = state.get("version", 0) if isinstance(state, dict) else 0
        return None

    __getstate__ = dumps
    __setstate__ = loads
