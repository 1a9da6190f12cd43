r"""The manuscript: the paper's displays, tables and inline formulas, read from a file.

One reader serves every manuscript: the shipped transcription (``transcription.md``
beside this file, the displays and tables of the paper verbatim), the full
extracted paper, a revision of it, or a LaTeX source.  Every claim receives its
printed form from the manuscript it is given (see :mod:`derivations.claims`); a
form that is missing or unreadable makes the claim ``unread``, never verified.

Two formats:

Markdown (the extraction's own)
    displays ``$$ ... \quad (N)$$`` (numbered when they end in ``\quad (N)``),
    tab-separated tables (a line ``(N)`` right after a table numbers it), and
    inline formulas ``$...$`` in the prose.
LaTeX
    displays in ``equation``/``align``/``gather`` (numbered by ``\tag{N}``, or
    by the running counter when untagged; starred environments, ``\[...\]``
    and ``\notag``/``\nonumber`` are unnumbered), tables as ``tabular``/``array``
    rows split at top-level ``&``, inline formulas ``$...$``.

>>> m = shipped()
>>> m.display("(4)").text
'l_0^2 + l_1^2 + l_2^2 + l_3^2 = 1 \\quad (4)'
>>> m.resolve("K2").text.startswith(r"\begin{aligned}\mathbf{K}_2")
True
>>> m.resolve("(38)").number
'(38)'
>>> read_manuscript("$$x = 1 \\quad (1)$$").resolve("(2)")
Traceback (most recent call last):
...
derivations.paper.UnreadError: (2) not found in the manuscript
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

__all__ = [
    "Item",
    "Locator",
    "LOCATORS",
    "Manuscript",
    "UnreadError",
    "read_manuscript",
    "shipped",
    "SHIPPED",
    "to_latex",
    "one_character_changes",
]

#: The shipped transcription of the paper (displays, tables, asserted inline formulas; verbatim).
SHIPPED = Path(__file__).with_name("transcription.md")


class UnreadError(ValueError):
    """A printed form that is missing from the manuscript or cannot be read."""


@dataclass(frozen=True)
class Item:
    """One display, table or inline formula of a manuscript.

    ``text`` is the source text of the item (a display without its ``$$``
    delimiters, an inline formula with its ``$``; a table's rows joined by
    newlines, cells by tabs); ``span`` its offsets in the source, ``cells``
    a table's cells with ``cell_spans`` their offsets.
    """

    kind: str  # "display", "table" or "inline"
    text: str
    number: str | None
    span: tuple[int, int]
    line: int
    cells: tuple[tuple[str, ...], ...] = ()
    cell_spans: tuple[tuple[tuple[int, int], ...], ...] = ()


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


_NUMBER_MD = re.compile(r"\\quad\s*\((\d+)\)")


def _line_of(source: str, offset: int) -> int:
    return source.count("\n", 0, offset) + 1


def _split_top(s: str, sep: str) -> list[tuple[int, int]]:
    """Spans of the pieces of s split at ``sep`` outside braces and environments."""
    out, depth, env, start, k = [], 0, 0, 0, 0
    while k < len(s):
        if s.startswith(r"\begin", k):
            env += 1
        elif s.startswith(r"\end", k):
            env -= 1
        elif s[k] == "{":
            depth += 1
        elif s[k] == "}":
            depth -= 1
        elif depth == 0 and env == 0 and s.startswith(sep, k) and (k == 0 or s[k - 1] != "\\"):
            out.append((start, k))
            start = k + len(sep)
            k = start
            continue
        k += 1
    out.append((start, len(s)))
    return out


def _markdown_items(src: str) -> list[Item]:
    items: list[Item] = []
    pos = 0
    table: list[tuple[int, str]] = []  # (offset, line)

    def flush_table(number: str | None) -> None:
        if not table:
            return
        cells, spans = [], []
        for off, line in table:
            parts = line.split("\t")
            row, row_spans, k = [], [], off
            for p in parts:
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
        items.append(Item("table", text, number, (start, end), _line_of(src, start), tuple(cells), tuple(spans)))
        table.clear()

    lines = src.split("\n")
    for line in lines:
        off = pos
        pos += len(line) + 1
        stripped = line.strip()
        if "\t" in line and not stripped.startswith("$$"):
            table.append((off, line))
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
        for m in re.finditer(r"\$\$(.+?)\$\$", line, flags=re.S):
            text = m.group(1)
            nums = _NUMBER_MD.findall(text)
            number = f"({nums[-1]})" if nums else None
            start = off + m.start(1)
            items.append(Item("display", text, number, (start, start + len(text)), _line_of(src, start)))
        rest = re.sub(r"\$\$(.+?)\$\$", lambda m: " " * len(m.group(0)), line)
        for m in re.finditer(r"(?<![\\$])\$([^$]+?)\$", rest):
            start = off + m.start()
            items.append(Item("inline", m.group(0), None, (start, off + m.end()), _line_of(src, start)))
    flush_table(None)
    return items


_ENV = re.compile(r"\\begin\{(equation\*?|align\*?|gather\*?|displaymath)\}(.*?)\\end\{\1\}|\\\[(.*?)\\\]", re.S)
_TAG = re.compile(r"\\tag\{([^{}]*)\}")


def _strip_comments(src: str) -> str:
    """LaTeX comments blanked (same length, so offsets stay those of the source)."""
    return re.sub(r"(?<!\\)%[^\n]*", lambda m: " " * len(m.group(0)), src)


def _latex_items(src: str) -> list[Item]:
    clean = _strip_comments(src)
    items: list[Item] = []
    counter = 0
    taken: list[tuple[int, int]] = []
    for m in _ENV.finditer(clean):
        env = m.group(1) or "displaymath"
        body_group = 2 if m.group(1) else 3
        body = m.group(body_group)
        start = m.start(body_group)
        taken.append((m.start(), m.end()))
        tag = _TAG.search(body)
        unnumbered = env.endswith("*") or env == "displaymath" or re.search(r"\\(notag|nonumber)\b", body)
        if tag:
            number: str | None = f"({tag.group(1).strip()})"
        elif unnumbered:
            number = None
        else:
            counter += 1
            number = f"({counter})"
        text = re.sub(r"\s*\\(tag\{[^{}]*\}|label\{[^{}]*\}|notag|nonumber)", "", body).strip()
        kind = "display"
        cells: tuple[tuple[str, ...], ...] = ()
        spans: tuple[tuple[tuple[int, int], ...], ...] = ()
        arr = re.fullmatch(r"\s*\\begin\{array\}\{[^{}]*\}(.*)\\end\{array\}\s*", text, flags=re.S)
        if arr and re.search(r"\\hline|\\\\", arr.group(1)):
            kind = "table"
            inner_start = start + body.find(arr.group(1))
            cells, spans = _latex_rows(arr.group(1), inner_start, src)
        items.append(Item(kind, text, number, (start, start + len(body)), _line_of(src, start), cells, spans))
    for m in re.finditer(r"\\begin\{tabular\}\{[^{}]*\}(.*?)\\end\{tabular\}", clean, flags=re.S):
        if any(a <= m.start() < b for a, b in taken):
            continue
        cells, spans = _latex_rows(m.group(1), m.start(1), src)
        items.append(Item("table", m.group(1).strip(), None, m.span(1), _line_of(src, m.start()), cells, spans))
        taken.append(m.span())
    masked = list(clean)
    for a, b in taken:
        masked[a:b] = " " * (b - a)
    text_only = "".join(masked)
    for m in re.finditer(r"(?<![\\$])\$([^$]+?)\$", text_only):
        items.append(Item("inline", src[m.start() : m.end()], None, m.span(), _line_of(src, m.start())))
    items.sort(key=lambda it: it.span[0])
    return items


def _latex_rows(body: str, offset: int, src: str) -> tuple[tuple[tuple[str, ...], ...], tuple]:
    rows, spans = [], []
    for a, b in _split_top(body, r"\\"):
        row_text = body[a:b]
        if not row_text.replace(r"\hline", "").strip():
            continue
        cells, cspans = [], []
        for ca, cb in _split_top(row_text, "&"):
            raw = row_text[ca:cb]
            lead = len(raw) - len(raw.lstrip())
            cell = raw.replace(r"\hline", "").strip()
            s0 = offset + a + ca + lead + (raw.lstrip().find(cell) if cell else 0)
            cells.append(cell)
            cspans.append((s0, s0 + len(cell)))
        rows.append(tuple(cells))
        spans.append(tuple(cspans))
    return tuple(rows), tuple(spans)


def _flat(s: str) -> str:
    s = re.sub(r"\s+", "", s)
    s = s.strip("$")
    for prefix in (r"\begin{aligned}",):
        if s.startswith(prefix):
            s = s[len(prefix) :]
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

    def numbered(self, number: str) -> Item | None:
        """The first display or table printed with this number."""
        for it in self.items:
            if it.number == number:
                return it
        return None

    def display(self, number: str) -> Item:
        """The display or table numbered ``number``, e.g. ``"(23)"``; :class:`UnreadError` if absent."""
        it = self.numbered(number)
        if it is None:
            raise UnreadError(f"{number} not found in the manuscript")
        return it

    def _index_after(self, number: str | None) -> int:
        if number is None:
            return 0
        for k, it in enumerate(self.items):
            if it.number == number:
                return k + 1
        raise UnreadError(f"{number} not found in the manuscript (it locates the forms that follow it)")

    def resolve(self, key: str) -> Item:
        """The item a claim's printed key names: ``"(N)"`` by number, a name by its :data:`LOCATORS` entry.

        For a table row (Table I, Table II) the returned item is the row's first cell.
        """
        if re.fullmatch(r"\(\d+\)", key):
            return self.display(key)
        loc = LOCATORS.get(key)
        if loc is None:
            raise KeyError(f"no locator for printed key {key!r}; known: {', '.join(LOCATORS)}")
        start = self._index_after(loc.after)
        pattern = re.compile(loc.anchor)
        seen = 0
        for it in self.items[start:]:
            if loc.kind == "row":
                if it.kind != "table":
                    continue
                for row, spans in zip(it.cells, it.cell_spans):
                    if row and pattern.match(_flat(row[0])):
                        if seen == loc.nth:
                            return Item("inline", row[0], None, spans[0], _line_of(self.source, spans[0][0]))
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


def _looks_like_latex(text: str) -> bool:
    return bool(re.search(r"\\begin\{(document|equation|align|gather)\*?\}|\\tag\{|\\documentclass", text))


def read_manuscript(source: str | Path, *, format: str | None = None) -> Manuscript:
    """Read a manuscript from a path or from its text (Markdown as extracted, or LaTeX).

    ``format`` forces ``"markdown"`` or ``"latex"``; by default a path ending in ``.tex``, or text
    with ``equation``/``align`` environments or ``\\tag``, is LaTeX.

    >>> m = read_manuscript(r"\\begin{equation} x = y \\tag{7} \\end{equation} and $a = b$")
    >>> [(it.kind, it.number, it.text) for it in m.items]
    [('display', '(7)', 'x = y'), ('inline', None, '$a = b$')]
    """
    name = "<text>"
    if isinstance(source, Path) or (
        isinstance(source, str)
        and "\n" not in source
        and len(source) < 4096
        and Path(source).suffix in (".md", ".txt", ".tex", ".markdown")
    ):
        path = Path(source)
        if not path.is_file():
            raise FileNotFoundError(f"manuscript not found: {path}")
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise ValueError(f"manuscript {path} is not UTF-8 text: {exc}") from None
        name = str(path)
        if format is None and path.suffix == ".tex":
            format = "latex"
    elif isinstance(source, str):
        text = source
    else:
        raise TypeError(f"read_manuscript needs a path or the manuscript's text, got {type(source).__name__}")
    fmt = format or ("latex" if _looks_like_latex(text) else "markdown")
    if fmt not in ("markdown", "latex"):
        raise ValueError(f"format must be 'markdown' or 'latex', got {fmt!r}")
    items = _latex_items(text) if fmt == "latex" else _markdown_items(text)
    return Manuscript(text, fmt, name, items)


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
    ``equation`` as an ``array``), inline formulas in paragraphs; headings as ``\section*``.

    >>> src = to_latex(read_manuscript("$$x = 1 \\quad (3)$$"))
    >>> read_manuscript(src).display("(3)").text
    'x = 1'
    """
    out = [
        r"\documentclass{article}",
        r"\usepackage{amsmath,amssymb}",
        r"\begin{document}",
    ]
    for it in m.items:
        if it.kind == "display":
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
