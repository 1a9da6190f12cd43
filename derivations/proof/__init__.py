"""The one place that decides, exactly, whether lhs == rhs, and says how.

Every claim of the paper goes through :func:`prove_equal`.  Methods (the
``method`` string recorded with each claim):

``expand``
    polynomial identity: expand(lhs - rhs) is 0.
``cancel``
    rational functions (square roots allowed as atoms): cancel(lhs - rhs) is 0.
``reduce``
    the numerator of together(lhs - rhs) reduces to 0 modulo the Groebner basis
    of the given polynomial constraints (unit norms (4), (5), c**2 + s**2 = 1).
``half-angle``
    cos(phi), sin(phi) replaced by (1 - t**2)/(1 + t**2), 2t/(1 + t**2), t = tan(phi/2)
    (Table I), then ``cancel``.
``trig-expand``
    expand_trig of sums of angles, then reduction by sin**2 + cos**2 = 1.
``dual``
    both sides read as a + eps b (eps**2 = 0), each part by ``cancel``.
``series``
    exact first-order expansion in a small symbol h (h = d/delta of Section V):
    the residual and its h-derivative vanish at h = 0.
``decimal``
    floats only where the paper computes with floats: each derived number,
    rounded to the printed number of decimals, equals the printed decimal.

No method calls ``simplify``: its result is slow and its shape unstable.

>>> x = sp.Symbol("x")
>>> prove_equal((x + 1) ** 2, x**2 + 2 * x + 1, "expand").holds
True
>>> prove_equal(x, x + 1, "expand").holds
False
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import sympy as sp

from derivations.core.decide import (
    dual_parts,
    half_angle_substitute,
    is_provably_zero,
    sin_cos_reduce,
    zero_cancel,
    zero_dual,
    zero_poly_or_none,
    zero_reduce,
)
from derivations.core.dual import eps, split_dual  # noqa: F401 - eps is used by the doctests
from derivations.core.inputs import refuse_strings

from .certificate import (
    DUAL,
    HALF_ANGLE,
    IDENTITY,
    PLAIN,
    TRIG_EXPANSION,
    Certificate,
    CertificateRule,
    UncertifiableError,
    certify,
)
from .counterexample import Hypotheses, entries_of, exactly_nonzero, refute

__all__ = [
    "ShapeError",
    "Proof",
    "prove_equal",
    "METHODS",
    "METHOD_TABLE",
    "Method",
    "Parameters",
    "is_provably_zero",
    "residual_entries",
]


@dataclass(frozen=True)
class Proof:
    """The outcome of one exact comparison.

    ``holds`` is the verdict, ``method`` how it was reached, ``residual`` the
    first entry of lhs - rhs that did not reduce to zero (None when it holds).
    A proof that holds carries its ``certificate`` (checked by expansion) or,
    in ``uncertified``, why it has none.
    """

    holds: bool
    method: str
    residual: sp.Expr | None = None
    where: tuple[int, ...] | None = None
    detail: str = field(default="")
    #: for a proof that does not hold: a checked point of the hypotheses where the two sides differ
    #: (:mod:`derivations.proof.counterexample`); without one the comparison is undecided, never refuted
    counterexample: dict | None = field(default=None, compare=False, repr=False)
    #: for a proof that holds: its certificate (:mod:`derivations.proof.certificate`), or None and why not
    certificate: Certificate | None = field(default=None, compare=False, repr=False)
    uncertified: str = field(default="", compare=False, repr=False)
    #: a proof made of several (each with its own certificate), as claims.all_of makes
    parts: tuple[Proof, ...] = field(default=(), compare=False, repr=False)
    #: the two sides as terms over the paper's named objects and their environment, when the check was made
    #: from terms (:func:`derivations.claims.prove_terms`): what its certificate states
    terms: tuple[Any, Any, Any] | None = field(default=None, compare=False, repr=False)

    def __bool__(self) -> bool:
        return self.holds

    @property
    def verdict(self) -> str:
        """``proved``, ``refuted`` (with a counterexample) or ``undecided``: never "false" for "cannot tell"."""
        if self.holds:
            return "proved"
        return "refuted" if self.counterexample is not None else "undecided"


class ShapeError(ValueError):
    """The two sides of a comparison have different shapes (a 3 x 3 matrix against a 4 x 4 one, ...)."""


def residual_entries(lhs: object, rhs: object) -> list[tuple[tuple[int, int] | None, sp.Expr]]:
    """Entry-wise lhs - rhs; :class:`ShapeError` when the shapes differ."""
    a, b = entries_of(lhs), entries_of(rhs)
    if len(a) != len(b) or [w for w, _ in a] != [w for w, _ in b]:
        raise ShapeError(f"cannot compare objects of different shapes: {_shape(lhs)} vs {_shape(rhs)}")
    return [(pa, ea - eb) for (pa, ea), (_, eb) in zip(a, b)]


def _shape(x: object) -> object:
    if isinstance(x, sp.MatrixBase):
        return x.shape
    if isinstance(x, (tuple, list)):
        return (len(x),)
    return "scalar"


@dataclass(frozen=True)
class Parameters:
    """The parameters a proof method may take (see :data:`METHOD_TABLE` for which method takes which)."""

    constraints: tuple[sp.Expr, ...] = ()
    angles: dict[sp.Symbol, sp.Symbol] | None = None
    small: sp.Symbol | None = None
    decimals: int | None = None
    trig: dict[sp.Symbol, sp.Expr] | None = None

    def given(self) -> tuple[str, ...]:
        """The names of the parameters passed (an empty or None value counts as not passed)."""
        return tuple(
            name
            for name, value in (
                ("constraints", self.constraints),
                ("angles", self.angles),
                ("small", self.small),
                ("decimals", self.decimals),
                ("trig", self.trig),
            )
            if value is not None and not (isinstance(value, (tuple, dict)) and not value)
        )

    def hypotheses(self) -> Hypotheses:
        """The hypotheses a counterexample must satisfy."""
        return Hypotheses(
            tuple(self.constraints), tuple((self.angles or {}).items()), tuple((self.trig or {}).items()), self.small
        )


@dataclass(frozen=True)
class Method:
    """One proof method: its name, the parameters it ``needs`` and those it ``accepts`` besides, and either
    ``decide(residual_entry, parameters)``, the exact zero test of one entry of lhs - rhs, or (for a method
    that compares whole entries, not residuals: ``decimal``) ``prove(lhs, rhs, parameters)``, the proof."""

    name: str
    decide: Callable[[sp.Expr, Parameters], bool] | None
    needs: tuple[str, ...] = ()
    accepts: tuple[str, ...] = ()
    prove: Callable[[object, object, Parameters], Proof] | None = None
    #: how its proofs are certified (the facts its decision used; see :mod:`derivations.proof.certificate`)
    certificate: CertificateRule = PLAIN

    def __post_init__(self) -> None:
        if (self.decide is None) == (self.prove is None):
            raise ValueError(f"method {self.name!r}: give exactly one of decide= and prove=")

    def check_parameters(self, params: Parameters) -> None:
        """ValueError naming the method and the parameter it does not use, or the one it is missing."""
        for name in params.given():
            if name not in self.needs and name not in self.accepts:
                uses = ", ".join(self.needs + self.accepts) or "no parameters"
                raise ValueError(f"method {self.name!r} does not use {name}= (it takes {uses})")
        for name in self.needs:
            if name not in params.given():
                raise ValueError(f"method {self.name!r} needs {name}=")


def _decide_expand(e: sp.Expr, p: Parameters) -> bool:
    if p.constraints:
        return zero_reduce(e, p.constraints)
    fast = zero_poly_or_none(e)
    return fast if fast is not None else sp.expand(e) == 0


def _decide_cancel(e: sp.Expr, p: Parameters) -> bool:
    return zero_cancel(e) or (bool(p.constraints) and zero_reduce(e, p.constraints))


def _decide_half_angle(e: sp.Expr, p: Parameters) -> bool:
    return _decide_cancel(half_angle_substitute(e, p.angles or {}), p)


def _decide_trig_expand(e: sp.Expr, p: Parameters) -> bool:
    red = sin_cos_reduce(e)
    return zero_cancel(red) or (bool(p.constraints) and zero_reduce(red, p.constraints))


def _decide_dual(e: sp.Expr, p: Parameters) -> bool:
    fast = zero_dual(e, p.constraints)
    if fast is not None:
        return fast
    a, b = dual_parts(e)
    if p.constraints:
        return zero_reduce(a, p.constraints) and zero_reduce(b, p.constraints)
    return zero_cancel(a) and zero_cancel(b)


def _decide_series(e: sp.Expr, p: Parameters) -> bool:
    e0 = e.subs(p.small, 0)
    e1 = sp.diff(e, p.small).subs(p.small, 0)
    return _decide_cancel(e0, p) and _decide_cancel(e1, p)


def _prove_decimal(lhs: object, rhs: object, p: Parameters) -> Proof:
    decimals = p.decimals
    assert decimals is not None  # "decimal" needs decimals=
    residual_entries(lhs, rhs)  # the shape check
    la, ra = entries_of(lhs), entries_of(rhs)
    for (where, a), (_, b) in zip(la, ra):
        a_r = round(float(a), decimals)
        b_r = round(float(b), decimals)
        if abs(a_r - b_r) > 0.5 * 10.0 ** (-decimals):
            return Proof(
                False,
                "decimal",
                residual=sp.Float(a_r - b_r),
                where=where,
                detail=f"derived {float(a):.{decimals + 2}f} rounds to {a_r}, printed {b_r}",
            )
    return Proof(
        True,
        "decimal",
        detail=f"every entry agrees to {decimals} decimals",
        uncertified="decimal: computed with floats",
    )


#: The parameters every method takes: the claim's hypotheses (a method that does not need one still keeps it,
#: so that a counterexample is a point of the hypotheses).
HYPOTHESES = ("constraints", "angles", "trig")

#: The proof methods (see the module docstring), by name.
METHOD_TABLE: dict[str, Method] = {
    m.name: m
    for m in (
        Method("expand", _decide_expand, accepts=HYPOTHESES, certificate=IDENTITY),
        Method("cancel", _decide_cancel, accepts=HYPOTHESES, certificate=IDENTITY),
        Method("reduce", lambda e, p: zero_reduce(e, p.constraints), needs=("constraints",), accepts=HYPOTHESES),
        Method("half-angle", _decide_half_angle, needs=("angles",), accepts=HYPOTHESES, certificate=HALF_ANGLE),
        Method("trig-expand", _decide_trig_expand, accepts=HYPOTHESES, certificate=TRIG_EXPANSION),
        Method("dual", _decide_dual, accepts=HYPOTHESES, certificate=DUAL),
        Method("series", _decide_series, needs=("small",), accepts=HYPOTHESES),
        Method("decimal", None, needs=("decimals",), prove=_prove_decimal),
    )
}

METHODS = tuple(METHOD_TABLE)


def prove_equal(
    lhs: object,
    rhs: object,
    method: str,
    *,
    constraints: Iterable[sp.Expr] = (),
    angles: dict[sp.Symbol, sp.Symbol] | None = None,
    small: sp.Symbol | None = None,
    decimals: int | None = None,
    trig: dict[sp.Symbol, sp.Expr] | None = None,
) -> Proof:
    """Decide lhs == rhs (scalars, tuples or matrices) exactly by ``method``.

    >>> t, phi = sp.symbols("t phi")
    >>> prove_equal(sp.cos(phi), (1 - t**2) / (1 + t**2), "half-angle", angles={phi: t}).holds
    True
    >>> l0, l1 = sp.symbols("l0 l1")
    >>> prove_equal(l0**2, 1 - l1**2, "reduce", constraints=[l0**2 + l1**2 - 1]).holds
    True
    >>> prove_equal(1 + 2 * eps, 1 + 3 * eps, "dual").residual
    -varepsilon

    A parameter the method does not use is refused, not dropped, and so is a missing one:

    >>> prove_equal(l0, 1, "decimal", decimals=2, constraints=[l0**2 + l1**2 - 1])
    Traceback (most recent call last):
    ...
    ValueError: method 'decimal' does not use constraints= (it takes decimals)
    >>> prove_equal(l0**2, 1 - l1**2, "reduce")
    Traceback (most recent call last):
    ...
    ValueError: method 'reduce' needs constraints=
    """
    refuse_strings("prove_equal", lhs, rhs)
    if method not in METHOD_TABLE:
        raise ValueError(f"unknown proof method {method!r}; expected one of {', '.join(METHODS)}")
    m = METHOD_TABLE[method]
    params = Parameters(tuple(sp.sympify(c, strict=True) for c in constraints), angles, small, decimals, trig)
    m.check_parameters(params)
    if m.prove is not None:  # a method that compares whole entries ("decimal"), not residuals
        return m.prove(lhs, rhs, params)
    assert m.decide is not None  # a method has one or the other
    algebraic = 0
    for where, e in residual_entries(lhs, rhs):
        if m.decide(e, params):
            continue
        if not e.free_symbols and exactly_nonzero(e) is False:  # a constant 0 by its minimal polynomial
            algebraic += 1
            continue
        shown = sp.cancel(sp.expand(e)) if method != "dual" else sp.expand(e)
        la, ra = entries_of(lhs), entries_of(rhs)
        cex = refute([(a, b) for (_, a), (_, b) in zip(la, ra)], [w for w, _ in la], params.hypotheses(), first=where)
        return Proof(False, method, residual=shown, where=where, counterexample=cex)
    proof = _certified(lhs, rhs, method, params.constraints, angles, small)
    if algebraic:
        return replace(proof, detail=f"{algebraic} constant entries proved by their minimal polynomial")
    return proof


def _certified(
    lhs: object,
    rhs: object,
    method: str,
    cons: Sequence[sp.Expr],
    angles: dict[sp.Symbol, sp.Symbol] | None,
    small: sp.Symbol | None,
) -> Proof:
    """The proof that holds, with its certificate (or the reason it has none)."""
    la, ra = entries_of(lhs), entries_of(rhs)
    pairs = [(a, b) for (_, a), (_, b) in zip(la, ra)]
    rule = METHOD_TABLE[method].certificate
    if rule.dual:  # modulo eps^2: eps is the small symbol of the remainder
        small = eps
    try:
        cert = certify(
            method, pairs, rule=rule, constraints=cons, angles=angles, small=small, wheres=[w for w, _ in la]
        )
    except UncertifiableError as exc:
        return Proof(True, method, uncertified=str(exc))
    return Proof(True, method, certificate=cert)
