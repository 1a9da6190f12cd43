"""Section VI: kinematic equations (35)-(39) and screw motions (40)-(42)."""

from __future__ import annotations

import re
from functools import cache

import sympy as sp
from sympy import ImmutableMatrix

from ..algebra import I4, B, left_isoclinic, right_isoclinic
from ..cayley import cayley_factor, isoclinic_factors
from ..claims import claim
from ..dual import Dual, dcos, dsin, dual_product, eps, split_dual, truncate
from ..motions import homogeneous, rotation3_from_unit_quaternion, rotation_about_axis, translation, translation_along
from ..motions import rotation4d_from_homogeneous as F
from ..transcription import evaluate_units, read
from ._common import Outcome, members, prove_equal, sym, syms

SEC = "VI"
theta, d = sym("theta"), sym("d")
n = syms("n_x", "n_y", "n_z")
c, s = syms("c", "s")  # cos(theta/2), sin(theta/2)
UNIT_N = sum(v**2 for v in n) - 1
HALF = c**2 + s**2 - 1
tvars = [syms(f"u_{k}x", f"u_{k}y", f"u_{k}z") for k in range(3)]
#: three fixed rational rotations (unit quaternions (a, b, c, d)/|.|, rational matrices), generic translations
QUATS = ((1, 1, 1, 1), (1, 2, 4, 2), (2, 3, 6, 0))  # norms 2, 5, 7: rational rotations


def rational_rotation(q: tuple[int, int, int, int]) -> ImmutableMatrix:
    norm = sp.sqrt(sum(x**2 for x in q))
    return rotation3_from_unit_quaternion([sp.Integer(x) / norm for x in q])


@cache
def chain() -> tuple[ImmutableMatrix, ...]:
    return tuple(ImmutableMatrix(translation(t) * rational_rotation(q)) for t, q in zip(tvars, QUATS))


@cache
def dual_factors(m: ImmutableMatrix) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    return isoclinic_factors(F(m))


@claim(
    "(35)",
    label="(35)",
    section=SEC,
    title="The kinematic equation M0 = M1 M2 ... Mn",
    printed="DISPLAYS:(35)",
    kind="definition",
)
def _eq35() -> Outcome:
    ms = chain()
    m0 = ImmutableMatrix(ms[0] * ms[1] * ms[2])
    rot = ImmutableMatrix(m0[:3, :3])
    return Outcome(
        m0,
        support=[
            prove_equal(m0[3, :], sp.Matrix([[0, 0, 0, 1]]), "expand"),
            prove_equal(rot.T * rot, sp.eye(3), "cancel"),
        ],
        note="checked on a chain of three motions (rational rotations, symbolic translations): "
        "the product is again a rigid motion",
    )


@claim("(36)", label="(36)", section=SEC, title="F(M0) = F(M1) F(M2) ... F(Mn)", printed="DISPLAYS:(36)")
def _eq36() -> Outcome:
    ms = chain()
    lhs = F(ImmutableMatrix(ms[0] * ms[1] * ms[2]))
    rhs = dual_product(F(ms[0]), F(ms[1]), F(ms[2]))
    return Outcome(
        rhs,
        comparison=prove_equal(lhs, rhs, "dual"),
        note="three motions; for any n by induction from the generic F homomorphism of (33)",
    )


@claim("(37)", label="(37)", section=SEC, title="M0^L M0^R = M1^L M1^R M2^L M2^R ...", printed="DISPLAYS:(37)")
def _eq37() -> Outcome:
    ms = chain()
    m0 = ImmutableMatrix(ms[0] * ms[1] * ms[2])
    l0, r0 = dual_factors(m0)
    facs = [dual_factors(m) for m in ms]
    rhs = dual_product(facs[0][0], facs[0][1], facs[1][0], facs[1][1], facs[2][0], facs[2][1])
    return Outcome(
        rhs,
        support=[prove_equal(dual_product(l0, r0), F(m0), "dual")],
        comparison=prove_equal(dual_product(l0, r0), rhs, "dual"),
        note="every factor from Cayley's factorization (appendix) of the dual matrices",
    )


def _products_equal(which: int) -> Outcome:
    ms = chain()
    m0 = ImmutableMatrix(ms[0] * ms[1] * ms[2])
    f0 = dual_factors(m0)[which]
    facs = [dual_factors(m)[which] for m in ms]
    prod = dual_product(facs[0], facs[1], facs[2])
    same = prove_equal(f0, prod, "dual")
    opposite = prove_equal(f0, -prod, "dual")
    result = same if same.holds else opposite
    return Outcome(
        prod,
        comparison=result,
        note="equal up to the common sign of the double cover"
        + (" (here with the opposite sign)" if not same.holds and opposite.holds else ""),
    )


@claim("(38)", label="(38)", section=SEC, title="M0^L = M1^L M2^L ... Mn^L", printed="DISPLAYS:(38)")
def _eq38() -> Outcome:
    return _products_equal(0)


@claim("(39)", label="(39)", section=SEC, title="M0^R = M1^R M2^R ... Mn^R", printed="DISPLAYS:(39)")
def _eq39() -> Outcome:
    return _products_equal(1)


@claim(
    "(39) exchange",
    label="(39)",
    section=SEC,
    title="Either of (38), (39) follows from the other by A_i <-> B_i and eps -> -eps",
)
def _exchange() -> Outcome:
    outs = []
    for m in chain():
        lq, rq = cayley_factor(F(m))
        outs.append(prove_equal(list(lq), [sp.sympify(x).subs(eps, -eps) for x in rq], "dual"))
    ok = all(p.holds for p in outs)
    return Outcome(
        [o.holds for o in outs],
        comparison=outs[0] if not ok else outs[-1],
        note="for each factor of the chain, l(eps) = r(-eps) coefficient by coefficient",
    )


def _rotation_cs() -> ImmutableMatrix:
    """R_n(theta) with cos(theta) = c^2 - s^2, sin(theta) = 2 c s (c, s the half-angle cosine and sine)."""
    return ImmutableMatrix(rotation_about_axis(n, theta).subs({sp.cos(theta): c**2 - s**2, sp.sin(theta): 2 * c * s}))


@cache
def screw_cs() -> ImmutableMatrix:
    """S = R_n(theta) T_n(d) of (40), in half-angle variables."""
    return ImmutableMatrix(_rotation_cs() * translation_along(n, d))


@claim(
    "(40)",
    label="(40)",
    section=SEC,
    title="Screw motion S = R_n(theta) T_n(d)",
    printed="DISPLAYS:(40)",
    kind="definition",
)
def _eq40() -> Outcome:
    rot = _rotation_cs()
    tr = translation_along(n, d)
    return Outcome(
        screw_cs(),
        support=[prove_equal(rot * tr, tr * rot, "reduce", constraints=[UNIT_N, HALF])],
        note="checked: the rotation and the translation along its axis commute (R_n n = n)",
    )


NB = n[0] * B[0] + n[1] * B[1] + n[2] * B[2]


@cache
def right_factor_screw() -> ImmutableMatrix:
    """The right-isoclinic factor of F(S), by (39): (c I + s n.B)(I + eps d/2 n.B), truncated."""
    return truncate((c * I4 + s * NB) * (I4 + eps * d / 2 * NB))


def _first_rows_of_brackets(latex: str) -> str:
    """(41) as reconstructed: each two-line bracket of the extraction replaced by its first line."""
    return re.sub(r"\\begin\{bmatrix\}(.*?)\\\\.*?\\end\{bmatrix\}", r"(\1)", latex, flags=re.S)


def _cs(e: object) -> object:
    return sp.sympify(e).subs({sp.cos(theta / 2): c, sp.sin(theta / 2): s})


@claim(
    "(41)",
    label="(41)",
    section=SEC,
    title="S^R = [cos - eps d/2 sin] I + [sin + eps d/2 cos] (n.B)",
    printed="DISPLAYS:(41)",
)
def _eq41() -> Outcome:
    rhs = members("(41)")[1]
    printed = ImmutableMatrix(evaluate_units(read(_first_rows_of_brackets(rhs)))).applyfunc(_cs)
    derived = right_factor_screw()
    return Outcome(
        derived,
        comparison=prove_equal(printed, derived, "dual", constraints=[UNIT_N]),
        printed=printed,
        note="layout reconstructed: the extraction shows each coefficient as a two-line bracket whose second line "
        "repeats the other coefficient; the first line of each bracket is read (the only reading that is a "
        "coefficient of I and of n.B respectively)",
    )


@claim(
    "(42)",
    label="(42)",
    section=SEC,
    title="S^R = cos(theta_hat/2) I + sin(theta_hat/2) (n.B), theta_hat = theta + eps d",
    printed="DISPLAYS:(42)",
)
def _eq42() -> Outcome:
    half = Dual(theta / 2, d / 2)
    cosd, sind = dcos(half), dsin(half)
    derived = ImmutableMatrix(cosd.expr * I4 + sind.expr * NB).applyfunc(lambda e: _cs(sp.expand(e)))
    thetahat = sym("thetahat")
    printed_raw = evaluate_units(read(members("(42)")[1]))
    printed = ImmutableMatrix(printed_raw).applyfunc(
        lambda e: _cs(e.subs({sp.cos(thetahat / 2): cosd.expr, sp.sin(thetahat / 2): sind.expr}))
    )
    # the factor also rebuilds F(S) with its left partner l(eps) = r(-eps) (A_i <-> B_i)
    rq = [cosd, sind * n[0], sind * n[1], sind * n[2]]
    rq_cs = [Dual(_cs(x.real), _cs(x.dual)).expr for x in rq]
    lq_cs = [sp.expand(x).subs(eps, -eps) for x in rq_cs]
    rebuilt = dual_product(left_isoclinic(lq_cs), right_isoclinic(rq_cs))
    return Outcome(
        derived,
        support=[
            prove_equal(derived, right_factor_screw(), "dual", constraints=[UNIT_N]),
            prove_equal(rebuilt, F(screw_cs(), check=False), "dual", constraints=[UNIT_N, HALF]),
        ],
        comparison=prove_equal(printed, derived, "dual"),
        printed=printed,
        note="cos and sin of the dual angle by f(a + eps b) = f(a) + eps b f'(a); it equals (41) and, with its "
        "A/B-exchanged partner, rebuilds F(S)",
    )


@claim("dual Taylor", label="(42)", section=SEC, title="f(a + eps b) = f(a) + eps b f'(a): sin, cos of dual numbers")
def _taylor() -> Outcome:
    a, b, h = sp.symbols("a b h", real=True)
    derived = [dsin(Dual(a, b)).expr, dcos(Dual(a, b)).expr]
    # the eps-linear part is the exact first-order Taylor term of f(a + h b) at h = 0
    series = [sp.sin(a + h * b), sp.cos(a + h * b)]
    pairs = [split_dual(x) for x in derived]
    support = [prove_equal(pp[0] + h * pp[1], sr, "series", small=h) for pp, sr in zip(pairs, series)]
    printed = [sp.sin(a) + eps * b * sp.cos(a), sp.cos(a) - eps * b * sp.sin(a)]
    return Outcome(
        derived,
        support=support,
        comparison=prove_equal(derived, printed, "dual"),
        note="sin(a + eps b) = sin a + eps b cos a, cos(a + eps b) = cos a - eps b sin a [43, p. 3]",
    )


__all__: list[str] = ["chain", "dual_factors", "screw_cs", "right_factor_screw", "homogeneous"]
