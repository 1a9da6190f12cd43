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
from derivations.core.dual import Dual, dacos, dcos, dsin, dual_product, eps, split_dual, truncate
from derivations.core.evaluate import Env
from derivations.core.motions import (
    ELEMENTARY_MOTIONS,
    general_screw,
    homogeneous_from_unit_quaternion,
    rotation4d_approximation,
    rotation_about_axis,
    rotation_y,
    rotation_z,
    translation,
    translation_along,
)
from derivations.core.motions import rotation4d_from_homogeneous as F
from derivations.core.terms import Term, key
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
    screw_factors,
    sym,
    syms,
)

SEC = "VII"
theta, d, q, delta = sym("theta"), sym("d"), sym("q"), sym("delta")
theta_hat = sym("thetahat")  # the dual angle theta + eps d of (54), as the reader names it
cq = syms("c_0", "c_1", "c_2", "c_3")  # the quaternion of C
pv = syms("p_x", "p_y", "p_z")
nv = syms("n_x", "n_y", "n_z")
C_, S_ = syms("C", "S")  # cos(theta), sin(theta)
ch, sh = syms("c", "s")  # cos(theta/2), sin(theta/2)
UNIT_C = sum(v**2 for v in cq) - 1
UNIT_P = sum(v**2 for v in pv) - 1
UNIT_N = sum(v**2 for v in nv) - 1
#: the general screw of (53)-(55): |n| = 1, c = cos(theta/2), s = sin(theta/2)
GENERAL_SCREW = Hypotheses(
    constraints=(UNIT_N, ch**2 + sh**2 - 1), trig=((ch, sp.cos(theta / 2)), (sh, sp.sin(theta / 2)))
)


def _rodrigues(axis: tuple, cos_: sp.Expr, sin_: sp.Expr) -> ImmutableMatrix:
    return ImmutableMatrix(rotation_about_axis(axis, theta).subs({sp.cos(theta): cos_, sp.sin(theta): sin_}))


def _rodrigues_at(axis: tuple, angle: sp.Expr) -> ImmutableMatrix:
    """The rotation about ``axis`` by the printed angle, cos(theta) and sin(theta) written C and S."""
    return ImmutableMatrix(rotation_about_axis(axis, angle).subs({sp.cos(theta): C_, sp.sin(theta): S_}))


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


@cache
def example_m() -> ImmutableMatrix:
    """M of (46), derived: T_x(4) T_y(-3) T_z(7) R_y(pi/2) R_z(pi/2)."""
    return ImmutableMatrix(translation((4, -3, 7)) * rotation_y(sp.pi / 2) * rotation_z(sp.pi / 2))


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
def example_factors() -> tuple[tuple, tuple]:
    lq, rq = cayley_factor(F(example_m()))
    return tuple(lq), tuple(rq)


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


@claim(
    "(53)",
    section=SEC,
    title="The general screw S = T_p(q) R_n(theta) T_n(d) T_p(-q)",
    kind="definition",
    given=Hypotheses(constraints=(UNIT_N, C_**2 + S_**2 - 1)),
)
def _eq53(p: PrintedForms) -> Outcome:
    s_ = general_screw(nv, pv, q, theta, d).subs({sp.cos(theta): C_, sp.sin(theta): S_})
    point = sp.Matrix([q * pv[0], q * pv[1], q * pv[2], 1])
    moved = s_ * point
    want = point + sp.Matrix([d * nv[0], d * nv[1], d * nv[2], 0])
    env = Env(
        names={
            "S": ImmutableMatrix(s_),
            "T_p": lambda a: translation_along(pv, a),
            "R_n": lambda a: _rodrigues_at(nv, a),
            "T_n": lambda a: translation_along(nv, a),
        }
    )
    printed = [p.read(k, env) for k in range(2)]
    return Outcome(
        ImmutableMatrix(s_),
        checks=[prove(moved, want, "reduce")],
        against_print=compare(printed, [ImmutableMatrix(s_)] * 2, "expand"),
        printed=printed,
        note="checked: the point q p of the axis slides by d along n (Chasles); C = cos(theta), S = sin(theta), "
        "|n| = 1",
    )


NB = nv[0] * B_[1] + nv[1] * B_[2] + nv[2] * B_[3]
PB = pv[0] * B_[1] + pv[1] * B_[2] + pv[2] * B_[3]


@cache
def screw_right_factor() -> ImmutableMatrix:
    """The right factor of F(S), S of (53), as the product of the right factors by (39), (34), (42)."""
    half = Dual(theta / 2, d / 2)
    core = dcos(half).expr * I4 + dsin(half).expr * NB
    return dual_product(I4 + eps * q / 2 * PB, core, I4 - eps * q / 2 * PB)


def _half(e: object) -> object:
    return sp.expand(sp.sympify(e, strict=True).subs({sp.cos(theta / 2): ch, sp.sin(theta / 2): sh}))


def dual_angle(p: PrintedForms, k: int) -> dict[sp.Expr, sp.Expr]:
    """cos and sin of theta_hat/2 as dual numbers, with theta_hat read from the printed definition
    theta_hat = theta + eps d (form ``k`` of the claim), by f(a + eps b) = f(a) + eps b f'(a)."""
    if p[k].member(0).op != "sym" or key(p[k].member(0)) != "thetahat":
        raise UnreadError(f"{p[k].key}: expected a definition of theta_hat")
    p[k].mark_read(p[k].member(0))
    value = sp.expand(p[k].read(1))
    half = Dual(*(sp.expand(v / 2) for v in split_dual(value)))
    return {sp.cos(theta_hat / 2): dcos(half).expr, sp.sin(theta_hat / 2): dsin(half).expr}


@claim(
    "(54)",
    section=SEC,
    title="S^R as the product of three right factors",
    printed=("(54)", "theta hat (54)"),
    given=GENERAL_SCREW,
)
def _eq54(p: PrintedForms) -> Outcome:
    members(p[0], 2, "S~^R = a bracket of three factors")
    raw = p.read(1)
    printed = truncate(ImmutableMatrix(raw).subs(dual_angle(p, 1)))
    derived = screw_right_factor()
    rq = right_coefficients(derived)
    lq = [sp.expand(x).subs(eps, -eps) for x in rq]
    rebuilt = dual_product(left_isoclinic(lq), derived).applyfunc(_half)
    target = F(general_screw(nv, pv, q, theta, d), check=False).subs(
        {sp.cos(theta): ch**2 - sh**2, sp.sin(theta): 2 * sh * ch}
    )
    named_ = ImmutableMatrix(p.read(0, Env(names=screw_factors(derived), dual=True)))
    return Outcome(
        derived,
        checks=[prove(rebuilt, target, "dual")],
        against_print=compare([named_, printed], [derived, derived], "dual"),
        printed=printed,
        note="T_p(q) and T_p(-q) by (34), the screw of (40) by (42), multiplied in the order of (53) by (39)",
    )


@claim(
    "(55)",
    section=SEC,
    title="S^R = cos(theta_hat/2) I + sin(theta_hat/2) (n_hat.B), n_hat = n + eps q p x n",
    printed=("(55)", "n hat (55)", "theta hat (54)"),
    given=GENERAL_SCREW,
    auxiliary=("theta hat (54)",),
)
def _eq55(p: PrintedForms) -> Outcome:
    members(p[0], 2, "S~^R = cos(theta_hat/2) I + sin(theta_hat/2) (n_hat.B)")
    # n_hat as the text defines it after (55): its components named, then their value in vector notation
    names_of = p[1].member(1)
    components = (
        [key(x) if x.op == "sym" else "" for x in names_of.args[0].args]
        if names_of.op == "T" and names_of.args[0].op == "tuple"
        else []
    )
    if components != ["nhat_x", "nhat_y", "nhat_z"] or p[1].member(0).op != "name" or key(p[1].member(0)) != "nhat":
        raise UnreadError("n hat (55): expected n_hat = (n_x hat, n_y hat, n_z hat)^T = ...")
    p[1].mark_read(p[1].member(0))
    p[1].mark_read(names_of)
    value = p[1].read(2, Env(names={"p": ImmutableMatrix(pv), "n": ImmutableMatrix(nv)}))
    nhat = {sym(c): value[k] for k, c in enumerate(components)}
    raw = ImmutableMatrix(p.read(1))
    printed = truncate(raw.subs(nhat).subs(dual_angle(p, 2)))
    derived = screw_right_factor()
    named_ = ImmutableMatrix(p.read(0, Env(names=screw_factors(derived), dual=True)))
    return Outcome(
        derived,
        against_print=compare(
            [named_.applyfunc(_half), printed.applyfunc(_half)], [derived.applyfunc(_half)] * 2, "dual"
        ),
        printed=printed,
        note="(54) = (55) modulo |n| = 1 and cos^2 + sin^2 = 1; it rests on (p.B)(n.B) - (n.B)(p.B) = 2 (p x n).B",
    )


@cache
def screw_parameters() -> dict[str, Any]:
    """theta_hat, n, and the moment q p x n read off (49) through (55)."""
    _, rq = example_factors()
    r0 = Dual.from_expr(rq[0])
    vec = [Dual.from_expr(x) for x in rq[1:]]
    half = dacos(r0)  # theta_hat / 2
    thetahat = Dual(2 * half.real, 2 * half.dual)
    s_half = dsin(half)
    n_dir = [sp.radsimp(v.real / s_half.real) for v in vec]
    # n_hat sin(theta_hat/2) = vec  =>  n_hat = vec / sin(theta_hat/2) = n + eps m
    nhat = [v / s_half for v in vec]
    moment = [sp.radsimp(sp.nsimplify(x.dual)) for x in nhat]
    return {"theta_hat": thetahat, "n": n_dir, "moment": moment, "theta": thetahat.real, "d": thetahat.dual}


#: The coefficients of I, B_1, B_2, B_3 in (55), S^R = cos(theta_hat/2) I + sin(theta_hat/2) (n_hat . B): what
#: the left-hand sides of (56)-(59) name.
COEFFICIENTS_55 = (sp.cos(theta_hat / 2), *(sym(f"nhat_{a}") * sp.sin(theta_hat / 2) for a in "xyz"))


def _identification(p: PrintedForms, k: int) -> Outcome:
    _, rq = example_factors()
    printed = p.read(1)
    return Outcome(
        rq[k],
        against_print=[
            compare(p.read(0), COEFFICIENTS_55[k], "dual"),  # the left-hand side names coefficient k of (55)
            compare(printed, rq[k], "dual"),
        ],
        printed=printed,
        note="the coefficient of " + ("I" if k == 0 else f"B_{k}") + " in (49), identified with (55)",
    )


for _k in range(4):
    claim(
        f"({56 + _k})",
        label=f"({56 + _k})",
        section=SEC,
        title=f"Identification of (49) with (55), coefficient {_k}",
        printed=f"({56 + _k})",
    )((lambda k: lambda p: _identification(p, k))(_k))


def _vector(p: PrintedForms, index: int) -> list:
    m = p.member(index)
    if m.op != "T" or m.args[0].op != "tuple":
        raise UnreadError(f"{p[0].key}: expected a column vector (...)^T as member {index}")
    return list(p.value(m))


@claim(
    "screw theta",
    label="(56)",
    section=SEC,
    title="theta_hat = 2 pi/3 + eps 8/sqrt(3) from (56)",
    printed="screw theta (56)",
)
def _screw_theta(p: PrintedForms) -> Outcome:
    par = screw_parameters()
    members(p[0], 3, "theta_hat = theta + eps d = value")
    derived = par["theta_hat"].expr
    # theta_hat, theta and d are the screw parameters of (46), as derived from (49) and (55)
    env = Env(scalars={"thetahat": derived, "theta": par["theta"], "d": par["d"]}, dual=True)
    printed = p.read(2, env)
    return Outcome(
        derived,
        against_print=compare([p.read(k, env) for k in range(3)], [derived] * 3, "dual"),
        printed=printed,
        note="theta_hat / 2 = acos(1/2 - 2 eps) in dual arithmetic",
    )


@claim(
    "screw n",
    label="(57)-(59)",
    section=SEC,
    title="n = (1, 1, 1)/sqrt(3) from (57)-(59)",
    printed="screw n (57)-(59)",
)
def _screw_n(p: PrintedForms) -> Outcome:
    par = screw_parameters()
    members(p[0], 2, "n = (...)^T")
    printed = _vector(p, 1)
    named_ = list(p.read(0, Env(names={"n": ImmutableMatrix(par["n"])})))
    return Outcome(par["n"], against_print=compare([named_, printed], [par["n"], par["n"]], "cancel"), printed=printed)


@claim(
    "screw moment",
    label="(57)-(59)",
    section=SEC,
    title="The moment q p x n of the screw axis of (46)",
    printed="screw moment (57)-(59)",
    expect="erratum",
)
def _screw_moment(p: PrintedForms) -> Outcome:
    par = screw_parameters()
    m = par["moment"]
    n_ = par["n"]
    members(p[0], 2, "q p x n = (...)^T")
    printed = _vector(p, 1)
    # independent check: the screw with this axis (point n x m, closest to the origin) rebuilds M exactly
    foot = sp.Matrix(n_).cross(sp.Matrix(m))
    qq = sp.sqrt(sum(x**2 for x in foot))
    pp = [sp.radsimp(x / qq) for x in foot]
    # q p x n with the axis point q p = n x m: the printed left-hand side names the derived moment
    env = Env(scalars={"q": qq}, names={"p": ImmutableMatrix(pp), "n": ImmutableMatrix(n_)})
    named_ = [sp.radsimp(x) for x in p.read(0, env)]
    rebuilt = general_screw(n_, pp, qq, par["theta"], par["d"]).applyfunc(sp.radsimp)
    orth = sp.radsimp(sum(a * b for a, b in zip(m, n_)))
    printed_orth = sp.radsimp(sp.expand(sum(a * b for a, b in zip(printed, n_))))
    return Outcome(
        m,
        checks=[prove(rebuilt, example_m(), "cancel"), prove(orth, 0, "cancel")],
        against_print=[compare(named_, m, "cancel"), compare(printed, m, "cancel")],
        printed=printed,
        note="the derived moment is orthogonal to n and the screw through the point n x m = (7/3, -10/3, 1) with "
        f"theta = 2 pi/3, d = 8/sqrt(3) rebuilds (46) exactly; the printed moment has m.n = {printed_orth} != 0",
        correction="q p x n = (-13 sqrt(3)/9, -4 sqrt(3)/9, 17 sqrt(3)/9) = (-13, -4, 17)/(3 sqrt(3))",
        fixes=[Fix(span=p[0].span_of(p.member(1)), new=r"\left(" + ", ".join(sp.latex(x) for x in m) + r"\right)^T")],
    )


__all__: list[str] = ["example_m", "example_factors", "screw_parameters", "translation_along", "split_dual"]
