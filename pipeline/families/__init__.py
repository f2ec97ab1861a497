"""The parametric families, by name, in the order ``sar families`` lists them."""

from . import armrest, bench, bookcase, cabinet, sideboard, sofa, stool, table

FAMILIES = {f.name: f for f in (stool.FAMILY, bench.FAMILY, table.FAMILY, armrest.FAMILY, sofa.FAMILY,
                                bookcase.FAMILY, sideboard.FAMILY, cabinet.FAMILY)}

__all__ = ["FAMILIES"]
