"""A Resizable's analysis kept in its document (the hidden AnalysisState and CutPieces), so that
the first edit after reopening does not tessellate, analyse and cut again."""

import json


#: Version of the analysis kept in the document: a different one is analysed again.
STATE_VERSION = 2


def keep_analysis(obj):
    """Keep a Resizable's analysis in its document (AnalysisState, CutPieces) unless it holds
    it already: called as the document is saved, so that reopening does not analyse again."""
    cache = getattr(getattr(obj, "Proxy", None), "_cache", None)
    if cache is None or cache.lasting is None or cache.resizer is None or not hasattr(obj, "AnalysisState"):
        return False
    if _stored_state(obj, cache.lasting) is not None:
        return False
    _store_state(obj, cache.lasting, cache.shape_analysis, cache.resizer)
    return True


def _store_state(obj, lasting, shape_analysis, resizer):
    """Keep the analysis in the document, with the seams, OCC's check of the source, what the
    resize on the source's own faces reads of them and the cut pieces of every axis: after a
    reopen, neither the analysis, the check, the walk over the faces nor the cuts are redone
    (the first edit costs about a later one)."""
    import Part

    pieces = resizer.source_pieces()  # makes every axis' plan: their states are known after it
    order = sorted(pieces)
    stretch = resizer.stretch_states()
    obj.AnalysisState = json.dumps({"key": lasting, "state": shape_analysis.to_state(),
                                    "seams": resizer.seam_indices(),
                                    "source_valid": resizer.source_is_valid(),
                                    "stretch": [[i, j, stretch[(i, j)]] for i, j in sorted(stretch)],
                                    "pieces": [[i, j, len(pieces[(i, j)])] for i, j in order]})
    if hasattr(obj, "CutPieces"):
        obj.CutPieces = Part.makeCompound([p for key in order for p in pieces[key]]) if order \
            else Part.Shape()


def _stored_pieces(obj, stored):
    """The cut pieces the document keeps, as :meth:`ShapeResizer.source_pieces` gave them."""
    layout = stored.get("pieces") or []
    shape = getattr(obj, "CutPieces", None)
    solids = shape.Solids if shape is not None and not shape.isNull() else []
    if sum(n for _, _, n in layout) != len(solids):
        return None
    out, start = {}, 0
    for i, j, n in layout:
        out[(i, j)] = solids[start:start + n]
        start += n
    return out


def _stored_state(obj, lasting):
    text = getattr(obj, "AnalysisState", "")
    if not text:
        return None
    try:
        data = json.loads(text)
    except ValueError:
        return None
    return data if data.get("key") == lasting and "state" in data else None
