"""One item of a manuscript: a display, a table or an inline formula, with where it is."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Item"]


@dataclass(frozen=True)
class Item:
    """One display, table or inline formula of a manuscript.

    ``text`` is the source text of the item (a display without its ``$$`` delimiters, an inline formula with
    its ``$``; a table's rows joined by newlines, cells by tabs); ``span`` its offsets in the source;
    ``line`` and ``column`` (1-based) where it starts; ``formula`` the text the parser reads (the equation
    tag, labels and what is not typeset blanked, so offsets stay those of ``text``); ``cells`` a table's cells
    with ``cell_spans`` their offsets; ``source`` the name of the manuscript.
    """

    kind: str  # "display", "table" or "inline"
    text: str
    number: str | None
    span: tuple[int, int]
    line: int
    cells: tuple[tuple[str, ...], ...] = ()
    cell_spans: tuple[tuple[tuple[int, int], ...], ...] = ()
    column: int = 1
    formula: str = ""
    source: str = "<text>"

    def where(self) -> str:
        """``paper.tex:240:5``: the manuscript, line and column of the item."""
        return f"{self.source}:{self.line}:{self.column}"
