"""Section VII: the examples, (43)-(59): the sandwich formula, the factorizations of (46), screw parameters."""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np
import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Fix, claim
from derivations.core.algebra import A_, B_, I4, left_coefficients, left_isoclinic, right_coefficients, right_isoclinic
from derivations.core.cayley import cayley_factor
from derivations.core.dual import eps, truncate
from derivations.core.evaluate import Env
from derivations.core.motions import (
    ELEMENTARY_MOTIONS,
    homogeneous_from_unit_quaternion,
    rotation4d_approximation,
)
from derivations.core.motions import rotation4d_from_homogeneous as F
from derivations.core.terms import Term
from derivations.paper import UnreadError

from ._common import (
    PAPER,
    Hypotheses,
    Outcome,
    PrintedForms,
    call,
    compare,
    compare_terms,
    members,
    prove,
    prove_equal,
)
from ._examples import (
    C_,
    S_,
    SEC,
    UNIT_C,
    UNIT_P,
    _rodrigues,
    _rodrigues_at,
    cq,
    delta,
    example_factors,
    example_m,
    pv,
)


@claim(
    "(43)",
    section=SEC,
    title="R_q(theta) = C R_p(theta) C^T for q = C p",
    given=Hypotheses(constraints=(UNIT_C, UNIT_P, C_**2 + S_**2 - 1)),
)
def _eq43(p: PrintedForms) -> Outcome:
    cmat = homogeneous_from_unit_quaternion(cq)
    qv = tuple(sp.expand(x) for x in (ImmutableMatrix(cmat[:3, :3]) * sp.Matrix(pv)))
    rq, rp = _rodrigues(qv, C_, S_), _rodrigues(pv, C_, S_)
    env = Env(names={"R_q": lambda a: _rodrigues_at(qv, a), "R_p": lambda a: _rodrigues_at(pv, a), "C": cmat})
    printed = [p.read(k, env) for k in range(2)]
    cons = [UNIT_C, UNIT_P, C_**2 + S_**2 - 1]
    return Outcome(
        rq,
        checks=[prove(rq, ImmutableMatrix(cmat * rp * cmat.T), "reduce", constraints=cons)],
        against_print=compare(printed, [rq, rq], "reduce", constraints=cons),
        printed=printed,
        note="C from a generic unit quaternion c, p a generic unit vector, C = cos(theta), S = sin(theta) "
        "(C^2 + S^2 = 1); Rodrigues' formula both sides",
    )


def _sandwich(p: PrintedForms, left: bool) -> Outcome:
    lq = left_isoclinic(cq) if left else right_isoclinic(cq)
    cmat = homogeneous_from_unit_quaternion(cq)
    qv = [sp.expand(x) for x in (ImmutableMatrix(cmat[:3, :3]) * sp.Matrix(pv))]
    units = A_ if left else B_
    pa = sum((x * u for x, u in zip(pv, units)), sp.zeros(4, 4))
    derived = ImmutableMatrix(lq * pa * lq.T)
    # C^L (C^R) is the left (right) factor of C, of the unit quaternion c; q = C p
    env = Env(
        names={"C^L": left_isoclinic(cq), "C^R": right_isoclinic(cq)}, scalars=dict(zip(("q_x", "q_y", "q_z"), qv))
    )
    if len(p.members()) != 2:
        raise UnreadError(f"{p[0].key}: expected (q.X) = C (p.X) C^T")
    printed = [p.read(k, env) for k in range(2)]
    return Outcome(
        derived,
        checks=[
            prove_equal(
                lq * right_isoclinic(cq) if left else left_isoclinic(cq) * lq, cmat, "reduce", constraints=[UNIT_C]
            )
        ],
        against_print=compare(printed, [derived, derived], "reduce", constraints=[UNIT_C]),
        printed=printed[0],
        note=f"C = C^L C^R with the unit quaternion c; (q.{'A' if left else 'B'}) with q = C p equals the sandwich "
        f"C^{'L' if left else 'R'} (p.{'A' if left else 'B'}) (C^{'L' if left else 'R'})^T",
    )


@claim(
    "(44)",
    section=SEC,
    title="q.A = C^L (p.A) (C^L)^T: the sandwich formula",
    given=Hypotheses(constraints=(UNIT_C,)),
)
def _eq44(p: PrintedForms) -> Outcome:
    return _sandwich(p, True)


@claim(
    "(45)",
    section=SEC,
    title="q.B = C^R (p.B) (C^R)^T",
    given=Hypotheses(constraints=(UNIT_C,)),
)
def _eq45(p: PrintedForms) -> Outcome:
    return _sandwich(p, False)


#: M of (46) as a term: the translation T(4, -3, 7) of Table II's motions, then R_y(pi/2) R_z(pi/2)
EXAMPLE_M = call("T", 4, -3, 7) * call("R_y", Term("const", (), "pi") / 2) * call("R_z", Term("const", (), "pi") / 2)


def _F_ANY(m: Any) -> ImmutableMatrix:  # noqa: N802 - the paper's F
    """F of (33) as a formula in the entries of any 4 x 4 matrix (what its Coq definition states)."""
    return F(ImmutableMatrix(m), check=False)


#: T_x, T_y, T_z, R_x, R_y, R_z of Table I as the printed (46) names them (the right-handed R_y)
MOTIONS = Env(names=dict(ELEMENTARY_MOTIONS))


def printed_motion_product(p: PrintedForms, index: int) -> ImmutableMatrix:
    r"""Member ``index`` of ``p`` read as a product of the elementary motions of Table I, as in (46).

    >>> from derivations.paper import shipped
    >>> p = PrintedForms(("(46)",), (shipped().resolve("(46)"),))
    >>> printed_motion_product(p, 1) == example_m()
    True
    """
    return ImmutableMatrix(p.read(index, MOTIONS))


@claim(
    "(46)",
    section=SEC,
    title="M = T_x(4) T_y(-3) T_z(7) R_y(pi/2) R_z(pi/2)",
)
def _eq46(p: PrintedForms) -> Outcome:
    printed = ImmutableMatrix(p.read(2))
    named_m, product, matrix = members(p[0], 3, "M = product of motions = matrix")
    env = PAPER.with_(names={"M": EXAMPLE_M})
    as_written = compare_terms(p[0], [named_m, product], [EXAMPLE_M, EXAMPLE_M], "expand", env)
    return Outcome(
        example_m(),
        against_print=[as_written, compare_terms(p[0], matrix, EXAMPLE_M, "expand", env)],
        # the printed matrix can be corrected cell by cell; a wrong factor of the product cannot
        fixes=[Fix(matrix=0, derived=example_m())] if as_written.holds else [],
        printed=printed,
        note="with the right-handed R_y (+sin at (1,3)); Table I's printed R_y would give another matrix",
    )


@claim(
    "(47)",
    section=SEC,
    title="F(M), the 4D rotation of (46)",
)
def _eq47(p: PrintedForms) -> Outcome:
    named_m, matrix = members(p[0], 2, "M~ = matrix")
    printed = ImmutableMatrix(p.read(1))
    derived = F(example_m())
    f_of_m = call("calF", EXAMPLE_M)  # (33) applied to (46)
    env = PAPER.with_(names={"calF": _F_ANY, "M~": f_of_m})
    return Outcome(
        derived,
        against_print=compare_terms(p[0], [named_m, matrix], [f_of_m, f_of_m], "expand", env),
        fixes=[Fix(matrix=0, derived=derived)],
        printed=printed,
    )


@cache
def _example_names() -> dict[str, object]:
    lq, rq = example_factors()
    return {
        "M": example_m(),
        "M~": F(example_m()),
        "M~^L": left_isoclinic(lq),
        "M~^R": right_isoclinic(rq),
        "M~~": rotation4d_approximation(example_m(), delta),
    }


def example_env() -> Env:
    """The objects of the example (46)-(52): M, M~ = F(M), its Cayley factors M~^L, M~^R, the approximation M~~."""
    return Env(names=_example_names())


def _dual_factor_claim(p: PrintedForms, left: bool) -> Outcome:
    lq, rq = example_factors()
    coeffs = lq if left else rq
    derived = (left_isoclinic if left else right_isoclinic)(coeffs)
    members(p[0], 3, f"M~^{'L' if left else 'R'} = matrix = quaternion")
    printed_matrix = ImmutableMatrix(p.read(1))
    printed_quat = p.read(2)
    return Outcome(
        derived,
        against_print=compare([p.read(0, example_env()), printed_matrix, printed_quat], [derived] * 3, "dual"),
        fixes=[Fix(matrix=0, derived=derived)],
        printed=printed_matrix,
        note=f"Cayley's factorization (appendix, pivot i = 1, j = 1) of (47) in dual arithmetic: "
        f"{'l' if left else 'r'} = ({', '.join(str(x) for x in coeffs)})",
    )


@claim(
    "(48)",
    section=SEC,
    title="Left-isoclinic factor of (47), a dual quaternion",
)
def _eq48(p: PrintedForms) -> Outcome:
    return _dual_factor_claim(p, True)


@claim(
    "(49)",
    section=SEC,
    title="Right-isoclinic factor of (47), a dual quaternion",
)
def _eq49(p: PrintedForms) -> Outcome:
    return _dual_factor_claim(p, False)


@claim(
    "M tilde product",
    label="(49)",
    section=SEC,
    title="M~ = M~^L M~^R with the printed quaternions",
    printed="M tilde product",
)
def _m_product(p: PrintedForms) -> Outcome:
    ms = members(p[0], 3, "M~ = M~^L M~^R = product of the quaternions")
    printed = truncate(p.read(2))
    env = PAPER.with_(names={**_example_names(), "calF": _F_ANY}, dual=True)
    f_of_m = call("calF", EXAMPLE_M)  # (47): (33) applied to (46)
    return Outcome(
        printed,
        against_print=compare_terms(p[0], ms, [f_of_m] * 3, "dual", env),
        printed=printed,
        note="the printed product, expanded and reduced modulo eps^2 (shown), is (47)",
    )


@claim(
    "(48)-(49) redundancy",
    label="(49)",
    section=SEC,
    title="(48) follows from (49) by A_i <-> B_i and eps -> -eps",
    printed="sentence: (48)-(49) redundancy",
)
def _redundancy(p: PrintedForms) -> Outcome:
    lq, rq = example_factors()
    return Outcome(lq, checks=prove_equal(list(lq), [sp.sympify(x, strict=True).subs(eps, -eps) for x in rq], "dual"))


def _approximation(m: Any, d: Any) -> ImmutableMatrix:
    """(50) as a formula in the entries of any 4 x 4 matrix and delta: F of (33) with eps replaced by 1/delta."""
    return ImmutableMatrix(F(ImmutableMatrix(m), check=False).subs(eps, 1 / sp.sympify(d, strict=True)))


#: M~~ of (50) as a term: the approximation of (46) with 1/delta
APPROXIMATION = call("approx", EXAMPLE_M, delta)
APPROXIMATION_ENV = PAPER.with_(names={"approx": _approximation, "M~~": APPROXIMATION})


@claim(
    "(50)",
    section=SEC,
    title="The approximation of M by a near-rotation with 1/delta",
)
def _eq50(p: PrintedForms) -> Outcome:
    named_, matrix = members(p[0], 2, "M~~ = matrix")
    printed = ImmutableMatrix(p.read(1))
    derived = rotation4d_approximation(example_m(), delta)
    x = sp.Symbol("x", positive=True)
    gram = (derived.T * derived).subs(delta, 1 / x)
    return Outcome(
        derived,
        checks=[prove(gram, I4, "series", small=x)],
        against_print=compare_terms(p[0], [named_, matrix], [APPROXIMATION] * 2, "expand", APPROXIMATION_ENV),
        fixes=[Fix(matrix=0, derived=derived)],
        printed=printed,
        note="(33) with eps replaced by 1/delta; orthogonal to first order in 1/delta",
    )


@claim("det (50)", label="(50)", section=SEC, title="det of (50)", printed="det (50)", expect="erratum")
def _det50(p: PrintedForms) -> Outcome:
    derived = sp.expand(rotation4d_approximation(example_m(), delta).det())
    named_, value = members(p[0], 2, "det(M~~) = value")
    printed = p.read(1)
    det = Term.fn("det", APPROXIMATION)
    return Outcome(
        derived,
        against_print=compare_terms(p[0], [named_, value], [det, det], "cancel", APPROXIMATION_ENV),
        fixes=[Fix(span=p[0].span_of(p.member(1)), new=sp.latex(derived))],
        printed=printed,
        correction="det = 1 + 74/delta^2 (the printed 1 - 5/delta^2 is not what (50) gives; "
        "at delta = 100 the determinant is 1.0074)",
    )


@cache
def _float_factors(pivot: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    m = np.array(rotation4d_approximation(example_m(), 100).evalf(), dtype=float)
    lq, rq = cayley_factor(m, pivot, check=False)
    return lq, rq


def _reproducing_pivots(printed_l: object, printed_r: object) -> list[tuple[int, int]]:
    want_l = [float(x) for x in left_coefficients(printed_l)]
    want_r = [float(x) for x in right_coefficients(printed_r)]
    hits = []
    for i in range(1, 5):
        for j in range(1, 5):
            lq, rq = _float_factors((i, j))
            if np.allclose(np.round(lq, 4), want_l, atol=1e-9) and np.allclose(np.round(rq, 4), want_r, atol=1e-9):
                hits.append((i, j))
    return hits


def _delta_claim(p: PrintedForms, left: bool) -> Outcome:
    lq, rq = _float_factors((1, 1))
    coeffs = lq if left else rq
    mat = (left_isoclinic if left else right_isoclinic)([sp.Float(float(x)) for x in coeffs])
    members(p[0], 3, "M~~^L = matrix = quaternion")
    printed_matrix = ImmutableMatrix(p.read(1))
    printed_coeffs = (left_coefficients if left else right_coefficients)(p.read(2))
    mine, other = p[0].read(2), p[1].read(2)
    hits = _reproducing_pivots(*((mine, other) if left else (other, mine)))
    named_ = ImmutableMatrix(p.read(0, Env(names={"M~~^L": mat, "M~~^R": mat})))
    # the same procedure (62)-(65) in exact arithmetic on the rational (50) at delta = 100: what the floats round
    exact_l, exact_r = cayley_factor(rotation4d_approximation(example_m(), 100), pivot=(1, 1), check=False)
    return Outcome(
        tuple(sp.radsimp(x) for x in (exact_l if left else exact_r)),
        against_print=compare(
            [named_, printed_matrix, list(printed_coeffs)], [mat, mat, list(coeffs)], "decimal", decimals=4
        ),
        printed=printed_coeffs,
        note="floats, as in the paper (at delta = 100 the matrix (50) is not exactly orthogonal), beside the same "
        "steps in exact arithmetic; pivots (i, j) of "
        "(63)-(65) that reproduce the printed 4 decimals of both (51) and (52): "
        + (", ".join(f"({i}, {j})" for i, j in hits) or "none")
        + " (the appendix's procedure is (1, 1))",
    )


@claim(
    "(51)",
    section=SEC,
    title="Left factor of (50) at delta = 100",
    printed=("(51)", "(52)"),
    auxiliary=("(52)",),
)
def _eq51(p: PrintedForms) -> Outcome:
    return _delta_claim(p, True)


@claim(
    "(52)",
    section=SEC,
    title="Right factor of (50) at delta = 100",
    printed=("(52)", "(51)"),
    auxiliary=("(51)",),
)
def _eq52(p: PrintedForms) -> Outcome:
    return _delta_claim(p, False)
