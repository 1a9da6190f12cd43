"""Section VII: the general screw (53), its dual quaternion and dual angle (54), (55), and the screw parameters
(56)-(59)."""

from __future__ import annotations

from functools import cache
from typing import Any

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Fix, claim
from derivations.core.algebra import B_, I4, left_isoclinic, right_coefficients
from derivations.core.dual import Dual, dacos, dcos, dsin, dual_product, eps, truncate
from derivations.core.evaluate import Env
from derivations.core.motions import (
    general_screw,
    translation_along,
)
from derivations.core.motions import rotation4d_from_homogeneous as F
from derivations.core.terms import key
from derivations.paper import UnreadError

from ._common import (
    Hypotheses,
    Outcome,
    PrintedForms,
    compare,
    members,
    prove,
    screw_factors,
    sym,
)
from ._examples import (
    C_,
    GENERAL_SCREW,
    S_,
    SEC,
    UNIT_N,
    _half,
    _rodrigues_at,
    ch,
    d,
    dual_angle,
    example_factors,
    example_m,
    nv,
    pv,
    q,
    sh,
    theta,
    theta_hat,
)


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


__all__: list[str] = ["screw_parameters"]
