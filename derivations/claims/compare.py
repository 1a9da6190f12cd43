"""The comparisons and checks a claim's derivation makes, under the hypotheses of the claim being proved:
:func:`compare` and :func:`compare_terms` (derived against printed), :func:`prove` and :func:`prove_terms`
(the derivation's own checks), :func:`all_of`, :func:`up_to_sign`.
"""

from __future__ import annotations

import contextvars
import dataclasses
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from derivations.core.cayley_steps import equal_up_to_sign
from derivations.paper import UnreadError
from derivations.proof import Proof, ShapeError, prove_equal
from derivations.proof.counterexample import Hypotheses

from .contract import Comparison

#: The hypotheses of the claim being proved (set by :func:`run_claim`): every comparison decides under them.
_GIVEN: contextvars.ContextVar[Hypotheses | None] = contextvars.ContextVar("given", default=None)


def _with_given(method: str, options: dict[str, Any]) -> dict[str, Any]:
    """``options`` with the running claim's hypotheses added (constraints, half angles, trigonometric symbols)."""
    g = _GIVEN.get() or Hypotheses()
    if method == "decimal" or not (g.constraints or g.angles or g.trig):
        return options
    out = dict(options)
    cons = list(dict.fromkeys([*out.get("constraints", ()), *g.constraints]))
    if cons:
        out["constraints"] = cons
    if g.angles:
        out["angles"] = {**dict(g.angles), **(out.get("angles") or {})}
    if g.trig:
        out["trig"] = {**dict(g.trig), **(out.get("trig") or {})}
    return out


def compare(printed: Any, derived: Any, method: str, **options: Any) -> Comparison:
    """The printed form against the derived one, by ``method`` (see :func:`~derivations.proof.prove_equal`),
    under the hypotheses of the claim being proved.
    A printed form of another shape than the derived one is a manuscript problem: :class:`UnreadError`.

    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> compare(x**2 - 1, (x - 1) * (x + 1), "expand").holds
    True
    """
    options = _with_given(method, options)
    try:
        return Comparison(prove_equal(printed, derived, method, **options), printed, derived, options)
    except ShapeError as exc:
        raise UnreadError(f"the printed form does not have the shape of the derived one: {exc}") from None


def compare_terms(
    form: Any,
    printed: Any,
    derived: Any,
    method: str,
    env: Any = None,
    *,
    transform: Callable[[Any], Any] | None = None,
    **options: Any,
) -> Comparison:
    """``printed`` (a term of the printed ``form``, or a list of them) against ``derived`` (a term over the
    paper's named objects, or a list), both evaluated under ``env``: the values are compared as by
    :func:`compare` (after ``transform``, applied to both: a change of variable such as delta = 1/x), the terms
    kept for the certificate.

    >>> from derivations.core.evaluate import Env

    >>> from derivations.core.terms import Term
    >>> from derivations.paper import shipped
    >>> from derivations.paper.forms import PrintedForm
    >>> f = PrintedForm("(9)", shipped().resolve("(9)"))
    >>> product = Term.named("A", 1) * Term.named("A", 2) * Term.named("A", 3)
    >>> cmp = compare_terms(f, f.members(), [product] * 5, "expand")
    >>> cmp.holds, len(cmp.terms[0])
    (True, 5)
    """
    from derivations.core.evaluate import Env, evaluate
    from derivations.core.terms import Term, walk

    e = env if env is not None else Env()

    def printed_value(t: Any) -> Any:
        if isinstance(t, list):
            return [printed_value(x) for x in t]
        return form.value(t, e) if isinstance(t, Term) else t

    def derived_value(t: Any) -> Any:
        if isinstance(t, list):
            return [derived_value(x) for x in t]
        if isinstance(t, Term) and any(n.span is not None for n in walk(t)):  # a printed part: read
            return form.value(t, e)
        return evaluate(t, e.with_(covered=None)) if isinstance(t, Term) else t

    pv, dv = printed_value(printed), derived_value(derived)
    if transform is not None:
        pv, dv = transform(pv), transform(dv)
    cmp = compare(pv, dv, method, **options)
    cmp.terms = (printed, derived, e)
    return cmp


def prove(lhs: Any, rhs: Any, method: str, **options: Any) -> Proof:
    """A check of the derivation (:func:`~derivations.proof.prove_equal`) under the running claim's hypotheses.

    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> prove(x + x, 2 * x, "expand").holds
    True
    """
    return prove_equal(lhs, rhs, method, **_with_given(method, options))


def prove_terms(lhs: Any, rhs: Any, method: str, env: Any = None, **options: Any) -> Proof:
    """A check of the derivation stated as terms over the paper's named objects (a term, or a list of them, on
    each side), evaluated under ``env`` and decided as by :func:`prove`; the proof keeps the terms, so that its
    certificate states the check as the paper does (:mod:`derivations.proof.coq_terms`).

    >>> from derivations.core.terms import Term
    >>> a = [Term.named("A", i) for i in (1, 2, 3)]
    >>> p = prove_terms(a[0] * a[1], a[2], "expand")
    >>> p.holds, p.terms[0] == a[0] * a[1]
    (True, True)
    """
    from derivations.core.evaluate import Env, evaluate

    e = env if env is not None else Env()

    def value(t: Any) -> Any:
        return [value(x) for x in t] if isinstance(t, list) else evaluate(t, e.with_(covered=None))

    return dataclasses.replace(prove(value(lhs), value(rhs), method, **options), terms=(lhs, rhs, e))


def all_of(*proofs: Proof) -> Proof:
    """One proof that holds when every one of ``proofs`` holds, reporting the first that does not.

    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> p = all_of(prove_equal(x, x, "expand"), prove_equal(x, x + 1, "expand"), prove_equal(1, 1, "expand"))
    >>> p.holds, p.detail
    (False, 'part 2 of 3 does not hold')
    """
    if not proofs:
        raise ValueError("all_of needs at least one proof")
    for k, p in enumerate(proofs):
        if not p.holds:
            return Proof(
                False,
                p.method,
                residual=p.residual,
                where=p.where,
                detail=f"part {k + 1} of {len(proofs)} does not hold",
            )
    methods = ", ".join(dict.fromkeys(p.method for p in proofs))
    return Proof(
        True,
        proofs[0].method if len(set(p.method for p in proofs)) == 1 else proofs[0].method,
        detail=f"all {len(proofs)} parts hold ({methods})",
        parts=tuple(proofs),  # each part keeps its certificate (derivations.render.coq)
    )


def up_to_sign(lhs: Any, rhs: Any, method: str, **options: Any) -> tuple[Proof, int]:
    """lhs == rhs or lhs == -rhs (the double cover: Cayley's factors are unique up to (l, r) -> (-l, -r)).

    Returns the proof and the sign that holds (+1 or -1; +1 with the failing proof when neither does).

    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> up_to_sign([x, 1], [-x, -1], "expand")[1]
    -1
    """
    sign, proof = equal_up_to_sign(lhs, rhs, lambda a, b: prove_equal(a, b, method, **options), _negate)
    if sign == -1:
        return replace(proof, detail="equal with the opposite sign (the double cover)"), -1
    return proof, 1


def _negate(x: Any) -> Any:
    if isinstance(x, (list, tuple)):
        return type(x)(_negate(v) for v in x)
    return -x
