"""LaTeX of derived objects, tables and documents, from records (no re-derivation here).

Everything typeset here comes from the ``derived`` objects of the claim records
(:mod:`derivations.claims`); the only computation is presentation: naming a
matrix by its unit (``-A_3``), reading a left/right-isoclinic matrix as its
quaternion, factoring out a common scalar, splitting a dual matrix into its
real and dual part, rounding floats to the printed decimals, and saying in
words what a matrix too long to print holds.

>>> from derivations.core.units import unit
>>> derived_latex(2 * unit("A1"))
'2 \\\\mathbf{A}_1'
"""

from __future__ import annotations

import functools
import os
import re
import shutil
import subprocess
import tempfile
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import sympy as sp

from derivations.core._deprecated import deprecated_names
from derivations.core.algebra import A_ as _A
from derivations.core.algebra import B_ as _B
from derivations.core.algebra import I4 as _I4
from derivations.core.algebra import coefficients_in_basis, left_coefficients, right_coefficients
from derivations.core.units import signed_unit, unit, units
from derivations.render._memo import memoized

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
]

_LATEX_SETTINGS = {"mat_delim": "", "mat_str": "pmatrix"}


#: the earlier renaming of the units before printing (units print as the paper's bold units by themselves now)
__getattr__ = deprecated_names(
    __name__,
    {
        "unit_symbols_for_latex": (
            "the units themselves (derivations.core.units.Unit prints as the paper's bold unit)",
            lambda: lambda: {u: u for u in units()},
        )
    },
)


_TEX_CACHE: dict[Any, str] = {}


def _tex(e: Any) -> str:
    """sympy's LaTeX with the paper's matrix delimiters (cached: long displays print their parts again)."""
    try:
        key = (type(e), e)
        hit = _TEX_CACHE.get(key)
    except TypeError:  # a mutable matrix
        return sp.latex(e, **_LATEX_SETTINGS)
    if hit is None:
        if len(_TEX_CACHE) > 50_000:
            _TEX_CACHE.clear()
        hit = _TEX_CACHE[key] = sp.latex(e, **_LATEX_SETTINGS)
    return hit


def record_latex(rec: Any) -> str:
    """LaTeX of a record's derived object, typeset once per record (``verify_all`` alone does not pay for it).

    >>> from derivations.claims import verify
    >>> record_latex(verify("(14)")[0]).startswith("\\\\left(\\\\begin{pmatrix}1 & 0")
    True
    """
    if rec._derived_latex is None:
        rec._derived_latex = memoized(rec, "record_latex", __name__, lambda: _record_latex(rec))
    return rec._derived_latex


def _record_latex(rec: Any) -> str:
    try:
        return derived_latex(rec.derived) if rec.derived is not None else ""
    except Exception as exc:  # pragma: no cover - printing must not hide a result
        return f"\\text{{unprintable: {type(exc).__name__}}}"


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
        return _tex(sp.sympify(obj, strict=True))
    if isinstance(obj, sp.Basic):
        return _tex(obj)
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


def unit_latex(m: sp.MatrixBase) -> str | None:
    """The unit (or minus a unit) a matrix equals, as the paper prints it; None if there is none.

    >>> from derivations.core.algebra import A_
    >>> unit_latex(-A_[3]), unit_latex(sp.zeros(4, 4)), unit_latex(sp.ones(4, 4))
    ('-\\\\mathbf{A}_3', '\\\\mathbf{0}', None)
    """
    found = signed_unit(m)
    if found is None:
        return None
    sign, u = found
    return ("-" if sign < 0 else "") + _tex(u)


def unit_name(m: sp.MatrixBase) -> str:
    """The signed unit a matrix equals, as the paper prints it (``-\\mathbf{A}_3``), else the matrix in full."""
    return unit_latex(m) or matrix_latex(m)


def quaternion_latex(q: Sequence[Any] | sp.MatrixBase, letter: str = "A") -> str:
    """q0 I + q1 X1 + q2 X2 + q3 X3 with a common factor pulled out front (X = A or B), as in Tables I, II.

    ``q`` is the four coefficients, or a matrix of the span of I, A_i (letter "A") or I, B_i (letter "B").

    >>> quaternion_latex((0, 1, 0, -2), "B")
    '\\\\mathbf{B}_1 - 2 \\\\mathbf{B}_3'
    >>> quaternion_latex(sp.eye(4) * sp.sqrt(2))
    '\\\\sqrt{2} \\\\left(\\\\mathbf{I}\\\\right)'
    """
    if letter not in ("A", "B"):
        raise ValueError(f"letter must be 'A' (left-isoclinic) or 'B' (right-isoclinic), got {letter!r}")
    if isinstance(q, sp.MatrixBase):
        q = left_coefficients(q) if letter == "A" else right_coefficients(q)
    cs = [sp.sympify(c, strict=True) for c in q]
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
        unit_tex = _tex(unit("I" if k == 0 else f"{letter}{k}"))
        if r == 1:
            body = f"+ {unit_tex}"
        elif r == -1:
            body = f"- {unit_tex}"
        else:
            tex = _tex(r)
            neg = tex.startswith("-")
            if r.is_Add:
                tex = rf"\left({tex}\right)"
                neg = False
            body = ("- " + tex[1:].strip() if neg else "+ " + tex) + " " + unit_tex
        terms.append(body)
    s = " ".join(terms).strip()
    s = s[2:] if s.startswith("+ ") else "-" + s[2:] if s.startswith("- ") else s
    if not s:
        return "0"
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


# ----------------------------------------------------------------------------- prose with math

_GREEK = (
    "alpha beta gamma delta epsilon theta phi psi pi sigma Sigma omega Omega lambda mu nu xi eta tau rho kappa "
    "chi zeta Delta Theta Phi Psi Gamma"
).split()
_FUNCS = {"cos": r"\cos", "sin": r"\sin", "tan": r"\tan", "atan": r"\arctan", "acos": r"\arccos", "det": r"\det"}
_FUNCS |= {
    "sum": r"\sum",
    "prod": r"\prod",
    "diag": r"\operatorname{diag}",
    "atan2": r"\operatorname{atan2}",
    "exp": r"\exp",
    "sqrt": r"\sqrt",
}
_MATHWORDS = set(_GREEK) | set(_FUNCS) | {"eps", "varepsilon", "oo"}
_TOKEN = re.compile(
    # prose that looks like mathematics: 4D, core's, F. Thomas, quotes, Table II, Sec. V, VII.C, 4x4
    r"(?P<prose>\d+D\b|'s\b|\b[A-Z]\.(?= [A-Z][a-z])|``|''|(?<=Table )I+\b|(?<=Sec\. )[IVX]+\b|[IVX]+\.[A-Z]\b"
    r"|\d+x\d+\b)"
    r"|(?P<num>\d+(?:\.\d+)?)"
    r"|(?P<ident>[A-Za-z]+\d*~?(?:[_^](?:\{[^{}]*\}|-?[A-Za-z0-9]+))*)"
    r"|(?P<script>[_^](?:\{[^{}]*\}|-?[A-Za-z0-9]+))"
    r"|(?P<op><->|->|\+-|-\+|!=|<=|>=|\.\.\.|\.\.|\*\*|[=+\-*/|.,;:()\[\]<>~']|'(?!s\b))"
    r"|(?P<space>\s+)"
    r"|(?P<other>.)"
)
_ARTICLES = {"a", "A"}


def _is_prose_word(tok: str, nxt: str | None) -> bool:
    m = re.match(r"[A-Za-z]+", tok)
    base = m.group() if m else tok
    if base in _MATHWORDS or re.sub(r"_hat$", "", tok) in _MATHWORDS:
        return False
    if "_" in tok or "^" in tok or "~" in tok or re.search(r"\d", tok):
        return False
    if len(base) == 1:
        return base in _ARTICLES and nxt is not None and nxt == "prose"
    if re.fullmatch(r"[A-Z][a-z]", base) and base not in ("An", "In", "Of", "On", "To", "By", "If", "It", "At", "As"):
        return False  # M_n written Mn
    return True


def _ident_tex(tok: str) -> str:
    m = re.match(r"([A-Za-z]+?)(\d*)(~?)((?:[_^].*)?)$", tok)
    if m is None:
        return escape(tok)
    base, digits, tilde, rest = m.groups()
    if base in ("eps", "varepsilon"):
        body = r"\varepsilon"
    elif base == "oo":
        body = r"\infty"
    elif base in _GREEK:
        body = "\\" + base
    elif base in _FUNCS:
        body = _FUNCS[base]
    elif re.fullmatch(r"[A-Z][a-z]?", base) and base != "F":
        body = rf"\mathbf{{{base[0]}}}" + (f"_{{{base[1]}}}" if len(base) == 2 else "")
    else:
        body = base
    if rest.startswith("_hat"):
        body, rest = rf"\hat{{{body}}}", rest[4:]
    if tilde:
        body = rf"\tilde{{{body}}}"
    sub = digits
    pieces = re.findall(r"([_^])(\{[^{}]*\}|-?[A-Za-z0-9]+)", rest)
    sup = ""
    for kind, val in pieces:
        val = val[1:-1] if val.startswith("{") else val
        if kind == "_":
            sub = f"{sub},{val}" if sub and val else sub + val
        else:
            sup = val
    return body + (f"_{{{sub}}}" if sub else "") + (f"^{{{sup}}}" if sup else "")


_OP_TEX = {"<->": r"\leftrightarrow", "->": r"\to", "+-": r"\pm", "-+": r"\mp", "!=": r"\neq", "<=": r"\le"}
_OP_TEX |= {">=": r"\ge", "...": r"\dots", "..": r"\dots", "*": r"\,", "**": "^"}


def ascii_math(text: str) -> str:
    """The toolkit's plain-text mathematics (``alpha_1``, ``R^L``, ``sqrt(3)``, ``->``) as LaTeX math.

    >>> ascii_math("alpha_1 = -alpha_2")
    '\\\\alpha_{1} = -\\\\alpha_{2}'
    >>> ascii_math("l_{i-1} = +-sqrt(w_ij^2 / 16)")
    'l_{i-1} = \\\\pm \\\\sqrt{w_{ij}^{2} / 16}'
    """
    toks = [(m.lastgroup, m.group()) for m in _TOKEN.finditer(text.replace("**", "^"))]
    return _math_tokens(toks)


def _math_tokens(toks: Sequence[tuple[str | None, str]]) -> str:
    out: list[str] = []
    stack: list[str] = []  # closing strings of open parentheses
    bars = 0
    for k, (kind, tok) in enumerate(toks):
        prev = next((t for kd, t in reversed(toks[:k]) if kd != "space"), "")
        nxt = next((t for kd, t in toks[k + 1 :] if kd != "space"), "")
        if kind == "ident" and tok == "sqrt" and nxt == "(":
            out.append(r"\sqrt")
            continue
        if kind == "op" and tok == "." and nxt == "" and not stack:
            out.append(".")
            continue
        if kind == "ident" and tok == "x" and prev and nxt and prev not in "(,=" and nxt not in "),=":
            out.append(r"\times ")
            continue
        if kind == "script":
            val = tok[1:]
            out.append(tok[0] + (val if val.startswith("{") else "{" + val + "}"))
        elif kind == "ident":
            out.append(_ident_tex(tok))
        elif kind == "op" and tok == "(":
            opener = out and out[-1] == r"\sqrt"
            stack.append("}" if opener else ")")
            out.append("{" if opener else "(")
        elif kind == "op" and tok == ")":
            out.append(stack.pop() if stack else ")")
        elif kind == "op" and tok == "." and prev and nxt and re.fullmatch(r"[\w)]+", prev[-1:]) and nxt[:1].isalpha():
            out.append(r"\cdot ")
        elif kind == "op" and tok == "|":
            bars += 1
            out.append(r"\lvert " if bars % 2 else r"\rvert ")
        elif kind == "op":
            out.append(_OP_TEX.get(tok, tok) + (" " if tok in _OP_TEX else ""))
        elif kind == "space":
            out.append(" ")
        else:
            out.append(tok)
    s = "".join(out)
    s = re.sub(r"(\\[A-Za-z]+)(?![A-Za-z])(?=[0-9])", r"\1 ", s)  # \pi3 -> \pi 3
    return re.sub(r" {2,}", " ", s).strip()


def _prose(text: str) -> str:
    """Plain text for LaTeX: special characters escaped, typewriter quotes made typographic."""
    text = re.sub(r'"([^"]*)"', r"``\1''", escape(text))
    text = re.sub(r"(?<=\(\d\d\))-(?=\(\d)|(?<=\(\d\))-(?=\(\d)", "--", text)  # (63)--(65)
    text = re.sub(r"\b(\d+)x(\d+)\b", r"$\1\\times \2$", text)  # the 4x4 matrix
    return re.sub(r"(?<![\w`])'([^'\n]+)'(?![\w'])", r"`\1'", text)  # 'up to sign' with an opening quote


def _balanced(toks: Sequence[tuple[str | None, str]]) -> bool:
    depth = 0
    for _, t in toks:
        depth += {"(": 1, ")": -1, "[": 1, "]": -1}.get(t, 0)
        if depth < 0:
            return False
    return depth == 0


def text_segments(text: str) -> list[tuple[bool, str]]:
    """A title, note or correction cut into (is_math, text) segments: ``$...$`` are math, the rest prose; text
    without ``$`` is the toolkit's plain text, in which runs of mathematics (``alpha_1 = alpha_2``, ``R^L R^R``,
    ``sqrt(3)``) are found and converted by :func:`ascii_math`."""
    text = re.sub(r'"([^"]*)"', r"``\1''", text)
    parts = text.split("$")
    if len(parts) > 1 and len(parts) % 2 == 1:
        return [(k % 2 == 1, p) for k, p in enumerate(parts) if p]
    toks = [(m.lastgroup, m.group()) for m in _TOKEN.finditer(text.replace("**", "^"))]
    kinds = []
    for k, (kind, tok) in enumerate(toks):
        if kind == "ident":
            nxt = next((kd for kd, _ in toks[k + 1 :] if kd != "space"), None)
            nxt_kind = None
            if nxt == "ident":
                j = next(j for j in range(k + 1, len(toks)) if toks[j][0] != "space")
                nxt_kind = "prose" if _is_prose_word(toks[j][1], None) else None
            kinds.append("prose" if _is_prose_word(tok, nxt_kind) else "ident")
        else:
            kinds.append(kind or "other")
    out: list[tuple[bool, str]] = []
    i = 0
    while i < len(toks):
        k = next((k for k in range(i, len(toks)) if kinds[k] != "space"), i)
        if toks[k][1] in ("+-", "-+") and next((kd for kd in kinds[k + 1 :] if kd != "space"), "prose") == "prose":
            out.append((False, "".join(t for _, t in toks[i:k])))
            out.append((True, _OP_TEX[toks[k][1]]))  # "the printed +- read as ..."
            i = k + 1
            continue
        if kinds[i] == "prose" or kinds[i] == "other":
            out.append((False, toks[i][1]))
            i += 1
            continue
        j, depth = i, 0
        while j < len(toks) and kinds[j] not in ("prose", "other"):
            depth += {"(": 1, "[": 1, ")": -1, "]": -1}.get(toks[j][1], 0)
            if depth < 0 or (depth == 0 and toks[j][1] in ";:"):
                break
            j += 1
        if j == i:  # an unmatched ")" or a ";" between prose
            out.append((False, toks[i][1]))
            i += 1
            continue
        lo, hi = i, j  # trim spaces, punctuation and unmatched brackets at both ends
        cut: int | None = None
        while True:
            before = (lo, hi)
            while lo < hi and (
                kinds[lo] == "space"
                or toks[lo][1] in ",;:.="
                or (toks[lo][1] in "+-" and (lo + 1 == hi or kinds[lo + 1] == "space"))
            ):
                lo += 1
            while hi > lo and (kinds[hi - 1] == "space" or toks[hi - 1][1] in ",;:.=([-+"):
                hi -= 1
            if lo < hi and toks[lo][1] in "([" and not _balanced(toks[lo:hi]):
                lo += 1
            if lo < hi and toks[hi - 1][1] in ")]" and not _balanced(toks[lo:hi]):
                hi -= 1
            if lo < hi and not _balanced(toks[lo:hi]):  # cut at the last unmatched "("
                opened: list[int] = []
                for k in range(lo, hi):
                    if toks[k][1] in "([":
                        opened.append(k)
                    elif toks[k][1] in ")]" and opened:
                        opened.pop()
                if opened:
                    hi = cut = opened[0]
            if (lo, hi) == before:
                break
        run = toks[lo:hi]
        idents = [t for kd, t in run if kd == "ident"]
        strong = any(
            "_" in t or "^" in t or "~" in t or re.search(r"\d", t) or t.isupper() or t in _MATHWORDS for t in idents
        ) or (bool(idents) and any(t in ("=", "->", "<->", "!=", "+-") for _, t in run))
        strong = strong or (any(t == "x" for t in idents) and len(idents) >= 3)
        strong = strong or (  # a signed tuple of symbols: (-l, -r)
            bool(run)
            and run[0][1] == "("
            and any(t == "-" and k + 1 < len(run) and run[k + 1][0] == "ident" for k, (_, t) in enumerate(run))
        )
        tail = i
        if run and strong and _balanced(run) and not (len(idents) == 1 and idents[0] in _ARTICLES):
            out.append((False, "".join(t for _, t in toks[i:lo])))
            out.append((True, _math_tokens(run)))
            tail = hi
        if cut is not None and hi <= cut:  # what follows an unmatched "(" is read again: "= -w (w(i,j) = ..."
            out.append((False, "".join(t for _, t in toks[tail : cut + 1])))
            i = cut + 1
            continue
        out.append((False, "".join(t for _, t in toks[tail:j])))
        i = j
    return [(m, x) for m, x in out if x]


def label_tex(label: str) -> str:
    """A claim's label as LaTeX: a range (``(57)-(59)``, ``D1-D3``) with an en dash, its parts as :func:`text_tex`.

    >>> label_tex("D1-D3 (Sec. III)")
    '$\\\\mathbf{D}_{1}$--$\\\\mathbf{D}_{3}$ (Sec. III)'
    """
    return "--".join(text_tex(part) for part in re.split(r"(?<=[)\d])-(?=\(|[A-Z]\d)", label))


def text_tex(text: str) -> str:
    """A title, note or correction as LaTeX: ``$...$`` segments are math, the rest prose.

    Text without ``$`` is the toolkit's plain text: runs of tokens that are mathematics
    (``alpha_1 = alpha_2``, ``R^L R^R``, ``sqrt(3)``) are typeset by :func:`ascii_math`.

    >>> text_tex("the angle $\\\\theta$ of 50% rotations")
    'the angle $\\\\theta$ of 50\\\\% rotations'
    >>> text_tex("with alpha_1 = u + v, a unit")
    'with $\\\\alpha_{1} = u + v$, a unit'
    """
    out, prose = [], ""
    for math, x in [*text_segments(text), (True, "")]:
        if not math:
            prose += x
            continue
        out.append(_prose(prose) + (f"${x}$" if x else ""))
        prose = ""
    return "".join(out)


# ----------------------------------------------------------------------------- displays that fit the page

#: the widest line of a display, in characters of typeset mathematics (about 17 cm at 10 pt)
LINE_WIDTH = 80
HIGHLIGHT = r"\differs"  # \colorbox around an entry that differs from the printed one (defined in document())


def _width(tex: str) -> int:
    r"""A rough printed width of LaTeX math: commands count as one glyph, \frac as its wider part."""
    env = re.compile(
        r"\\begin\{([a-z]*matrix|array|aligned|cases)\}(?:\{[^{}]*\})?((?:(?!\\begin\{).)*?)\\end\{\1\}", re.S
    )
    while m := env.search(tex):  # a matrix is as wide as its widest cells, column by column
        rows = [[_width(c) for c in row.split("&")] for row in re.split(r"\\\\(?:\[[^]]*\])?", m.group(2))]
        cols = [max((r[k] for r in rows if k < len(r)), default=0) + 2 for k in range(max(map(len, rows)))]
        tex = tex[: m.start()] + "x" * sum(cols) + tex[m.end() :]
    s = re.sub(r"\\(left|right|big|Big|bigg|Bigg)[lr]?(?![A-Za-z])", "", tex)
    s = re.sub(r"\\(mathbf|operatorname|displaystyle|mathrm|text)(?![A-Za-z])", "", s)
    while True:
        m = re.search(r"\\frac\{", s)
        if not m:
            break
        num, k = _group_at(s, m.end() - 1)
        den, k2 = _group_at(s, k)
        s = s[: m.start()] + ("x" * max(_width(num), _width(den))) + s[k2:]
    s = re.sub(r"[_^]\{([^{}]*)\}", lambda m: "x" * ((len(m.group(1)) + 1) // 2), s)
    s = re.sub(r"\\(sin|cos|tan|log|exp|det|arctan|arccos|operatorname\{\w+\})", lambda m: "xxxx", s)
    s = re.sub(r"\\[A-Za-z]+", "x", s)
    s = re.sub(r"\s*[-+=]\s*", "xx", s)  # binary operators and relations carry space on both sides
    return len(s.replace("{", "").replace("}", "").replace(" ", "").replace("&", ""))


def _group_at(s: str, k: int) -> tuple[str, int]:
    """The braced group starting at s[k] == '{': (its content, the index after it)."""
    depth = 0
    for j in range(k, len(s)):
        depth += {"{": 1, "}": -1}.get(s[j], 0)
        if depth == 0:
            return s[k + 1 : j], j + 1
    return s[k + 1 :], len(s)


_PIECES_CACHE: dict[tuple[Any, int], list[str]] = {}


def _pieces(e: Any, width: int) -> list[str]:
    """LaTeX of a scalar in pieces that may be set on separate lines (sums split between terms); cached,
    as printed and derived forms share their long entries."""
    try:
        hit = _PIECES_CACHE.get((e, width))
    except TypeError:  # unhashable: not cached
        return _pieces_of(e, width)
    if hit is None:
        if len(_PIECES_CACHE) > 50_000:
            _PIECES_CACHE.clear()
        hit = _PIECES_CACHE[(e, width)] = _pieces_of(e, width)
    return list(hit)


def _pieces_of(e: Any, width: int) -> list[str]:
    tex = _tex(e)
    if _width(tex) <= width or not isinstance(e, sp.Basic):
        return [tex]
    if e.is_Add:
        out: list[str] = []
        for k, term in enumerate(e.as_ordered_terms()):
            neg = term.could_extract_minus_sign()
            sub = _pieces(-term if neg else term, width - 4)
            sign = "-" if neg else ("+" if k else "")
            out.append(f"{sign} {sub[0]}".strip())
            out.extend(sub[1:])
        return out
    num, den = sp.fraction(sp.together(e)) if not e.is_Add else (e, sp.Integer(1))
    if den != 1 and _width(_tex(den)) < width // 2:
        inner = _pieces(sp.expand(num) if not num.is_Add else num, width - 8)
        if len(inner) > 1:
            return [rf"\frac{{1}}{{{_tex(den)}}} \Bigl( {inner[0]}"] + inner[1:-1] + [inner[-1] + r" \Bigr)"]
    if e.is_Mul:
        coeff, rest = e.as_coeff_Mul()
        out = [_tex(coeff) if coeff not in (1, -1) else ("-" if coeff == -1 else "")]
        for f in sp.Mul.make_args(rest):
            base = f.base if f.is_Pow and f.exp.is_Integer and f.exp > 0 else f
            exp = f"^{{{f.exp}}}" if base is not f else ""
            if base.is_Add:
                inner = _pieces(base, width - 8)
                inner[0] = r"\Bigl(" + inner[0]
                inner[-1] += r"\Bigr)" + exp
                out.extend(inner)
            else:
                out.append(_tex(f))
        return [p for p in out if p] or [tex]
    return [tex]


def _lines(pieces: Sequence[str], width: int) -> list[str]:
    """Pack pieces greedily into lines no wider than width (a piece wider than that gets its own line)."""
    lines: list[str] = []
    for p in pieces:
        if lines and _width(lines[-1]) + _width(p) + 1 <= width:
            lines[-1] += " " + p
        else:
            lines.append(p)
    return lines


def _mark(tex: str, on: bool) -> str:
    return f"{HIGHLIGHT}{{{tex}}}" if on else tex


def _matrix_rows(m: sp.MatrixBase, marks: set[tuple[int, int]]) -> str:
    rows = [" & ".join(_mark(_tex(m[i, j]), (i, j) in marks) for j in range(m.cols)) for i in range(m.rows)]
    return r"\begin{pmatrix}" + r" \\ ".join(rows) + r"\end{pmatrix}"


def _matrix_fits(m: sp.MatrixBase, width: int) -> bool:
    cols = [max(_width(_tex(m[i, j])) for i in range(m.rows)) + 2 for j in range(m.cols)]
    return sum(cols) <= width


def display_rows(obj: Any, marks: Any = None, width: int = LINE_WIDTH) -> list[tuple[str | None, list[str]]]:
    """An object as rows (left label, lines) of an ``align*``: a matrix whole when it fits the line, else an
    isoclinic one by its four coefficients, else entry by entry (zeros left out) with long entries broken between
    terms, and beyond :data:`MATRIX_BUDGET` abridged (:func:`_abridged`); tuples and dicts by member.  A row whose
    label is None is a sentence set between displays.

    ``marks``: what differs from the printed form, of the object's shape (a set of (i, j) for a matrix,
    a list for a list, True for a scalar); those entries are highlighted.
    """
    members = _members(obj, marks)
    if members and all(isinstance(v, sp.MatrixBase) and _matrix_fits(v, width // 2) for _, v, _ in members):
        cells = [
            (f"{name}\\colon\\ " if name else "") + _matrix_rows(v, mk if isinstance(mk, set) else set())
            for name, v, mk in members
        ]
        return [("", [r"\quad ".join(c)]) for c in _chunks(cells, width)]
    if isinstance(obj, dict):
        out: list[tuple[str | None, list[str]]] = []
        for k, v in obj.items():
            name = ascii_math(k) if isinstance(k, str) else derived_latex(k)
            sub = display_rows(v, marks.get(k) if isinstance(marks, dict) else None, width - 10)
            out.extend((lab if lab is None else rf"{name},\ {lab}" if lab else name, ls) for lab, ls in sub)
        return out
    if isinstance(obj, (list, tuple)) and any(isinstance(x, (sp.MatrixBase, list, tuple, dict)) for x in obj):
        out = []
        for k, v in enumerate(obj):
            sub = display_rows(v, marks[k] if isinstance(marks, list) and k < len(marks) else None, width - 10)
            out.extend((lab if lab is None else f"[{k + 1}]" + (rf"\ {lab}" if lab else ""), ls) for lab, ls in sub)
        return out
    if isinstance(obj, (list, tuple)):
        items = [
            _mark(_tex(sp.sympify(x, strict=True)), isinstance(marks, list) and k < len(marks) and bool(marks[k]))
            for k, x in enumerate(obj)
        ]
        whole = r"\left(" + ", ".join(items) + r"\right)"
        if _width(whole) <= width:
            return [("", [whole])]
        out = []
        for k, x in enumerate(obj):
            on = isinstance(marks, list) and k < len(marks) and bool(marks[k])
            ls = _lines(_pieces(sp.sympify(x, strict=True), width - 12), width - 12)
            out.append((_mark(f"[{k + 1}]", on), ls))
        return out
    if isinstance(obj, sp.MatrixBase):
        mk = marks if isinstance(marks, set) else set()
        if _matrix_fits(obj, width):
            return [("", [_matrix_rows(obj, mk) if mk else matrix_latex(obj, factor_out=True)])]
        iso = _isoclinic(obj, mk, width)
        if iso is not None:
            return iso
        out = []
        skipped = 0
        for i in range(obj.rows):
            row = [_mark(_tex(obj[i, j]), (i, j) in mk) for j in range(obj.cols)]
            whole = r"\left(" + r",\ \ ".join(row) + r"\right)"
            if _width(whole) <= width - 14:
                out.append((rf"\text{{row {i + 1}}}", [whole]))
                continue
            for j in range(obj.cols):
                if obj[i, j] == 0 and (i, j) not in mk:
                    skipped += 1
                    continue
                ls = _lines(_pieces(obj[i, j], width - 12), width - 12)
                out.append((_mark(f"({i + 1},{j + 1})", (i, j) in mk), ls))
        if all(len(ls) == 1 and _width(ls[0]) <= width // 2 - 12 for _, ls in out):  # two entries a line
            out = [
                (a[0], a[1] if b is None else [f"{a[1][0]} &\\qquad {b[0]}\\colon\\ & {b[1][0]}"])
                for a, b in zip(out[::2], out[1::2] + [None] * (len(out) % 2))
            ]
        zeros = skipped
        if zeros:
            out.append(("", [rf"\text{{the other {zeros} entries of the ${obj.rows}\times{obj.cols}$ matrix are }} 0"]))
        if sum(len(x) for _, ls in out for x in ls) > MATRIX_BUDGET:
            return _abridged(obj, mk, width)
        return out
    if isinstance(obj, sp.Basic):
        ls = _lines(_pieces(obj, width), width)
        if marks is True:
            ls = [_mark(x, True) for x in ls]
        return [("", ls)]
    return [("", [derived_latex(obj)])]


#: the most LaTeX (characters) one matrix may take when listed entry by entry; a longer one is abridged
MATRIX_BUDGET = 2400


def _entry_rows(
    m: sp.MatrixBase, mk: set[tuple[int, int]], width: int, cells: Sequence[tuple[int, int]]
) -> list[tuple[str | None, list[str]]]:
    return [
        (_mark(f"({i + 1},{j + 1})", (i, j) in mk), _lines(_pieces(m[i, j], width - 12), width - 12)) for i, j in cells
    ]


def _size(rows: Sequence[tuple[Any, list[str]]]) -> int:
    return sum(len(x) for _, ls in rows for x in ls)


def _isoclinic(m: sp.MatrixBase, mk: set[tuple[int, int]], width: int) -> list[tuple[str | None, list[str]]] | None:
    """A left- or right-isoclinic 4x4 matrix by its four coefficients, as (7), (8) write it; None for another."""
    if m.shape != (4, 4) or mk or all(e.is_number for e in m):
        return None
    for letter, basis, side in (("A", _A, "left"), ("B", _B, "right")):
        q = coefficients_in_basis(m, (_I4, *basis))
        if q is None:
            continue
        units_tex = [_tex(unit("I" if k == 0 else f"{letter}{k}")) for k in range(4)]
        rows: list[tuple[str | None, list[str]]] = [
            (u, _lines(_pieces(c, width - 12), width - 12)) for u, c in zip(units_tex, q)
        ]
        what = f"The {side}-isoclinic matrix with these coefficients of ${', '.join(units_tex)}$:"
        return [(None, [what]), *rows]
    return None


def _abridged(m: sp.MatrixBase, mk: set[tuple[int, int]], width: int) -> list[tuple[str | None, list[str]]]:
    """A matrix too long to list in full, in the structure it has: a dual matrix as its real and dual parts
    (each entry by entry) when those fit the budget; else, for an erratum, the entries that differ, and for a
    claim that holds, its first entries, with the rest said in words (a row labelled None is prose)."""
    cells = [(i, j) for i in range(m.rows) for j in range(m.cols) if m[i, j] != 0 or (i, j) in mk]
    rows: list[tuple[str | None, list[str]]] = []
    eps = next((s for s in sorted(m.free_symbols, key=str) if s.name == "varepsilon"), None)
    if eps is not None and not mk:
        parts = [m.applyfunc(lambda e, k=k: sp.expand(e).coeff(eps, k)) for k in (0, 1)]
        if sp.expand(parts[0] + eps * parts[1] - m) == sp.zeros(*m.shape):
            rows = []
            for name, part in zip((r"\text{real part}", r"\text{dual part}"), parts):
                if _matrix_fits(part, width - 16):
                    rows.append((name, [matrix_latex(part, factor_out=True)]))
                    continue
                nz = [(i, j) for i in range(m.rows) for j in range(m.cols) if part[i, j] != 0]
                rows.extend((rf"{name},\ {lab}", ls) for lab, ls in _entry_rows(part, set(), width - 10, nz))
            if _size(rows) <= MATRIX_BUDGET:
                return [(None, [r"The matrix as real part $+\ \varepsilon\,\cdot$ dual part:"]), *rows]
    shown: list[tuple[int, int]] = []
    rows = []
    for ij in sorted(cells, key=lambda ij: (ij not in mk, ij)):
        if mk and ij not in mk:
            break
        row = _entry_rows(m, mk, width, [ij])
        if _size(rows) + _size(row) > MATRIX_BUDGET and (shown or not mk):
            break
        rows.extend(row)
        shown.append(ij)
    rest = [ij for ij in cells if ij not in shown]
    zeros = m.rows * m.cols - len(cells)
    if not rest:
        return rows
    words = f"Of this ${m.rows}\\times{m.cols}$ matrix, " + (f"{zeros} entries are $0$ and " if zeros else "")
    words += f"the {len(rest)} entries not shown " if shown else f"the {len(rest)} nonzero entries "
    if mk:
        words += "are the same in the printed and the derived form"
    else:
        words += _describe([m[ij] for ij in rest])
    return [*rows, (None, [words + " (report.json holds every entry)."])]


def _describe(exprs: Sequence[Any]) -> str:
    """A few words on a list of long expressions: what they are, in which symbols, how many terms."""
    symbols = sorted(set().union(*(e.free_symbols for e in exprs)), key=str)
    groups: dict[str, list[Any]] = {}
    for s in symbols:
        groups.setdefault(s.name.split("_")[0] if "_" in s.name else s.name, []).append(s)
    names = ", ".join(
        f"${_tex(g[0])}, \\dots, {_tex(g[-1])}$" if len(g) > 2 else ", ".join(f"${_tex(x)}$" for x in g)
        for g in groups.values()
    )
    terms = [len(sp.Add.make_args(sp.expand(e))) for e in exprs]
    count = f"{min(terms)}" if min(terms) == max(terms) else f"{min(terms)} to {max(terms)}"
    try:
        degrees = {sp.Poly(e, *symbols).total_degree() for e in exprs}
    except (sp.PolynomialError, sp.GeneratorsNeeded):
        degrees = set()
    what = (
        f"are polynomials of degree {max(degrees)}"
        if degrees and len(degrees) == 1
        else f"are polynomials of degree up to {max(degrees)}"
        if degrees
        else "are expressions"
    )
    return f"{what} in {names}, of {count} terms each when expanded"


def _members(obj: Any, marks: Any) -> list[tuple[str, Any, Any]] | None:
    """(name, value, marks) of the members of a dict or of a list of matrices, else None."""
    if isinstance(obj, dict):
        mk = marks if isinstance(marks, dict) else {}
        return [(ascii_math(k) if isinstance(k, str) else derived_latex(k), v, mk.get(k)) for k, v in obj.items()]
    if isinstance(obj, (list, tuple)) and obj and all(isinstance(v, sp.MatrixBase) for v in obj):
        per = marks if isinstance(marks, list) else [None] * len(obj)
        return [(f"[{k + 1}]", v, per[k]) for k, v in enumerate(obj)]
    return None


def _chunks(cells: list[str], width: int) -> list[list[str]]:
    """Cells side by side, as many on a line as fit."""
    lines: list[list[str]] = []
    for c in cells:
        if lines and sum(_width(x) + 4 for x in lines[-1]) + _width(c) <= width:
            lines[-1].append(c)
        else:
            lines.append([c])
    return lines


def display(obj: Any, marks: Any = None) -> str:
    """A displayed object (see :func:`display_rows`) as an ``align*`` environment that fits the line."""
    rows = display_rows(obj, marks)
    out, body = "", []
    for label, ls in [*rows, (None, [])]:
        if label is not None:
            lab = rf"{label}\colon\ " if label else ""
            body.append(f"{lab}&{ls[0]}" + "".join(rf" \\ &\quad {x}" for x in ls[1:]))
            continue
        if body:
            out += "\\begin{align*}\n" + " \\\\\n".join(body) + "\n\\end{align*}\n"
            body = []
        out += "".join(f"{x}\n" for x in ls)
    return out


def _same(a: Any, b: Any) -> bool:
    """Exact equality of two scalars: the expanded, cancelled difference is zero."""
    try:
        d = sp.sympify(a, strict=True) - sp.sympify(b, strict=True)
    except (sp.SympifyError, TypeError):
        return a == b
    return sp.expand(d) == 0 or sp.cancel(sp.expand(d)) == 0


def differing(printed: Any, derived: Any) -> Any:
    """Where printed and derived differ, shaped like derived (None when their shapes do not match).

    >>> differing(sp.Matrix([[1, 2], [3, 4]]), sp.Matrix([[1, 2], [3, 5]]))
    {(1, 1)}
    >>> differing([1, sp.sqrt(2)], [1, 2 / sp.sqrt(2)])
    [False, False]
    """
    if isinstance(derived, sp.MatrixBase) and isinstance(printed, sp.MatrixBase):
        if derived.shape != printed.shape:
            return None
        return {
            (i, j) for i in range(derived.rows) for j in range(derived.cols) if not _same(printed[i, j], derived[i, j])
        }
    if isinstance(derived, (list, tuple)) and isinstance(printed, (list, tuple)) and len(derived) == len(printed):
        return [differing(p, d) for p, d in zip(printed, derived)]
    if isinstance(derived, dict) and isinstance(printed, dict) and set(derived) == set(printed):
        return {k: differing(printed[k], derived[k]) for k in derived}
    if isinstance(derived, (sp.MatrixBase, list, tuple, dict)) or isinstance(
        printed, (sp.MatrixBase, list, tuple, dict)
    ):
        return None
    return not _same(printed, derived)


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
    "unread": r"\textbf{unread}",
    "failed": r"\textbf{FAILED}",
}


def _header(title: str) -> str:
    return f"% {title}\n% generated by build_paper_tables.py from the proved claims; do not edit\n"


def _by_id(records: Iterable[Any]) -> dict[str, Any]:
    return {r.id: r for r in records}


def _coefficients(m: Any, basis: Sequence[Any]) -> tuple[Any, ...]:
    """The coefficients of a derived matrix in a quaternion basis (a derived isoclinic factor always has them)."""
    c = coefficients_in_basis(m, basis)
    if c is None:
        raise ValueError(f"not a combination of the basis: {m}")
    return c


def _table_rows(recs: dict[str, Any], table: str, letter_pair: tuple[str, str], names: Sequence[str]) -> str:
    rows = []
    for name in names:
        t = recs[f"{table} {name} transformation"]
        left = recs[f"{table} {name} left"]
        right = recs[f"{table} {name} right"]
        lq = _coefficients(left.derived, (_I4, *_A))
        rq = _coefficients(right.derived, (_I4, *_B))
        sym_name = name.replace("_", "_{", 1) + "}"
        arg = r"(\phi)" if table == "Table I" else r"\left(\frac{d}{\delta}\right)"
        cell = matrix_latex(t.derived)
        if t.status == "erratum":
            cell = _matrix_rows(t.derived, differing(t.printed, t.derived) or set())
        row_claims = (t, left, right, recs[f"{table} {name} double quaternion"])
        rows.append(
            "".join(_place_mark(r) for r in row_claims)
            + rf"$\mathbf{{{sym_name[0]}}}{sym_name[1:]}{arg}$"
            + (r"$\big|_{\delta\to\infty}$" if table == "Table II" else "")
            + f" & ${cell}$"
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
    errata = [r for r in recs.values() if r.label == table and r.status == "erratum"]
    cells = "; ".join(text_tex(r.title.removeprefix(f"{table}, ")) for r in errata)
    erratum_note = (
        f" Erratum cells (the highlighted entries differ from the printed table; see the errata): {cells}."
        if errata
        else " No cell is an erratum."
    )
    return (
        _header(f"{table}, as derived")
        + "\\begin{table}[p]\n\\centering\n"
        + f"\\caption{{{caption}.{erratum_note}}}\n"
        + "\\resizebox{\\linewidth}{!}{%\n\\begin{tabular}{lcccc}\n\\toprule\n"
        + f" & {first} & Left-isoclinic & Right-isoclinic & Double quaternion \\\\\n\\midrule\n"
        + _table_rows(recs, table, ("A", "B"), names)
        + "\n\\bottomrule\n\\end{tabular}}\n"
        + "\\par\\smallskip\\footnotesize Every cell is derived exactly from the definitions. "
        + ("$t = \\tan(\\phi/2)$." if table == "Table I" else "Entries to first order in $d/\\delta$.")
        + "\n\\end{table}\n"
    )


def _product_table(rec: Any, names: Sequence[str], caption: str) -> str:
    bold = {n: _tex(unit(n)) for n in names}
    lines = [" & " + " & ".join(f"${bold[n]}$" for n in names) + r" \\", r"\midrule"]
    for a in names:
        cells = [f"${unit_name(rec.derived[a + b])}$" for b in names]
        lines.append(f"${bold[a]}$ & " + " & ".join(cells) + r" \\")
    return (
        _header(caption)
        + _place_mark(rec)
        + "\\begin{table}[ht]\n\\centering\n"
        + f"\\caption{{{caption}: {label_tex(rec.label)}, "
        + ("every cell verified" if rec.status == "verified" else f"status {rec.status}")
        + "}\n"
        + "\\begin{tabular}{c|"
        + "c" * len(names)
        + "}\n\\toprule\n"
        + "\n".join(lines)
        + "\n\\bottomrule\n\\end{tabular}\n"
        + (
            f"\\par\\smallskip\\footnotesize {text_tex(rec.note)} \\emph{{({escape(rec.method)})}}\n"
            if rec.note
            else ""
        )
        + "\\end{table}\n"
    )


def _k_basis(recs: dict[str, Any]) -> str:
    lines = []
    for k in range(1, 5):
        rec = recs[f"K{k}"]
        coeffs = _coefficients(rec.derived, (_I4, *_A))
        terms = []
        for c, name in zip(coeffs, ("I", "A1", "A2", "A3")):
            terms.append(rf"\left({_tex(c)}\right) {_tex(unit(name))}")
        lines.append(rf"{_tex(unit(f'K{k}'))} &= " + r" \\ &\quad + ".join(terms))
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
    signs = ("", "-", "")  # D1 = A1 B1^-1, D2 = -A2 B2^-1, D3 = A3 B3^-1
    dl = [
        rf"{_tex(unit(f'D{i}'))} &= {signs[i - 1]}{_tex(unit(f'A{i}'))}{_tex(unit(f'B{i}'))}^{{-1}} = "
        + matrix_latex(d[i - 1])
        for i in (1, 2, 3)
    ]
    el = []
    for k in range(4):
        rec = recs[f"({19 + k})"]
        el.append(rf"{_tex(unit(f'E{k + 1}'))} &= {matrix_latex(rec.derived)}")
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


def paper_display(printed_latex: str | None) -> str | None:
    """The paper's own display, made typesettable: equation tag and stray punctuation removed."""
    if not printed_latex or "\n" in printed_latex.strip() or "\t" in printed_latex:
        return None
    s = re.sub(r"\\quad \(\d+\)", "", printed_latex).strip().strip("$").strip()
    s = s.replace(r"\Big _", r"\Big|_").replace(r"\Bigg|_", r"\Big|_")
    if "aligned" not in s:
        s = s.rstrip(".,")
    return s


def _marks(rec: Any) -> Any:
    """For an erratum, where the printed form differs from the derived one (None when not comparable); two
    matrices of different shapes but as many entries (a layout the extraction lost, as in (61)) are compared as
    multisets: the derived entries that no printed entry equals."""
    if rec.status != "erratum" or rec.printed is None or rec.derived is None:
        return None
    multi = _multiset_marks(rec.printed, rec.derived)
    return multi[1] if multi else differing(rec.printed, rec.derived)


def _printed_marks(rec: Any, marks: Any) -> Any:
    """The marks of the printed side: the derived side's, except for matrices compared as multisets."""
    if rec.status != "erratum" or rec.printed is None or rec.derived is None:
        return marks
    multi = _multiset_marks(rec.printed, rec.derived)
    return multi[0] if multi else marks


def _multiset_marks(printed: Any, derived: Any) -> tuple[set[tuple[int, int]], set[tuple[int, int]]] | None:
    """(printed entries matched by no derived entry, derived entries matched by no printed one), matched one
    to one in reading order; None unless both are matrices of different shapes with as many entries."""
    if not (isinstance(printed, sp.MatrixBase) and isinstance(derived, sp.MatrixBase)):
        return None
    if printed.shape == derived.shape or len(printed) != len(derived):
        return None
    free = [(i, j) for i in range(printed.rows) for j in range(printed.cols)]
    lonely: set[tuple[int, int]] = set()
    for i in range(derived.rows):
        for j in range(derived.cols):
            hit = next((ij for ij in free if _same(printed[ij], derived[i, j])), None)
            if hit is None:
                lonely.add((i, j))
            else:
                free.remove(hit)
    return set(free), lonely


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


def _decimals_block(rec: Any) -> str | None:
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


def _printed_block(rec: Any, marks: Any) -> str:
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


def _side_by_side(rec: Any, marks: Any) -> str | None:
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


def _where_words(where: Sequence[int]) -> str:
    """A place in a derived object (0-based, as the records hold it) in the paper's 1-based words."""
    w = [k + 1 for k in where]
    if len(w) == 3:
        return f"member {w[0]}, entry $({w[1]},{w[2]})$"
    if len(w) == 2:
        return f"entry $({w[0]},{w[1]})$"
    return f"component {w[0]}" if w else ""


_WHERE = re.compile(r" at (None|\((?:\d+, )*\d+,?\)|\d+)(?=[:,]|$)")


def finding_tex(residual: str) -> str:
    """A record's finding (``differs at (0, 3): -d*x``) as LaTeX: places in 1-based words (``at entry (1,4)``, none
    for a scalar), the expression after ``differs at ...:`` as mathematics, the rest as :func:`text_tex`.

    >>> finding_tex("differs at (0, 3): -d*x")
    'differs at entry $(1,4)$: $-d\\\\, x$'
    >>> finding_tex("differs at None: -79/delta**2")
    'differs: $-79/\\\\delta^{2}$'
    """

    def words(m: re.Match[str]) -> str:
        if m.group(1) == "None":
            return ""
        return " at " + _where_words([int(k) for k in re.findall(r"\d+", m.group(1))])

    head, sep, expr = residual.partition(": ")
    if head.startswith("differs at ") and sep and "\n" not in expr and "$" not in expr:
        return _WHERE.sub(words, head) + ": $" + ascii_math(expr) + "$"
    return text_tex(_WHERE.sub(lambda m: words(m).replace("$", ""), residual))


def _counterexample(rec: Any) -> str:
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


#: a heading is kept with what follows it: a new page when fewer than n lines are left (defined in document())
_NEEDLINES = (
    "\\makeatletter\n\\newcommand{\\needlines}[1]{\\par\\penalty-100\\begingroup\\dimen@=#1\\baselineskip"
    "\\dimen@ii=\\pagegoal\\advance\\dimen@ii-\\pagetotal\\ifdim\\dimen@>\\dimen@ii\\break\\fi\\endgroup}\n"
    "\\makeatother\n"
)


def _heading(command: str, title: str, lines: int = 10) -> str:
    """A sectioning command that is not left at the foot of a page."""
    return f"\\needlines{{{lines}}}\\{command}*{{{title}}}\n"


def _claim_block(rec: Any, keep: bool = True) -> str:
    """A claim's entry; ``keep``: the conditional page break before it (not after a heading)."""
    return (_KEEP_TOGETHER if keep else "") + memoized(rec, "claim_block", __name__, lambda: _claim_body(rec))


def _claim_body(rec: Any) -> str:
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


#: claims typeset as tables of their own (Tables I, II by label, the product tables by id), not among the equations
_IN_TABLES = ("Table I", "Table II", "(12)", "(13)", "(17)", "E table")


def _places(records: Sequence[Any]) -> list[int | None]:
    """The equation number under which each claim is typeset: its own; for "(7)-(8) bases" and the like the
    first number of its label; for an unnumbered claim ("Sec. II properties") that of the claim before it."""
    out: list[int | None] = []
    last = None
    for r in records:
        n = _eq_number(r.label)
        if n is None and (m := re.match(r"\((\d+)\)", r.label)):
            n = int(m.group(1))
        tabled = r.label in _IN_TABLES or r.id in _IN_TABLES
        if n is None and not tabled:
            n = last
        out.append(None if tabled else n)
        last = n if n is not None else last
    return out


_TABLE_FRAGMENTS = {
    "Table I": "table_I.tex",
    "Table II": "table_II.tex",
    "(12)": "product_table_12.tex",
    "(13)": "product_table_13.tex",
    "(17)": "product_table_17.tex",
    "E table": "e_basis_table.tex",
}


def placements(records: Sequence[Any]) -> dict[str, str]:
    """Where each claim is typeset: the one fragment that holds its block (claim id -> file name).

    A claim of Table I or II is a cell of its table, a product table is its own fragment, every other claim
    is in the group of equations its label names (an unnumbered one beside the claim before it, see
    :func:`_places`).  ``errata.tex`` repeats the errata as a list; it is not a place.
    """
    starts = sorted(a for a, _ in _GROUPS.values())
    out: dict[str, str] = {}
    for r, n in zip(records, _places(records)):
        table = _TABLE_FRAGMENTS.get(r.label) or _TABLE_FRAGMENTS.get(r.id)
        if table:
            out[r.id] = table
            continue
        lo = max(a for a in starts if a <= n) if n is not None and n >= starts[0] else None
        out[r.id] = next(name for name, (a, _) in _GROUPS.items() if a == lo) if lo is not None else ""
    return out


def _place_mark(rec: Any) -> str:
    """The comment that marks where a claim is typeset (tested: once per claim in the whole document)."""
    return f"% claim: {rec.id}\n"


def _group(records: Sequence[Any], lo: int, hi: int) -> str:
    where = placements(records)
    name = next(n for n, (a, _) in _GROUPS.items() if a == lo)
    chosen = [r for r in records if where[r.id] == name]
    body = "\n".join(_place_mark(r) + _claim_block(r, keep=k > 0) for k, r in enumerate(chosen))
    return (
        _header(f"Equations ({lo})-({hi}), as derived")
        + _heading("subsection", f"Equations ({lo})--({hi})")
        + f"\\begin{{description}}\n{body}\n\\end{{description}}\n"
    )


def _erratum_item(r: Any) -> str:
    """An erratum's entry in errata.tex."""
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


def _errata(records: Sequence[Any]) -> str:
    items = []
    for r in records:
        if r.status != "erratum":
            continue
        items.append(memoized(r, "erratum_item", __name__, functools.partial(_erratum_item, r)))
    if not items:  # an empty description environment is a LaTeX error ("perhaps a missing \item")
        unread = sum(1 for r in records if r.status in ("unread", "failed"))
        rest = (
            f" {unread} claim{' was' if unread == 1 else 's were'} not read or not decided (see their entries)."
            if unread
            else ""
        )
        return (
            _header("Errata: printed beside derived")
            + "\\section*{Errata}\nNone: every printed form that was compared is as derived."
            + rest
            + " The derivation decides.\n"
        )
    return (
        _header("Errata: printed beside derived")
        + _heading("section", "Errata")
        + "Each entry: the correction, the printed form (as transcribed from the paper and read) "
        "and the derived form; $\\differs{\\text{highlighted}}$ entries are those where the two differ. "
        "The derivation decides.\n\\begin{description}\n" + "\n".join(items) + "\n\\end{description}\n"
    )


#: the claims each table fragment is typeset from (by id prefix or id)
_TABLE_CLAIMS = {
    "table_I.tex": ("Table I ",),
    "table_II.tex": ("Table II ",),
    "product_table_12.tex": ("(12)",),
    "product_table_13.tex": ("(13)",),
    "product_table_17.tex": ("(17)",),
    "e_basis_table.tex": ("E table",),
    "k_basis_23.tex": ("K1", "K2", "K3", "K4"),
    "d_e_matrices.tex": ("D_i", "(19)", "(20)", "(21)", "(22)"),
}


def _tables(recs: dict[str, Any], name: str) -> str:
    """The fragment of a table: Tables I, II, the product tables, the K_i, the D_i and E_i.  A table whose claims
    were not all read from the manuscript (unread, failed) is not typeset: a line says which claims are missing."""
    wanted = [r for cid, r in recs.items() if any(cid == k or cid.startswith(k) for k in _TABLE_CLAIMS[name])]
    missing = [r for r in wanted if r.derived is None or r.status in ("unread", "failed")]
    if missing or not wanted:
        what = ", ".join(escape(r.id) for r in missing) or "its claims"
        return (
            _header(f"{name}: not typeset")
            + f"\\paragraph{{{escape(name[:-4])}.}} Not typeset: {what} "
            + ("was" if len(missing) == 1 else "were")
            + " not read from the manuscript (see their entries).\n"
        )
    if name == "table_I.tex":
        return _table(
            recs,
            "Table I",
            "3D rotations in homogeneous coordinates interpreted as 4D rotations and their factorizations into "
            "left- and right-isoclinic rotations ($t = \\tan(\\phi/2)$), as derived",
            ("R_x", "R_y", "R_z"),
        )
    if name == "table_II.tex":
        return _table(
            recs,
            "Table II",
            "Infinitesimal 3D translations in homogeneous coordinates approximated by 4D rotations and their "
            "factorizations into left- and right-isoclinic rotations, as derived",
            ("T_x", "T_y", "T_z"),
        )
    if name == "product_table_12.tex":
        return _product_table(recs["(12)"], ("I", "A1", "A2", "A3"), "Products of $\\mathbf{I}, \\mathbf{A}_i$")
    if name == "product_table_13.tex":
        return _product_table(recs["(13)"], ("I", "B1", "B2", "B3"), "Products of $\\mathbf{I}, \\mathbf{B}_i$")
    if name == "product_table_17.tex":
        return _product_table(recs["(17)"], ("I", "D1", "D2", "D3"), "Products of $\\mathbf{I}, \\mathbf{D}_i$")
    if name == "e_basis_table.tex":
        return _product_table(recs["E table"], ("E1", "E2", "E3", "E4"), "Products of the $\\mathbf{E}_i$")
    if name == "k_basis_23.tex":
        return _k_basis(recs)
    return _d_e(recs)


def fragment(records: Sequence[Any], name: str) -> str:
    """One .tex fragment (a name of :data:`FRAGMENT_ORDER`) from the proved records."""
    if name not in FRAGMENT_ORDER:
        raise ValueError(f"unknown fragment {name!r}; expected one of {', '.join(FRAGMENT_ORDER)}")
    if name in _GROUPS:
        return _group(records, *_GROUPS[name])
    if name == "errata.tex":
        return _errata(records)
    return _tables(_by_id(records), name)


def fragments(records: Sequence[Any]) -> dict[str, str]:
    """Every .tex fragment, keyed by file name, from the proved records."""
    return {name: fragment(records, name) for name in FRAGMENT_ORDER}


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
        "\\ifdefined\\pdftrailerid\\pdftrailerid{}\\pdfinfoomitdate=1\\pdfsuppressptexinfo=-1\\fi\n"
        "\\documentclass[10pt]{article}\n"
        "\\usepackage[T1]{fontenc}\n\\usepackage{lmodern}\n"
        "\\usepackage[margin=2cm]{geometry}\n"
        "\\usepackage{amsmath,amssymb,booktabs,graphicx,pdflscape,xcolor}\n"
        "\\newcommand{\\differs}[1]{\\mathpalette\\differsbox{#1}}\n"
        "\\newcommand{\\differsbox}[2]{\\colorbox{yellow!60}{$#1#2$}}\n"
        "\\setcounter{MaxMatrixCols}{20}\n" + _NEEDLINES + "\\clubpenalty=10000\n\\widowpenalty=10000\n"
        "\\allowdisplaybreaks\n"
        f"\\title{{Tables and identities of {_prose(paper)}, re-derived}}\n"
        "\\author{generated by the \\texttt{derivations} toolkit}\n\\date{}\n"
        "\\begin{document}\n\\maketitle\n"
        "Every table and identity below is typeset from its exact derivation (sympy); the status of each claim "
        "(verified, definition, erratum) comes from an exact proof. Each claim shows its note (what was checked, and "
        "what its symbols mean), the printed form and the derived one; long matrices are listed entry by entry, long "
        "sums set over several lines; a matrix too long for that is shown by its structure (an isoclinic matrix by "
        "its coefficients) or by its first entries, the others described in words. Errata are listed at the end "
        "with the entries that differ highlighted.\n\n" + "\n".join(inputs) + "\n\\end{document}\n"
    )


def latex_errors(log: str) -> str:
    """The error lines of a pdflatex log: each line starting with "!" and the lines up to its "l.NN" line."""
    lines = log.splitlines()
    out: list[str] = []
    for k, line in enumerate(lines):
        if line.startswith("!"):
            out.append(line)
            for follow in lines[k + 1 : k + 6]:
                out.append(follow)
                if follow.startswith("l."):
                    break
    return "\n".join(out) or "\n".join(lines[-25:])


def failed_log_path(out: Path) -> Path:
    """Where a failed build's pdflatex log is kept: beside the output folder (which is left as it was).

    >>> failed_log_path(Path("/tmp/build")).as_posix()
    '/tmp/build-pdflatex.log'
    """
    out = out.resolve()
    return out.parent / f"{out.name}-pdflatex.log"


def compile_pdf(
    folder: Path,
    *,
    keep_log: Path | None = None,
    source: str = "paper_tables.tex",
    inputs: Iterable[str] | None = None,
) -> str | None:
    """Compile ``folder/source`` into ``folder/<stem>.pdf`` with pdflatex, in a sandbox: a fresh temporary
    folder holding copies of ``source`` and the ``inputs`` (default: the fragments of
    :data:`FRAGMENT_ORDER` that ``folder`` holds) and nothing else, shell escape off (``-no-shell-escape``),
    reading and writing paranoid (``openin_any=p``, ``openout_any=p``: no absolute paths, no ``..``, no dot
    files) and ``TEXMFOUTPUT`` unset.  Only the PDF is copied out; the sandbox is removed.

    pdflatex runs again only when its log asks to rerun (the document has no cross references, so one run
    gives the final bytes); the PDF is reproducible (no date, no ID: SOURCE_DATE_EPOCH,
    ``\\pdftrailerid{}``, ``\\pdfinfoomitdate``).  Returns a notice when pdflatex is not installed, else None.

    On a LaTeX error raises RuntimeError with the log's error lines; the whole log is copied to ``keep_log``.
    On success a stale ``keep_log`` is removed.
    """
    exe = shutil.which("pdflatex")
    if exe is None:
        return "pdflatex not found: paper_tables.pdf not written (install texlive-latex-base/-recommended)"
    env = {k: v for k, v in os.environ.items() if k not in ("TEXMFOUTPUT", "shell_escape")}
    env.update(
        SOURCE_DATE_EPOCH=os.environ.get("SOURCE_DATE_EPOCH", "0"),
        FORCE_SOURCE_DATE="1",
        openout_any="p",
        openin_any="p",
        shell_escape="f",
    )
    stem = Path(source).stem
    names = [source, *(inputs if inputs is not None else (n for n in FRAGMENT_ORDER if (folder / n).is_file()))]
    with tempfile.TemporaryDirectory(prefix="derivations-pdflatex-") as tmp:
        box = Path(tmp)
        for name in dict.fromkeys(names):
            if Path(name).name != name or name.startswith("."):
                raise ValueError(f"compile_pdf: {name!r} is not a plain file name")
            shutil.copyfile(folder / name, box / name)
        log = box / f"{stem}.log"
        for _ in range(3):
            proc = subprocess.run(
                [exe, "-no-shell-escape", "-interaction=nonstopmode", "-halt-on-error", source],
                cwd=box,
                stdin=subprocess.DEVNULL,
                capture_output=True,
                text=True,
                errors="replace",
                timeout=300,
                env=env,
            )
            if proc.returncode != 0:
                text = log.read_text(errors="replace") if log.is_file() else proc.stdout
                kept = ""
                if keep_log is not None:
                    keep_log.parent.mkdir(parents=True, exist_ok=True)
                    keep_log.write_text(text)
                    kept = f"\nthe full log is kept in {keep_log}"
                raise RuntimeError(f"pdflatex failed on {source}:\n{latex_errors(text)}{kept}")
            if "Rerun to get" not in (log.read_text(errors="replace") if log.is_file() else ""):
                break
        pdf = box / f"{stem}.pdf"
        if not pdf.is_file() or pdf.is_symlink():
            raise RuntimeError(f"pdflatex wrote no {pdf.name} for {source}:\n{latex_errors(proc.stdout)}")
        shutil.copyfile(pdf, folder / pdf.name)
    if keep_log is not None:
        keep_log.unlink(missing_ok=True)
    return None
