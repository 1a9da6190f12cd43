"""sympy expressions as Coq text over R, and the Coq identifiers of the paper's names: the one writer of
Coq text that the certificates use (the statements of :mod:`derivations.proof.coq_terms`, the definitions of
:mod:`derivations.proof.coq_definitions`, the proofs of :mod:`derivations.render.coq`).

>>> x = sp.Symbol("x")
>>> coq_term(x**2 / 3 - 1, {x: "x"}), coq_ident("R_x^L")
('(((x ^ 2) / 3) - 1)', 'R_x_L')
"""

from __future__ import annotations

import re

import sympy as sp

__all__ = ["NoCoqFormError", "coq_ident", "coq_term"]


class NoCoqFormError(ValueError):
    """A term (or a value) that has no Coq form in the certificates: the message says what it is."""


_NAME_CHARS = re.compile(r"[^A-Za-z0-9_]")


def coq_ident(k: str) -> str:
    """The Coq identifier of a name key: ``A_1`` stays, ``R_x^L`` is ``R_x_L``, ``T~_n`` is ``Ttilde_n``.

    >>> coq_ident("R_x^L"), coq_ident("T~_n"), coq_ident("RL")
    ('R_x_L', 'Ttilde_n', 'RL')
    """
    s = k.replace("~", "tilde").replace("^", "_").replace("{", "").replace("}", "").replace(",", "_")
    s = _NAME_CHARS.sub("_", s)
    return s if s[:1].isalpha() else "n_" + s


_RESERVED = {"R", "S", "O", "sin", "cos", "sqrt", "PI", "exp", "ln", "pow", "fun", "forall", "let", "in", "if"}
_RESERVED |= {"then", "else", "match", "end", "Type", "Prop", "Set", "as", "at", "with", "return", "Rsqr", "IZR"}


def _ident(name: str, taken: set[str]) -> str:
    base = name if re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name) and name not in _RESERVED else None
    if base is None:
        base = "v_" + (re.sub(r"[^A-Za-z0-9_]", "_", name) or "x")
    out, k = base, 1
    while out in taken:
        k += 1
        out = f"{base}{k}"
    taken.add(out)
    return out


# --- sympy expressions as Coq text --------------------------------------------------------------------


def coq_term(e: sp.Expr, names: dict[sp.Symbol, str], memo: dict[sp.Expr, str] | None = None) -> str:
    """e as a Coq term over R (compound terms parenthesized); ``names`` maps symbols to Coq text.

    ``memo`` (for one ``names``) keeps the terms already written: a certificate repeats its subterms.

    >>> x = sp.Symbol("x")
    >>> coq_term(x**2 / 3 - 1, {x: "x"})
    '(((x ^ 2) / 3) - 1)'
    """
    e = sp.sympify(e, strict=True)
    if memo is None:
        memo = {}
    hit = memo.get(e)
    if hit is None:
        hit = memo[e] = _coq_term(e, names, memo)
    return hit


def _coq_term(e: sp.Expr, names: dict[sp.Symbol, str], memo: dict[sp.Expr, str]) -> str:
    if e.is_Symbol:
        return names[e]
    if e.is_Integer:
        return str(int(e)) if e >= 0 else f"(- {-int(e)})"
    if e.is_Rational:
        s = f"({abs(e.p)} / {e.q})"
        return s if e.p > 0 else f"(- {s})"
    if e is sp.pi:
        return "PI"
    if e.is_Add:
        terms = e.as_ordered_terms()
        out = coq_term(terms[0], names, memo)
        for t in terms[1:]:
            if t.could_extract_minus_sign():
                out += " - " + coq_term(-t, names, memo)
            else:
                out += " + " + coq_term(t, names, memo)
        return f"({out})"
    if e.is_Mul:
        c, rest = e.as_coeff_Mul()
        if c < 0:
            return f"(- {coq_term(-e, names, memo)})"
        num: list[str] = [] if c.p == 1 else [str(c.p)]
        den: list[str] = [] if c.q == 1 else [str(c.q)]
        for f in sp.Mul.make_args(rest):
            if f.is_Pow and f.exp.is_Integer and f.exp < 0:
                den.append(coq_term(f.base ** (-f.exp), names, memo))
            else:
                num.append(coq_term(f, names, memo))
        top = " * ".join(num) if num else "1"
        if not den:
            return f"({top})" if len(num) > 1 else top
        bottom = " * ".join(den)
        return f"({top} / {bottom if len(den) == 1 else '(' + bottom + ')'})"
    if e.is_Pow:
        b, x = e.args
        if x.is_Integer:
            if x > 0:
                return f"({coq_term(b, names, memo)} ^ {int(x)})"
            return f"(/ {coq_term(b ** (-x), names, memo)})"
        if x == sp.Rational(1, 2):
            return f"(sqrt {coq_term(b, names, memo)})"
        if x.is_Rational and x.q == 2:
            return coq_term(sp.sqrt(b) ** x.p, names, memo)
    if isinstance(e, (sp.sin, sp.cos)):
        return f"({type(e).__name__} {coq_term(e.args[0], names, memo)})"
    raise ValueError(f"no Coq term for {e!r}")
