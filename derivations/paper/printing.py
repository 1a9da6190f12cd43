"""The LaTeX of a term, printed from the term: every output is printed from parsed objects, never copied from the
manuscript."""

from __future__ import annotations

from derivations.core.terms import Term

from .cursor import _walk
from .lexer import _GREEK

__all__ = ["latex"]


_PREC = {"add": 1, "pm": 1, "neg": 1, "div": 2, "mul": 3, "cross": 3, "sum": 3, "fn": 4, "pow": 5, "T": 5, "inv": 5}


def _script(t: Term) -> str:
    s = latex(t)
    return s if len(s) == 1 and s.isalnum() else "{" + s + "}"


def _base_tex(base: str) -> str:
    if base in _GREEK:
        return "\\" + base
    return base


def _name_tex(base: str) -> str:
    if base.startswith("cal"):
        return "\\mathcal{" + base[3:] + "}"
    tildes = len(base) - len(base.rstrip("~"))
    core = base.rstrip("~")
    hat = core.endswith("hat") and len(core) > 3
    if hat:
        core = core[:-3]
    out = "\\mathbf{" + core + "}"
    if hat:
        out = "\\hat{" + out + "}"
    for _ in range(tildes):
        out = "\\tilde{" + out + "}"
    return out


def _sym_tex(base: str) -> str:
    prime = base.endswith("'")
    core = base.rstrip("'")
    for mark, cmd in (("hat", "\\hat"), ("~", "\\tilde"), ("bar", "\\bar")):
        if core.endswith(mark) and len(core) > len(mark):
            return cmd + "{" + _sym_tex(core[: -len(mark)]) + "}" + ("'" if prime else "")
    return _base_tex(core) + ("'" if prime else "")


def latex(t: Term) -> str:
    r"""The LaTeX of a term, printed from the term (never from the text it was read from).

    >>> from derivations.paper.grammar import parse
    >>> latex(parse(r"\frac{1}{\sqrt{t^2 + 1}} (\mathbf{I} + t\mathbf{A}_1) \quad"))
    '\\frac{1}{\\sqrt{t^2 + 1}} (\\mathbf{I} + t \\mathbf{A}_1)'
    >>> latex(parse(r"\mathbf{T}_{\mathbf{x}}(4) \mathbf{R}_y\left(\frac{\pi}{2}\right)"))
    '\\mathbf{T}_x(4) \\mathbf{R}_y\\left(\\frac{\\pi}{2}\\right)'
    """
    op = t.op
    if op == "display":
        return ", ".join(latex(s) for s in t.args)
    if op == "chain":
        out = latex(t.args[0])
        for rel, m in zip(t.value, t.args[1:]):
            out += " " + _rel_tex(rel) + " " + latex(m)
        return out
    if op == "rel":
        return _rel_tex(t)
    if op == "num":
        v = t.value
        if v.is_Integer:
            return str(v)
        for digits in range(1, 13):  # a decimal fraction is printed as the paper prints it: 0.5, 3.5, 0.5204
            if 10**digits % v.q == 0:
                whole, frac = divmod(abs(v.p) * (10**digits // v.q), 10**digits)
                return ("-" if v < 0 else "") + f"{whole}.{str(frac).rjust(digits, '0')}"
        return f"\\frac{{{v.p}}}{{{v.q}}}" if v > 0 else f"-\\frac{{{-v.p}}}{{{v.q}}}"
    if op == "const":
        return "\\pi" if t.value == "pi" else "\\infty"
    if op == "eps":
        return "\\varepsilon"
    if op == "sym":
        out = _sym_tex(t.value)
        if t.args:
            out += "_" + _subs_tex(t.args)
        return out
    if op == "name":
        base, sup = t.value
        out = _name_tex(base)
        if t.args:
            out += "_" + _subs_tex(t.args)
        if sup:
            out += "^" + sup
        return out
    if op == "add":
        out = latex(t.args[0])
        for a in t.args[1:]:
            if a.op == "neg":
                out += " - " + _wrap(a.args[0], 1)
            elif a.op == "pm":
                out += " \\pm " + _wrap(a.args[0], 1)
            else:
                out += " + " + latex(a)
        return out
    if op == "neg":
        return "-" + _wrap(t.args[0], 2)
    if op == "pm":
        return "\\pm " + _wrap(t.args[0], 2)
    if op == "mul":
        if t.value == "cdot":
            return " \\cdot ".join(_wrap(a, 3) for a in t.args)
        out = ""
        for k, a in enumerate(t.args):
            s = _wrap(a, 3)
            applied = k > 0 and t.args[k - 1].op == "name" and a.op in ("paren", "tuple")  # R_x(\phi), F(M)
            out += s if k == 0 or applied else " " + s
        return out
    if op == "cross":
        return _wrap(t.args[0], 3) + " \\times " + _wrap(t.args[1], 4)
    if op == "div":
        if t.value == "frac":
            return "\\frac{" + latex(t.args[0]) + "}{" + latex(t.args[1]) + "}"
        return _wrap(t.args[0], 3) + "/" + _wrap(t.args[1], 3)
    if op == "pow":
        return _wrap(t.args[0], 6) + "^" + _script(t.args[1])
    if op == "T":
        return _wrap(t.args[0], 6) + "^T"
    if op == "inv":
        return _wrap(t.args[0], 6) + "^{-1}"
    if op == "sqrt":
        return "\\sqrt{" + latex(t.args[0]) + "}"
    if op == "fn":
        arg = t.args[0]
        inner = latex(arg)
        if arg.op in ("paren", "tuple"):
            return "\\" + t.value + inner
        return "\\" + t.value + " " + (inner if arg.op in ("sym", "num", "name", "div") else "(" + inner + ")")
    if op == "paren":
        o, c = {"(": ("(", ")"), "[": ("[", "]"), "{": ("{", "}")}[t.value]
        if any(n.op in ("div", "matrix", "sqrt", "bracket", "sum") for n in _walk(t.args[0])):
            o, c = "\\left" + o, "\\right" + c  # sized to what they hold, as the paper's \left( \right)
        return o + latex(t.args[0]) + c
    if op == "tuple":
        return "(" + ", ".join(latex(a) for a in t.args) + ")"
    if op == "matrix":
        rows = [" & ".join(latex(c) for c in r.args) for r in t.args]
        return "\\begin{pmatrix} " + " \\\\ ".join(rows) + " \\end{pmatrix}"
    if op == "bracket":
        return "\\begin{bmatrix} " + " \\\\ ".join(latex(a) for a in t.args) + " \\end{bmatrix}"
    if op == "sum":
        var, lo, hi, body = t.args
        return f"\\sum_{{{latex(var)}={latex(lo)}}}^{_script(hi)} {_wrap(body, 3)}"
    if op == "dots":
        return "\\cdots"
    if op == "at":
        return latex(t.args[0]) + " \\Big|_{" + latex(t.args[1]) + "}"
    if op == "row":
        return " & ".join(latex(c) for c in t.args)
    raise ValueError(f"no LaTeX for a {op}")


def _subs_tex(subs: tuple[Term, ...]) -> str:
    return _subs_tex_spaced(subs).replace(" - ", "-").replace(" + ", "+")


def _subs_tex_spaced(subs: tuple[Term, ...]) -> str:
    if len(subs) == 1:
        s = subs[0]
        if s.op == "name" and not s.args and not s.value[1]:
            return s.value[0] if len(s.value[0]) == 1 else "{" + latex(s) + "}"
        if s.op == "cross":
            return "{" + latex(s.args[0]) + " \\times " + latex(s.args[1]) + "}"
        return _script(s)
    return "{" + ",".join(latex(s) for s in subs) + "}"


def _wrap(t: Term, level: int) -> str:
    s = latex(t)
    prec = _PREC.get(t.op, 9)
    if t.op == "div" and t.value == "frac":
        prec = 9
    if t.op == "num" and t.value < 0:
        prec = 1
    return "(" + s + ")" if prec < level else s


def _rel_tex(rel: Term) -> str:
    v = rel.value
    if v == "=":
        return "="
    if v == "~=":
        return "\\simeq"
    if v == "<=>":
        return "\\iff"
    if v == "||":
        return "\\parallel"
    if v == "->":
        if len(rel.args) == 2:
            above, below = rel.args
            return "\\xrightarrow[" + latex(below) + "]{" + latex(above) + "}"
        return "\\xrightarrow{" + latex(rel.args[0]) + "}"
    if v == "to":
        return latex(rel.args[0]) + " \\rightarrow " + latex(rel.args[1])
    raise ValueError(f"no LaTeX for the relation {v!r}")
