"""Section IV: 3D rotations and ordinary quaternions, (24)-(30) and Table I."""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Fix, claim
from derivations.core.algebra import A_, B_, I4, left_coefficients, left_isoclinic, right_coefficients, right_isoclinic
from derivations.core.cayley import cayley_factor, isoclinic_factors
from derivations.core.motions import (
    ELEMENTARY_MOTIONS,
    half_angle,
    homogeneous_from_unit_quaternion,
    rotation_about_axis,
    rotation_x,
)
from derivations.core.terms import Env, key
from derivations.paper import UnreadError

from ._common import Outcome, PrintedForms, compare, prove_equal, sym, syms

SEC = "IV"
t, phi, theta = sym("t"), sym("phi"), sym("theta")
t1, t2, t3 = syms("t_1", "t_2", "t_3")
phi1, phi2, phi3 = syms("phi_1", "phi_2", "phi_3")
pq = syms("p_0", "p_1", "p_2", "p_3")
n = syms("n_x", "n_y", "n_z")
c, s = sp.symbols("c s", real=True)  # cos(theta/2), sin(theta/2)
HALF = {phi: t}
AXES = {a: (ELEMENTARY_MOTIONS[f"R_{a}"], k) for k, a in enumerate("xyz")}  # R_a of (24) and a's index


@cache
def rotation_half_angle(axis: str) -> ImmutableMatrix:
    """R_axis(phi) with t = tan(phi/2), from the trigonometric matrices of (24) and its y, z analogues."""
    return half_angle(AXES[axis][0](phi), phi, t)


#: phi_1, phi_2, phi_3 of the Cardan angles with their half-angle tangents t_1, t_2, t_3 (and phi with t)
HALF_TANGENTS = {phi1: t1, phi2: t2, phi3: t3, phi: t}


def half_angle_rotation(axis: str):  # noqa: ANN201
    """R_axis as a function of its printed angle: R_axis(phi_k) with cos, sin in t_k = tan(phi_k / 2) (Table I)."""

    def rotation(angle: sp.Expr) -> ImmutableMatrix:
        if angle not in HALF_TANGENTS:
            return AXES[axis][0](angle)
        return rotation_half_angle(axis).subs(t, HALF_TANGENTS[angle])

    return rotation


@cache
def _factors(axis: str) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    return isoclinic_factors(rotation_half_angle(axis))


@claim(
    "(24)",
    label="(24)",
    section=SEC,
    title="R_x(phi) in homogeneous coordinates",
    printed="(24)",
    kind="definition",
)
def _eq24(p: PrintedForms) -> Outcome:
    printed = ImmutableMatrix(p.read(1))
    m = rotation_x(phi)
    return Outcome(
        m,
        checks=[prove_equal(m.T * m, I4, "trig-expand"), prove_equal(m.det(), 1, "trig-expand")],
        against_print=compare(printed, m, "expand"),
        fixes=[Fix(matrix=0, derived=m)],
        printed=printed,
        note="checked: a rotation of R^4 (orthogonal, det +1), equal to the core's R_x",
    )


def _factor_claim(p: PrintedForms, which: int) -> Outcome:
    printed = ImmutableMatrix(p.read(1))
    derived = _factors("x")[which]
    return Outcome(
        derived,
        against_print=compare(printed, derived, "cancel"),
        fixes=[Fix(matrix=0, derived=derived, factor=p[0].factor_of(1))],
        printed=printed,
        note="Cayley's factorization of R_x(phi) by the appendix's procedure (pivot i = 1, j = 1), t = tan(phi/2)",
    )


@claim("(25)", label="(25)", section=SEC, title="Left-isoclinic factor of R_x(phi)", printed="(25)")
def _eq25(p: PrintedForms) -> Outcome:
    return _factor_claim(p, 0)


@claim("(26)", label="(26)", section=SEC, title="Right-isoclinic factor of R_x(phi)", printed="(26)")
def _eq26(p: PrintedForms) -> Outcome:
    return _factor_claim(p, 1)


@claim("(27)", label="(27)", section=SEC, title="R_x(phi) = (I + t A1)(I + t B1)/(t^2 + 1)", printed="(27)")
def _eq27(p: PrintedForms) -> Outcome:
    printed = p.read(1)
    derived = rotation_half_angle("x")
    left, right = _factors("x")
    return Outcome(
        derived,
        checks=[prove_equal(left * right, derived, "cancel")],
        against_print=compare(printed, derived, "cancel"),
        printed=printed,
    )


def _table_i_parts(p: PrintedForms) -> dict[str, object]:
    ps = p.members()
    if len(ps) != 4:
        raise UnreadError(f"{p[0].key}: expected 4 members (R = matrix = L . R = quaternions), found {len(ps)}")
    lr, dq = ps[2], ps[3]
    if not (lr.op == dq.op == "mul" and lr.value == dq.value == "cdot" and len(lr.args) == len(dq.args) == 2):
        raise UnreadError(f"{p[0].key}: expected two factors separated by \\cdot in the last two members")
    return {
        "transformation": ImmutableMatrix(p.value(ps[1])),
        "left": ImmutableMatrix(p.value(lr.args[0])),
        "right": ImmutableMatrix(p.value(lr.args[1])),
        "dq_left": p.value(dq.args[0]),
        "dq_right": p.value(dq.args[1]),
    }


def _table_i(p: PrintedForms, axis: str, column: str) -> Outcome:
    parts = _table_i_parts(p)
    derived_t = rotation_half_angle(axis)
    left, right = _factors(axis)
    k = AXES[axis][1]
    if column == "transformation":
        std = AXES[axis][0](phi)
        return Outcome(
            derived_t,
            checks=[prove_equal(derived_t, std, "half-angle", angles=HALF)],
            against_print=compare(parts["transformation"], derived_t, "cancel"),
            printed=parts["transformation"],
            note=f"R_{axis}(phi) with cos(phi) = (1-t^2)/(1+t^2), sin(phi) = 2t/(1+t^2)",
            correction=f"the (1,3) entry of R_{axis}(phi) is +2t/(t^2+1): R_y maps z to x under the right-hand rule"
            if axis == "y"
            else "",
            fixes=[Fix(matrix=0, derived=derived_t)],
        )
    if column in ("left", "right"):
        derived = left if column == "left" else right
        unit = (A_ if column == "left" else B_)[k + 1]
        return Outcome(
            derived,
            checks=[prove_equal(derived, (I4 + t * unit) / sp.sqrt(t**2 + 1), "cancel")],
            against_print=compare(parts[column], derived, "cancel"),
            fixes=[Fix(matrix=1 if column == "left" else 2, derived=derived, factor=1 / sp.sqrt(t**2 + 1))],
            printed=parts[column],
            note=f"Cayley's factorization (appendix) of the derived R_{axis}(phi)",
        )
    # double quaternion column: (I + t A_k)/sqrt(t^2+1) . (I + t B_k)/sqrt(t^2+1), and its product
    dq = (parts["dq_left"], parts["dq_right"])
    return Outcome(
        (left, right),
        checks=[prove_equal(left * right, derived_t, "cancel")],
        against_print=compare([dq[0], dq[1]], [left, right], "cancel"),
        printed=dq,
        note=f"the quaternion forms equal the factors; their product is R_{axis}(phi)",
    )


for _axis in ("x", "y", "z"):
    for _col, _expect in (
        ("transformation", "verified"),
        ("left", "verified"),
        ("right", "verified"),
        ("double quaternion", "verified"),
    ):
        if _axis == "y" and _col == "transformation":
            _expect = "erratum"
        claim(
            f"Table I R_{_axis} {_col}",
            label="Table I",
            section=SEC,
            title=f"Table I, R_{_axis}(phi): {_col} column",
            printed=f"Table I R_{_axis}",
            expect=_expect,
        )((lambda a, col: lambda p: _table_i(p, a, col))(_axis, _col))


@claim(
    "Cardan product",
    label="(28)",
    section=SEC,
    title="R_x(phi1) R_y(phi2) R_z(phi3) as the product of the three factorizations of Table I",
    printed="Cardan product",
)
def _cardan(p: PrintedForms) -> Outcome:
    ms = p.members()[1:]  # the extraction writes '=' between the three factor lines
    if len(ms) != 3:
        raise UnreadError(f"Cardan product: expected three factor lines, found {len(ms)}")
    lines = [p.value(m) for m in ms]
    subs = [{t: t1}, {t: t2}, {t: t3}]
    derived = [rotation_half_angle(a).subs(sb) for a, sb in zip("xyz", subs)]
    product = derived[0] * derived[1] * derived[2]
    return Outcome(
        product,
        against_print=compare(lines[0] * lines[1] * lines[2], product, "cancel"),
        printed=lines,
        note="reconstructed: the three printed lines are multiplied (the extraction shows '=' between them, "
        "which cannot be meant literally: each line is a different rotation)",
    )


@cache
def _cardan_quaternions() -> tuple[ImmutableMatrix, ImmutableMatrix]:
    norm = 1 / sp.sqrt((t1**2 + 1) * (t2**2 + 1) * (t3**2 + 1))
    q1 = norm * (I4 + t1 * A_[1]) * (I4 + t2 * A_[2]) * (I4 + t3 * A_[3])
    q2 = norm * (I4 + t1 * B_[1]) * (I4 + t2 * B_[2]) * (I4 + t3 * B_[3])
    return ImmutableMatrix(q1.expand()), ImmutableMatrix(q2.expand())


@claim(
    "(28)",
    label="(28)",
    section=SEC,
    title="R_x R_y R_z = Q1 Q2 = Q2 Q1 with the printed Q1, Q2",
    printed=("(28)", "Q1 of (28)", "Q2 of (28)"),
)
def _eq28(p: PrintedForms) -> Outcome:
    q1, q2 = _cardan_quaternions()
    pq1 = p[1].read(1)
    pq2 = p[2].read(1)
    rx, ry, rz = (rotation_half_angle(a).subs(t, ti) for a, ti in zip("xyz", (t1, t2, t3)))
    rxyz = rx * ry * rz
    if len(p.members()) != 3:
        raise UnreadError(f"(28): expected R_x R_y R_z = Q1 Q2 = Q2 Q1, found {len(p.members())} members")
    # the product of the three rotations (R_a(phi_k) with t_k = tan(phi_k/2)), then Q1 Q2 and Q2 Q1 with the
    # printed Q1, Q2
    env = Env(names={"R_x": half_angle_rotation("x"), "R_y": half_angle_rotation("y"),
                     "R_z": half_angle_rotation("z"), "Q_1": pq1, "Q_2": pq2})  # fmt: skip
    chain = [p.read(k, env) for k in range(3)]
    return Outcome(
        {"Q1": left_coefficients(q1), "Q2": right_coefficients(q2)},
        checks=[prove_equal(q1 * q2, rxyz, "cancel"), prove_equal(q2 * q1, rxyz, "cancel")],
        against_print=[compare([pq1, pq2], [q1, q2], "cancel"), compare(chain, [rxyz] * 3, "cancel")],
        printed=(pq1, pq2),
        note="Q1 = prod (I + t_i A_i)/sqrt(t_i^2+1) by the table (12), Q2 likewise with B_i (13)",
    )


@claim(
    "(29)",
    label="(29)",
    section=SEC,
    title="(p0 I + p.A)(p0 I + p.B) is the quaternion-to-matrix formula",
    printed="(29)",
    expect="erratum",
)
def _eq29(p: PrintedForms) -> Outcome:
    unit = sum(x**2 for x in pq) - 1
    product = ImmutableMatrix((left_isoclinic(pq) * right_isoclinic(pq)).expand())
    # shown in the printed shape: the product reduced with p0^2 + p1^2 + p2^2 + p3^2 = 1
    derived = ImmutableMatrix(homogeneous_from_unit_quaternion(pq)).applyfunc(sp.expand)
    printed = [p.read(k) for k in range(len(p.members()))]
    return Outcome(
        derived,
        checks=[prove_equal(product, derived, "reduce", constraints=[unit])],
        against_print=compare(printed, [derived] * len(printed), "reduce", constraints=[unit]),
        printed=printed[-1],
        note="the units and the two printed isoclinic matrices multiply to the textbook formula [7, p. 85] "
        "(with p0^2 + p1^2 + p2^2 + p3^2 = 1)",
        correction="entry (3,3) of the final matrix is 1 - 2p_1^2 - 2p_2^2 (printed 1 - p_1^2 - p_2^2)",
        fixes=[Fix(matrix=2, derived=derived)],
    )


def _axis_angle_subs(e: object) -> object:
    return sp.sympify(e, strict=True).subs({sp.cos(theta / 2): c, sp.sin(theta / 2): s})


@claim(
    "(30)",
    label="(30)",
    section=SEC,
    title="R_n(theta) = [cos(theta/2) I + sin(theta/2) n.A][... n.B]",
    printed=("(30)", "p of (30)"),
)
def _eq30(p: PrintedForms) -> Outcome:
    sts = p[1].statements()
    if [key(st[0]) if st[0].op == "sym" else None for st in sts] != ["p_0", "p_1", "p_2", "p_3"]:
        raise UnreadError("p of (30): expected the values of p_0, p_1, p_2, p_3")
    for st in sts:
        p[1].mark_read(st[0])
    pvals = [p[1].value(st[1]) for st in sts]
    ref = rotation_about_axis(n, theta).subs({sp.cos(theta): c**2 - s**2, sp.sin(theta): 2 * s * c})
    quat = [_axis_angle_subs(x) for x in pvals]
    derived = ImmutableMatrix((left_isoclinic(quat) * right_isoclinic(quat)).expand())
    printed = ImmutableMatrix(p.read(1)).applyfunc(_axis_angle_subs)
    cons = [c**2 + s**2 - 1, sum(x**2 for x in n) - 1]
    return Outcome(
        derived,
        against_print=[
            compare(derived, ref, "reduce", constraints=cons),
            compare(printed, ref, "reduce", constraints=cons),
        ],
        printed=printed,
        note="Rodrigues' formula [36, p. 47] as reference; c = cos(theta/2), s = sin(theta/2), "
        "reduced modulo c^2 + s^2 = 1 and |n| = 1",
    )


@claim(
    "(30) Cayley",
    label="(30)",
    section=SEC,
    title="Cayley's factorization of a rotation gives its axis and angle (exact example)",
    no_print="a statement of the text, checked on an exact example",
)
def _eq30_cayley(p: PrintedForms) -> Outcome:
    # the rotation by 2 pi / 3 about (1, 1, 1)/sqrt(3): p = (1/2, 1/2, 1/2, 1/2)
    m = rotation_about_axis([1 / sp.sqrt(3)] * 3, 2 * sp.pi / 3)
    lq, rq = cayley_factor(m)
    want = (sp.Rational(1, 2),) * 4
    return Outcome(
        (lq, rq),
        checks=prove_equal([lq, rq], [want, want], "cancel"),
        note="l = r = (cos(theta/2), n sin(theta/2)) for theta = 2 pi/3, n = (1, 1, 1)/sqrt(3)",
    )


__all__: list[str] = ["rotation_half_angle", "phi1", "phi2", "phi3"]
