r"""The corrected manuscript: the input with every erratum's display replaced by the derived form.

Each erratum claim states how its display is corrected (:class:`~derivations.claims.Fix`): a matrix of the
display takes the derived entries where they differ from the printed ones, every other cell keeping its
printed text, or a piece of the display is rewritten (e.g. the factor 4 of (64)).  The changed entries are
typeset by sympy in the paper's symbols (``t``, ``p_1``, ``\delta``, ``\varepsilon``), so the corrected
manuscript reads with the same reader, and checking it gives no erratum (tested).

>>> import sympy as sp
>>> from derivations.claims import Fix
>>> t = sp.Symbol("t", real=True)
>>> fix = Fix(matrix=0, derived=sp.Matrix([[1, 2 * t / (t**2 + 1)]]))
>>> fix_matrix(r"R = \begin{pmatrix} 1 & \frac{-2t}{t^2+1} \end{pmatrix}", fix)
'R = \\begin{pmatrix} 1 & \\frac{2 t}{t^{2} + 1} \\end{pmatrix}'
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Sequence
from typing import Any

import sympy as sp

from derivations.claims import Fix, Record
from derivations.paper import Manuscript
from derivations.paper.formulas import read

from .latex import record_latex

__all__ = ["corrected_manuscript", "fix_matrix", "unified_diff"]

_PMATRIX = re.compile(r"\\begin\{pmatrix\}(.*?)\\end\{pmatrix\}", re.S)


def _cells(body: str) -> list[list[tuple[int, int]]]:
    """Spans of the cells of a pmatrix body, row by row (rows split at \\\\, cells at &)."""
    rows, start = [], 0
    for m in list(re.finditer(r"\\\\", body)) + [None]:
        end = m.start() if m else len(body)
        row_text = body[start:end]
        if row_text.strip():
            cells, cstart = [], start
            for k in range(start, end + 1):
                if k == end or body[k] == "&":
                    cells.append((cstart, k))
                    cstart = k + 1
            rows.append(cells)
        start = m.end() if m else len(body)
    return rows


def _tex(e: Any) -> str:
    return sp.latex(sp.sympify(e, strict=True), mul_symbol=None)


def fix_matrix(text: str, fix: Fix) -> str:
    """``text`` with the ``fix.matrix``-th pmatrix given the entries of ``fix.derived`` where they differ."""
    found = list(_PMATRIX.finditer(text))
    if fix.matrix is None or fix.matrix >= len(found):
        raise ValueError(f"the display has {len(found)} matrices, the fix names matrix {fix.matrix}")
    m = found[fix.matrix]
    body = m.group(1)
    cells = _cells(body)
    derived = sp.Matrix(fix.derived)
    if fix.factor != 1:
        derived = derived.applyfunc(lambda e: sp.radsimp(sp.cancel(e / fix.factor)))
    if (len(cells), max(len(r) for r in cells)) != derived.shape:
        raise ValueError(f"the printed matrix is {len(cells)} x {max(len(r) for r in cells)}, derived {derived.shape}")
    out, last = [], 0
    for i, row in enumerate(cells):
        for j, (a, b) in enumerate(row):
            cell = body[a:b]
            want = derived[i, j]
            if sp.expand(read(cell) - want) == 0:
                continue
            lead = cell[: len(cell) - len(cell.lstrip())]
            trail = cell[len(cell.rstrip()) :]
            out.append(body[last:a] + lead + _tex(want) + trail)
            last = b
    out.append(body[last:])
    start = m.start(1)
    return text[:start] + "".join(out) + text[m.end(1) :]


def _apply(text: str, fix: Fix) -> str:
    if fix.matrix is not None:
        return fix_matrix(text, fix)
    if fix.span is None or not (0 <= fix.span[0] <= fix.span[1] <= len(text)):
        raise ValueError(f"the correction names no part of the display (span {fix.span})")
    a, b = fix.span
    return text[:a] + fix.new + text[b:]


def corrected_manuscript(manuscript: Manuscript, records: Sequence[Record]) -> tuple[str, list[str]]:
    """The manuscript's text with every erratum's printed form corrected, and the errata it could not correct.

    Replacements are made in the manuscript's own source, at the offsets its reader found, so nothing else
    changes (prose, layout, numbering).
    """
    edits: dict[tuple[int, int], str] = {}
    uncorrected: list[str] = []
    for rec in records:
        if rec.status != "erratum":
            continue
        if not rec.fixes:
            uncorrected.append(f"{rec.label} ({rec.id}): no automatic correction; derived: {record_latex(rec)}")
            continue
        for fix in rec.fixes:
            item = manuscript.resolve(rec.printed_keys[fix.form])
            span = item.span
            text = edits.get(span, manuscript.source[span[0] : span[1]])
            try:
                edits[span] = _apply(text, fix)
            except (ValueError, sp.SympifyError) as exc:
                uncorrected.append(f"{rec.label} ({rec.id}): {exc}")
    out = manuscript.source
    for (a, b), text in sorted(edits.items(), reverse=True):
        out = out[:a] + text + out[b:]
    return out, uncorrected


def unified_diff(before: str, after: str, name: str) -> str:
    """A unified diff of the input manuscript against the corrected one."""
    return "".join(
        difflib.unified_diff(
            before.splitlines(keepends=True), after.splitlines(keepends=True), f"a/{name}", f"b/{name}"
        )
    )
