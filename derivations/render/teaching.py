r"""Display helpers for the teaching notebooks: a claim's printed form beside its derived form, with the verdict.

Used by every notebook in ``notebooks/`` (one place, instead of a helper cell copied into each).
Nothing here derives anything: it shows records of :mod:`derivations.claims`.

>>> unit_of(-basis_by_name()["A1"])
'-\\mathbf{A}_1'
>>> esc("a*b")
'a\\*b'
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable
from typing import Any

import sympy as sp

from derivations.claims import registry, run_claim, verify
from derivations.core.algebra import basis_by_name
from derivations.core.units import unit

from .latex import derived_latex, quaternion_latex, record_latex, text_segments
from .latex import unit_latex as unit_of

__all__ = [
    "VERDICTS",
    "setup",
    "paper_tex",
    "esc",
    "md_text",
    "unit_of",
    "product_table",
    "claim_record",
    "show_record",
    "record_latex",
    "show",
    "show_one",
    "eq",
    "verdict",
    "quaternion_latex",
    "section_summary",
    "not_answered",
    "exercise",
]


def _display():  # IPython is imported only when something is shown (it comes with the notebooks extra)
    from IPython.display import Markdown, Math, display

    return Markdown, Math, display


def setup() -> None:
    """Matplotlib and sympy settings shared by the notebooks."""
    import matplotlib.pyplot as plt

    sp.init_printing(use_latex="mathjax")
    plt.rcParams.update({"figure.dpi": 90, "axes.grid": True, "grid.alpha": 0.3})


VERDICTS = {
    "verified": "✓ **verified**: proved exactly, and equal to the printed form",
    "erratum": "⚠ **erratum**: the derivation holds, but the printed form differs from it",
    "definition": "≔ **definition**: the paper defines it; what can be checked about it holds",
    "unread": "? **unread**: the printed form could not be read, so it was not compared",
    "failed": "✗ **failed**: the toolkit could not prove its own derivation",
}


def paper_tex(s):
    """The paper's LaTeX as MathJax reads it: tables become arrays, long '=' chains are broken into lines."""
    if "\t" in s:  # a product table: tab-separated cells, first row and column are the units
        rows = [[c.strip().strip("$") for c in line.split("\t")] for line in s.splitlines() if line.strip()]
        width = max(len(row) for row in rows)
        rows = [row + [""] * (width - len(row)) for row in rows]
        lines = [" & ".join(row) for row in rows]
        return (
            rf"\begin{{array}}{{c|{'c' * (width - 1)}}} {lines[0]} \\ \hline "
            + r" \\ ".join(lines[1:])
            + r" \end{array}"
        )
    s = s.strip().strip("$").replace(r"\Big _", r"\Big|_")  # the PDF extraction lost the bar of \Big|
    if r"\\" in re.sub(r"\\begin\{(\w+)\}.*?\\end\{\1\}", "", s, flags=re.S):  # a line break outside any environment
        s = r"\begin{gathered}" + s + r"\end{gathered}"
    if len(s) > 400 and "aligned" not in s and "gathered" not in s:
        parts = _equals_parts(s)
        if len(parts) > 2:
            return r"\begin{aligned} " + parts[0] + " &= " + r" \\ &= ".join(parts[1:]) + r" \end{aligned}"
    return s


def _equals_parts(s: str) -> list[str]:
    """The members of a printed chain a = b = c (split at '=' outside braces and environments)."""
    parts, depth, start = [], 0, 0
    for k, ch in enumerate(s):
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        elif ch == "=" and depth == 0 and "\\begin" not in s[start:k].replace("\\end", ""):
            parts.append(s[start:k].strip())
            start = k + 1
    parts.append(s[start:].strip())
    return [x for x in parts if x]


def esc(text):
    """Plain text (a title, a note) safe inside Markdown: no accidental emphasis, code or tables."""
    for ch in "\\`*_[]|":
        text = text.replace(ch, "\\" + ch)
    return text.replace("<", "&lt;").replace(">", "&gt;")


def md_text(text: str) -> str:
    """A title, note or correction as Markdown: its mathematics as $...$ (MathJax), the rest escaped plain text.

    >>> md_text("R^L R^R for all alpha_1 [see (3)]")
    '$\\\\mathbf{R}^{L} \\\\mathbf{R}^{R}$ for all $\\\\alpha_{1}$ \\\\[see (3)\\\\]'
    """
    return "".join(
        f"${x}$" if math else esc(x).replace("``", "\u201c").replace("''", "\u201d") for math, x in text_segments(text)
    )


def product_table(names):
    """The product table of the named units, each product computed with the matrices and named back."""
    units = basis_by_name()
    head = " & ".join(sp.latex(unit(n)) for n in names)
    rows = [sp.latex(unit(a)) + " & " + " & ".join(unit_of(units[a] * units[b]) for b in names) for a in names]
    return rf"\begin{{array}}{{c|{'c' * len(names)}}} & {head} \\ \hline " + r" \\ ".join(rows) + r" \end{array}"


def claim_record(claim_id):
    """Prove the one claim with this id and return its record."""
    return run_claim(next(c for c in registry() if c.id == claim_id))


def show_record(rec, derived=True):
    """The paper's printed form, the toolkit's derived form and the verdict of one record."""
    text = VERDICTS[rec.status]
    if rec.status == "verified" and not rec.printed_latex:
        text = "✓ **verified**: proved exactly (nothing printed to compare with)"
    Markdown, Math, display = _display()
    display(
        Markdown(
            f"**{esc(rec.label)}**: {md_text(rec.title)}  \n{text} "
            f"(proof method `{rec.method}`, {1000 * rec.seconds:.0f} ms)"
        )
    )
    if rec.printed_latex:
        display(Markdown("*As printed in the paper:*"))
        display(Math(paper_tex(rec.printed_latex)))
    if derived is True and record_latex(rec):
        display(Markdown("*As derived by the toolkit:*"))
        display(Math(record_latex(rec)))
    elif isinstance(derived, str):
        display(Markdown("*As derived by the toolkit:*"))
        display(Math(derived))
    if rec.status == "erratum":
        details = rec.note.strip()
        display(
            Markdown(
                f"> **Erratum.** {md_text(rec.correction)}"
                + (f"  \n> *Details:* {md_text(details)}" if details else "")
            )
        )
    elif rec.note:
        note = rec.note[len("checked: ") :] if rec.note.startswith("checked: ") else rec.note
        display(Markdown(f"*What was checked:* {md_text(note)}"))
    return rec


def show(key, derived=True):
    """Prove and show every claim with this label (or the one claim with this id); return the records."""
    recs = [show_record(rec, derived) for rec in verify(key)]
    return recs[0] if len(recs) == 1 else recs


def show_one(claim_id, derived=True):
    """Prove and show the one claim with this id."""
    return show_record(claim_record(claim_id), derived)


def eq(lhs, rhs):
    """Display lhs = rhs; lhs is LaTeX, rhs a sympy object (or LaTeX)."""
    Markdown, Math, display = _display()
    display(Math(lhs + " = " + (rhs if isinstance(rhs, str) else derived_latex(rhs))))


def verdict(ok, good="✓ Correct!", bad="✗ Not yet."):
    Markdown, Math, display = _display()
    display(Markdown(good if ok else bad))
    return bool(ok)


def section_summary(section):
    """One line per claim of a section of the paper: label, claim, verdict."""
    Markdown, Math, display = _display()
    rows = ["| label | claim | verdict | method |", "|---|---|---|---|"]
    for c in registry():
        if c.section == section:
            rec = run_claim(c)
            rows.append(f"| {esc(rec.label)} | {md_text(rec.title)} | {rec.status} | `{rec.method}` |")
    display(Markdown("\n".join(rows)))


def not_answered(answer):
    Markdown, Math, display = _display()
    if answer is ...:
        display(Markdown("✎ *Not answered yet: replace the `...` in the cell above, run it, then run this cell.*"))
        return True
    return False


#: what a reader's answer can raise when it has the wrong shape or type ("abc" for a number, 3 entries for 4)
ANSWER_ERRORS = (TypeError, ValueError, IndexError, KeyError, AttributeError, ArithmeticError, sp.SympifyError)


def exercise(check: Callable[..., Any]) -> Callable[..., Any]:
    """A notebook exercise's check that answers every input: an answer it cannot read is "not yet", with the reason.

    >>> @exercise
    ... def check(n, quiet=False):
    ...     return [1, 2, 3][n] == 2
    >>> check(1, quiet=True), check(7, quiet=True), check("x", quiet=True)
    (True, False, False)
    """

    @functools.wraps(check)
    def run(*answers: Any, quiet: bool = False) -> Any:
        try:
            return check(*answers, quiet=quiet)
        except ANSWER_ERRORS as exc:
            if not quiet:
                verdict(False, bad=f"✗ That answer cannot be read here ({type(exc).__name__}: {esc(str(exc))}).")
            return False

    return run
