"""LaTeX of derived objects, tables and documents, from records (no re-derivation here).

Everything typeset here comes from the ``derived`` objects of the claim records
(:mod:`derivations.claims`); the only computation is presentation: naming a
matrix by its unit (``-A_3``), reading a left/right-isoclinic matrix as its
quaternion, and factoring out a common scalar.

>>> from derivations.transcription import UNITS
>>> derived_latex(2 * UNITS["A1"])
'2 \\\\mathbf{A}_{1}'
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from typing import Any

import sympy as sp

from .algebra import I4 as _I4
from .algebra import A as _A
from .algebra import B as _B
from .algebra import basis_by_name, coefficients_in_basis
from .transcription import UNITS

__all__ = [
    "derived_latex",
    "unit_symbols_for_latex",
    "unit_name",
    "quaternion_latex",
    "matrix_latex",
    "escape",
    "fragments",
    "document",
    "FRAGMENT_ORDER",
]

_LATEX_SETTINGS = {"mat_delim": "", "mat_str": "pmatrix"}


def unit_symbols_for_latex() -> dict[sp.Symbol, sp.Symbol]:
    """Map each unit placeholder (A1, I, ...) to a symbol that prints as the paper's bold unit."""
    out = {}
    for name, sym in UNITS.items():
        if name == "Zero":
            tex = r"\mathbf{0}"
        elif name == "I":
            tex = r"\mathbf{I}"
        else:
            tex = rf"\mathbf{{{name[0]}}}_{{{name[1:]}}}"
        out[sym] = sp.Symbol(tex, commutative=False)
    return out


def _tex(e: Any) -> str:
    return sp.latex(e, **_LATEX_SETTINGS)


def derived_latex(obj: Any) -> str:
    """LaTeX for a derived object: sympy expression or matrix, or a tuple/list/dict of them."""
    if isinstance(obj, dict):
        return r",\quad ".join(
            f"{k if isinstance(k, str) else derived_latex(k)} = {derived_latex(v)}" for k, v in obj.items()
        )
    if isinstance(obj, (tuple, list)):
        return r"\left(" + ", ".join(derived_latex(x) for x in obj) + r"\right)"
    if isinstance(obj, str):
        return obj
    if isinstance(obj, (bool, int, float)):
        return _tex(sp.sympify(obj))
    if isinstance(obj, sp.Basic):
        return _tex(obj.xreplace(unit_symbols_for_latex()))
    if isinstance(obj, sp.MatrixBase):
        return _tex(obj)
    if hasattr(obj, "expr"):  # a Dual
        return _tex(obj.expr)
    return escape(str(obj))


def escape(text: str) -> str:
    """Escape plain text for LaTeX."""
    rep = {
        "\\": r"\textbackslash{}",
        "&": r"\&",
        "%": r"\%",
        "$": r"\$",
        "#": r"\#",
        "_": r"\_",
        "{": r"\{",
        "}": r"\}",
        "~": r"\textasciitilde{}",
        "^": r"\textasciicircum{}",
    }
    return "".join(rep.get(ch, ch) for ch in text)


def unit_name(m: sp.MatrixBase) -> str:
    """The signed unit a matrix equals, as the paper prints it (``-\\mathbf{A}_3``, ``\\mathbf{0}``)."""
    for name, unit in basis_by_name().items():
        bold = {"I": r"\mathbf{I}", "0": r"\mathbf{0}"}.get(name, rf"\mathbf{{{name[0]}}}_{name[1:]}")
        if sp.ImmutableMatrix(m) == unit:
            return bold
        if name != "0" and sp.ImmutableMatrix(m) == -unit:
            return "-" + bold
    return matrix_latex(m)


def _unit_tex(k: int, letter: str) -> str:
    return r"\mathbf{I}" if k == 0 else rf"\mathbf{{{letter}}}_{k}"


def quaternion_latex(coeffs: Sequence[Any], letter: str) -> str:
    """q0 I + q1 X1 + q2 X2 + q3 X3 with a common factor pulled out front (X = A or B), as in Tables I, II."""
    cs = [sp.sympify(c) for c in coeffs]
    nonzero = [c for c in cs if c != 0]
    lead = nonzero[0] if nonzero else sp.Integer(1)
    factor = sp.Integer(1)
    if lead.is_Pow or (lead.is_Mul and any(a.is_Pow and a.exp.is_Rational and not a.exp.is_integer for a in lead.args)):
        factor = lead
    terms = []
    for k, c in enumerate(cs):
        if c == 0:
            continue
        r = sp.cancel(c / factor)
        unit = _unit_tex(k, letter)
        if r == 1:
            body = f"+ {unit}"
        elif r == -1:
            body = f"- {unit}"
        else:
            tex = _tex(r)
            neg = tex.startswith("-")
            if r.is_Add:
                tex = rf"\left({tex}\right)"
                neg = False
            body = ("- " + tex[1:].strip() if neg else "+ " + tex) + " " + unit
        terms.append(body)
    s = " ".join(terms).strip()
    s = s[2:] if s.startswith("+ ") else "-" + s[2:] if s.startswith("- ") else s
    if factor != 1:
        return f"{_tex(factor)} \\left({s}\\right)"
    return s


def matrix_latex(m: sp.MatrixBase, factor_out: bool = False) -> str:
    """A matrix in parentheses; with factor_out, a common scalar factor printed in front (Table I)."""
    m = sp.ImmutableMatrix(m)
    if factor_out:
        lead = next((e for e in m if e != 0), sp.Integer(1))
        if lead != 1 and all(sp.cancel(e / lead).is_polynomial() for e in m):
            inner = m.applyfunc(lambda e: sp.cancel(e / lead))
            return f"{_tex(lead)} {_tex(inner)}"
    return _tex(m)


# ----------------------------------------------------------------------------- fragments

#: file name -> (title, builder name); the order of the standalone document.
FRAGMENT_ORDER: tuple[str, ...] = (
    "table_I.tex",
    "table_II.tex",
    "product_table_12.tex",
    "product_table_13.tex",
    "product_table_17.tex",
    "e_basis_table.tex",
    "k_basis_23.tex",
    "d_e_matrices.tex",
    "eq_01-08.tex",
    "eq_09-11.tex",
    "eq_14-16.tex",
    "eq_18-23.tex",
    "eq_24-27.tex",
    "eq_28-30.tex",
    "eq_31-34.tex",
    "eq_35-40.tex",
    "eq_41-42.tex",
    "eq_43-45.tex",
    "eq_46-52.tex",
    "eq_53-59.tex",
    "eq_60-65.tex",
    "errata.tex",
)

_GROUPS: dict[str, tuple[int, int]] = {
    "eq_01-08.tex": (1, 8),
    "eq_09-11.tex": (9, 11),
    "eq_14-16.tex": (14, 16),
    "eq_18-23.tex": (18, 23),
    "eq_24-27.tex": (24, 27),
    "eq_28-30.tex": (28, 30),
    "eq_31-34.tex": (31, 34),
    "eq_35-40.tex": (35, 40),
    "eq_41-42.tex": (41, 42),
    "eq_43-45.tex": (43, 45),
    "eq_46-52.tex": (46, 52),
    "eq_53-59.tex": (53, 59),
    "eq_60-65.tex": (60, 65),
}

_STATUS_MARK = {
    "verified": r"\checkmark",
    "erratum": r"\textbf{erratum}",
    "definition": "def.",
    "failed": r"\textbf{FAILED}",
}


def _header(title: str) -> str:
    return f"% {title}\n% generated by build_paper_tables.py from the proved claims; do not edit\n"


def _by_id(records: Iterable[Any]) -> dict[str, Any]:
    return {r.id: r for r in records}


def _table_rows(recs: dict[str, Any], table: str, letter_pair: tuple[str, str], names: Sequence[str]) -> str:
    rows = []
    for name in names:
        t = recs[f"{table} {name} transformation"]
        left = recs[f"{table} {name} left"]
        right = recs[f"{table} {name} right"]
        lq = coefficients_in_basis(left.derived, (_I4,) + _A)
        rq = coefficients_in_basis(right.derived, (_I4,) + _B)
        sym_name = name.replace("_", "_{", 1) + "}"
        arg = r"(\phi)" if table == "Table I" else r"\left(\frac{d}{\delta}\right)"
        rows.append(
            rf"$\mathbf{{{sym_name[0]}}}{sym_name[1:]}{arg}$"
            + (r"$\big|_{\delta\to\infty}$" if table == "Table II" else "")
            + f" & ${matrix_latex(t.derived)}$"
            + f" & ${matrix_latex(left.derived, factor_out=True)}$"
            + f" & ${matrix_latex(right.derived, factor_out=True)}$"
            + f" & ${_paren(quaternion_latex(lq, letter_pair[0]))}"
            + f" \\cdot {_paren(quaternion_latex(rq, letter_pair[1]))}$"
            + r" \\[1ex]"
        )
    return "\n".join(rows)


def _paren(q: str) -> str:
    return q if q.endswith(r"\right)") else rf"\left({q}\right)"


def _table(recs: dict[str, Any], table: str, caption: str, names: Sequence[str]) -> str:
    first = "Transformation" if table == "Table I" else r"Transformation ($\simeq$ nearest rotation)"
    statuses = sorted({recs[k].status for k in recs if recs[k].label == table})
    return (
        _header(f"{table}, as derived")
        + "\\begin{table}[p]\n\\centering\n"
        + f"\\caption{{{caption}}}\n"
        + "\\resizebox{\\linewidth}{!}{%\n\\begin{tabular}{lcccc}\n\\toprule\n"
        + f" & {first} & Left-isoclinic & Right-isoclinic & Double quaternion \\\\\n\\midrule\n"
        + _table_rows(recs, table, ("A", "B"), names)
        + "\n\\bottomrule\n\\end{tabular}}\n"
        + f"\\par\\smallskip\\footnotesize Claim statuses: {', '.join(statuses)}. "
        + ("$t = \\tan(\\phi/2)$." if table == "Table I" else "Entries to first order in $d/\\delta$.")
        + "\n\\end{table}\n"
    )


def _product_table(rec: Any, names: Sequence[str], caption: str) -> str:
    bold = {n: (r"\mathbf{I}" if n == "I" else rf"\mathbf{{{n[0]}}}_{n[1:]}") for n in names}
    lines = [" & " + " & ".join(f"${bold[n]}$" for n in names) + r" \\", r"\midrule"]
    for a in names:
        cells = [f"${unit_name(rec.derived[a + b])}$" for b in names]
        lines.append(f"${bold[a]}$ & " + " & ".join(cells) + r" \\")
    return (
        _header(caption)
        + "\\begin{table}[ht]\n\\centering\n"
        + f"\\caption{{{caption} ({escape(rec.label)}, {rec.status})}}\n"
        + "\\begin{tabular}{c|"
        + "c" * len(names)
        + "}\n\\toprule\n"
        + "\n".join(lines)
        + "\n\\bottomrule\n\\end{tabular}\n\\end{table}\n"
    )


def _k_basis(recs: dict[str, Any]) -> str:
    lines = []
    for k in range(1, 5):
        rec = recs[f"K{k}"]
        coeffs = coefficients_in_basis(rec.derived, (_I4,) + _A)
        terms = []
        for c, unit in zip(coeffs, (r"\mathbf{I}", r"\mathbf{A}_1", r"\mathbf{A}_2", r"\mathbf{A}_3")):
            terms.append(rf"\left({_tex(c)}\right) {unit}")
        lines.append(rf"\mathbf{{K}}_{k} &= " + r" \\ &\quad + ".join(terms))
    return (
        _header("The K_i of (23), as derived")
        + "\\paragraph{The quaternions $\\mathbf{K}_i$ of (23).}\n"
        + "$\\mathbf{R} = \\mathbf{E}_1\\mathbf{K}_1 + \\mathbf{E}_2\\mathbf{K}_2 + \\mathbf{E}_3\\mathbf{K}_3 "
        + "+ \\mathbf{E}_4\\mathbf{K}_4$, with\n\\begin{align*}\n"
        + " \\\\\n".join(lines)
        + "\n\\end{align*}\n"
    )


def _d_e(recs: dict[str, Any]) -> str:
    d = recs["D_i"].derived
    defs = (r"\mathbf{A}_1\mathbf{B}_1^{-1}", r"-\mathbf{A}_2\mathbf{B}_2^{-1}", r"\mathbf{A}_3\mathbf{B}_3^{-1}")
    dl = [rf"\mathbf{{D}}_{k + 1} &= {defs[k]} = {matrix_latex(d[k])}" for k in range(3)]
    el = []
    for k in range(4):
        rec = recs[f"({19 + k})"]
        el.append(rf"\mathbf{{E}}_{k + 1} &= {matrix_latex(rec.derived)}")
    return (
        _header("The units D_i and E_i of Section III, as derived")
        + "\\paragraph{The units $\\mathbf{D}_i$ and $\\mathbf{E}_i$ (Section III).}\n"
        + "\\begin{align*}\n"
        + ", &\n".join(dl)
        + "\n\\end{align*}\n"
        + "\\begin{align*}\n"
        + ", &\n".join(el)
        + "\n\\end{align*}\n"
    )


def _eq_number(label: str) -> int | None:
    if label.startswith("(") and label.endswith(")") and label[1:-1].isdigit():
        return int(label[1:-1])
    return None


def _fit(tex: str) -> str:
    """A display scaled down to the line width when it is wider (graphicx's \\width)."""
    return (
        f"\\[\\resizebox{{\\ifdim\\width>\\linewidth\\linewidth\\else\\width\\fi}}{{!}}{{$\\displaystyle {tex}$}}\\]\n"
    )


def paper_display(printed_latex: str | None) -> str | None:
    """The paper's own display, made typesettable: equation tag and stray punctuation removed."""
    if not printed_latex or "\n" in printed_latex.strip() or "\t" in printed_latex:
        return None
    s = re.sub(r"\\quad \(\d+\)", "", printed_latex).strip().strip("$").strip()
    s = s.replace(r"\Big _", r"\Big|_").replace(r"\Bigg|_", r"\Big|_")
    if "aligned" not in s:
        s = s.rstrip(".,")
    return s


def _claim_block(rec: Any) -> str:
    tex = rec.derived_latex if len(rec.derived_latex) < 4000 else r"\text{(long; see report.json)}"
    paper = paper_display(rec.printed_latex)
    return (
        f"\\item[{escape(rec.label)}] {escape(rec.title)} --- {_STATUS_MARK[rec.status]} "
        f"\\emph{{({escape(rec.method)})}}\n"
        + ("\\\\ \\emph{Paper:}" + _fit(paper) if paper else "")
        + "\\emph{Derived:}"
        + _fit(tex)
    )


def _group(records: Sequence[Any], lo: int, hi: int) -> str:
    chosen = [r for r in records if (n := _eq_number(r.label)) is not None and lo <= n <= hi]
    body = "\n".join(_claim_block(r) for r in chosen)
    return (
        _header(f"Equations ({lo})-({hi}), as derived")
        + f"\\subsection*{{Equations ({lo})--({hi})}}\n\\begin{{description}}\n{body}\n\\end{{description}}\n"
    )


def _errata(records: Sequence[Any]) -> str:
    items = []
    for r in records:
        if r.status != "erratum":
            continue
        printed = derived_latex(r.printed) if r.printed is not None else None
        printed_tex = printed if printed and len(printed) < 4000 else None
        derived = r.derived_latex if len(r.derived_latex) < 4000 else None
        items.append(
            f"\\item[{escape(r.label)}] {escape(r.title)}.\\\\\n"
            f"\\emph{{Correction:}} {escape(r.correction)}\\\\\n"
            + ("Printed:" + _fit(printed_tex) if printed_tex else "Printed: see the paper.\\\\\n")
            + ("Derived:" + _fit(derived) if derived else "")
        )
    return (
        _header("Errata: printed beside derived")
        + "\\section*{Errata}\nEach entry: the printed form (as transcribed from the paper and read), the derived "
        "form, and the correction. The derivation decides.\n\\begin{description}\n"
        + "\n".join(items)
        + "\n\\end{description}\n"
    )


def fragments(records: Sequence[Any]) -> dict[str, str]:
    """Every .tex fragment, keyed by file name, from the proved records."""
    recs = _by_id(records)
    out: dict[str, str] = {}
    out["table_I.tex"] = _table(
        recs,
        "Table I",
        "3D rotations in homogeneous coordinates interpreted as 4D rotations and their factorizations into left- "
        "and right-isoclinic rotations ($t = \\tan(\\phi/2)$), as derived",
        ("R_x", "R_y", "R_z"),
    )
    out["table_II.tex"] = _table(
        recs,
        "Table II",
        "Infinitesimal 3D translations in homogeneous coordinates approximated by 4D rotations and their "
        "factorizations into left- and right-isoclinic rotations, as derived",
        ("T_x", "T_y", "T_z"),
    )
    out["product_table_12.tex"] = _product_table(
        recs["(12)"], ("I", "A1", "A2", "A3"), "Products of $\\mathbf{I}, \\mathbf{A}_i$"
    )
    out["product_table_13.tex"] = _product_table(
        recs["(13)"], ("I", "B1", "B2", "B3"), "Products of $\\mathbf{I}, \\mathbf{B}_i$"
    )
    out["product_table_17.tex"] = _product_table(
        recs["(17)"], ("I", "D1", "D2", "D3"), "Products of $\\mathbf{I}, \\mathbf{D}_i$"
    )
    out["e_basis_table.tex"] = _product_table(
        recs["E table"], ("E1", "E2", "E3", "E4"), "Products of the $\\mathbf{E}_i$"
    )
    out["k_basis_23.tex"] = _k_basis(recs)
    out["d_e_matrices.tex"] = _d_e(recs)
    for name, (lo, hi) in _GROUPS.items():
        out[name] = _group(records, lo, hi)
    out["errata.tex"] = _errata(records)
    assert list(out) == list(FRAGMENT_ORDER)
    return out


def document(paper: str) -> str:
    """The standalone document that inputs every fragment."""
    inputs = []
    for name in FRAGMENT_ORDER:
        if name.startswith("table_"):
            inputs.append(f"\\begin{{landscape}}\n\\input{{{name}}}\n\\end{{landscape}}")
        else:
            inputs.append(f"\\input{{{name}}}")
    return (
        "% generated by build_paper_tables.py; do not edit\n"
        "\\documentclass[10pt]{article}\n"
        "\\usepackage[margin=2cm]{geometry}\n"
        "\\usepackage{amsmath,amssymb,booktabs,graphicx,pdflscape}\n"
        "\\setcounter{MaxMatrixCols}{20}\n"
        "\\allowdisplaybreaks\n"
        f"\\title{{Tables and identities of {escape(paper)}, re-derived}}\n"
        "\\author{generated by the \\texttt{derivations} toolkit}\n\\date{}\n"
        "\\begin{document}\n\\maketitle\n"
        "Every table and identity below is typeset from its exact derivation (sympy); the status of each claim "
        "(verified, definition, erratum) comes from an exact proof. Errata are listed at the end with the printed "
        "form beside the derived one.\n\n" + "\n".join(inputs) + "\n\\end{document}\n"
    )
