r"""A claim's printed forms, as the runner resolved them from the manuscript, and how a check reads them.

The runner resolves a claim's printed keys once (:meth:`derivations.paper.Manuscript.resolve`) and passes a
:class:`PrintedForms` to the check: the check never names a key again, it reads ``p.members()`` (the terms of
the first key's display), ``p.read(1)`` (a member's value), ``p[1].table()`` (the second key's table), and so
on.  A formula is parsed once, by the grammar of :mod:`derivations.paper.tex`, into terms, and evaluated under
an :class:`~derivations.core.evaluate.Env` that says what the paper's named objects stand for.  Anything the
reader cannot read raises :class:`derivations.paper.UnreadError` (with the manuscript's line and column), which
the runner records as the claim's status ``unread``.

Each form remembers which of its tokens were evaluated (:meth:`PrintedForm.unread_tokens`): a claim must read
its whole display, and the runner refuses one that leaves a part of it uncompared.

>>> from derivations.paper import shipped
>>> p = PrintedForms(("(9)",), (shipped().resolve("(9)"),))
>>> [m.op for m in p.members()]
['pow', 'pow', 'pow', 'mul', 'neg']
>>> p.read(-1) == -sp.eye(4)
True
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import cached_property
from typing import Any

import sympy as sp
from sympy import ImmutableMatrix

from derivations.core.evaluate import Env, evaluate
from derivations.core.terms import EvaluationError, Term, key, leaves, walk

from . import Item, UnreadError
from .tex import TexError, latex, parse_expression, parse_with_extents

__all__ = ["PrintedForm", "PrintedForms", "names_env", "name_key", "preorder"]


def name_key(name: str | Term) -> str:
    r"""The key of a name given as LaTeX (``\mathbf{R}^L`` is ``R^L``) or as a term.

    >>> name_key(r"\tilde{\mathbf{M}}_0^L"), name_key(r"\mathbf{R}_{\mathbf{n}}")
    ('M~_0^L', 'R_n')
    """
    t = parse_expression(name) if isinstance(name, str) else name
    if t.op not in ("name", "sym"):
        raise ValueError(f"{name!r} is not a name")
    return key(t)


def names_env(names: Mapping[Any, Any], **options: Any) -> Env:
    """An environment binding names given as LaTeX or terms (see :func:`name_key`) to values."""
    return Env(names={name_key(k): v for k, v in names.items()}, **options)


class PrintedForm:
    """One resolved printed form (a display, table, table row or inline formula) and readers for it."""

    def __init__(self, key: str, item: Item) -> None:
        self.key = key
        self.item = item
        self.covered: set[tuple[int, int]] = set()

    @property
    def text(self) -> str:
        """The printed source text, verbatim (for locating a correction; never copied into an output)."""
        return self.item.text

    def where(self, offset: int | None = None) -> str:
        """``source:line:column`` of the form, or of an offset of its formula text."""
        if offset is None:
            return self.item.where()
        text = self.item.text
        before = text[:offset]
        line = self.item.line + before.count("\n")
        col = (offset - before.rfind("\n")) if "\n" in before else self.item.column + offset
        return f"{self.item.source}:{line}:{col}"

    def _unread(self, exc: Exception) -> UnreadError:
        offset = getattr(exc, "offset", None)
        where = self.where(offset) if offset is not None else self.where()
        msg = str(exc)
        if offset is not None and msg.startswith("column "):
            msg = msg.split(": ", 1)[1]
        return UnreadError(f"{self.key} ({where}): {msg}")

    @cached_property
    def _parsed(self) -> tuple[Term, dict[int, tuple[int, int]]]:
        if self.item.kind in ("table", "sentence"):
            raise UnreadError(f"{self.key} ({self.where()}): a {self.item.kind}, not a formula")
        try:
            return parse_with_extents(self.item.formula or self.item.text)
        except TexError as exc:
            raise self._unread(exc) from None
        except RecursionError:
            raise UnreadError(f"{self.key} ({self.where()}): too deeply nested to read") from None

    @property
    def term(self) -> Term:
        """The parsed form: a ``display`` term (a table: see :meth:`table`)."""
        return self._parsed[0]

    @property
    def latex(self) -> str:
        """The form printed back from its terms (what outputs show; never the manuscript's own text)."""
        if self.item.kind == "table":
            return "\n".join("\t".join(latex(c) for c in row) for row in self.rows())
        if self.item.kind == "sentence":
            return ""  # words, not a formula: outputs name the sentence, never copy it
        return latex(self.term)

    def statements(self) -> list[list[Term]]:
        """The members of each statement of the form (a display of several comma-separated statements)."""
        return [list(s.args) for s in self.term.args]

    def relations(self, statement: int = 0) -> list[Term]:
        """The relations between the members of a statement (``rel`` terms: =, ~=, <=>, ||, ->)."""
        return list(self.term.args[statement].value)

    def members(self) -> list[Term]:
        """The members of the form's one statement; UnreadError if it has several."""
        sts = self.statements()
        if len(sts) != 1:
            raise UnreadError(f"{self.key} ({self.where()}): expected one statement, found {len(sts)}")
        return sts[0]

    def member(self, index: int) -> Term:
        ms = self.members()
        if not -len(ms) <= index < len(ms):
            raise UnreadError(
                f"{self.key} ({self.where()}): the claim reads member {index} of the display, which has {len(ms)}"
            )
        return ms[index]

    def value(self, t: Term, env: Env | None = None) -> Any:
        """The value of a term of this form under ``env`` (default: the paper's units and symbols); the
        tokens evaluated count as read."""
        e = (env or Env()).with_(covered=self.covered)
        try:
            return evaluate(t, e)
        except (EvaluationError, ZeroDivisionError) as exc:
            raise UnreadError(f"{self.key} ({self._where_term(t)}): {exc}") from None
        except (ValueError, TypeError, sp.SympifyError, sp.polys.polyerrors.PolynomialError) as exc:
            raise UnreadError(f"{self.key} ({self._where_term(t)}): cannot evaluate: {exc}") from None
        except RecursionError:
            raise UnreadError(f"{self.key} ({self._where_term(t)}): too deeply nested to evaluate") from None

    def _where_term(self, t: Term) -> str:
        spans = [n.span for n in walk(t) if n.span is not None]
        return self.where(min(s[0] for s in spans)) if spans else self.where()

    def read(self, index: int, env: Env | None = None, *, evaluate: bool = True, extra: dict | None = None) -> Any:
        """Member ``index``, evaluated; ``extra`` binds more names (LaTeX or key); ``evaluate=False`` keeps the
        units as symbols (for tables of units)."""
        e = env or Env()
        if extra:
            e = e.with_(names={name_key(k) if "\\" in k else k: v for k, v in extra.items()})
        if not evaluate:
            e = e.with_(units=False)
        return self.value(self.member(index), e)

    def read_with(self, index: int, names: Mapping[Any, Any], *, dual: bool = False, **options: Any) -> Any:
        """Member ``index`` with the named objects ``names`` (LaTeX or terms) standing for values."""
        return self.value(self.member(index), names_env(names, dual=dual, **options))

    def matrices(self, env: Env | None = None) -> list[ImmutableMatrix]:
        """Every matrix printed in the form, in order, evaluated (units and symbols as in ``env``)."""
        found = [n for n in preorder(self.term) if n.op == "matrix"]
        return [ImmutableMatrix(self.value(m, env)) for m in found]

    def rows(self) -> list[list[Term]]:
        """A table's cells, row by row, parsed (an empty cell is refused)."""
        if self.item.kind != "table":
            raise UnreadError(f"{self.key} ({self.where()}): expected a table, found a {self.item.kind}")
        cached = self.__dict__.get("_rows")
        if cached is not None:
            return cached
        out: list[list[Term]] = []
        for r, row in enumerate(self.item.cells, 1):
            cells = []
            for c, cell in enumerate(row, 1):
                text = cell.strip()
                if text.startswith("$") and text.endswith("$") and len(text) > 1:
                    text = text[1:-1]
                if not text.strip():
                    if r == 1 and c == 1:
                        continue  # the empty corner of a product table
                    raise UnreadError(f"{self.key}: row {r}, column {c} of the table is empty")
                try:
                    cells.append(parse_expression(text))
                except TexError as exc:
                    where = f"{self.item.source}:{self.item.line + r - 1}"
                    raise UnreadError(f"{self.key} ({where}): row {r}, column {c}: {exc}") from None
            out.append(cells)
        self.__dict__["_rows"] = out
        return out

    def table(self) -> dict[tuple[str, str], Term]:
        """A product table as {(row unit, column unit): the printed entry's term}; the header row and column
        are read as names (their keys: ``I``, ``A_1``, ...)."""
        rows = self.rows()
        if not rows:
            raise UnreadError(f"{self.key}: an empty table")
        header = [_unit_key(c, self) for c in rows[0]]
        out: dict[tuple[str, str], Term] = {}
        for r, row in enumerate(rows[1:], 2):
            if len(row) != len(header) + 1:
                raise UnreadError(
                    f"{self.key}: row {r} of the table has {len(row) - 1} entries, the header {len(header)}"
                )
            left = _unit_key(row[0], self)
            for col, cell in zip(header, row[1:]):
                if (left, col) in out:
                    raise UnreadError(f"{self.key}: the table has the entry ({left}, {col}) twice")
                out[(left, col)] = cell
        return out

    def span_of(self, member: Term) -> tuple[int, int]:
        """The offsets, in the form's text, of a member of the display (for a correction in place)."""
        extent = self._parsed[1].get(id(member))
        if extent is None:
            raise UnreadError(f"{self.key}: the part to correct is not a member of the display")
        return extent

    def factor_of(self, index: int, env: Env | None = None) -> Any:
        """The scalar printed in front of the first matrix of member ``index`` (1 when there is none): how a
        correction of the matrix's cells is scaled (``\\frac{1}{\\sqrt{t^2+1}} \\begin{pmatrix}...``)."""
        m = self.member(index)
        factors = list(m.args) if m.op == "mul" else [m]
        head = []
        for f in factors:
            if f.op == "matrix":
                break
            head.append(f)
        out: Any = sp.Integer(1)
        for f in head:
            out = out * self.value(f, env)
        return out

    def mark_read(self, t: Term) -> None:
        """Count the tokens of ``t`` as read (a part the claim compares without evaluating, e.g. a table's
        header)."""
        for n in walk(t):
            if n.span is not None:
                self.covered.add(n.span)

    def unread_tokens(self) -> list[str]:
        """The printed tokens of the form that no evaluation read (empty when the claim read all of it)."""
        if self.item.kind in ("table", "sentence"):
            return []
        try:
            t = self.term
        except UnreadError:
            return []
        text = self.item.formula or self.item.text
        out = []
        for n in leaves(t):
            if n.span is not None and n.span not in self.covered and n.op != "rel":
                out.append(f"{text[n.span[0] : n.span[1]].strip()!r} at {self.where(n.span[0])}")
        return out

    def __repr__(self) -> str:
        return f"PrintedForm({self.key!r}, line {self.item.line})"


def _unit_key(t: Term, form: PrintedForm) -> str:
    if t.op != "name":
        raise UnreadError(f"{form.key}: a table's header names units, found {latex(t)}")
    form.mark_read(t)
    return key(t)


def preorder(t: Term) -> list[Term]:
    """The nodes of ``t`` in source order (depth first, left to right)."""
    return list(walk(t))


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

    def __iter__(self):  # noqa: ANN204 - the forms, in order (none for a claim without a printed form)
        return iter(self._forms)

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(f.key for f in self._forms)

    @property
    def text(self) -> str:
        return self[0].text

    def members(self) -> list[Term]:
        return self[0].members()

    def member(self, index: int) -> Term:
        return self[0].member(index)

    def statements(self) -> list[list[Term]]:
        return self[0].statements()

    def value(self, t: Term, env: Env | None = None) -> Any:
        return self[0].value(t, env)

    def read(self, index: int, env: Env | None = None, *, evaluate: bool = True, extra: dict | None = None) -> Any:
        return self[0].read(index, env, evaluate=evaluate, extra=extra)

    def read_with(self, index: int, names: Mapping[Any, Any], *, dual: bool = False, **options: Any) -> Any:
        return self[0].read_with(index, names, dual=dual, **options)

    def matrices(self, env: Env | None = None) -> list[ImmutableMatrix]:
        return self[0].matrices(env)

    def table(self) -> dict[tuple[str, str], Term]:
        return self[0].table()
