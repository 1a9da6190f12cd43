"""What the section modules share: the paper's named objects as an environment, and readers of whole displays.

A claim reads its display as terms (:mod:`derivations.paper.tex`) and evaluates every part of it under an
:class:`~derivations.core.evaluate.Env` that says what the paper's names stand for: the units A_i, B_i, D_i, E_i
(by default), the isoclinic matrices of (2), (3) as the functions ``RL``, ``RR`` of their coefficients, the
motions of Table I, and whatever the claim defines (``R := R^L R^R`` in (6)).  The derivation is written as
terms over the same names, so the certificate can state it (:mod:`derivations.render.coq`).
"""

from __future__ import annotations

from typing import Any

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Comparison, Outcome, all_of, compare, prove, up_to_sign
from derivations.claims import compare_terms as _compare_terms
from derivations.claims import prove_terms as _prove_terms
from derivations.core.algebra import (
    I4,
    L_SYMS,
    R_SYMS,
    PaperIndexed,
    left_isoclinic,
    quaternion_product,
    right_isoclinic,
)
from derivations.core.evaluate import Env
from derivations.core.motions import ELEMENTARY_MOTIONS, translation
from derivations.core.terms import Term, real_symbol
from derivations.paper import UnreadError
from derivations.paper.forms import PrintedForm, PrintedForms
from derivations.paper.formulas import evaluate_units
from derivations.proof import Proof, prove_equal
from derivations.proof.counterexample import Hypotheses

__all__ = [
    "Comparison",
    "Hypotheses",
    "Outcome",
    "PrintedForms",
    "Proof",
    "all_of",
    "compare",
    "compare_terms",
    "prove",
    "prove_terms",
    "term_of",
    "prove_equal",
    "up_to_sign",
    "L_SYMS",
    "R_SYMS",
    "unit_norm_l",
    "unit_norm_r",
    "unit_norm",
    "sym",
    "syms",
    "mat",
    "units",
    "unit_table",
    "PAPER",
    "call",
    "named",
    "symbol",
    "members",
    "statements",
    "read_chain",
]

unit_norm_l = sum(x**2 for x in L_SYMS) - 1  # (4)
unit_norm_r = sum(x**2 for x in R_SYMS) - 1  # (5)


def unit_norm(v: tuple[sp.Symbol, ...]) -> sp.Expr:
    """|v|^2 - 1, the constraint of a unit vector or quaternion."""
    return sum(x**2 for x in v) - 1


def sym(name: str) -> sp.Symbol:
    """The real symbol the transcription reader produces for ``name``."""
    return real_symbol(name)


def syms(*names: str) -> tuple[sp.Symbol, ...]:
    return tuple(sym(x) for x in names)


def units(value: Any) -> Any:
    return evaluate_units(value)


def mat(m: Any) -> ImmutableMatrix:
    return ImmutableMatrix(m)


def unit_table(p: PrintedForms, table: dict[tuple[str, str], Term]) -> dict[tuple[str, str], Any]:
    """A product table as read, its entries as unit expressions (units as symbols), for display."""
    return {(a.replace("_", ""), b.replace("_", "")): p[0].value(v, Env(units=False)) for (a, b), v in table.items()}


#: The paper's objects every claim may name: (2) and (3) as functions of their coefficients, Hamilton's product,
#: the motions of Table I (T_x, ..., R_z) and the translation T(t).
PAPER = Env(
    names={
        "RL": lambda *q: left_isoclinic(q),
        "RR": lambda *q: right_isoclinic(q),
        "qmul": lambda *pq: sp.Matrix(quaternion_product(pq[:4], pq[4:])).T,
        "T": lambda *t: translation(t),
        **ELEMENTARY_MOTIONS,
    }
)


def compare_terms(form: PrintedForm, printed: Any, derived: Any, method: str, env: Env | None = None, **kw: Any):  # noqa: ANN201
    """:func:`derivations.claims.compare_terms` with the paper's names (:data:`PAPER`) by default."""
    return _compare_terms(form, printed, derived, method, env if env is not None else PAPER, **kw)


def prove_terms(lhs: Any, rhs: Any, method: str, env: Env | None = None, **kw: Any) -> Proof:
    """:func:`derivations.claims.prove_terms` with the paper's names (:data:`PAPER`) by default."""
    return _prove_terms(lhs, rhs, method, env if env is not None else PAPER, **kw)


def term_of(e: Any) -> Term:
    """A sympy polynomial (the Hamilton product of (1)'s quaternions, say) as a term over the paper's symbols.

    >>> from derivations.core.evaluate import evaluate
    >>> a, b = L_SYMS[:2]
    >>> evaluate(term_of(a * b - 2 * a**2), Env()) == a * b - 2 * a**2
    True
    """
    e = sp.sympify(e, strict=True)
    if e.is_Symbol:
        return symbol(e)
    if e.is_Rational:
        return Term.num(e)
    if e.is_Add:
        return Term("add", tuple(term_of(a) for a in e.as_ordered_terms()))
    if e.is_Mul:
        c, rest = e.as_coeff_Mul()
        if c < 0:
            return -term_of(-e)
        return Term("mul", tuple(term_of(f) for f in ((c,) if c != 1 else ()) + sp.Mul.make_args(rest)))
    if e.is_Pow and e.exp.is_Integer and e.exp > 0:
        return term_of(e.base) ** Term.num(e.exp)
    raise ValueError(f"no term for {e!r}")


def call(head: str, *args: object) -> Term:
    """A term applying one of the paper's functions: ``call("RL", *L_TERMS)`` is R^L of (2)."""
    return Term.call(head, *(symbol(a) if isinstance(a, sp.Symbol) else a for a in args))


def named(base: str, *subs: object, sup: str = "") -> Term:
    """A named object as a term: ``named("A", 1)`` is A_1, ``named("R", sup="L")`` is R^L."""
    return Term.named(base, *subs, sup=sup)


def symbol(s: sp.Symbol | str) -> Term:
    """The term of a real symbol of the paper (``l_0`` -> the term l_0)."""
    name = s if isinstance(s, str) else s.name
    base, _, sub = name.partition("_")
    if sub:
        return Term.sym(base, *(int(x) if x.isdigit() else x for x in sub.split(",")))
    return Term.sym(base)


def members(form: PrintedForm, count: int | tuple[int, ...], what: str = "") -> list[Term]:
    """The members of the form's one statement, refused (unread) unless there are ``count`` of them."""
    ms = form.members()
    allowed = (count,) if isinstance(count, int) else count
    if len(ms) not in allowed:
        raise UnreadError(
            f"{form.key} ({form.where()}): expected {' or '.join(map(str, allowed))} members"
            + (f" ({what})" if what else "")
            + f", found {len(ms)}"
        )
    return ms


def statements(form: PrintedForm, count: int, size: int, what: str = "") -> list[list[Term]]:
    """The form's statements, refused unless there are ``count`` of them of ``size`` members each."""
    sts = form.statements()
    if len(sts) != count or any(len(st) != size for st in sts):
        shape = ", ".join(str(len(st)) for st in sts)
        raise UnreadError(
            f"{form.key} ({form.where()}): expected {count} statements of {size} members"
            + (f" ({what})" if what else "")
            + f", found members {shape}"
        )
    return sts


def read_chain(form: PrintedForm, derived: Term, method: str, env: Env | None = None, **options: Any) -> Comparison:
    """Every member of the form's statement against the derived term: the display as the chain of
    equalities it prints, under the claim's hypotheses."""
    ms = form.members()
    return compare_terms(form, ms, [derived] * len(ms), method, env if env is not None else PAPER, **options)


def rewrite_trig(value: Any, angle: sp.Symbol, unit: sp.Expr, cos_unit: sp.Expr, sin_unit: sp.Expr) -> Any:
    """``value`` (a scalar or a matrix) with every cos and sin of an integer multiple of ``unit`` (an angle such
    as theta or theta/2) written in cos(unit) = ``cos_unit``, sin(unit) = ``sin_unit``; a multiple that is not an
    integer one is left as it is (and then differs from the derived form, which is decided exactly).

    >>> th, c, s = sp.symbols("theta c s")
    >>> rewrite_trig(sp.cos(th), th, th / 2, c, s)
    2*c**2 - 1
    """
    if isinstance(value, sp.MatrixBase):
        return ImmutableMatrix(value.applyfunc(lambda e: rewrite_trig(e, angle, unit, cos_unit, sin_unit)))
    if isinstance(value, (list, tuple)):
        return type(value)(rewrite_trig(v, angle, unit, cos_unit, sin_unit) for v in value)
    e = sp.sympify(value, strict=True)
    x = sp.Dummy("x")
    swap = {}
    for a in e.atoms(sp.sin, sp.cos):
        k = sp.cancel(a.args[0] / unit)
        if k.is_Integer:
            swap[a] = sp.expand(sp.expand_trig(type(a)(k * x))).subs({sp.cos(x): cos_unit, sp.sin(x): sin_unit})
    return sp.expand(e.xreplace(swap)) if swap else e


def tangent_form(value: Any, angle: sp.Symbol, t: sp.Symbol) -> Any:
    """``value`` with the sines and cosines of multiples of ``angle`` in t = tan(angle/2) (Table I)."""
    return rewrite_trig(value, angle, angle, (1 - t**2) / (1 + t**2), 2 * t / (1 + t**2))


__all__ += ["rewrite_trig", "tangent_form"]


def screw_factors(right: ImmutableMatrix) -> dict[str, ImmutableMatrix]:
    """S~^R (the right factor of F(S), as derived) and S~^L, its partner: A_i for B_i and eps -> -eps ((39))."""
    from derivations.core.algebra import right_coefficients
    from derivations.core.dual import eps

    rq = right_coefficients(right)
    lq = [sp.expand(x).subs(eps, -eps) for x in rq]
    return {"S~^R": right, "S~^L": left_isoclinic(lq)}


__all__ += ["screw_factors"]


#: R^L of (2) and R^R of (3) at the symbols l, r, as terms
RL_L = call("RL", *L_SYMS)
RR_R = call("RR", *R_SYMS)


def product_table(p: PrintedForms, units: PaperIndexed, prefix: str) -> Outcome:
    """A product table of units, (12), (13), (17): each printed cell against the product of its row and column
    units, computed from the matrices."""
    table = p.table()
    names = ["I"] + [f"{prefix}_{i}" for i in (1, 2, 3)]
    mats = dict(zip(names, (I4, *units)))
    keys = [(a, b) for a in names for b in names]
    if set(table) != set(keys):
        raise UnreadError(f"{p[0].key}: the table has entries {sorted(table)}, expected {sorted(keys)}")
    products = [unit_term(a) * unit_term(b) for a, b in keys]
    return Outcome(
        {f"{a}{b}".replace("_", ""): mats[a] * mats[b] for a, b in keys},
        against_print=compare_terms(p[0], [table[k] for k in keys], products, "expand"),
        printed=unit_table(p, table),
        note="row unit times column unit, each product computed from the matrices",
    )


def unit_term(k: str) -> Term:
    """The unit of a table's header key: ``A_1`` -> A_1, ``I`` -> I."""
    base, _, index = k.partition("_")
    return named(base, int(index)) if index else named(base)


__all__ += ["RL_L", "RR_R", "product_table", "unit_term"]
