"""Prose with mathematics: titles, notes, corrections and findings as LaTeX.

The toolkit's plain text (``alpha_1 = alpha_2``, ``R^L R^R``, ``sqrt(3)``) is tokenized; runs of tokens that
are mathematics are typeset as math (:func:`ascii_math`), the rest escaped as prose.

>>> text_tex("with alpha_1 = u + v, a unit")
'with $\\\\alpha_{1} = u + v$, a unit'
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from .objects import escape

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
