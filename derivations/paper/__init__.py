r"""The manuscript: the paper's displays, tables and inline formulas, read from a file.

One reader serves every manuscript: the shipped transcription (``transcription.md`` beside this file, the
displays and tables of the paper verbatim), the full extracted paper, a revision of it, or a LaTeX source.
Every claim receives its printed form from the manuscript it is given (see :mod:`derivations.claims`); a
form that is missing or unreadable makes the claim ``unread``, never verified.

Two formats:

Markdown (the extraction's own)
    displays ``$$ ... \quad (N)$$`` (numbered when they end in ``\quad (N)``), tab-separated tables (a line
    ``(N)`` right after a table numbers it), and inline formulas ``$...$`` in the prose.  HTML comments
    ``<!-- -->``, fenced code and inline code are not typeset, so not read.
LaTeX
    displays in ``equation``/``align``/``gather``/``multline`` (numbered by ``\tag{N}``, or by the running
    counter when untagged; starred environments, ``displaymath``, ``\[...\]`` and ``\notag``/``\nonumber`` are
    unnumbered), tables as ``tabular``/``array`` rows split at top-level ``&``, inline formulas ``$...$``.
    Comments (``%``, but not ``\%``), ``\iffalse ... \fi``, ``comment``, ``verbatim`` and listing
    environments and ``\verb`` are not typeset, so not read.  Macros are not expanded.

Only the text is scanned here (in one pass, linear in the input); a formula is parsed by
:mod:`derivations.paper.tex` when a claim reads it.  Each item keeps its offsets, line and column, so a
finding points at the manuscript.  A number printed on two items is kept on both and refused when a claim
asks for it (:class:`UnreadError` naming both lines), never silently one of them.

>>> m = shipped()
>>> m.display("(4)").text
'l_0^2 + l_1^2 + l_2^2 + l_3^2 = 1 \\quad (4)'
>>> m.display("(4)").formula.rstrip()
'l_0^2 + l_1^2 + l_2^2 + l_3^2 = 1'
>>> m.resolve("K2").text.startswith(r"\begin{aligned}\mathbf{K}_2")
True
>>> read_manuscript("$$x = 1 \\quad (1)$$").display("(2)")
Traceback (most recent call last):
...
derivations.paper.UnreadError: (2) not found in the manuscript
>>> twice = read_manuscript("$$x = 1 \\quad (1)$$\n\n$$y = 2 \\quad (1)$$")
>>> twice.display("(1)")
Traceback (most recent call last):
...
derivations.paper.UnreadError: (1) is printed twice: line 1 and line 3 (a number must name one display)
"""

from __future__ import annotations

import bisect
import os
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .items import Item

__all__ = [
    "Item",
    "Locator",
    "LOCATORS",
    "SENTENCES",
    "prose_words",
    "Manuscript",
    "UnreadError",
    "ManuscriptError",
    "read_manuscript",
    "parse_manuscript",
    "shipped",
    "SHIPPED",
    "to_latex",
    "one_character_changes",
    "MAX_BYTES",
    "MAX_ITEMS",
]

#: The shipped transcription of the paper (displays, tables, asserted inline formulas; verbatim).
SHIPPED = Path(__file__).with_name("transcription.md")
#: The largest manuscript read (bytes), and the most formulas it may hold.
MAX_BYTES = 64 * 1024 * 1024
MAX_ITEMS = 100_000
#: An inline formula longer than this (characters) is taken for an unclosed ``$``.
MAX_INLINE = 20_000


class UnreadError(ValueError):
    """A printed form that is missing from the manuscript or cannot be read."""


class ManuscriptError(ValueError):
    """A manuscript that cannot be read at all (too large, not UTF-8 text, too many formulas)."""


@dataclass(frozen=True)
class Locator:
    """Where an unnumbered form is found: the ``nth`` item of ``kind`` after the numbered item ``after``
    whose text, without blanks, matches ``anchor`` at its start (``$`` delimiters and a leading
    ``\\begin{aligned}`` ignored).  The anchor names what the form is about (its left-hand side), not
    what it asserts, so a revision's changed right-hand side is still found."""

    kind: str
    after: str | None
    anchor: str
    nth: int = 0


def _al(lhs: str) -> str:
    return re.escape(lhs.replace(" ", ""))


#: The unnumbered forms the claims read, each located by what it is about.
LOCATORS: dict[str, Locator] = {
    "A, B matrices": Locator("display", "(8)", _al(r"\mathbf{A}_1 &= \begin{pmatrix}")),
    "D matrices": Locator("display", "(15)", _al(r"\mathbf{D}_1 &=")),
    "B from D": Locator("display", "(17)", _al(r"\mathbf{B}_1 =")),
    "D inverse": Locator("inline", "(17)", _al(r"\mathbf{D}_i =")),
    "Q of (18)": Locator("display", "(18)", _al(r"\mathbf{Q}_0 &=")),
    "E table": Locator("table", "(22)", _al(r"\mathbf{E}_1 \mathbf{E}_2")),
    "inversion of (19)-(22)": Locator("display", "(22)", _al(r"\mathbf{I} &=")),
    "K1": Locator("display", "(23)", _al(r"\mathbf{K}_1 &=")),
    "K2": Locator("display", "(23)", _al(r"\mathbf{K}_2 &=")),
    "K3": Locator("display", "(23)", _al(r"\mathbf{K}_3 &=")),
    "K4": Locator("display", "(23)", _al(r"\mathbf{K}_4 &=")),
    "Cardan product": Locator(
        "display", "(27)", _al(r"\mathbf{R}_x(\phi_1)\mathbf{R}_y(\phi_2)\mathbf{R}_z(\phi_3) &=")
    ),
    "Q1 of (28)": Locator("display", "(28)", _al(r"\mathbf{Q}_1 &=")),
    "Q2 of (28)": Locator("display", "(28)", _al(r"\mathbf{Q}_2 &=")),
    "Table I R_x": Locator("row", "(29)", _al(r"\mathbf{R}_x(\phi) =")),
    "Table I R_y": Locator("row", "(29)", _al(r"\mathbf{R}_y(\phi) =")),
    "Table I R_z": Locator("row", "(29)", _al(r"\mathbf{R}_z(\phi) =")),
    "p of (30)": Locator("display", "(29)", _al(r"p_0 &=")),
    "SVD of T_x": Locator("display", "(30)", _al(r"\begin{pmatrix} 1 & 0 & 0 & d/\delta"), 0),
    "nearest rotation to T_x": Locator("display", "(30)", _al(r"\begin{pmatrix} 1 & 0 & 0 & d/\delta"), 1),
    "Table II T_x": Locator("row", "(30)", _al(r"\mathbf{T}_x\left(\frac{d}{\delta}\right)")),
    "Table II T_y": Locator("row", "(30)", _al(r"\mathbf{T}_y\left(\frac{d}{\delta}\right)")),
    "Table II T_z": Locator("row", "(30)", _al(r"\mathbf{T}_z\left(\frac{d}{\delta}\right)")),
    "infinitesimal translation product": Locator(
        "display", "(30)", _al(r"\mathbf{T}_x\left(\frac{t_x}{\delta}\right)"), 0
    ),
    "infinitesimal translation result": Locator(
        "display", "(30)", _al(r"\mathbf{T}_x\left(\frac{t_x}{\delta}\right)"), 1
    ),
    "F homomorphism": Locator("inline", "(33)", _al(r"\mathcal{F}(\mathbf{M}_1\mathbf{M}_2) =")),
    "F inverse": Locator("inline", "(33)", _al(r"\mathcal{F}(\mathbf{M}^{-1}) =")),
    "dual Taylor": Locator("inline", "(41)", _al(r"f(a + \varepsilon b)")),
    "dual Taylor result": Locator("inline", "(41)", _al(r"f(a) + \varepsilon b")),
    "dual sin": Locator("inline", "(41)", _al(r"\sin(a + \varepsilon b) =")),
    "dual cos": Locator("inline", "(41)", _al(r"\cos(a + \varepsilon b) =")),
    "theta hat (42)": Locator("inline", "(42)", _al(r"\hat{\theta} =")),
    "M tilde product": Locator("display", "(49)", _al(r"\widetilde{\mathbf{M}} &= \widetilde{\mathbf{M}}^L")),
    "det (50)": Locator("inline", "(50)", _al(r"\det(")),
    "theta hat (54)": Locator("inline", "(54)", _al(r"\hat{\theta} =")),
    "n hat (55)": Locator("inline", "(55)", _al(r"\hat{\mathbf{n}} =")),
    "screw theta (56)": Locator("inline", "(59)", _al(r"\hat{\theta} = \theta + \varepsilon d =")),
    "screw n (57)-(59)": Locator("inline", "(59)", _al(r"\mathbf{n} =")),
    "screw moment (57)-(59)": Locator("inline", "(59)", _al(r"q\mathbf{p} \times \mathbf{n} =")),
}


#: The sentences of the text that state, in words, what a claim checks (the claims' printed keys
#: ``"sentence: ..."``): the words that identify each, as they read after :func:`prose_words`.
SENTENCES: dict[str, str] = {
    "sentence: property 1": "the product of two right- (left-) isoclinic matrices is a right- (left-) isoclinic matrix",
    "sentence: property 2": "the product of a right- and a left-isoclinic matrix is commutative",
    "sentence: property 3": "can be decomposed into the product of a right- and a left-isoclinic matrix",
    "sentence: E_i R": "these four quaternions operate independently",
    "sentence: (30) Cayley": "cayley's factorization gives the axis-angle representation",
    "sentence: (38)-(39) exchange": "can be obtained from the other by exchanging a_i and b_i and changing the sign of "
    "the dual symbol",
    "sentence: (48)-(49) redundancy": "this double quaternion representation is redundant as one quaternion can be "
    "deduced from the other",
    "sentence: uniqueness": "cayley's factorization is unique up to a sign change",
    "sentence: two factorizations": "into isoclinic rotations can either be expressed as",
}


def prose_words(text: str) -> str:
    r"""Text as the sentence locator compares it: lower case, ``\mathbf{A}`` as ``a``, other markup, ``$`` and
    braces dropped, quotes and spaces made plain.

    >>> prose_words(r"Cayley’s  *factorization* of $\mathbf{A}_i$")
    "cayley's factorization of a_i"
    """
    text = re.sub(r"\\mathbf\{(\w)\}", r"\1", text)
    text = re.sub(r"\\[A-Za-z]+\*?", " ", text)
    text = text.replace("’", "'").replace("‘", "'")
    text = re.sub(r"[${}*_`]", lambda m: "_" if m.group(0) == "_" else "", text)
    return re.sub(r"\s+", " ", text).strip().lower()


class _Lines:
    """Offsets to (line, column), 1-based, by bisection on the line starts (linear to build, log per query)."""

    def __init__(self, source: str) -> None:
        self.starts = [0] + [m.end() for m in re.finditer("\n", source)]

    def at(self, offset: int) -> tuple[int, int]:
        k = bisect.bisect_right(self.starts, offset) - 1
        return k + 1, offset - self.starts[k] + 1


_NUMBER_MD = re.compile(r"\\quad\s*\((\d+)\)")
_TAG_TAIL = re.compile(r"\\quad\s*\((\d+)\)\s*$")


def _spaces(m: re.Match[str]) -> str:
    return "".join(c if c == "\n" else " " for c in m.group(0))


def _blank(text: str, a: int, b: int) -> str:
    return text[:a] + "".join(c if c == "\n" else " " for c in text[a:b]) + text[b:]


def _markdown_tag(text: str) -> tuple[str | None, str]:
    r"""The equation number of a Markdown display (its last ``\quad (N)``) and the text with that tag blanked."""
    found = list(_NUMBER_MD.finditer(text))
    if not found:
        return None, text
    m = found[-1]
    tail = text[m.end() :].strip()
    if tail and tail not in (r"\end{aligned}",):
        return None, text
    return f"({m.group(1)})", _blank(text, m.start(), m.end())


class _Collector:
    def __init__(self, source: str, name: str) -> None:
        self.source = source
        self.name = name
        self.lines = _Lines(source)
        self.items: list[Item] = []

    def add(
        self,
        kind: str,
        text: str,
        number: str | None,
        span: tuple[int, int],
        formula: str,
        cells: tuple[tuple[str, ...], ...] = (),
        cell_spans: tuple[tuple[tuple[int, int], ...], ...] = (),
    ) -> None:
        if len(self.items) >= MAX_ITEMS:
            raise ManuscriptError(
                f"{self.name}: more than {MAX_ITEMS:,} formulas: too large to read (is a '$' unbalanced?)"
            )
        line, col = self.lines.at(span[0])
        self.items.append(Item(kind, text, number, span, line, cells, cell_spans, col, formula, self.name))


def _code_spans(line: str) -> str:
    """A Markdown line with its inline code spans (`...`) blanked: what is in them is not typeset."""
    if "`" not in line:
        return line
    out, k = [], 0
    while k < len(line):
        if line[k] == "`":
            run = len(line[k:]) - len(line[k:].lstrip("`"))
            close = line.find("`" * run, k + run)
            if close < 0:
                out.append(line[k:])
                break
            out.append(" " * (close + run - k))
            k = close + run
            continue
        out.append(line[k])
        k += 1
    return "".join(out)


def _markdown_items(src: str, name: str) -> list[Item]:
    col = _Collector(src, name)
    table: list[tuple[int, str]] = []  # (offset, line)

    def flush_table(number: str | None) -> None:
        if not table:
            return
        cells, spans = [], []
        for off, line in table:
            row, row_spans, k = [], [], off
            for p in line.split("\t"):
                row.append(p)
                row_spans.append((k, k + len(p)))
                k += len(p) + 1
            while row and row[-1] == "":  # the extraction ends each row with a tab
                row.pop()
                row_spans.pop()
            cells.append(tuple(row))
            spans.append(tuple(row_spans))
        start, end = table[0][0], table[-1][0] + len(table[-1][1])
        text = "\n".join(line for _, line in table)
        col.add("table", text, number, (start, end), text, tuple(cells), tuple(spans))
        table.clear()

    pos = 0
    in_comment = False
    fence = ""
    display_start: int | None = None  # offset after an opening $$ that is not closed on its line
    for raw in src.split("\n"):
        off = pos
        pos += len(raw) + 1
        line = raw
        if in_comment:
            end = line.find("-->")
            if end < 0:
                continue
            line = " " * (end + 3) + line[end + 3 :]
            in_comment = False
        stripped = line.strip()
        if fence:
            if stripped.startswith(fence):
                fence = ""
            continue
        if display_start is None and (stripped.startswith("```") or stripped.startswith("~~~")):
            if len(line) - len(line.lstrip(" ")) < 4:
                flush_table(None)
                fence = stripped[:3]
                continue
        # HTML comments in the line (one that does not close here runs on)
        k = line.find("<!--")
        while k >= 0:
            end = line.find("-->", k + 4)
            if end < 0:
                line = line[:k] + " " * (len(line) - k)
                in_comment = True
                break
            line = line[:k] + " " * (end + 3 - k) + line[end + 3 :]
            k = line.find("<!--", end + 3)
        line = _code_spans(line)
        stripped = line.strip()
        if display_start is None and "\t" in line and not stripped.startswith("$$"):
            table.append((off, raw))
            continue
        if table:
            if not stripped:
                continue
            m = re.fullmatch(r"\((\d+)\)", stripped)
            flush_table(f"({m.group(1)})" if m else None)
            if m:
                continue
        if not stripped:
            continue
        # displays ($$ ... $$, possibly over several lines) and inline formulas ($ ... $) outside them
        k = 0
        prose: list[tuple[int, int]] = []
        while k <= len(line):
            if display_start is not None:
                end = _dollars(line, k)
                if end < 0:
                    break
                start = display_start
                text = src[start : off + end]
                display_start = None
                number, formula = _markdown_tag(text)
                col.add("display", text, number, (start, start + len(text)), formula)
                k = end + 2
                continue
            nxt = _dollars(line, k)
            prose.append((k, nxt if nxt >= 0 else len(line)))
            if nxt < 0:
                break
            display_start = off + nxt + 2
            k = nxt + 2
        for a, b in prose:
            _inline(col, src, line, off, a, b)
    if display_start is not None:
        _, column = col.lines.at(display_start)
        raise ManuscriptError(
            f"{name}:{col.lines.at(display_start)[0]}:{column - 2}: a display opened with $$ is never closed"
        )
    flush_table(None)
    return col.items


def _dollars(line: str, k: int) -> int:
    """The offset of the next unescaped ``$$`` in line from k, or -1."""
    while True:
        j = line.find("$$", k)
        if j < 0:
            return -1
        if j > 0 and line[j - 1] == "\\" and not (j > 1 and line[j - 2] == "\\"):
            k = j + 2
            continue
        return j


def _inline(col: _Collector, src: str, line: str, off: int, a: int, b: int) -> None:
    """The inline formulas ``$...$`` of line[a:b] (no ``$$`` in it)."""
    k = a
    while k < b:
        j = line.find("$", k, b)
        if j < 0:
            return
        if j > 0 and line[j - 1] == "\\":
            k = j + 1
            continue
        end = j + 1
        while True:
            end = line.find("$", end, b)
            if end < 0 or line[end - 1] != "\\":
                break
            end += 1
        if end < 0:
            return
        text = src[off + j : off + end + 1]
        if len(text) <= MAX_INLINE and text.strip("$").strip():
            col.add("inline", text, None, (off + j, off + end + 1), " " + text[1:-1] + " ")
        k = end + 1


# --- LaTeX ---------------------------------------------------------------------------------------------

_SKIP_ENVS = ("comment", "verbatim", "verbatim*", "Verbatim", "lstlisting", "minted", "alltt")
_MASK = re.compile(
    r"(?P<pair>\\\\)|(?P<escaped>\\[%$])|(?P<comment>%)|(?P<iffalse>\\iffalse(?![A-Za-z@]))"
    r"|(?P<iftrue>\\iftrue(?![A-Za-z@]))|(?P<if>\\if[A-Za-z@]*)|(?P<else>\\else(?![A-Za-z@]))"
    r"|(?P<fi>\\fi(?![A-Za-z@]))|(?P<skip>\\begin\{(?P<env>" + "|".join(re.escape(e) for e in _SKIP_ENVS) + r")\})"
    r"|(?P<verb>\\verb\*?(?P<delim>[^A-Za-z\s]))"
)


def _mask(src: str) -> str:
    """The source with what TeX does not typeset blanked (same length): comments, the false branches of
    ``\\iffalse``/``\\iftrue ... \\else``, comment/verbatim/listing environments, ``\\verb``.  A conditional
    that cannot be evaluated here (``\\ifx``, ...) is read in both branches."""
    out = list(src)

    def blank(a: int, b: int) -> None:
        for i in range(a, min(b, len(out))):
            if out[i] != "\n":
                out[i] = " "

    stack: list[bool | None] = []  # per open conditional: its branch is typeset (None: cannot be evaluated)

    def active() -> bool:
        return all(x is not False for x in stack)

    hidden_from = 0
    pos = 0
    while True:
        m = _MASK.search(src, pos)
        if m is None:
            break
        kind = m.lastgroup
        kind = {"env": "skip", "delim": "verb"}.get(kind or "", kind)
        if kind == "comment":  # TeX drops comments even in a false branch: a % hides a \\fi
            end = src.find("\n", m.start())
            end = len(src) if end < 0 else end
            blank(m.start(), end)
            pos = end
            continue
        if kind in ("iffalse", "iftrue", "if", "else", "fi"):
            before = active()
            if kind == "iffalse":
                stack.append(False)
            elif kind == "iftrue":
                stack.append(True)
            elif kind == "if":
                stack.append(None)
            elif kind == "else" and stack and stack[-1] is not None:
                stack[-1] = not stack[-1]
            elif kind == "fi" and stack:
                stack.pop()
            after = active()
            if before and not after:
                hidden_from = m.start()
            elif after and not before:
                blank(hidden_from, m.end())
            pos = m.end()
            continue
        if not active():
            pos = m.end()
            continue
        if kind == "skip":
            end_tok = "\\end{" + m.group("env") + "}"
            end = src.find(end_tok, m.end())
            end = len(src) if end < 0 else end + len(end_tok)
            blank(m.start(), end)
            pos = end
            continue
        if kind == "verb":
            end = src.find(m.group("delim"), m.end())
            nl = src.find("\n", m.end())
            if end < 0 or 0 <= nl < end:
                end = m.end() - 1
            blank(m.start(), end + 1)
            pos = end + 1
            continue
        pos = m.end()
    if not active():
        blank(hidden_from, len(src))
    return "".join(out)


_DISPLAY_ENVS = ("equation", "align", "gather", "multline", "eqnarray", "flalign", "alignat")
_LATEX_TOKEN = re.compile(
    r"(?P<pair>\\\\)|(?P<escaped>\\\$)|\\begin\{(?P<begin>(?:"
    + "|".join(_DISPLAY_ENVS)
    + r")\*?|displaymath|tabular)\}"
    r"|\\end\{(?P<end>(?:" + "|".join(_DISPLAY_ENVS) + r")\*?|displaymath|tabular)\}"
    r"|(?P<bopen>\\\[)|(?P<bclose>\\\])|(?P<popen>\\\()|(?P<pclose>\\\))|(?P<dd>\$\$)|(?P<d>\$)"
)
_TAG = re.compile(r"\\tag\*?\{([^{}]*)\}")
_META = re.compile(r"\\(?:tag\*?\{[^{}]*\}|label\{[^{}]*\}|notag\b|nonumber\b)")


def _latex_items(src: str, name: str) -> list[Item]:
    clean = _mask(src)
    col = _Collector(src, name)
    counter = 0
    pos = 0
    while True:
        m = _LATEX_TOKEN.search(clean, pos)
        if m is None:
            break
        kind = m.lastgroup
        if kind in ("pair", "escaped", "end", "bclose", "pclose"):
            pos = m.end()
            continue
        if kind == "begin" and m.group("begin") == "tabular":
            close = clean.find("\\end{tabular}", m.end())
            if close < 0:
                _unclosed(col, m.start(), "\\begin{tabular}")
            body_start = _after_spec(clean, m.end())
            cells, spans = _latex_rows(clean[body_start:close], body_start)
            text = clean[body_start:close]
            col.add("table", text.strip(), None, (body_start, close), text, cells, spans)
            pos = close + len("\\end{tabular}")
            continue
        if kind == "begin":
            env = m.group("begin")
            close_tok = "\\end{" + env + "}"
            close = clean.find(close_tok, m.end())
            if close < 0:
                _unclosed(col, m.start(), f"\\begin{{{env}}}")
            start, end = m.end(), close
            numbered_env = not env.endswith("*") and env != "displaymath"
            pos = close + len(close_tok)
        elif kind in ("bopen", "dd"):
            close_tok = "\\]" if kind == "bopen" else "$$"
            close = _find_unescaped(clean, close_tok, m.end())
            if close < 0:
                _unclosed(col, m.start(), "\\[" if kind == "bopen" else "$$")
            start, end, numbered_env = m.end(), close, False
            pos = close + len(close_tok)
        else:  # inline: $...$ or \(...\)
            close_tok = "$" if kind == "d" else "\\)"
            close = _find_unescaped(clean, close_tok, m.end())
            if close < 0 or close - m.end() > MAX_INLINE:
                pos = m.end()
                continue
            text = src[m.start() : close + len(close_tok)]
            formula = " " * len(m.group(0)) + clean[m.end() : close] + " " * len(close_tok)
            if formula.strip():
                col.add("inline", text, None, (m.start(), close + len(close_tok)), formula)
            pos = close + len(close_tok)
            continue
        body = clean[start:end]
        tag = _TAG.search(body)
        unnumbered = not numbered_env or re.search(r"\\(notag|nonumber)\b", body)
        if tag:
            number: str | None = f"({tag.group(1).strip()})"
        elif unnumbered:
            number = None
        else:
            counter += 1
            number = f"({counter})"
        formula = _META.sub(lambda x: " " * len(x.group(0)), body)
        text = src[start:end]
        arr = re.fullmatch(r"\s*\\begin\{array\}\{[^{}]*\}(.*)\\end\{array\}\s*", formula, flags=re.S)
        if arr and re.search(r"\\hline|\\\\", arr.group(1)):
            inner = start + arr.start(1)
            cells, spans = _latex_rows(arr.group(1), inner)
            col.add("table", text.strip(), number, (start, end), formula, cells, spans)
        else:
            col.add("display", text, number, (start, end), formula)
    return col.items


def _unclosed(col: _Collector, at: int, what: str) -> None:
    line, column = col.lines.at(at)
    raise ManuscriptError(f"{col.name}:{line}:{column}: {what} is never closed")


def _find_unescaped(s: str, tok: str, k: int) -> int:
    while True:
        j = s.find(tok, k)
        if j < 0 or j == 0 or s[j - 1] != "\\" or (j > 1 and s[j - 2] == "\\"):
            return j
        k = j + 1


def _after_spec(s: str, k: int) -> int:
    """Past the column specification ``{lcr}`` of a tabular (nested braces allowed)."""
    while k < len(s) and s[k].isspace():
        k += 1
    if k < len(s) and s[k] == "{":
        depth = 0
        for j in range(k, min(len(s), k + 2000)):
            depth += {"{": 1, "}": -1}.get(s[j], 0)
            if depth == 0:
                return j + 1
    return k


def _split_top(s: str, sep: str) -> list[tuple[int, int]]:
    """Spans of the pieces of s split at ``sep`` outside braces and environments."""
    out, depth, env, start, k = [], 0, 0, 0, 0
    n = len(s)
    while k < n:
        c = s[k]
        if c == "\\" and s.startswith("\\begin", k):
            env += 1
        elif c == "\\" and s.startswith("\\end", k):
            env -= 1
        elif c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
        elif depth == 0 and env == 0 and s.startswith(sep, k) and (k == 0 or s[k - 1] != "\\" or sep == "\\\\"):
            out.append((start, k))
            start = k + len(sep)
            k = start
            continue
        if c == "\\" and k + 1 < n and not s[k + 1].isalpha():
            k += 2  # \\, \&, \{ are one token
            continue
        k += 1
    out.append((start, n))
    return out


def _latex_rows(body: str, offset: int) -> tuple[tuple[tuple[str, ...], ...], tuple]:
    rows, spans = [], []
    for a, b in _split_top(body, "\\\\"):
        row_text = body[a:b]
        if not row_text.replace("\\hline", "").strip():
            continue
        cells, cspans = [], []
        for ca, cb in _split_top(row_text, "&"):
            raw = row_text[ca:cb]
            cell = raw.replace("\\hline", "").strip()
            lead = raw.find(cell) if cell else 0
            s0 = offset + a + ca + lead
            cells.append(cell)
            cspans.append((s0, s0 + len(cell)))
        rows.append(tuple(cells))
        spans.append(tuple(cspans))
    return tuple(rows), tuple(spans)


def _flat(s: str) -> str:
    s = re.sub(r"\s+", "", s)
    s = s.strip("$")
    if s.startswith(r"\begin{aligned}"):
        s = s[len(r"\begin{aligned}") :]
    return s


@dataclass
class Manuscript:
    """A manuscript read into its items, in order.

    ``format`` is ``"markdown"`` or ``"latex"``; ``source`` the text as given; ``name`` where it came from.
    """

    source: str
    format: str
    name: str = "<text>"
    items: list[Item] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._alignment: Any = None  # derivations.paper.align.Alignment, made on first use
        #: claims' keys found under another number than the transcription's: key -> (before, now)
        self.relocated: dict[str, tuple[str, str]] = {}
        self._by_number: dict[str, list[Item]] = {}
        for it in self.items:
            if it.number is not None:
                self._by_number.setdefault(it.number, []).append(it)

    def numbered(self, number: str) -> Item | None:
        """The display or table printed with this number (None if absent; UnreadError if printed twice)."""
        found = self._by_number.get(number, [])
        if len(found) > 1:
            lines = " and ".join(f"line {it.line}" for it in found[:2])
            more = f" (and {len(found) - 2} more)" if len(found) > 2 else ""
            raise UnreadError(f"{number} is printed twice: {lines}{more} (a number must name one display)")
        return found[0] if found else None

    def display(self, number: str) -> Item:
        """The display or table numbered ``number``, e.g. ``"(23)"``; :class:`UnreadError` if absent."""
        it = self.numbered(number)
        if it is None:
            raise UnreadError(f"{number} not found in the manuscript")
        return it

    def _index_after(self, number: str | None) -> int:
        if number is None:
            return 0
        it = self.display(number)
        return self.items.index(it) + 1

    def resolve(self, key: str) -> Item:
        """The item a claim's printed key names: ``"(N)"`` by number, a name by its :data:`LOCATORS` entry.

        In the shipped transcription the key is looked up directly; in any other manuscript the item is the
        one that states what the transcription's item states (:mod:`derivations.paper.align`), the number only a
        hint: a revision that renumbers its displays keeps every claim on its display, and
        :attr:`relocated` records ``key -> (printed before, printed now)``.  A number printed on two items is
        refused.  For a table row (Table I, Table II) the item is the row, its text the row's first cell.
        """
        ref = shipped()
        if self is ref or self.source == ref.source or key.startswith("sentence: "):
            return self._resolve_here(key)
        reference = ref._resolve_here(key)
        from .align import alignment

        if self._alignment is None:
            self._alignment = alignment(ref, self)
        found = self._alignment.match(reference)
        what = {"row": "table row", "inline": "inline formula"}.get(reference.kind, reference.kind)
        if found is None and reference.number is not None:
            # no item states it, but one carries its number and states nothing else: the number decides
            same = self.numbered(reference.number)
            if same is not None and same.kind == reference.kind and not self._alignment.is_matched(same):
                found = same
        if found is None:
            raise UnreadError(
                f"{key} not found in the manuscript: no {what} states what the transcription's {key} states"
            )
        if found.number is not None:
            self.numbered(found.number)  # refuses a number printed twice
        if reference.number is not None and found.number != reference.number:
            self.relocated[key] = (reference.number, found.number or "unnumbered")
        return found

    def sentence(self, key: str) -> Item:
        """The sentence of the text a claim reads (:data:`SENTENCES`); UnreadError when the manuscript does not
        say it (a manuscript of displays only, a revision that dropped the sentence)."""
        words = SENTENCES.get(key)
        if words is None:
            raise KeyError(f"no sentence {key!r}; known: {', '.join(SENTENCES)}")
        text = self.__dict__.get("_typeset")
        if text is None:
            text = _mask(self.source) if self.format == "latex" else re.sub(r"(?s)<!--.*?-->", _spaces, self.source)
            self.__dict__["_typeset"] = text
        start = 0
        for para in re.finditer(r"(?:[^\n]+\n?)+", text):
            if words in prose_words(para.group(0)):
                start = para.start()
                line, col = self.line_col(start)
                body = para.group(0).strip()
                return Item("sentence", body, None, (start, start + len(body)), line, (), (), col, "", self.name)
        raise UnreadError(f"{key[len('sentence: ') :]}: the manuscript does not say it (no sentence with {words!r})")

    def _resolve_here(self, key: str) -> Item:
        """The item of this manuscript a key names by its number or locator (no alignment)."""
        if key.startswith("sentence: "):
            return self.sentence(key)
        if re.fullmatch(r"\(\d+\)", key):
            return self.display(key)
        loc = LOCATORS.get(key)
        if loc is None:
            raise KeyError(f"no locator for printed key {key!r}; known: {', '.join(LOCATORS)}")
        try:
            start = self._index_after(loc.after)
        except UnreadError as exc:
            raise UnreadError(f"{key}: {exc} (it locates the forms that follow it)") from None
        pattern = re.compile(loc.anchor)
        seen = 0
        for it in self.items[start:]:
            if loc.kind == "row":
                if it.kind != "table":
                    continue
                from .align import rows

                for row in rows(it):
                    if pattern.match(_flat(row.text)):
                        if seen == loc.nth:
                            return row
                        seen += 1
                continue
            if it.kind != loc.kind:
                continue
            flat = _flat("".join("".join(row) for row in it.cells) if it.kind == "table" else it.text)
            if pattern.match(flat):
                if seen == loc.nth:
                    return it
                seen += 1
        where = f"after {loc.after}" if loc.after else "anywhere"
        raise UnreadError(f"{key} not found in the manuscript (no {loc.kind} {where} starting like {loc.anchor!r})")

    def line_col(self, offset: int) -> tuple[int, int]:
        """The 1-based (line, column) of an offset of the source."""
        lines = self.__dict__.get("_line_index")
        if lines is None:
            lines = self.__dict__["_line_index"] = _Lines(self.source)
        return lines.at(offset)


def _looks_like_latex(text: str) -> bool:
    return bool(re.search(r"\\begin\{(document|equation|align|gather)\*?\}|\\tag\{|\\documentclass", text[:2_000_000]))


def parse_manuscript(text: str, *, format: str | None = None, name: str = "<text>") -> Manuscript:
    """Read a manuscript from its text (Markdown as extracted, or LaTeX; by default LaTeX when the text has
    ``equation``/``align`` environments, ``\\tag`` or ``\\documentclass``).  Line endings are read as Python's
    text mode reads them (``\\r\\n`` and ``\\r`` as ``\\n``).

    >>> m = parse_manuscript(r"\\begin{equation} x = y \\tag{7} \\end{equation} and $a = b$ % $c = d$")
    >>> [(it.kind, it.number, it.text) for it in m.items]
    [('display', '(7)', ' x = y \\\\tag{7} '), ('inline', None, '$a = b$')]
    """
    if not isinstance(text, str):
        raise TypeError(f"parse_manuscript takes the manuscript's text, got {type(text).__name__}")
    if len(text) > MAX_BYTES:
        raise ManuscriptError(f"{name}: {len(text):,} characters: too large to read (at most {MAX_BYTES:,})")
    text = text.replace("\r\n", "\n").replace("\r", "\n")  # line endings as Python's text mode reads them
    fmt = format or ("latex" if _looks_like_latex(text) else "markdown")
    if fmt not in ("markdown", "latex"):
        raise ValueError(f"format must be 'markdown' or 'latex', got {fmt!r}")
    items = _latex_items(text, name) if fmt == "latex" else _markdown_items(text, name)
    return Manuscript(text, fmt, name, items)


def read_manuscript(source: str | os.PathLike[str], *, format: str | None = None) -> Manuscript:
    """Read a manuscript from a path (a ``Path``, or a one-line ``str`` that ends in .md, .txt, .tex or .markdown
    or names an existing file) or from its text (any other ``str``); see :func:`parse_manuscript`.  This is the
    one rule by which a path is told from a text (``verify_all(paper=...)`` follows it too).

    >>> m = read_manuscript(r"\\begin{equation} x = y \\tag{7} \\end{equation} and $a = b$")
    >>> [(it.kind, it.number) for it in m.items]
    [('display', '(7)'), ('inline', None)]
    """
    if isinstance(source, os.PathLike) or (
        isinstance(source, str)
        and "\n" not in source
        and len(source) < 4096
        and (Path(source).suffix in (".md", ".txt", ".tex", ".markdown") or os.path.isfile(source))
    ):
        path = Path(source)
        if not path.is_file():
            raise FileNotFoundError(f"manuscript not found: {path}")
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise ManuscriptError(f"{path}: {size:,} bytes: too large to read (at most {MAX_BYTES:,})")
        raw = path.read_bytes()
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise ManuscriptError(f"manuscript {path} is not UTF-8 text: {exc}") from None
        if format is None and path.suffix == ".tex":
            format = "latex"
        return parse_manuscript(text, format=format, name=str(path))
    if isinstance(source, str):
        return parse_manuscript(source, format=format)
    raise TypeError(f"read_manuscript needs a path or the manuscript's text, got {type(source).__name__}")


_SHIPPED: Manuscript | None = None


def shipped() -> Manuscript:
    """The shipped transcription of the paper (read once)."""
    global _SHIPPED
    if _SHIPPED is None:
        _SHIPPED = read_manuscript(SHIPPED)
    return _SHIPPED


def to_latex(m: Manuscript) -> str:
    r"""A LaTeX source with the items of a Markdown manuscript: numbered displays as ``equation`` with
    ``\tag``, unnumbered ones as ``equation*``, tables as ``tabular`` (numbered ones inside an
    ``equation`` as an ``array``), inline formulas in paragraphs,
    and the sentences the claims read (:data:`SENTENCES`) as paragraphs in their place.

    >>> src = to_latex(read_manuscript("$$x = 1 \\quad (3)$$"))
    >>> read_manuscript(src).display("(3)").formula.strip()
    'x = 1'
    """
    out = [
        r"\documentclass{article}",
        r"\usepackage{amsmath,amssymb}",
        r"\begin{document}",
    ]
    said = []
    for k in SENTENCES:
        try:
            said.append(m.sentence(k))
        except UnreadError:
            continue
    paragraphs = list({p.span: p for p in said}.values())
    for it in sorted([*m.items, *paragraphs], key=lambda it: it.span[0]):
        if it.kind == "sentence":
            out.append(it.text)
        elif it.kind == "display":
            body = _NUMBER_MD.sub("", it.text).strip()
            if it.number:
                out.append(f"\\begin{{equation}}\n{body} \\tag{{{it.number[1:-1]}}}\n\\end{{equation}}")
            else:
                out.append(f"\\begin{{equation*}}\n{body}\n\\end{{equation*}}")
        elif it.kind == "table":
            ncol = max(len(r) for r in it.cells)
            if any(r"\begin{pmatrix}" in c for r in it.cells for c in r):  # Tables I, II: text cells with $...$
                rows = " \\\\\n".join(" & ".join(r) for r in it.cells)
                out.append(f"\\begin{{tabular}}{{{'l' * ncol}}}\n{rows} \\\\\n\\end{{tabular}}")
            else:  # a product table: an array in a display, numbered like the paper's
                rows = " \\\\\n".join(" & ".join(c.strip("$") for c in r) for r in it.cells)
                env = "equation" if it.number else "equation*"
                tag = f" \\tag{{{it.number[1:-1]}}}" if it.number else ""
                array = f"\\begin{{array}}{{{'c' * ncol}}}\n{rows} \\\\\n\\end{{array}}"
                out.append(f"\\begin{{{env}}}\n{array}{tag}\n\\end{{{env}}}")
        else:
            out.append(f"Inline: {it.text}")
        out.append("")
    out.append(r"\end{document}")
    return "\n".join(out) + "\n"


_SWAP = {"L": "R", "R": "L", "T": "R", "x": "y", "y": "z", "z": "x", "i": "j", "j": "i", "k": "j", "n": "p", "p": "n"}


def one_character_changes(text: str) -> Iterator[tuple[int, str]]:
    r"""One-character edits of a printed form, outside its equation tag, as (offset, new character):
    a minus dropped (new character ``""``), a plus made a minus, a digit changed, a sub- or superscript letter
    changed (``R^L`` to ``R^R``, ``n_x`` to ``n_y``, ``C^T`` to ``C^R``), a one-letter argument changed
    (``T_n(d)`` to ``T_n(q)``).  The edits a claim must notice: they show that it reads
    its display (tests, and the mutation harness).

    >>> list(one_character_changes(r"a - 1 + R^L \quad (7)"))
    [(2, ''), (6, '-'), (4, '2'), (10, 'R')]
    """
    tag = re.search(r"\\quad\s*\(\d+\)", text)
    body_end = tag.start() if tag else len(text)
    for k in range(body_end):
        if text[k] == "-":
            yield k, ""
    for k in range(body_end):
        if text[k] == "+":
            yield k, "-"
    for k in range(body_end):
        if text[k].isdigit():
            yield k, str((int(text[k]) + 1) % 10)
    for k in range(1, body_end):
        if text[k - 1] in "^_" and text[k] in _SWAP:
            yield k, _SWAP[text[k]]
    for k in range(1, body_end - 1):
        if text[k - 1] == "(" and text[k + 1] == ")" and text[k].isalpha():
            yield k, "q" if text[k] != "q" else "d"
