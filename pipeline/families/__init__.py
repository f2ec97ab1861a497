"""The parametric families, by name, in the order ``sar families`` lists them."""

from . import (armrest, bed, bench, bookcase, cabinet, chair, cot_end, settee, sideboard, slatted_bench, sofa,
               stool, table)

FAMILIES = {f.name: f for f in (stool.FAMILY, bench.FAMILY, table.FAMILY, armrest.FAMILY, sofa.FAMILY,
                                bookcase.FAMILY, sideboard.FAMILY, cabinet.FAMILY, chair.FAMILY, settee.FAMILY,
                                bed.FAMILY, slatted_bench.FAMILY, cot_end.FAMILY)}

__all__ = ["FAMILIES"]
