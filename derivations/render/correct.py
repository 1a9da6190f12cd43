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

The manuscript's line endings are kept: the reader sees the text with every line ending read as ``\n``
(Python's universal newlines), and :func:`corrected_manuscript`, given the text as written (``original``),
makes its replacements there, so the corrected manuscript is the input byte for byte outside the corrected
displays, CRLF, LF or mixed.  :func:`unified_diff` splits lines at ``\n`` only, as ``patch`` does, so the
diff applies to the input with ``patch -p1``.
"""

from __future__ import annotations

import bisect
import difflib
import re
from collections.abc import Callable, Sequence
from pathlib import PurePath
from typing import Any

import sympy as sp

from derivations.claims import Fix, Record
from derivations.paper import Manuscript
from derivations.paper.formulas import read

from .latex import record_latex

__all__ = ["corrected_manuscript", "diff_name", "fix_matrix", "read_as_written", "unified_diff"]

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


def corrected_manuscript(
    manuscript: Manuscript, records: Sequence[Record], *, original: str | None = None
) -> tuple[str, list[str]]:
    r"""The manuscript's text with every erratum's printed form corrected, and the errata it could not correct.

    Replacements are made in the manuscript's own source, at the offsets its reader found, so nothing else
    changes (prose, layout, numbering).  ``original`` is the text as written in the file (see
    :func:`read_as_written`), whose line endings may be ``\r\n`` or ``\r`` where the reader's source has
    ``\n``: the replacements are then made in it, and every line keeps its ending.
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
    source = manuscript.source
    if original is None or original == source:
        out = source
        for (a, b), text in sorted(edits.items(), reverse=True):
            out = out[:a] + text + out[b:]
        return out, uncorrected
    if _universal_newlines(original) != source:
        raise ValueError("the text as written is not the manuscript's source (read with universal newlines)")
    to_raw = _offsets_in(original)
    out = original
    for (a, b), text in sorted(edits.items(), reverse=True):
        ra, rb = to_raw(a), to_raw(b)
        out = out[:ra] + _with_endings(source[a:b], original[ra:rb], text, original) + out[rb:]
    return out, uncorrected


_ENDING = re.compile(r"\r\n|\r|\n")


def _universal_newlines(text: str) -> str:
    r"""text as Python's text mode reads it: ``\r\n`` and ``\r`` become ``\n``.

    >>> _universal_newlines("a\r\nb\rc\n")
    'a\nb\nc\n'
    """
    return text.replace("\r\n", "\n").replace("\r", "\n")


def _offsets_in(original: str) -> Callable[[int], int]:
    r"""Maps an offset in the universal-newline text of ``original`` to the same place in ``original``.

    >>> to_raw = _offsets_in("ab\r\ncd\r\nef")
    >>> [to_raw(k) for k in (0, 2, 3, 5, 6, 8)]
    [0, 2, 4, 6, 8, 10]
    """
    crlf: list[int] = []  # where each \r\n of original sits in the converted text
    for m in re.finditer(r"\r\n", original):
        crlf.append(m.start() - len(crlf))
    return lambda offset: offset + bisect.bisect_left(crlf, offset)


def _with_endings(before: str, raw: str, after: str, original: str) -> str:
    r"""``after`` (a corrected display, ``\n`` line ends) with the line endings of ``raw``, the display as
    written, whose universal-newline text is ``before``: an unchanged line is copied from ``raw``, a changed
    line takes the ending of the line it replaces, a new line the display's (or the file's) first ending.

    >>> _with_endings("a\nb x\nc", "a\r\nb x\r\nc", "a\nb y\nc", "")
    'a\r\nb y\r\nc'
    """
    endings = _ENDING.findall(raw)  # one per \n of before
    new = after.split("\n")
    first = _ENDING.search(raw) or _ENDING.search(original)
    default = first.group() if first else "\n"
    out: list[str] = []
    matcher = difflib.SequenceMatcher(None, before.split("\n"), new, autojunk=False)
    for tag, i1, i2, j1, j2 in matcher.get_opcodes():
        for j in range(j1, j2):
            i = i1 + (j - j1) if tag == "equal" or (tag == "replace" and j - j1 < i2 - i1) else None
            out.append(new[j])  # the same text as the line of raw it stands for, if any
            if j < len(new) - 1:
                out.append(endings[i] if i is not None and i < len(endings) else default)
    return "".join(out)


def read_as_written(manuscript: Manuscript) -> str | None:
    r"""The manuscript's text as its file holds it (line endings kept), or None when there is no such file or
    it no longer reads as the manuscript's source (changed since it was read).

    >>> from derivations.paper import read_manuscript
    >>> read_as_written(read_manuscript("x = y")) is None
    True
    """
    try:
        with open(manuscript.name, encoding="utf-8", newline="") as f:
            raw = f.read()
    except (OSError, ValueError):
        return None
    if raw != manuscript.source and _universal_newlines(raw) != manuscript.source:
        return None
    return raw


def diff_name(manuscript: Manuscript, default: str) -> str:
    """The name the diff gives the manuscript (``a/NAME``, ``b/NAME``): its path as given when relative and
    inside the current folder, else its file name; ``default`` for a manuscript given as text.

    >>> import dataclasses
    >>> from derivations.paper import read_manuscript
    >>> m = read_manuscript("x = y")
    >>> [diff_name(dataclasses.replace(m, name=n), "paper.md") for n in ("<text>", "rev/p.md", "/abs/p.md", "../p.md")]
    ['paper.md', 'rev/p.md', 'p.md', 'p.md']
    """
    if not manuscript.name or manuscript.name == "<text>":
        return default
    path = PurePath(manuscript.name)
    if path.is_absolute() or ".." in path.parts or not path.parts:
        return path.name or default
    return path.as_posix()


def _quoted(name: str) -> str:
    r"""A file name for a diff header as GNU patch reads it: C-quoted when it holds a quote, a backslash or a
    control character, followed by a tab when it holds a space (as git writes them).

    >>> _quoted("my paper.md"), _quoted('a"b.md'), _quoted("plain.md")
    ('my paper.md\t', '"a\\"b.md"', 'plain.md')
    """
    if re.search(r'["\\\x00-\x1f\x7f]', name):
        escape = {"\\": "\\\\", '"': '\\"', "\t": "\\t", "\n": "\\n", "\r": "\\r"}
        body = "".join(escape.get(c) or (f"\\{ord(c):03o}" if c < " " or c == "\x7f" else c) for c in name)
        return f'"{body}"'
    return name + "\t" if " " in name else name


def _patch_lines(text: str) -> list[str]:
    r"""text split after each ``\n`` only, as patch reads lines (``\r`` and form feeds stay inside lines).

    >>> _patch_lines("a\r\nb\x0cc\rd\ne")
    ['a\r\n', 'b\x0cc\rd\n', 'e']
    """
    return re.findall(r"[^\n]*\n|[^\n]+$", text)


def unified_diff(before: str, after: str, name: str) -> str:
    r"""A unified diff of the input manuscript against the corrected one, which ``patch -p1`` applies to the
    input: lines end where ``\n`` does (a ``\r\n`` line keeps its ``\r``), a last line without ``\n`` is
    marked ``\ No newline at end of file``, names are ``a/NAME`` and ``b/NAME`` (quoted when patch needs it).

    >>> print(unified_diff("x\ny = 1", "x\ny = 2", "p.md"), end="")
    --- a/p.md
    +++ b/p.md
    @@ -1,2 +1,2 @@
     x
    -y = 1
    \ No newline at end of file
    +y = 2
    \ No newline at end of file
    """
    out = []
    a_name, b_name = _quoted(f"a/{name}"), _quoted(f"b/{name}")
    for line in difflib.unified_diff(_patch_lines(before), _patch_lines(after), a_name, b_name):
        out.append(line if line.endswith("\n") else line + "\n\\ No newline at end of file\n")
    return "".join(out)
