# SARWorkbench: structure-aware resizing of furniture models (App side).
# Thin on purpose: the objects live in SARWorkbench.freecad and load when a document needs them.
# The App tests are registered with FreeCAD's test framework: `freecadcmd -t SARWorkbench`, or
# the Test workbench's list (`-t 0` runs them with all others).
FreeCAD.__unit_test__ += ["SARWorkbench"]  # noqa: F821 (FreeCAD runs this file with FreeCAD defined)


class _SARReviver:
    """A document saved by a FreeCAD without this workbench keeps its Resizables with no proxy:
    give them theirs back when it opens (SARWorkbench.freecad.revive, imported only then).
    FreeCAD 0.20's observers hear of no finished restore; a document is made active once it is
    read, and checking its objects then costs microseconds."""

    def slotActivateDocument(self, doc):
        dead = [o for o in doc.Objects if o.TypeId.endswith("Python") and "Proxy" in o.PropertiesList
                and o.Proxy is None and ("SlabBoxes" in o.PropertiesList or "SourcePart" in o.PropertiesList)]
        if dead:
            from SARWorkbench.freecad.revive import revive_document

            revive_document(doc)


FreeCAD.addDocumentObserver(_SARReviver())  # noqa: F821
