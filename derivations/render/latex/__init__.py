"""LaTeX of derived objects, tables and documents, from records (no re-derivation here).

One job a module: :mod:`.objects` formats sympy objects and matrices, :mod:`.prose` typesets titles and notes
(the toolkit's plain text with its mathematics), :mod:`.layout` fits displays to the line, :mod:`.marks` finds
where a printed form differs from the derived one, :mod:`.blocks` sets a claim's entry, :mod:`.fragments`
assembles the .tex fragments in their order and the document, :mod:`.pdf` compiles it with pdflatex.

>>> from derivations.core.units import unit
>>> derived_latex(2 * unit("A1"))
'2 \\\\mathbf{A}_1'
"""

from __future__ import annotations

from .blocks import paper_display
from .fragments import FRAGMENT_ORDER, document, fragment, fragments, placements
from .layout import LINE_WIDTH, display, display_rows
from .marks import differing
from .objects import derived_latex, escape, matrix_latex, quaternion_latex, record_latex, unit_latex, unit_name
from .pdf import compile_pdf, failed_log_path, latex_errors
from .prose import ascii_math, finding_tex, label_tex, text_segments, text_tex

__all__ = [
    "derived_latex",
    "fragment",
    "record_latex",
    "unit_name",
    "unit_latex",
    "quaternion_latex",
    "matrix_latex",
    "escape",
    "text_tex",
    "label_tex",
    "text_segments",
    "ascii_math",
    "display",
    "differing",
    "fragments",
    "document",
    "compile_pdf",
    "failed_log_path",
    "FRAGMENT_ORDER",
    "placements",
    "paper_display",
    "finding_tex",
    "display_rows",
    "LINE_WIDTH",
    "latex_errors",
]
