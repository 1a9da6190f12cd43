r"""The :class:`Manuscript` (its items, found by number, locator or sentence), :func:`parse_manuscript` and
:func:`read_manuscript`, the :func:`shipped` transcription, and what is made from a manuscript:
:func:`to_latex` and :func:`one_character_changes`.

>>> read_manuscript("$$x = 1 \\quad (1)$$").display("(1)").number
'(1)'
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .items import Item
from .locators import LOCATORS, SENTENCES, _flat, prose_words
from .scan import (
    _NUMBER_MD,
    MAX_BYTES,
    ManuscriptError,
    _latex_items,
    _Lines,
    _looks_like_latex,
    _markdown_items,
    _mask,
    _spaces,
)

__all__ = [
    "UnreadError",
    "Manuscript",
    "parse_manuscript",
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
