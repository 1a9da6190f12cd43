r"""A claim's printed forms, as the runner resolved them from the manuscript, and how a check reads them.

The runner resolves a claim's printed keys once (:meth:`derivations.paper.Manuscript.resolve`) and
passes a :class:`PrintedForms` to the check: the check never names a key again, it reads ``p.members()``
(the first key's display), ``p[1].matrices()`` (the second key's), and so on.  Anything the reader cannot
read raises :class:`derivations.paper.UnreadError`, which the runner records as the claim's status ``unread``.

>>> from derivations.paper import shipped
>>> p = PrintedForms(("(9)",), (shipped().resolve("(9)"),))
>>> p.members()[-1]
'-\\mathbf{I},'
>>> p.read(-1, evaluate=False)
-I
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from sympy import ImmutableMatrix

from . import Item, UnreadError
from .formulas import evaluate_units, pieces, pmatrices, read, read_table, read_with, statements

__all__ = ["PrintedForm", "PrintedForms"]


class PrintedForm:
    """One resolved printed form (a display, table, table row or inline formula) and readers for it."""

    def __init__(self, key: str, item: Item) -> None:
        self.key = key
        self.item = item

    @property
    def text(self) -> str:
        """The printed LaTeX, verbatim."""
        return self.item.text

    def _guard(self, fn: Any, *args: Any) -> Any:
        try:
            return fn(*args)
        except UnreadError:
            raise
        except (ValueError, TypeError, IndexError, KeyError) as exc:
            raise UnreadError(f"{self.key}: cannot read the printed form: {exc}") from None

    def members(self) -> list[str]:
        """The '='-separated members of the display (tag, layout and line breaks removed)."""
        return self._guard(pieces, self.text)

    def member_text(self, index: int) -> str:
        ms = self.members()
        if not -len(ms) <= index < len(ms):
            raise UnreadError(f"{self.key}: the claim reads member {index} of the display, which has {len(ms)}")
        return ms[index]

    def read(self, index: int, *, evaluate: bool = True, extra: dict[str, Any] | None = None) -> Any:
        """Member ``index``, read; its units replaced by their matrices unless ``evaluate=False``."""
        value = self._guard(read, self.member_text(index))
        return self._guard(evaluate_units, value, extra) if evaluate else value

    def read_with(self, index: int, names: dict[str, Any], *, dual: bool = False) -> Any:
        """Member ``index`` read with the LaTeX tokens ``names`` standing for values (see
        :func:`derivations.paper.formulas.read_with`): how a claim reads R^L, M_1, w_{i,j} in a display.
        ``dual=True`` reduces every product modulo eps**2 as it is formed."""
        return self._guard(lambda t: read_with(t, names, dual=dual), self.member_text(index))

    def factor_of(self, index: int) -> Any:
        """The scalar printed in front of the first matrix of member ``index`` (1 when there is none): how a
        correction of the matrix's cells is scaled (``\\frac{1}{\\sqrt{t^2+1}} \\begin{pmatrix}...``)."""
        text = self.member_text(index)
        head = text.split(r"\begin{pmatrix}", 1)[0].strip()
        return self._guard(read, head) if head else 1

    def statements(self) -> list[list[str]]:
        """A display of several comma-separated statements, as lists of '='-members."""
        return self._guard(statements, self.text)

    def matrices(self, text: str | None = None) -> list[ImmutableMatrix]:
        """Every pmatrix of the form (or of ``text``, a part of it), read."""
        src = self.text if text is None else text
        return [ImmutableMatrix(self._guard(read, m)) for m in pmatrices(src)]

    def rows(self) -> tuple[tuple[str, ...], ...]:
        """A table's cells, row by row."""
        if self.item.kind != "table":
            raise UnreadError(f"{self.key}: expected a table, found a {self.item.kind}")
        return self.item.cells

    def table(self) -> dict[tuple[str, str], Any]:
        """A product table as {(row unit, column unit): printed entry}."""
        return self._guard(read_table, self.rows())

    def parse(self, latex: str) -> Any:
        """Read a piece of this form's LaTeX (a part the claim has cut out of :attr:`text`)."""
        return self._guard(read, latex)

    def __repr__(self) -> str:
        return f"PrintedForm({self.key!r}, line {self.item.line})"


class PrintedForms(Sequence[PrintedForm]):
    """The printed forms of one claim, in the order the claim declared its keys.

    Indexing gives each form; the reading methods without an index read the first.
    """

    def __init__(self, keys: Sequence[str], items: Sequence[Item]) -> None:
        self._forms = tuple(PrintedForm(k, it) for k, it in zip(keys, items))

    def __getitem__(self, k: int) -> PrintedForm:  # type: ignore[override]
        if not self._forms:
            raise LookupError("this claim declares no printed form: it cannot read one")
        return self._forms[k]

    def __len__(self) -> int:
        return len(self._forms)

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(f.key for f in self._forms)

    @property
    def text(self) -> str:
        return self[0].text

    def members(self) -> list[str]:
        return self[0].members()

    def read(self, index: int, *, evaluate: bool = True, extra: dict[str, Any] | None = None) -> Any:
        return self[0].read(index, evaluate=evaluate, extra=extra)

    def read_with(self, index: int, names: dict[str, Any], *, dual: bool = False) -> Any:
        return self[0].read_with(index, names, dual=dual)

    def statements(self) -> list[list[str]]:
        return self[0].statements()

    def matrices(self, text: str | None = None) -> list[ImmutableMatrix]:
        return self[0].matrices(text)

    def table(self) -> dict[tuple[str, str], Any]:
        return self[0].table()

    def parse(self, latex: str) -> Any:
        return self[0].parse(latex)
