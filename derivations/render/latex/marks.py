"""Where a printed form differs from the derived one: the entries an erratum highlights."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import sympy as sp

if TYPE_CHECKING:
    from derivations.claims import Record


def _same(a: Any, b: Any) -> bool:
    """Exact equality of two scalars: the expanded, cancelled difference is zero."""
    try:
        d = sp.sympify(a, strict=True) - sp.sympify(b, strict=True)
    except (sp.SympifyError, TypeError):
        return a == b
    return sp.expand(d) == 0 or sp.cancel(sp.expand(d)) == 0


def differing(printed: Any, derived: Any) -> Any:
    """Where printed and derived differ, shaped like derived (None when their shapes do not match).

    >>> differing(sp.Matrix([[1, 2], [3, 4]]), sp.Matrix([[1, 2], [3, 5]]))
    {(1, 1)}
    >>> differing([1, sp.sqrt(2)], [1, 2 / sp.sqrt(2)])
    [False, False]
    """
    if isinstance(derived, sp.MatrixBase) and isinstance(printed, sp.MatrixBase):
        if derived.shape != printed.shape:
            return None
        return {
            (i, j) for i in range(derived.rows) for j in range(derived.cols) if not _same(printed[i, j], derived[i, j])
        }
    if isinstance(derived, (list, tuple)) and isinstance(printed, (list, tuple)) and len(derived) == len(printed):
        return [differing(p, d) for p, d in zip(printed, derived)]
    if isinstance(derived, dict) and isinstance(printed, dict) and set(derived) == set(printed):
        return {k: differing(printed[k], derived[k]) for k in derived}
    if isinstance(derived, (sp.MatrixBase, list, tuple, dict)) or isinstance(
        printed, (sp.MatrixBase, list, tuple, dict)
    ):
        return None
    return not _same(printed, derived)


def _marks(rec: Record) -> Any:
    """For an erratum, where the printed form differs from the derived one (None when not comparable); two
    matrices of different shapes but as many entries (a layout the extraction lost, as in (61)) are compared as
    multisets: the derived entries that no printed entry equals."""
    if rec.status != "erratum" or rec.printed is None or rec.derived is None:
        return None
    multi = _multiset_marks(rec.printed, rec.derived)
    return multi[1] if multi else differing(rec.printed, rec.derived)


def _printed_marks(rec: Record, marks: Any) -> Any:
    """The marks of the printed side: the derived side's, except for matrices compared as multisets."""
    if rec.status != "erratum" or rec.printed is None or rec.derived is None:
        return marks
    multi = _multiset_marks(rec.printed, rec.derived)
    return multi[0] if multi else marks


def _multiset_marks(printed: Any, derived: Any) -> tuple[set[tuple[int, int]], set[tuple[int, int]]] | None:
    """(printed entries matched by no derived entry, derived entries matched by no printed one), matched one
    to one in reading order; None unless both are matrices of different shapes with as many entries."""
    if not (isinstance(printed, sp.MatrixBase) and isinstance(derived, sp.MatrixBase)):
        return None
    if printed.shape == derived.shape or len(printed) != len(derived):
        return None
    free = [(i, j) for i in range(printed.rows) for j in range(printed.cols)]
    lonely: set[tuple[int, int]] = set()
    for i in range(derived.rows):
        for j in range(derived.cols):
            hit = next((ij for ij in free if _same(printed[ij], derived[i, j])), None)
            if hit is None:
                lonely.add((i, j))
            else:
                free.remove(hit)
    return set(free), lonely
