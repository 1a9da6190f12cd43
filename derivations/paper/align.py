r"""Aligning a manuscript with the shipped transcription: each claim's printed form is found by what it states.

A revision may insert a display and renumber the rest, move a sentence, add an inline formula before the one a
claim reads, or spell the same object another way (``\boldsymbol`` for ``\mathbf``).  The claims name their
printed forms by the transcription's numbers and locators; here every item of the transcription (the
*reference*) is matched to the item of the manuscript that states the same thing, the printed number serving
only as a hint:

1. each formula is reduced to a normalized token sequence (notation variants read alike, equation tags
   dropped);
2. items whose token sequence is the same in both, and unique in each, are anchors (taken in order: the
   longest increasing run of them, as a patience diff takes its unique lines);
3. between two anchors, the items left are paired by a dynamic program that keeps their order and maximizes
   the sum of their similarities (the ratio of matching tokens), same kind with same kind, with a small bonus
   for an equal number; a pair below :data:`MIN_SIMILARITY` is no match.

>>> from derivations.paper import parse_manuscript, shipped
>>> src = shipped().source.replace(r"\quad (7)$$", r"\quad (77)$$")
>>> m = parse_manuscript(src)
>>> a = alignment(shipped(), m)
>>> ref = shipped().display("(7)")
>>> a.match(ref).number
'(77)'
"""

from __future__ import annotations

import bisect
import difflib
import re
from collections.abc import Sequence
from dataclasses import dataclass

from .items import Item

__all__ = ["Alignment", "alignment", "normalized", "similarity", "MIN_SIMILARITY", "rows"]

#: Below this ratio of matching tokens two formulas are not the same statement.
MIN_SIMILARITY = 0.5
#: The bonus of an equal printed number, in units of similarity: a tie-breaker, never more than content.
NUMBER_HINT = 0.05
#: At most this many candidates of a gap are compared with one reference item (the most similar by a cheap
#: multiset ratio first).
MAX_CANDIDATES = 400

_TOKEN = re.compile(r"\\[A-Za-z]+|\\.|\d+(?:\.\d+)?|[A-Za-z]|[^\s]")
_DROP = {
    r"\left", r"\right", r"\big", r"\Big", r"\bigg", r"\Bigg", r"\quad", r"\qquad", r"\,", r"\;", r"\:", r"\!",
    r"\ ", "&", r"\\", r"\tag", r"\label", r"\notag", r"\nonumber", "$",
}  # fmt: skip
_SAME = {
    r"\boldsymbol": r"\mathbf", r"\bm": r"\mathbf", r"\tfrac": r"\frac", r"\dfrac": r"\frac",
    r"\widetilde": r"\tilde", r"\widehat": r"\hat", r"\varphi": r"\phi", r"\epsilon": r"\varepsilon",
}  # fmt: skip
_TAG = re.compile(r"\\quad\s*\(\d+\)|\\tag\*?\{[^{}]*\}|\\label\{[^{}]*\}")
_LAYOUT = re.compile(r"\\(?:begin|end)\{(?:aligned|split)\}")


def normalized(text: str) -> tuple[str, ...]:
    r"""The tokens of a formula as compared: tags, layout, sizes and spacing dropped, variants made alike.

    >>> normalized(r"\boldsymbol{A}_1 = \left( x \right) \quad (3)")
    ('\\mathbf', '{', 'A', '}', '_', '1', '=', '(', 'x', ')')
    """
    text = _LAYOUT.sub(" ", _TAG.sub(" ", text))
    out = []
    for tok in _TOKEN.findall(text):
        tok = _SAME.get(tok, tok)
        if tok not in _DROP:
            out.append(tok)
    return tuple(out)


def similarity(a: Sequence[str], b: Sequence[str]) -> float:
    """The ratio of matching tokens of two formulas (1.0: the same; difflib's ratio)."""
    if a == b:
        return 1.0
    return difflib.SequenceMatcher(None, a, b, autojunk=False).ratio()


@dataclass(frozen=True)
class _Entry:
    item: Item
    kind: str  # display, table, inline, row
    tokens: tuple[str, ...]
    row: int | None = None  # for a table row: its index in the table


def rows(item: Item) -> list[Item]:
    """The rows of a table as items of their own (the row's cells joined by ``&``): Tables I and II are read
    row by row.  The row's item text is its first cell, as :meth:`Manuscript.resolve` returns it."""
    out = []
    for k, (row, spans) in enumerate(zip(item.cells, item.cell_spans)):
        if not row:
            continue
        a, b = spans[0]
        cell = row[0]
        formula = cell.strip()
        if formula.startswith("$") and formula.endswith("$") and len(formula) > 1:
            formula = " " + cell.strip()[1:-1] + " "
        out.append(Item("row", cell, None, (a, b), item.line + k, (row,), (spans,), 1, formula or cell, item.source))
    return out


def _entries(items: Sequence[Item]) -> list[_Entry]:
    out = []
    for it in items:
        if it.kind == "table":
            text = "\n".join("&".join(r) for r in it.cells)
            out.append(_Entry(it, "table", normalized(text)))
            for k, r in enumerate(rows(it)):
                out.append(_Entry(r, "row", normalized("&".join(r.cells[0])), k))
        else:
            out.append(_Entry(it, it.kind, normalized(it.formula or it.text)))
    return out


class Alignment:
    """The match of every reference item to an item of the manuscript (or to none)."""

    def __init__(self, pairs: dict[int, _Entry], ref: list[_Entry]) -> None:
        self._pairs = pairs
        self._ref = ref
        self._index = {id(e.item): k for k, e in enumerate(ref)}
        self._by_span = {(e.kind, e.item.span): k for k, e in enumerate(ref)}

    def match(self, reference: Item) -> Item | None:
        """The manuscript's item that states what ``reference`` (an item of the transcription) states."""
        k = self._index.get(id(reference))
        if k is None:
            k = self._by_span.get((reference.kind, reference.span))
        if k is None:
            raise KeyError("not an item of the reference manuscript")
        e = self._pairs.get(k)
        return e.item if e is not None else None

    def is_matched(self, item: Item) -> bool:
        """Whether ``item`` (of the manuscript) is the match of some reference item."""
        spans = self.__dict__.get("_matched")
        if spans is None:
            spans = self.__dict__["_matched"] = {(e.kind, e.item.span) for e in self._pairs.values()}
        return (item.kind, item.span) in spans

    def similarity(self, reference: Item) -> float:
        """How alike the reference item and its match are (0 when it has none)."""
        k = self._index.get(id(reference), self._by_span.get((reference.kind, reference.span)))
        e = self._pairs.get(k) if k is not None else None
        return similarity(self._ref[k].tokens, e.tokens) if e is not None and k is not None else 0.0


def _anchors(ref: list[_Entry], tgt: list[_Entry]) -> list[tuple[int, int]]:
    """Pairs (i, j) of entries with the same kind and tokens, unique on both sides, in increasing order."""
    count_r: dict[tuple, list[int]] = {}
    count_t: dict[tuple, list[int]] = {}
    for i, e in enumerate(ref):
        count_r.setdefault((e.kind, e.tokens), []).append(i)
    for j, e in enumerate(tgt):
        count_t.setdefault((e.kind, e.tokens), []).append(j)
    pairs = [(r[0], count_t[k][0]) for k, r in count_r.items() if len(r) == 1 and len(count_t.get(k, ())) == 1]
    pairs.sort()
    # the longest increasing subsequence of the target indices (patience sorting)
    tails: list[int] = []
    tails_idx: list[int] = []
    prev = [-1] * len(pairs)
    for n, (_, j) in enumerate(pairs):
        pos = bisect.bisect_left(tails, j)
        if pos == len(tails):
            tails.append(j)
            tails_idx.append(n)
        else:
            tails[pos] = j
            tails_idx[pos] = n
        prev[n] = tails_idx[pos - 1] if pos > 0 else -1
    out = []
    n = tails_idx[-1] if tails_idx else -1
    while n >= 0:
        out.append(pairs[n])
        n = prev[n]
    return out[::-1]


def _gap(ref: list[_Entry], tgt: list[_Entry], ri: range, ti: range, pairs: dict[int, _Entry]) -> None:
    """Pair the entries of a gap between anchors: order kept, total similarity maximal."""
    if not ri or not ti:
        return
    cands: dict[int, list[int]] = {}
    for i in ri:
        same = [j for j in ti if tgt[j].kind == ref[i].kind]
        if len(same) > MAX_CANDIDATES:
            toks = ref[i].tokens
            same.sort(key=lambda j: -difflib.SequenceMatcher(None, toks, tgt[j].tokens, autojunk=False).quick_ratio())
            same = sorted(same[:MAX_CANDIDATES])
        cands[i] = same
    score: dict[tuple[int, int], float] = {}
    for i in ri:
        for j in cands[i]:
            s = similarity(ref[i].tokens, tgt[j].tokens)
            if s >= MIN_SIMILARITY:
                if ref[i].item.number is not None and ref[i].item.number == tgt[j].item.number:
                    s += NUMBER_HINT
                score[(i, j)] = s
    if not score:
        return
    # dynamic program over the candidate columns only (order kept)
    cols = sorted({j for (_, j) in score})
    rows_ = list(ri)
    best = [[0.0] * (len(cols) + 1) for _ in range(len(rows_) + 1)]
    take = [[False] * (len(cols) + 1) for _ in range(len(rows_) + 1)]
    for a, i in enumerate(rows_, 1):
        for b, j in enumerate(cols, 1):
            options = [best[a - 1][b], best[a][b - 1]]
            got = score.get((i, j))
            diag = best[a - 1][b - 1] + got if got is not None else -1.0
            if got is not None and diag >= max(options):
                best[a][b] = diag
                take[a][b] = True
            else:
                best[a][b] = max(options)
    a, b = len(rows_), len(cols)
    while a > 0 and b > 0:
        if take[a][b]:
            pairs[rows_[a - 1]] = tgt[cols[b - 1]]
            a, b = a - 1, b - 1
        elif best[a - 1][b] >= best[a][b - 1]:
            a -= 1
        else:
            b -= 1


def alignment(reference: object, manuscript: object) -> Alignment:
    """Match every item of ``reference`` (the transcription) with the item of ``manuscript`` that states it."""
    ref = _entries(reference.items)  # type: ignore[attr-defined]
    tgt = _entries(manuscript.items)  # type: ignore[attr-defined]
    pairs: dict[int, _Entry] = {}
    anchors = _anchors(ref, tgt)
    for i, j in anchors:
        pairs[i] = tgt[j]
    bounds = [(-1, -1), *anchors, (len(ref), len(tgt))]
    for (i0, j0), (i1, j1) in zip(bounds, bounds[1:]):
        _gap(ref, tgt, range(i0 + 1, i1), range(j0 + 1, j1), pairs)
    return Alignment(pairs, ref)
