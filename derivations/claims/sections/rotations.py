"""Section IV: 3D rotations and ordinary quaternions, (24)-(30) and Table I.

The rotations R_x, R_y, R_z, R_n are the core's, of their printed arguments; their sines and cosines are
compared with the printed forms in the half-angle tangent t = tan(phi/2) (Table I), or in c = cos(theta/2),
s = sin(theta/2) for the axis-angle rotation (30), each hypothesis declared once per claim.
"""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Fix, claim
from derivations.core.algebra import A_, B_, I4, left_coefficients, left_isoclinic, right_coefficients, right_isoclinic
from derivations.core.cayley import cayley_factor, isoclinic_factors
from derivations.core.evaluate import evaluate
from derivations.core.motions import ELEMENTARY_MOTIONS, homogeneous_from_unit_quaternion, rotation_about_axis
from derivations.core.terms import Term

from ._common import (
    PAPER,
    Hypotheses,
    Outcome,
    PrintedForms,
    call,
    compare_terms,
    members,
    named,
    prove,
    read_chain,
    rewrite_trig,
    statements,
    sym,
    symbol,
    syms,
    tangent_form,
    unit_norm,
)

SEC = "IV"
t, phi, theta = sym("t"), sym("phi"), sym("theta")
t1, t2, t3 = syms("t_1", "t_2", "t_3")
phi1, phi2, phi3 = syms("phi_1", "phi_2", "phi_3")
pq = syms("p_0", "p_1", "p_2", "p_3")
n = syms("n_x", "n_y", "n_z")
c, s = sp.symbols("c s", real=True)  # cos(theta/2), sin(theta/2)
#: the printed angles with their half-angle tangents: t = tan(phi/2) of Table I, t_k = tan(phi_k/2) of (28)
HALF_TANGENTS = {phi: t, phi1: t1, phi2: t2, phi3: t3}
TABLE_I = Hypotheses(angles=((phi, t),))
CARDAN = Hypotheses(angles=((phi1, t1), (phi2, t2), (phi3, t3)))
AXES = {a: (ELEMENTARY_MOTIONS[f"R_{a}"], k) for k, a in enumerate("xyz")}  # R_a of (24) and a's index


def in_tangents(value: object) -> object:
    """The sines and cosines of the printed angles phi, phi_k written in their tangents t, t_k."""
    for angle, tan_half in HALF_TANGENTS.items():
        value = tangent_form(value, angle, tan_half)
    return value


@cache
def rotation_half_angle(axis: str, angle: sp.Expr = phi) -> ImmutableMatrix:
    """R_axis(angle) in the half-angle tangents (t = tan(phi/2)), from (24) and its y, z analogues."""
    return ImmutableMatrix(in_tangents(AXES[axis][0](angle))).applyfunc(sp.cancel)


@cache
def _factors(axis: str, angle: sp.Expr = phi) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    """Cayley's factorization (appendix) of R_axis(angle), in the half-angle tangents."""
    return isoclinic_factors(rotation_half_angle(axis, angle))


def _factor_function(axis: str, which: int):  # noqa: ANN202
    """R_axis^L (which = 0) or R_axis^R (1) as a function of the printed angle: Cayley's factor of R_axis."""
    return lambda angle: _factors(axis, angle)[which]


#: R_x^L, R_x^R, ... of (25)-(27) and Table I: the factors of R_x, ... by the appendix's procedure
FACTORS = PAPER.with_(names={f"R_{a}^{lr}": _factor_function(a, k) for a in "xyz" for k, lr in enumerate("LR")})


#: R_x, R_y, R_z with their sines and cosines in the half-angle tangents of their printed angles
TANGENTS = PAPER.with_(names={f"R_{a}": (lambda a_: lambda angle: rotation_half_angle(a_, angle))(a) for a in "xyz"})


def _rotation(axis: str, angle: sp.Expr = phi) -> Term:
    return call(f"R_{axis}", angle)


@claim(
    "(24)",
    section=SEC,
    title="R_x(phi) in homogeneous coordinates",
    kind="definition",
)
def _eq24(p: PrintedForms) -> Outcome:
    members(p[0], 2, "R_x(phi) = matrix")
    m = ImmutableMatrix(evaluate(_rotation("x"), PAPER))
    return Outcome(
        m,
        checks=[prove(m.T * m, I4, "trig-expand"), prove(m.det(), 1, "trig-expand")],
        against_print=read_chain(p[0], _rotation("x"), "expand"),
        fixes=[Fix(matrix=0, derived=m)],
        printed=ImmutableMatrix(p.read(1)),
        note="checked: a rotation of R^4 (orthogonal, det +1), equal to the core's R_x",
    )


def _factor_claim(p: PrintedForms, which: int) -> Outcome:
    members(p[0], 2, f"R_x^{'LR'[which]}(phi) = matrix")
    derived = call(f"R_x^{'LR'[which]}", phi)
    value = _factors("x")[which]
    return Outcome(
        value,
        against_print=read_chain(p[0], derived, "cancel", FACTORS),
        fixes=[Fix(matrix=0, derived=value, factor=p[0].factor_of(1))],
        printed=ImmutableMatrix(p.read(1)),
        note="Cayley's factorization of R_x(phi) by the appendix's procedure (pivot i = 1, j = 1), t = tan(phi/2)",
    )


@claim("(25)", section=SEC, title="Left-isoclinic factor of R_x(phi)", given=TABLE_I)
def _eq25(p: PrintedForms) -> Outcome:
    return _factor_claim(p, 0)


@claim("(26)", section=SEC, title="Right-isoclinic factor of R_x(phi)", given=TABLE_I)
def _eq26(p: PrintedForms) -> Outcome:
    return _factor_claim(p, 1)


@claim(
    "(27)",
    section=SEC,
    title="R_x(phi) = (I + t A1)(I + t B1)/(t^2 + 1)",
    given=TABLE_I,
)
def _eq27(p: PrintedForms) -> Outcome:
    members(p[0], 2, "R_x(phi) = a product of two factors")
    left, right = _factors("x")
    return Outcome(
        rotation_half_angle("x"),
        checks=[prove(left * right, rotation_half_angle("x"), "cancel")],
        against_print=read_chain(p[0], _rotation("x"), "half-angle", angles={phi: t}),
        printed=p.read(1),
    )


def _table_i(p: PrintedForms, axis: str, column: str) -> Outcome:
    r, matrix, lr, dq = members(p[0], 4, "R = matrix = L . R = quaternions")
    if not (lr.op == dq.op == "mul" and lr.value == dq.value == "cdot" and len(lr.args) == len(dq.args) == 2):
        from derivations.paper import UnreadError

        raise UnreadError(f"{p[0].key}: expected two factors separated by \\cdot in the last two members")
    derived_t = rotation_half_angle(axis)
    left, right = _factors(axis)
    k = AXES[axis][1]
    rotation = _rotation(axis)
    if column == "transformation":
        return Outcome(
            derived_t,
            checks=[prove(derived_t, AXES[axis][0](phi), "half-angle", angles={phi: t})],
            against_print=compare_terms(p[0], [r, matrix], [rotation, rotation], "half-angle", PAPER, angles={phi: t}),
            printed=ImmutableMatrix(p.value(matrix)),
            note=f"R_{axis}(phi) with cos(phi) = (1-t^2)/(1+t^2), sin(phi) = 2t/(1+t^2)",
            correction=f"the (1,3) entry of R_{axis}(phi) is +2t/(t^2+1): R_y maps z to x under the right-hand rule"
            if axis == "y"
            else "",
            fixes=[Fix(matrix=0, derived=derived_t)],
        )
    if column in ("left", "right"):
        which = 0 if column == "left" else 1
        derived = call(f"R_{axis}^{'LR'[which]}", phi)
        unit = (A_ if column == "left" else B_)[k + 1]
        return Outcome(
            (left, right)[which],
            checks=[prove((left, right)[which], (I4 + t * unit) / sp.sqrt(t**2 + 1), "cancel")],
            against_print=compare_terms(p[0], lr.args[which], derived, "cancel", FACTORS),
            fixes=[Fix(matrix=1 + which, derived=(left, right)[which], factor=1 / sp.sqrt(t**2 + 1))],
            printed=ImmutableMatrix(p.value(lr.args[which])),
            note=f"Cayley's factorization (appendix) of the derived R_{axis}(phi)",
        )
    # double quaternion column: (I + t A_k)/sqrt(t^2+1) . (I + t B_k)/sqrt(t^2+1), and its product
    factors = [call(f"R_{axis}^{x}", phi) for x in "LR"]
    return Outcome(
        (left, right),
        checks=[prove(left * right, derived_t, "cancel")],
        against_print=compare_terms(p[0], list(dq.args), factors, "cancel", FACTORS),
        printed=tuple(p.value(x) for x in dq.args),
        note="the quaternion forms equal the factors; their product is R_{axis}(phi)".replace("{axis}", axis),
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
            given=TABLE_I,
            # each column's claim reads its own cells of the row (the four together read all of it)
            auxiliary=(f"Table I R_{_axis}",),
            cell=("Table I", f"R_{_axis}", _col),
        )((lambda a, col: lambda p: _table_i(p, a, col))(_axis, _col))


CARDAN_PRODUCT = _rotation("x", phi1) * _rotation("y", phi2) * _rotation("z", phi3)


@claim(
    "Cardan product",
    label="(28)",
    section=SEC,
    title="R_x(phi1) R_y(phi2) R_z(phi3) as the product of the three factorizations of Table I",
    printed="Cardan product",
    given=CARDAN,
)
def _cardan(p: PrintedForms) -> Outcome:
    product, *lines = members(p[0], 4, "R_x R_y R_z = three factor lines")  # the extraction writes '=' between them
    derived = ImmutableMatrix(evaluate(CARDAN_PRODUCT, TANGENTS))
    return Outcome(
        derived,
        against_print=compare_terms(
            p[0], [product, Term("mul", tuple(lines))], [CARDAN_PRODUCT] * 2, "cancel", TANGENTS
        ),
        printed=[p.value(m) for m in lines],
        note="reconstructed: the three printed lines are multiplied (the extraction shows '=' between them, "
        "which cannot be meant literally: each line is a different rotation)",
    )


#: Q_1, Q_2 of (28): the products of the factors of Table I, (I + t_k A_k)/sqrt(t_k^2 + 1), in order
NORM = Term.num(1) / Term("sqrt", ((symbol(t1) ** 2 + 1) * (symbol(t2) ** 2 + 1) * (symbol(t3) ** 2 + 1),))
Q1_DERIVED = NORM * Term("mul", tuple(named("I") + symbol(tk) * named("A", k) for k, tk in ((1, t1), (2, t2), (3, t3))))
Q2_DERIVED = NORM * Term("mul", tuple(named("I") + symbol(tk) * named("B", k) for k, tk in ((1, t1), (2, t2), (3, t3))))


@claim(
    "(28)",
    section=SEC,
    title="R_x R_y R_z = Q1 Q2 = Q2 Q1 with the printed Q1, Q2",
    printed=("(28)", "Q1 of (28)", "Q2 of (28)"),
    given=CARDAN,
)
def _eq28(p: PrintedForms) -> Outcome:
    members(p[0], 3, "R_x R_y R_z = Q_1 Q_2 = Q_2 Q_1")
    q_defs = [members(p[k], 2, f"Q_{k} = ...") for k in (1, 2)]
    env = TANGENTS.with_(names={"Q_1": q_defs[0][1], "Q_2": q_defs[1][1]})
    q1, q2 = (ImmutableMatrix(evaluate(x, PAPER)) for x in (Q1_DERIVED, Q2_DERIVED))
    rxyz = ImmutableMatrix(evaluate(CARDAN_PRODUCT, TANGENTS))
    return Outcome(
        {"Q1": left_coefficients(q1), "Q2": right_coefficients(q2)},
        checks=[prove(q1 * q2, rxyz, "cancel"), prove(q2 * q1, rxyz, "cancel")],
        against_print=[
            compare_terms(p[1], q_defs[0], [Q1_DERIVED] * 2, "cancel", PAPER.with_(names={"Q_1": Q1_DERIVED})),
            compare_terms(p[2], q_defs[1], [Q2_DERIVED] * 2, "cancel", PAPER.with_(names={"Q_2": Q2_DERIVED})),
            read_chain(p[0], CARDAN_PRODUCT, "cancel", env),
        ],
        printed=(p[1].value(q_defs[0][1]), p[2].value(q_defs[1][1])),
        note="Q1 = prod (I + t_i A_i)/sqrt(t_i^2+1) by the table (12), Q2 likewise with B_i (13)",
    )


@claim(
    "(29)",
    section=SEC,
    title="(p0 I + p.A)(p0 I + p.B) is the quaternion-to-matrix formula",
    expect="erratum",
    given=Hypotheses(constraints=(unit_norm(pq),)),
)
def _eq29(p: PrintedForms) -> Outcome:
    members(p[0], 3, "(p.A)(p.B) = L R = matrix")
    product = call("RL", *pq) * call("RR", *pq)
    derived = ImmutableMatrix(homogeneous_from_unit_quaternion(pq)).applyfunc(sp.expand)
    return Outcome(
        derived,
        checks=[prove(ImmutableMatrix(evaluate(product, PAPER)), derived, "reduce")],
        against_print=read_chain(p[0], product, "reduce"),
        printed=p.read(2),
        note="the units and the two printed isoclinic matrices multiply to the textbook formula [7, p. 85] "
        "(with p0^2 + p1^2 + p2^2 + p3^2 = 1)",
        correction="entry (3,3) of the final matrix is 1 - 2p_1^2 - 2p_2^2 (printed 1 - p_1^2 - p_2^2)",
        fixes=[Fix(matrix=2, derived=derived)],
    )


def in_halves(value: object) -> object:
    """The sines and cosines of theta written in c = cos(theta/2), s = sin(theta/2)."""
    return rewrite_trig(value, theta, theta / 2, c, s)


#: (30): |n| = 1, and c, s stand for cos(theta/2), sin(theta/2)
AXIS_ANGLE = Hypotheses(
    constraints=(c**2 + s**2 - 1, unit_norm(n)), trig=((c, sp.cos(theta / 2)), (s, sp.sin(theta / 2)))
)
AXIS = PAPER.with_(names={"R_n": lambda a: ImmutableMatrix(in_halves(rotation_about_axis(n, a)))})


@claim(
    "(30)",
    section=SEC,
    title="R_n(theta) = [cos(theta/2) I + sin(theta/2) n.A][... n.B]",
    printed=("(30)", "p of (30)"),
    given=AXIS_ANGLE,
)
def _eq30(p: PrintedForms) -> Outcome:
    sts = statements(p[1], 4, 2, "p_0 = ..., p_3 = ...")
    lhs, bracket = members(p[0], 2, "R_n(theta) = a twofold bracket")
    cos_, sin_ = Term.fn("cos", symbol(theta) / 2), Term.fn("sin", symbol(theta) / 2)
    p_derived = [cos_, *(symbol(x) * sin_ for x in n)]
    rotation = call("R_n", theta)
    ref = ImmutableMatrix(evaluate(rotation, AXIS))
    quat = [in_halves(evaluate(x, PAPER)) for x in p_derived]
    derived = ImmutableMatrix((left_isoclinic(quat) * right_isoclinic(quat)).expand())
    printed_p = [st[1] for st in sts]
    return Outcome(
        derived,
        checks=[prove(derived, ref, "reduce")],
        against_print=[
            compare_terms(p[0], lhs, rotation, "reduce", AXIS),
            _in_halves_compare(p, bracket, rotation),
            compare_terms(p[1], [st[0] for st in sts], [symbol(x) for x in pq], "expand"),
            _p_compare(p, printed_p, p_derived),
        ],
        printed=ImmutableMatrix(in_halves(p.value(bracket))),
        note="Rodrigues' formula [36, p. 47] as reference; c = cos(theta/2), s = sin(theta/2), "
        "reduced modulo c^2 + s^2 = 1 and |n| = 1",
    )


def _in_halves_compare(p: PrintedForms, printed: Term, derived: Term):  # noqa: ANN202
    """printed against derived, both with the sines and cosines of theta written in c, s."""
    from derivations.claims import compare

    cmp = compare(
        ImmutableMatrix(in_halves(p.value(printed, AXIS))), ImmutableMatrix(evaluate(derived, AXIS)), "reduce"
    )
    cmp.terms = (printed, derived, AXIS)
    return cmp


def _p_compare(p: PrintedForms, printed: list[Term], derived: list[Term]):  # noqa: ANN202
    from derivations.claims import compare

    cmp = compare(
        [in_halves(p[1].value(x)) for x in printed], [in_halves(evaluate(x, PAPER)) for x in derived], "reduce"
    )
    cmp.terms = (printed, derived, PAPER)
    return cmp


@claim(
    "(30) Cayley",
    label="(30)",
    section=SEC,
    title="Cayley's factorization of a rotation gives its axis and angle (exact example)",
    printed="sentence: (30) Cayley",
)
def _eq30_cayley(p: PrintedForms) -> Outcome:
    # the rotation by 2 pi / 3 about (1, 1, 1)/sqrt(3): p = (1/2, 1/2, 1/2, 1/2)
    m = rotation_about_axis([1 / sp.sqrt(3)] * 3, 2 * sp.pi / 3)
    lq, rq = cayley_factor(m)
    want = (sp.Rational(1, 2),) * 4
    return Outcome(
        (lq, rq),
        checks=prove([lq, rq], [want, want], "cancel"),
        note="l = r = (cos(theta/2), n sin(theta/2)) for theta = 2 pi/3, n = (1, 1, 1)/sqrt(3)",
    )


__all__: list[str] = ["rotation_half_angle", "phi1", "phi2", "phi3", "in_halves", "in_tangents"]
