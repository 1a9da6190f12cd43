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
derivations.paper.manuscript.UnreadError: (2) not found in the manuscript
>>> twice = read_manuscript("$$x = 1 \\quad (1)$$\n\n$$y = 2 \\quad (1)$$")
>>> twice.display("(1)")
Traceback (most recent call last):
...
derivations.paper.manuscript.UnreadError: (1) is printed twice: line 1 and line 3 (a number must name one display)
"""

from .items import Item
from .locators import LOCATORS, SENTENCES, Locator, prose_words
from .manuscript import (
    SHIPPED,
    Manuscript,
    UnreadError,
    one_character_changes,
    parse_manuscript,
    read_manuscript,
    shipped,
    to_latex,
)
from .scan import MAX_BYTES, MAX_ITEMS, ManuscriptError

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
