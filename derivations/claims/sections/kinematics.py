"""Section VI: kinematic equations (35)-(39) and screw motions (40)-(42)."""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Comparison, claim
from derivations.core.algebra import B_, I4, left_isoclinic, right_isoclinic
from derivations.core.cayley import cayley_factor, isoclinic_factors
from derivations.core.dual import Dual, dcos, dsin, dual_product, eps, split_dual, truncate
from derivations.core.evaluate import Env
from derivations.core.motions import (
    homogeneous,
    homogeneous_from_unit_quaternion,
    rotation_about_axis,
    translation,
    translation_along,
)
from derivations.core.motions import rotation4d_from_homogeneous as F
from derivations.paper import UnreadError
from derivations.paper.forms import preorder

from ._common import (
    Hypotheses,
    Outcome,
    PrintedForms,
    all_of,
    compare,
    members,
    prove,
    prove_equal,
    screw_factors,
    sym,
    syms,
    up_to_sign,
)
from ._examples import dual_angle

SEC = "VI"
theta, d = sym("theta"), sym("d")
n = syms("n_x", "n_y", "n_z")
c, s = syms("c", "s")  # cos(theta/2), sin(theta/2)
UNIT_N = sum(v**2 for v in n) - 1
HALF = c**2 + s**2 - 1
tvars = [syms(f"u_{k}x", f"u_{k}y", f"u_{k}z") for k in range(3)]
#: three fixed rational rotations (unit quaternions (a, b, c, d)/|.|, rational matrices), generic translations
QUATS = ((1, 1, 1, 1), (1, 2, 4, 2), (2, 3, 6, 0))  # norms 2, 5, 7: rational rotations
CHAIN_NOTE = (
    "M_k = T(u_k) R(q_k): u_k = (u_kx, u_ky, u_kz) symbolic translations, R(q_k) the rotations of the fixed "
    "rational unit quaternions q_1 = (1,1,1,1)/2, q_2 = (1,2,4,2)/5, q_3 = (2,3,6,0)/7"
)


def rational_rotation(q: tuple[int, int, int, int]) -> ImmutableMatrix:
    norm = sp.sqrt(sum(x**2 for x in q))
    return homogeneous_from_unit_quaternion([sp.Integer(x) / norm for x in q])


@cache
def chain() -> tuple[ImmutableMatrix, ...]:
    return tuple(ImmutableMatrix(translation(t) * rational_rotation(q)) for t, q in zip(tvars, QUATS))


@cache
def dual_factors(m: ImmutableMatrix) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    return isoclinic_factors(F(m))


@claim(
    "(35)",
    section=SEC,
    title="The kinematic equation M0 = M1 M2 ... Mn",
    kind="definition",
)
def _eq35(p: PrintedForms) -> Outcome:
    ms = chain()
    m0 = ImmutableMatrix(ms[0] * ms[1] * ms[2])
    rot = ImmutableMatrix(m0[:3, :3])
    env = Env(names={"M_0": m0, "M_1": ms[0], "M_2": ms[1], "M_n": ms[2]}, dots=False)
    printed = [p.read(k, env) for k in range(2)]
    return Outcome(
        m0,
        checks=[
            prove_equal(m0[3, :], sp.Matrix([[0, 0, 0, 1]]), "expand"),
            prove_equal(rot.T * rot, sp.eye(3), "cancel"),
        ],
        against_print=compare(printed, [m0, m0], "expand"),
        printed=printed,
        note="checked on a chain of three motions (rational rotations, symbolic translations; n = 3, the printed "
        "M_1 M_2 ... M_n read as M_1 M_2 M_3): the product is again a rigid motion",
    )


def _chain_names(kind: str, values: list) -> dict[str, object]:
    r"""The keys of the chain (35)-(39), n = 3: ``M~_k{kind}`` (the printed \tilde{\mathbf{M}}_k^L, ...) for
    k = 0..3, with ``M_n`` the last factor, M_3 (the printed M_1 M_2 ... M_n read as M_1 M_2 M_3, the ellipsis
    dropped)."""
    sup = kind.lstrip("^")
    names: dict[str, object] = {}
    for k, v in enumerate(values):
        names[f"M~_{k}" + (f"^{sup}" if sup else "")] = v
    names["M~_n" + (f"^{sup}" if sup else "")] = values[3]
    return names


@cache
def _chain_images() -> tuple[ImmutableMatrix, ...]:
    """F(M_0), F(M_1), F(M_2), F(M_3) for the chain M_0 = M_1 M_2 M_3."""
    ms = chain()
    return (F(ImmutableMatrix(ms[0] * ms[1] * ms[2])), *(F(m) for m in ms))


@cache
def _chain_factors() -> tuple[tuple[ImmutableMatrix, ImmutableMatrix], ...]:
    """Cayley's factors (appendix) of F(M_0), ..., F(M_3)."""
    ms = chain()
    return (dual_factors(ImmutableMatrix(ms[0] * ms[1] * ms[2])), *(dual_factors(m) for m in ms))


@claim(
    "(36)",
    section=SEC,
    title="F(M0) = F(M1) F(M2) ... F(Mn)",
)
def _eq36(p: PrintedForms) -> Outcome:
    images = list(_chain_images())
    rhs = dual_product(*images[1:])
    env = Env(names=_chain_names("", images), dual=True, dots=False)
    printed = [p.read(k, env) for k in range(2)]
    return Outcome(
        rhs,
        checks=[prove_equal(images[0], rhs, "dual")],
        against_print=compare(printed, [images[0], images[0]], "dual"),
        printed=printed,
        note="three motions (n = 3); for any n by induction from the generic F homomorphism of (33); " + CHAIN_NOTE,
    )


@claim(
    "(37)",
    section=SEC,
    title="M0^L M0^R = M1^L M1^R M2^L M2^R ...",
)
def _eq37(p: PrintedForms) -> Outcome:
    facs = _chain_factors()
    rhs = dual_product(*(f for pair in facs[1:] for f in pair))
    names = {**_chain_names("^L", [f[0] for f in facs]), **_chain_names("^R", [f[1] for f in facs])}
    env = Env(names=names, dual=True, dots=False)
    printed = [p.read(k, env) for k in range(2)]
    f0 = _chain_images()[0]
    return Outcome(
        rhs,
        checks=[prove_equal(dual_product(*facs[0]), f0, "dual"), prove_equal(rhs, f0, "dual")],
        against_print=compare(printed, [f0, f0], "dual"),
        printed=printed,
        note="every factor from Cayley's factorization (appendix) of the dual matrices; n = 3; " + CHAIN_NOTE,
    )


def _products_equal(p: PrintedForms, which: int) -> Outcome:
    both = _chain_factors()
    facs = [f[which] for f in both]
    prod = dual_product(*facs[1:])
    names = {**_chain_names("^L", [f[0] for f in both]), **_chain_names("^R", [f[1] for f in both])}
    env = Env(names=names, dual=True, dots=False)
    lhs, rhs = (p.read(k, env) for k in range(2))
    # the printed product against the derived factor of F(M_0): equal up to the sign of the double cover
    proof, sign = up_to_sign(rhs, facs[0], "dual")
    derived_sign = up_to_sign(facs[0], prod, "dual")
    return Outcome(
        prod,
        checks=[derived_sign[0]],
        against_print=[
            compare(lhs, facs[0], "dual"),
            Comparison(proof, rhs, facs[0]),
        ],
        printed=rhs,
        note="equal up to the common sign of the double cover (n = 3; "
        + CHAIN_NOTE
        + ")"
        + (" (here with the opposite sign)" if sign < 0 else ""),
    )


@claim(
    "(38)",
    section=SEC,
    title="M0^L = M1^L M2^L ... Mn^L",
)
def _eq38(p: PrintedForms) -> Outcome:
    return _products_equal(p, 0)


@claim(
    "(39)",
    section=SEC,
    title="M0^R = M1^R M2^R ... Mn^R",
)
def _eq39(p: PrintedForms) -> Outcome:
    return _products_equal(p, 1)


@claim(
    "(39) exchange",
    label="(39)",
    section=SEC,
    title="Either of (38), (39) follows from the other by A_i <-> B_i and eps -> -eps",
    printed="sentence: (38)-(39) exchange",
)
def _exchange(p: PrintedForms) -> Outcome:
    outs = []
    for m in chain():
        lq, rq = cayley_factor(F(m))
        outs.append(prove_equal(list(lq), [sp.sympify(x, strict=True).subs(eps, -eps) for x in rq], "dual"))
    return Outcome(
        [list(cayley_factor(F(m))[0]) for m in chain()],
        checks=[all_of(*outs)],
        note="shown: the left factors l of the chain; for each, l(eps) = r(-eps) coefficient by coefficient; "
        + CHAIN_NOTE,
    )


def _rotation_cs() -> ImmutableMatrix:
    """R_n(theta) with cos(theta) = c^2 - s^2, sin(theta) = 2 c s (c, s the half-angle cosine and sine)."""
    return rotation_n_cs(theta)


def rotation_n_cs(angle: sp.Expr) -> ImmutableMatrix:
    """R_n(angle) about n of (40), with cos and sin of theta in the half-angle variables c, s."""
    return ImmutableMatrix(rotation_about_axis(n, angle).subs({sp.cos(theta): c**2 - s**2, sp.sin(theta): 2 * c * s}))


@cache
def screw_cs() -> ImmutableMatrix:
    """S = R_n(theta) T_n(d) of (40), in half-angle variables."""
    return ImmutableMatrix(_rotation_cs() * translation_along(n, d))


@claim(
    "(40)",
    section=SEC,
    title="Screw motion S = R_n(theta) T_n(d)",
    kind="definition",
    given=Hypotheses(constraints=(UNIT_N, HALF), trig=((c, sp.cos(theta / 2)), (s, sp.sin(theta / 2)))),
)
def _eq40(p: PrintedForms) -> Outcome:
    rot = _rotation_cs()
    tr = translation_along(n, d)
    env = Env(names={"S": screw_cs(), "R_n": rotation_n_cs, "T_n": lambda a: translation_along(n, a)})
    printed = [p.read(k, env) for k in range(2)]
    return Outcome(
        screw_cs(),
        checks=[prove(rot * tr, tr * rot, "reduce")],
        against_print=compare(printed, [screw_cs()] * 2, "expand"),
        printed=printed,
        note="checked: the rotation and the translation along its axis commute (R_n n = n); c = cos(theta/2), "
        "s = sin(theta/2), n = (n_x, n_y, n_z) with |n| = 1",
    )


NB = n[0] * B_[1] + n[1] * B_[2] + n[2] * B_[3]
#: the screw of (40)-(42): |n| = 1, c = cos(theta/2), s = sin(theta/2)
SCREW = Hypotheses(constraints=(UNIT_N, HALF), trig=((c, sp.cos(theta / 2)), (s, sp.sin(theta / 2))))


@cache
def right_factor_screw() -> ImmutableMatrix:
    """The right-isoclinic factor of F(S), by (39): (c I + s n.B)(I + eps d/2 n.B), truncated."""
    return truncate((c * I4 + s * NB) * (I4 + eps * d / 2 * NB))


def _cs(e: object) -> object:
    return sp.sympify(e, strict=True).subs({sp.cos(theta / 2): c, sp.sin(theta / 2): s})


@claim(
    "(41)",
    section=SEC,
    title="S^R = [cos - eps d/2 sin] I + [sin + eps d/2 cos] (n.B)",
    given=SCREW,
)
def _eq41(p: PrintedForms) -> Outcome:
    lhs, rhs = members(p[0], 2, "S~^R = [..] I + [..] (n.B)")
    derived = right_factor_screw()
    # each two-line bracket of the extraction read by its first line
    printed = ImmutableMatrix(p.value(rhs, Env(bracket=lambda lines: lines[0]))).applyfunc(_cs)
    brackets = [b for b in preorder(rhs) if b.op == "bracket"]
    if len(brackets) != 2 or any(len(b.args) != 2 for b in brackets):
        raise UnreadError(f"(41): expected two two-line brackets, found {len(brackets)}")
    (first_1, second_1), (first_2, second_2) = ([_cs(p.value(x)) for x in b.args] for b in brackets)
    return Outcome(
        derived,
        against_print=[
            compare(ImmutableMatrix(p.value(lhs, Env(names=screw_factors(derived), dual=True))), derived, "dual"),
            compare(printed, derived, "dual"),
            # the reading of the layout: each bracket's second line repeats the other bracket's first line
            compare([second_1, second_2], [first_2, first_1], "dual"),
        ],
        printed=printed,
        note="c = cos(theta/2), s = sin(theta/2), |n| = 1; "
        "layout reconstructed: the extraction shows each coefficient as a two-line bracket whose second line "
        "repeats the other coefficient; the first line of each bracket is read (the only reading that is a "
        "coefficient of I and of n.B respectively)",
    )


@claim(
    "(42)",
    section=SEC,
    title="S^R = cos(theta_hat/2) I + sin(theta_hat/2) (n.B), theta_hat = theta + eps d",
    printed=("(42)", "theta hat (42)"),
    given=SCREW,
)
def _eq42(p: PrintedForms) -> Outcome:
    half = Dual(theta / 2, d / 2)
    cosd, sind = dcos(half), dsin(half)
    derived = ImmutableMatrix(cosd.expr * I4 + sind.expr * NB).applyfunc(lambda e: _cs(sp.expand(e)))
    lhs, _ = members(p[0], 2, "S~^R = cos(theta_hat/2) I + sin(theta_hat/2) (n.B)")
    printed_raw = p.read(1)
    angle = dual_angle(p, 1)
    printed = ImmutableMatrix(printed_raw).applyfunc(lambda e: _cs(sp.expand(sp.sympify(e, strict=True).subs(angle))))
    # the factor also rebuilds F(S) with its left partner l(eps) = r(-eps) (A_i <-> B_i)
    rq = [cosd, sind * n[0], sind * n[1], sind * n[2]]
    rq_cs = [Dual(_cs(x.real), _cs(x.dual)).expr for x in rq]
    lq_cs = [sp.expand(x).subs(eps, -eps) for x in rq_cs]
    rebuilt = dual_product(left_isoclinic(lq_cs), right_isoclinic(rq_cs))
    return Outcome(
        derived,
        checks=[
            prove(derived, right_factor_screw(), "dual"),
            prove(rebuilt, F(screw_cs(), check=False), "dual"),
        ],
        against_print=[
            compare(ImmutableMatrix(p.value(lhs, Env(names=screw_factors(derived), dual=True))), derived, "dual"),
            compare(printed, derived, "dual"),
        ],
        printed=printed,
        note="c = cos(theta/2), s = sin(theta/2); "
        "cos and sin of the dual angle by f(a + eps b) = f(a) + eps b f'(a); it equals (41) and, with its "
        "A/B-exchanged partner, rebuilds F(S)",
    )


@claim(
    "dual Taylor",
    label="(42)",
    section=SEC,
    title="f(a + eps b) = f(a) + eps b f'(a): sin, cos of dual numbers",
    printed=("dual Taylor", "dual Taylor result", "dual sin", "dual cos"),
)
def _taylor(p: PrintedForms) -> Outcome:
    a, b, h = sp.symbols("a b h", real=True)
    derived = [dsin(Dual(a, b)).expr, dcos(Dual(a, b)).expr]
    # the eps-linear part is the exact first-order Taylor term of f(a + h b) at h = 0
    series = [sp.sin(a + h * b), sp.cos(a + h * b)]
    pairs = [split_dual(x) for x in derived]
    checks = [prove_equal(pp[0] + h * pp[1], sr, "series", small=h) for pp, sr in zip(pairs, series)]
    # the rule as printed, f(a + eps b) -> f(a) + eps b f'(a), applied to sin and cos; then the printed results
    # the rule as printed: f applied to a + eps b, read with f := sin and f := cos (f' their derivatives)
    rules = [{"f": sp.sin, "f'": sp.cos}, {"f": sp.cos, "f'": lambda x: -sp.sin(x)}]
    rule_in = [p[0].read(0, Env(names=r)) for r in rules]
    if rule_in != [sp.sin(a + eps * b), sp.cos(a + eps * b)]:
        raise UnreadError("dual Taylor: expected the rule for f(a + eps b)")
    by_rule = [p[1].read(0, Env(names=r)) for r in rules]
    printed_lhs = [p[2].read(0), p[3].read(0)]
    printed_rhs = [p[2].read(1), p[3].read(1)]
    return Outcome(
        derived,
        checks=checks,
        against_print=[
            compare(printed_lhs, [sp.sin(a + eps * b), sp.cos(a + eps * b)], "expand"),
            compare(printed_rhs, derived, "dual"),
            compare(by_rule, derived, "dual"),
        ],
        printed=printed_rhs,
        note="sin(a + eps b) = sin a + eps b cos a, cos(a + eps b) = cos a - eps b sin a [43, p. 3]",
    )


__all__: list[str] = ["chain", "dual_factors", "screw_cs", "right_factor_screw", "homogeneous"]
