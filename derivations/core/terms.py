r"""Terms: the paper's formulas as trees over named objects, evaluated exactly.

A :class:`Term` is what the manuscript reader (:mod:`derivations.paper.tex`) makes of a printed formula, and what a
claim builds for its derivation.  The same tree is evaluated here (with sympy, under an :class:`Env` that says
what each named object of the paper stands for), printed back as LaTeX by the reader, and written as a Coq term
by the certificate exporter: one formula, written once, read by all three.

A term is an operation ``op``, its arguments ``args`` (terms) and, for leaves, a ``value``:

========== ================================================================================================
``num``    an exact rational (``0.5`` is 1/2)                      ``const``  ``pi`` or ``oo``
``eps``    the dual unit of Section V                              ``sym``    a scalar: base name, subscripts
``name``   a bold (or calligraphic) object: (base, superscript),   ``fn``     cos, sin, tan, det of one argument
           subscripts in ``args``: A_1, R^L, R_x^L, M~_0^L, F
``add``    a sum                      ``neg``  a negation          ``pm``     a printed +-
``mul``    an ordered product (a name bound to a function applies to the group that follows it)
``div``    a / b                      ``pow``  b^e                 ``sqrt``   the square root
``T``      a transpose                ``inv``  an inverse          ``cross``  a cross product (or 3 x 3)
``paren``  a group (value: ``(``, ``[`` or ``{``)                  ``tuple``  (a, b, c)
``matrix`` rows of cells (each row a ``row`` term)                 ``bracket`` the twofold bracket of (30)
``sum``    sum_{var = lo}^{hi} body                                ``dots``   the ellipsis of M_1 M_2 ... M_n
``at``     x evaluated at a limit (``\Big|_{\delta \to \infty}``)   ``rel``    a relation: =, ~=, <=>, ||, ->
``chain``  members joined by relations                             ``display`` statements
========== ================================================================================================

Each leaf keeps the span of its source text (``span``, excluded from equality), so a claim can say which
token of its display it did not compare, and a finding can point at the manuscript's line and column.

>>> from derivations.core.evaluate import Env, evaluate
>>> a1 = Term.named("A", 1)
>>> evaluate(a1 * a1 * a1 * a1, Env()) == sp.eye(4)
True
>>> key(Term.named("R", sup="L")), key(Term.named("M~", 0, sup="R"))
('R^L', 'M~_0^R')
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from .algebra import L_SYMS, R_SYMS

__all__ = [
    "Term",
    "key",
    "leaves",
    "walk",
    "substitute",
    "UndefinedNameError",
    "EvaluationError",
    "real_symbol",
    "SYMBOLS",
    "symbol_name",
    "LIMITS",
]


class EvaluationError(ValueError):
    """A term that cannot be evaluated: a shape that does not fit, a power that is not an integer, ..."""


class UndefinedNameError(EvaluationError):
    """A term names an object the environment does not define."""


#: Bounds on what is evaluated (the reader has its own on what is read): an exponent, a sum's range, a matrix side.
LIMITS = {"exponent": 64, "sum_terms": 64, "matrix_side": 16}


@dataclass(frozen=True)
class Term:
    """One node of a formula; see the module docstring for the operations."""

    op: str
    args: tuple[Term, ...] = ()
    value: Any = None
    span: tuple[int, int] | None = field(default=None, compare=False, hash=False, repr=False)

    # --- builders (a claim writes its derivation with these) ---------------------------------------------
    @staticmethod
    def num(x: object) -> Term:
        """An exact number.

        >>> Term.num(sp.Rational(1, 2)).value
        1/2
        """
        v = sp.Rational(x) if not isinstance(x, sp.Rational) else x  # type: ignore[arg-type]
        return Term("num", value=v)

    @staticmethod
    def sym(base: str, *subs: object) -> Term:
        """A scalar symbol, e.g. ``Term.sym("l", 0)`` for l_0 or ``Term.sym("n", "x")`` for n_x."""
        return Term("sym", tuple(_sub(s) for s in subs), base)

    @staticmethod
    def named(base: str, *subs: object, sup: str = "") -> Term:
        """A named object, e.g. ``Term.named("A", 1)`` (A_1), ``Term.named("R", sup="L")`` (R^L)."""
        return Term("name", tuple(_sub(s) for s in subs), (base, sup))

    @staticmethod
    def fn(name: str, arg: Term) -> Term:
        return Term("fn", (arg,), name)

    @staticmethod
    def call(head: Term | str, *args: object) -> Term:
        """A named function applied to its arguments: ``Term.call("RL", l0, l1, l2, l3)`` is RL(l_0, ..., l_3).

        >>> from derivations.core.evaluate import Env, evaluate
        >>> evaluate(Term.call("f", Term.num(2)), Env(names={"f": lambda x: x**2}))
        4
        """
        h = Term.named(head) if isinstance(head, str) else head
        terms = tuple(_term(a) for a in args)
        group = Term("paren", terms, "(") if len(terms) == 1 else Term("tuple", terms)
        return Term("mul", (h, group))

    def entry(self, i: int, j: int) -> Term:
        """Entry (i, j) of a matrix, numbered from 0."""
        return Term("entry", (self,), (i, j))

    def __mul__(self, other: object) -> Term:
        return Term("mul", (*flatten("mul", self), *flatten("mul", _term(other))))

    def __rmul__(self, other: object) -> Term:
        return _term(other) * self

    def __add__(self, other: object) -> Term:
        return Term("add", (*flatten("add", self), *flatten("add", _term(other))))

    def __radd__(self, other: object) -> Term:
        return _term(other) + self

    def __sub__(self, other: object) -> Term:
        return self + Term("neg", (_term(other),))

    def __neg__(self) -> Term:
        return Term("neg", (self,))

    def __truediv__(self, other: object) -> Term:
        return Term("div", (self, _term(other)))

    def __pow__(self, other: object) -> Term:
        return Term("pow", (self, _term(other)))

    @property
    def T(self) -> Term:  # noqa: N802 - the transpose, as in sympy
        return Term("T", (self,))


def _term(x: object) -> Term:
    if isinstance(x, Term):
        return x
    if isinstance(x, (int, sp.Rational)) and not isinstance(x, bool):
        return Term.num(x)
    raise TypeError(f"a term is built from terms and exact numbers, got {type(x).__name__}")


def _sub(s: object) -> Term:
    if isinstance(s, Term):
        return s
    if isinstance(s, int) and not isinstance(s, bool):
        return Term.num(s)
    if isinstance(s, str) and s.isalpha():
        return Term("sym", (), s)
    raise TypeError(f"a subscript is a term, an integer or a letter, got {s!r}")


def flatten(op: str, t: Term) -> tuple[Term, ...]:
    return t.args if t.op == op else (t,)


def substitute(t: Term, symbols: Mapping[str, Term] | None = None, indices: Mapping[str, int] | None = None) -> Term:
    """``t`` with the scalar symbols of ``symbols`` (by key) replaced by terms and the index letters of
    ``indices`` by numbers (so a formula in i, j reads at i = 1, j = 2 as printed there).

    >>> latex_free = substitute(Term.sym("l", Term.sym("i")), indices={"i": 2})
    >>> key(latex_free)
    'l_2'
    """
    symbols = dict(symbols or {})
    idx = dict(indices or {})

    def go(n: Term) -> Term:
        if n.op == "sym" and not n.args and n.value in idx:
            return Term("num", (), sp.Integer(idx[n.value]), n.span)
        if n.op == "sym":
            subs = tuple(go(a) for a in n.args)
            k = key(Term("sym", subs, n.value)) if not any(a.op not in ("num", "sym") for a in subs) else None
            if k is not None and k in symbols:
                return symbols[k]
            if subs and all(a.op == "num" or a.op == "add" for a in subs):
                subs = tuple(Term("num", (), sp.Integer(_index_value(a, {})), a.span) for a in subs)
            return Term("sym", subs, n.value, n.span)
        if n.op == "sum" and n.args[0].value in idx:
            raise EvaluationError(f"the sum runs over {n.args[0].value}, which is also given a value")
        if not n.args:
            return n
        return Term(n.op, tuple(go(a) for a in n.args), n.value, n.span)

    return go(t)


def walk(t: Term) -> Iterator[Term]:
    """Every node of ``t``, depth first (iteratively: deep terms need no recursion)."""
    stack = [t]
    while stack:
        node = stack.pop()
        yield node
        stack.extend(reversed(node.args))


def leaves(t: Term) -> list[Term]:
    """The nodes of ``t`` that hold a source token (those with a span), in source order."""
    return sorted((n for n in walk(t) if n.span is not None), key=lambda n: n.span)  # type: ignore[arg-type,return-value]


# --- names --------------------------------------------------------------------------------------------


def _sub_text(t: Term, indices: Mapping[str, int]) -> str:
    """A subscript as it enters a key: 1, x, n (bold n), 3x3, or an index expression evaluated (i - 1 at i = 2)."""
    if t.op == "num":
        return str(t.value)
    if t.op in ("sym", "name") and not t.args:
        base = t.value if t.op == "sym" else t.value[0]
        if t.op == "sym" and base in indices:
            return str(indices[base])
        return str(base)
    if t.op == "cross" and len(t.args) == 2:
        return f"{_sub_text(t.args[0], indices)}x{_sub_text(t.args[1], indices)}"
    if t.op == "paren" and len(t.args) == 1:
        return _sub_text(t.args[0], indices)
    value = _index_value(t, indices)
    return str(value)


def _index_value(t: Term, indices: Mapping[str, int]) -> int:
    """An index expression (i - 1, k + 1, 2 j) at the bound indices, as an integer."""
    if t.op == "num":
        if not t.value.is_Integer:
            raise EvaluationError(f"an index must be an integer, got {t.value}")
        return int(t.value)
    if t.op == "sym" and not t.args:
        if t.value not in indices:
            raise EvaluationError(f"the index {t.value} has no value here")
        return int(indices[t.value])
    if t.op == "add":
        return sum(_index_value(a, indices) for a in t.args)
    if t.op == "neg":
        return -_index_value(t.args[0], indices)
    if t.op == "mul":
        out = 1
        for a in t.args:
            out *= _index_value(a, indices)
        return out
    if t.op == "paren":
        return _index_value(t.args[0], indices)
    raise EvaluationError(f"cannot read an index from a {t.op}")


def key(t: Term, indices: Mapping[str, int] | None = None) -> str:
    """The key of a name or symbol: ``A_1``, ``R^L``, ``R_x^L``, ``M~_0^L``, ``I_3x3``, ``l_0``, ``w_1,2``.

    >>> key(Term.sym("w", Term.sym("i"), Term.sym("j")), {"i": 1, "j": 2})
    'w_1,2'
    """
    idx = indices or {}
    if t.op == "sym":
        base, sup = t.value, ""
    elif t.op == "name":
        base, sup = t.value
    else:
        raise EvaluationError(f"a {t.op} has no name")
    out = base
    if t.args:
        out += "_" + ",".join(_sub_text(s, idx) for s in t.args)
    if sup:
        out += "^" + sup
    return out


#: Symbols shared with the derivations: the reader's l_0 is the core's l_0 (same name, same assumptions).
SYMBOLS: dict[str, sp.Symbol] = {s.name: s for s in (*L_SYMS, *R_SYMS)}


def symbol_name(k: str) -> str:
    """The sympy name of a symbol key: ``thetahat`` for the hat of theta, ``w_{1,2}`` for two indices.

    >>> symbol_name("w_1,2"), symbol_name("l_0")
    ('w_{1,2}', 'l_0')
    """
    if "," in k:
        base, _, subs = k.partition("_")
        return f"{base}_{{{subs}}}"
    return k


def real_symbol(name: str) -> sp.Symbol:
    """The real symbol named ``name``: the one convention shared by the reader and the derivations.

    >>> real_symbol("l_0") is L_SYMS[0], real_symbol("t").is_real
    (True, True)
    """
    s = SYMBOLS.get(name)
    if s is None:
        s = SYMBOLS[name] = sp.Symbol(name, real=True)
    return s
