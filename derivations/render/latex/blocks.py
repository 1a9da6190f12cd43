"""A claim's block: its title, status, note, the printed form beside the derived one, its counterexample."""

from __future__ import annotations

import functools
import re
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import sympy as sp

from derivations.render.memo import memoized

from .layout import LINE_WIDTH, _width, display, display_rows
from .marks import _marks, _printed_marks
from .objects import _tex, derived_latex, escape
from .prose import _where_words, finding_tex, label_tex, text_tex

if TYPE_CHECKING:
    from derivations.claims import Record

_STATUS_MARK = {
    "verified": r"\checkmark",
    "erratum": r"\textbf{erratum}",
    "definition": "def.",
    "unread": r"\textbf{unread}",
    "failed": r"\textbf{FAILED}",
}


def paper_display(printed_latex: str | None) -> str | None:
    """The paper's own display, made typesettable: equation tag and stray punctuation removed."""
    if not printed_latex or "\n" in printed_latex.strip() or "\t" in printed_latex:
        return None
    s = re.sub(r"\\quad \(\d+\)", "", printed_latex).strip().strip("$").strip()
    s = s.replace(r"\Big _", r"\Big|_").replace(r"\Bigg|_", r"\Big|_")
    if "aligned" not in s:
        s = s.rstrip(".,")
    return s


def _decimal_places(printed: Any, derived: Any) -> int | None:
    """The decimals a printed tuple of decimal numbers gives, when the derived one is floats of its length."""
    if not (isinstance(printed, (list, tuple)) and isinstance(derived, (list, tuple))) or len(printed) != len(derived):
        return None
    if not derived or not all(
        isinstance(x, (float, sp.Float)) or (isinstance(x, sp.Expr) and x.is_number and not x.is_Rational)
        for x in derived
    ):
        return None
    places = 0
    for p in printed:
        if not isinstance(p, sp.Rational):
            return None
        k = next((k for k in range(9) if (p * 10**k).is_integer), None)
        if k is None:
            return None
        places = max(places, k)
    return places or None


def _decimals_block(rec: Record) -> str | None:
    """Derived numbers against printed decimals: both at the printed precision, the exact values (or the unrounded
    floats) beside."""
    k = _decimal_places(rec.printed, rec.derived)
    if k is None:
        return None

    def row(xs: Sequence[Any], digits: str) -> str:
        return r"\left(" + ", ".join(format(float(x), digits) for x in xs) + r"\right)"

    exact = all(isinstance(x, sp.Expr) and not isinstance(x, sp.Float) for x in rec.derived)
    beside = (
        f"\\[\\text{{Derived exactly: }} \\left({', '.join(sp.latex(x) for x in rec.derived)}\\right)\\]\n"
        if exact
        else f"{{\\small The derived floats unrounded (12 significant digits): ${row(rec.derived, '.12g')}$.}}\n"
    )
    return (
        f"\\[\\text{{Printed: }} {row(rec.printed, f'.{k}f')} \\qquad "
        f"\\text{{Derived, to {k} decimals: }} {row(rec.derived, f'.{k}f')}\\]\n" + beside
    )


def _printed_block(rec: Record, marks: Any) -> str:
    """The printed side: the paper's own display when it fits and nothing is to be highlighted, else the printed
    form as read (entries that differ highlighted); for a claim that holds, a printed form too wide for the line
    is not repeated (it is proved equal to the derived one)."""
    paper = paper_display(rec.printed_latex)
    if paper and marks is None and _width(paper) <= LINE_WIDTH:
        return "\\emph{Printed:}\n\\[" + paper + "\\]\n"
    if rec.printed is not None and rec.status != "erratum" and paper:
        return "\\emph{Printed:} the paper's display, too wide to repeat here, equals the derived form (proved).\n"
    if rec.printed is not None and not _is_table_of_symbols(rec.printed):
        return "\\emph{Printed} (as read):\n" + display(rec.printed, _printed_marks(rec, marks))
    if paper:
        return "\\emph{Printed:}\n\\[" + paper + "\\]\n"
    return ""


def _one_line(obj: Any, marks: Any, width: int) -> str | None:
    """The object on one line no wider than width, else None."""
    rows = display_rows(obj, marks, width)
    if len(rows) != 1 or rows[0][0] is None or rows[0][0] or len(rows[0][1]) != 1:
        return None
    return rows[0][1][0]


def _side_by_side(rec: Record, marks: Any) -> str | None:
    """Printed and derived on one line, when both are small."""
    if rec.derived is None:
        return None
    half = LINE_WIDTH // 2 - 6
    paper = paper_display(rec.printed_latex)
    printed = None
    if paper and marks is None and "aligned" not in paper and _width(paper) <= half:
        printed = paper
    elif rec.printed is not None and not _is_table_of_symbols(rec.printed):
        printed = _one_line(rec.printed, _printed_marks(rec, marks), half)
    derived = _one_line(rec.derived, marks, half)
    if printed is None and (paper or rec.printed is not None):
        return None
    if derived is None:
        return None
    if printed is None:
        return f"\\[\\text{{Derived: }} {derived}\\]\n"
    return f"\\[\\text{{Printed: }} {printed} \\qquad \\text{{Derived: }} {derived}\\]\n"


def _is_table_of_symbols(obj: Any) -> bool:
    return isinstance(obj, dict) and any(isinstance(k, tuple) for k in obj)


def _value_tex(value: Any) -> str:
    """A value of a counterexample (sympy's string form, or a few words) as LaTeX."""
    if not isinstance(value, str):
        return f"${derived_latex(value)}$"
    return escape(value)  # text is typeset as text, never read back as an expression


def _counterexample(rec: Record) -> str:
    """The record's counterexample (a dict with "point" and the printed and derived values there), if any."""
    ce = getattr(rec, "counterexample", None)
    if not ce:
        return ""
    where = ce.get("where")
    at = []
    if where:
        at.append(_where_words([int(k) for k in where]))
    values = ce.get("values") or {}
    point = values.get("point") or {}
    if point:
        at.append("with " + ", ".join(f"${_tex(k)} = {_tex(v)}$" for k, v in point.items()))
    elif ce.get("point"):
        at.append("with " + ", ".join(escape(f"{k} = {v}") for k, v in ce["point"].items()))
    constraints = values.get("constraints") or []
    if constraints:
        at.append("(satisfying " + ", ".join(f"${_tex(c)} = 0$" for c in constraints) + ")")
    parts = [(("at " if where else "") + " ".join(at) + ":") if at else ""]
    order = f" ({escape(values['order'])})" if values.get("order") else ""
    for side in ("printed", "derived"):
        if side in values:
            parts.append(f"{side} ${_tex(values[side])}${order}")
        elif side in ce:
            parts.append(f"{side} {_value_tex(ce[side])}")
    text = parts[0] + " " + ", ".join(parts[1:]) if parts[0] else ", ".join(parts[1:])
    decided = f" (decided {escape(str(ce['decided']))})" if ce.get("decided") else ""
    return f"\\par\\emph{{Counterexample}} {text}{decided}.\n\n"


#: a page break before a claim rather than inside its first lines (stretch that cancels when no break is taken)
_KEEP_TOGETHER = "\\par\\vspace{0pt plus 6\\baselineskip}\\penalty-100\\vspace{0pt plus -6\\baselineskip}\n"


def _claim_block(rec: Record, keep: bool = True) -> str:
    """A claim's entry; ``keep``: the conditional page break before it (not after a heading)."""
    return (_KEEP_TOGETHER if keep else "") + memoized(rec, "claim_block", __name__, lambda: _claim_body(rec))


def _claim_body(rec: Record) -> str:
    marks = _marks(rec)
    derived = display(rec.derived, marks) if rec.derived is not None else "\\ (nothing derived)\n"
    return (
        f"\\item[{{{label_tex(rec.label)}}}] {text_tex(rec.title)} --- {_STATUS_MARK[rec.status]} "
        f"\\emph{{({escape(rec.method)})}}\n"
        + (f"\\\\ {{\\small {text_tex(rec.note)}}}\n" if rec.note else "")
        + (f"\\\\ {{\\small \\emph{{Correction:}} {text_tex(rec.correction)}}}\n" if rec.correction else "")
        + (
            f"\\\\ {{\\small \\emph{{Finding:}} {finding_tex(rec.residual)}}}\n"
            if rec.residual and rec.status in ("unread", "failed")
            else ""
        )
        + "\\par\\nopagebreak"
        + (
            _decimals_block(rec)
            or _side_by_side(rec, marks)
            or _printed_block(rec, marks) + "\\emph{Derived:}\n" + derived
        )
        + _counterexample(rec)
    )


def erratum_item(r: Record) -> str:
    """An erratum's entry in errata.tex (typeset once per record)."""
    return memoized(r, "erratum_item", __name__, functools.partial(_erratum_item, r))


def _erratum_item(r: Record) -> str:
    marks = _marks(r)
    printed = _printed_block(r, marks) or "\\emph{Printed:} see the paper.\n"
    return (
        _KEEP_TOGETHER + f"\\item[{{{label_tex(r.label)}}}] {text_tex(r.title.removeprefix(r.label + ', '))}.\\\\\n"
        f"\\emph{{Correction:}} {text_tex(r.correction)}\n\\par\\nopagebreak"
        + (
            _decimals_block(r)
            or _side_by_side(r, marks)
            or printed + "\\emph{Derived:}\n" + (display(r.derived, marks) if r.derived is not None else "")
        )
        + _counterexample(r)
    )
