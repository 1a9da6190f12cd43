"""Section V: 3D translations and dual quaternions: the SVD, Table II, (31)-(34) and the map F.

Statements "as delta -> oo" are checked as exact first-order expansions in
x = 1/delta (method ``series``); statements with eps are checked modulo eps**2
(method ``dual``).
"""

from __future__ import annotations

from functools import cache
from typing import Any

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Fix, claim
from derivations.core.algebra import A_, B_, I4, left_isoclinic, right_isoclinic
from derivations.core.cayley import cayley_factor
from derivations.core.dual import DualMatrix, dual_product, eps, truncate
from derivations.core.motions import (
    homogeneous,
    homogeneous_from_rotation4d,
    homogeneous_from_unit_quaternion,
    translation,
)
from derivations.core.motions import rotation4d_from_homogeneous as F
from derivations.core.terms import Env, Term
from derivations.paper import UnreadError
from derivations.paper.forms import names_env
from derivations.paper.tex import latex

from ._common import Comparison, Outcome, PrintedForms, compare, prove_equal, sym, syms

SEC = "V"
d, delta = sym("d"), sym("delta")
x = sp.Symbol("x", positive=True)  # x = 1/delta, the small parameter
tx, ty, tz = syms("t_x", "t_y", "t_z")
n = syms("n_x", "n_y", "n_z")
AXIS = {"x": 0, "y": 1, "z": 2}


def small(e: object) -> object:
    """Rewrite delta as 1/x, so that 'delta -> oo' becomes a first-order expansion at x = 0."""
    if isinstance(e, (list, tuple)):
        return [small(v) for v in e]
    if isinstance(e, sp.MatrixBase):
        return ImmutableMatrix(e).subs(delta, 1 / x)
    return sp.sympify(e, strict=True).subs(delta, 1 / x)


def first_order(lhs: object, rhs: object):  # noqa: ANN201
    """lhs == rhs to first order in 1/delta (a proof about the derivation)."""
    return prove_equal(small(lhs), small(rhs), "series", small=x)


def first_order_against_print(printed: object, derived: object) -> Comparison:
    """printed == derived to first order in 1/delta (a comparison with the paper)."""
    return compare(small(printed), small(derived), "series", small=x)


def nearest_rotation_first_order(m: ImmutableMatrix) -> ImmutableMatrix:
    """The polar (nearest, Frobenius) rotation of m = I + N to first order: I + (N - N^T)/2."""
    nn = ImmutableMatrix(m - I4)
    return ImmutableMatrix(I4 + (nn - nn.T) / 2)


@claim(
    "SVD of T_x",
    label="Sec. V SVD",
    section=SEC,
    title="The SVD of the infinitesimal translation T_x(d/delta)",
    printed="SVD of T_x",
    expect="erratum",
)
def _svd(p: PrintedForms) -> Outcome:
    mats = p.matrices()
    if len(mats) != 4:
        raise UnreadError(f"SVD of T_x: expected T_x = U Sigma V^T (four matrices), found {len(mats)}")
    m, u, sigma, vt = mats
    h = d / delta
    sigma_ok = ImmutableMatrix(sp.diag(1 + h / 2, 1, 1, 1 - h / 2))
    return Outcome(
        sigma_ok,
        against_print=[
            compare(m, _translation_axis("x", h), "expand"),
            compare(u.T * u, I4, "cancel"),
            compare(vt * vt.T, I4, "cancel"),
            first_order_against_print(u * sigma_ok * vt, m),
            first_order_against_print(u * sigma * vt, m),
        ],
        printed=sigma,
        note="the printed U and V^T are orthogonal exactly; U Sigma V^T = T_x holds to first order in d/delta "
        "only with Sigma = diag(1 + d/2delta, 1, 1, 1 - d/2delta)",
        correction="Sigma = diag(1 + d/(2 delta), 1, 1, 1 - d/(2 delta)): the printed diagonal is in the wrong order "
        "(with it, U Sigma V^T has (1,4) entry 0 and (4,1) entry -d/delta)",
        fixes=[Fix(matrix=2, derived=sigma_ok)],
    )


@claim(
    "nearest rotation to T_x",
    label="Sec. V SVD",
    section=SEC,
    title="The nearest rotation U V^T to T_x(d/delta), to first order",
    printed=("nearest rotation to T_x", "SVD of T_x"),
)
def _nearest(p: PrintedForms) -> Outcome:
    mats, svd = p[0].matrices(), p[1].matrices()
    if len(mats) != 2 or len(svd) != 4:
        raise UnreadError("nearest rotation to T_x: expected T_x ~ R (two matrices) after the SVD (four)")
    m, rot = mats
    _, u, _, vt = svd
    h = d / delta
    # exact polar factor of the shear [[1, h], [0, 1]]: the rotation by a with tan a = h/2
    c, s = 2 / sp.sqrt(4 + h**2), h / sp.sqrt(4 + h**2)
    exact = ImmutableMatrix([[c, 0, 0, s], [0, 1, 0, 0], [0, 0, 1, 0], [-s, 0, 0, c]])
    sym_part = exact.T * m
    return Outcome(
        exact,
        checks=[
            prove_equal(exact.T * exact, I4, "cancel"),
            prove_equal(sym_part, sym_part.T, "cancel"),  # m = R P with P symmetric: R is the polar factor
        ],
        against_print=[
            compare(m, _translation_axis("x", h), "expand"),
            first_order_against_print(u * vt, exact),
            first_order_against_print(rot, exact),
        ],
        printed=rot,
        note="exact polar factor: rotation by atan(d/2delta) in the (x, w) plane; R^T T_x is symmetric",
    )


def _table_ii_parts(p: PrintedForms) -> dict[str, object]:
    mats = p.matrices()
    dq = p.members()[-1]
    if len(mats) != 4 or not (dq.op == "mul" and dq.value == "cdot" and len(dq.args) == 2):
        raise UnreadError(f"{p[0].key}: expected T ~ approximation = L . R = quaternions (4 matrices, 2 factors)")
    return {
        "T": mats[0],
        "approx": mats[1],
        "left": mats[2],
        "right": mats[3],
        "dq_left": p.value(dq.args[0]),
        "dq_right": p.value(dq.args[1]),
    }


def _translation_axis(axis: str, amount: object) -> ImmutableMatrix:
    t: list[object] = [0, 0, 0]
    t[AXIS[axis]] = amount
    return translation(t)


@cache
def _table_ii_factors(axis: str) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    """Cayley factors of the approximating rotation, computed with d/delta -> eps d and read back at eps = 1/delta."""
    approx = nearest_rotation_first_order(_translation_axis(axis, eps * d))
    lq, rq = cayley_factor(approx)
    back = {eps: 1 / delta}
    return left_isoclinic(lq).subs(back), right_isoclinic(rq).subs(back)


def _table_ii(p: PrintedForms, axis: str, column: str) -> Outcome:
    parts = _table_ii_parts(p)
    tm = _translation_axis(axis, d / delta)
    approx = nearest_rotation_first_order(tm)
    left, right = _table_ii_factors(axis)
    note = ""
    if axis == "z":
        note = "the printed row writes the limit as d -> 0 where the others write delta -> oo: both mean d/delta -> 0"
    if column == "transformation":
        return Outcome(
            approx,
            against_print=[
                compare(parts["T"], tm, "cancel"),
                first_order_against_print(parts["approx"], approx),
            ],
            printed=parts["approx"],
            note=(note + "; " if note else "") + "nearest rotation to first order: I + (N - N^T)/2, N = T - I",
        )
    if column in ("left", "right"):
        derived = left if column == "left" else right
        return Outcome(
            derived,
            against_print=compare(parts[column], derived, "cancel"),
            fixes=[Fix(matrix=2 if column == "left" else 3, derived=derived)],
            printed=parts[column],
            note="Cayley's factorization (appendix) of the approximating rotation, d/delta as eps d",
        )
    k = AXIS[axis]
    return Outcome(
        (left, right),
        checks=[
            first_order(left * right, approx),
            prove_equal([left, right], [I4 - d / (4 * delta) * A_[k + 1], I4 + d / (4 * delta) * B_[k + 1]], "cancel"),
        ],
        against_print=compare([parts["dq_left"], parts["dq_right"]], [left, right], "cancel"),
        printed=(parts["dq_left"], parts["dq_right"]),
        note="the quaternion forms equal the factors; their product is the approximation to first order",
    )


for _axis in ("x", "y", "z"):
    for _col in ("transformation", "left", "right", "double quaternion"):
        claim(
            f"Table II T_{_axis} {_col}",
            label="Table II",
            section=SEC,
            title=f"Table II, T_{_axis}(d/delta): {_col} column",
            printed=f"Table II T_{_axis}",
        )((lambda a, col: lambda p: _table_ii(p, a, col))(_axis, _col))


@cache
def _translation_factors_dual(scale: object) -> tuple[ImmutableMatrix, ImmutableMatrix, ImmutableMatrix]:
    """The approximating rotation of T(eps t * scale) and its Cayley factors (dual)."""
    approx = nearest_rotation_first_order(translation((eps * tx * scale, eps * ty * scale, eps * tz * scale)))
    lq, rq = cayley_factor(approx)
    return approx, left_isoclinic(lq), right_isoclinic(rq)


@claim(
    "infinitesimal translation",
    label="(31)",
    section=SEC,
    title="T_x(t_x/delta) T_y(t_y/delta) T_z(t_z/delta) as a product of Table II factors, to first order",
    printed=("infinitesimal translation product", "infinitesimal translation result"),
)
def _infinitesimal(p: PrintedForms) -> Outcome:
    first, res = p[0].members(), p[1].members()
    if len(first) != 2 or len(res) != 3:
        raise UnreadError("infinitesimal translation: expected 'T T T ~ six factors' and 'T T T ~ bracket = matrix'")
    six = p[0].value(first[1])
    bracket = p[1].value(res[1])
    matrix = ImmutableMatrix(p[1].value(res[2]))
    derived = nearest_rotation_first_order(translation((tx / delta, ty / delta, tz / delta)))
    return Outcome(
        derived,
        against_print=first_order_against_print([six, bracket, matrix], [derived] * 3),
        printed=matrix,
        note="product of the six printed factors, the bracket and the matrix all agree to first order in 1/delta",
    )


@claim(
    "(31)",
    label="(31)",
    section=SEC,
    title="T_x(eps t_x) T_y(eps t_y) T_z(eps t_z) with the dual unit",
    printed="(31)",
)
def _eq31(p: PrintedForms) -> Outcome:
    bracket = truncate(p.read(1))
    matrix = ImmutableMatrix(p.read(2))
    approx, left, right = _translation_factors_dual(1)
    return Outcome(
        approx,
        checks=[prove_equal(dual_product(left, right), approx, "dual")],
        against_print=compare([bracket, matrix], [approx, approx], "dual"),
        printed=matrix,
        note="the nearest rotation of T(eps t), and its Cayley factors (I - eps t.A/4)(I + eps t.B/4), modulo eps^2",
    )


def _is_dual_rotation(m: ImmutableMatrix) -> list:
    dm = DualMatrix.from_matrix(m)
    g = dm.T @ dm
    return [
        prove_equal(g.real, I4, "cancel"),
        prove_equal(g.dual, sp.zeros(4, 4), "cancel"),
        prove_equal(dm.real.det(), 1, "cancel"),
    ]


def _blocks(rot: ImmutableMatrix, t: tuple) -> dict[str, object]:
    """The block names of (32), (33): I_3x3, R_3x3, t, t^T, 0, 0^T."""
    tcol = ImmutableMatrix(t)
    return {
        r"\mathbf{I}_{3\times 3}": ImmutableMatrix(sp.eye(3)),
        r"\mathbf{R}_{3\times 3}": rot,
        r"\mathbf{t}": tcol,
        r"\mathbf{0}": ImmutableMatrix(sp.zeros(3, 1)),
    }


def _block_matrices(p: PrintedForms, names: dict[str, object], count: int) -> list[ImmutableMatrix]:
    mats = p.matrices(names_env(names, dual=True))
    if len(mats) != count:
        raise UnreadError(f"{p[0].key}: expected {count} block matrices, found {len(mats)}")
    return mats


@claim(
    "(32)",
    label="(32)",
    section=SEC,
    title="Translations (I t; 0 1) <-> (I eps t; -eps t^T 1)",
    printed="(32)",
    kind="definition",
)
def _eq32(p: PrintedForms) -> Outcome:
    image = F(translation((tx, ty, tz)))
    approx, _, _ = _translation_factors_dual(1)
    left, right = _block_matrices(p, _blocks(ImmutableMatrix(sp.eye(3)), (tx, ty, tz)), 2)
    return Outcome(
        image,
        checks=_is_dual_rotation(image) + [prove_equal(image - I4, 2 * (approx - I4), "dual")],
        against_print=compare([left, right], [translation((tx, ty, tz)), image], "dual"),
        printed=right,
        note="checked: the image is a 4D rotation modulo eps^2, and is (31) with the factor 1/2 dropped",
    )


q1, q2 = syms("a_0", "a_1", "a_2", "a_3"), syms("b_0", "b_1", "b_2", "b_3")
s1, s2 = syms("u_x", "u_y", "u_z"), syms("v_x", "v_y", "v_z")
UNIT = [sum(v**2 for v in q1) - 1, sum(v**2 for v in q2) - 1]


def generic_motion(q: tuple, t: tuple) -> ImmutableMatrix:
    """T(t) R(q) with R from the unit quaternion q (|q| = 1 is imposed by reduction, never assumed)."""
    return ImmutableMatrix(translation(t) * homogeneous_from_unit_quaternion(q))


def map_of_label(label: Term) -> tuple[str, Any]:
    r"""The map an arrow label of (33) names: ``\mathcal{F}`` is F, ``\mathcal{F}^{-1}`` its inverse.

    >>> from derivations.paper.tex import parse_expression
    >>> map_of_label(parse_expression(r"\mathcal{F}^{-1}"))[0]
    'F^-1'
    >>> map_of_label(parse_expression(r"\mathcal{G}"))
    Traceback (most recent call last):
    ...
    derivations.paper.UnreadError: an arrow label of (33) names the map \mathcal{G}; only F and F^{-1} are defined
    """
    if label.op == "pow" and label.args[1].op == "num" and label.args[1].value == 1:
        label = label.args[0]  # F^1 is F
    if label.op == "name" and label.value == ("calF", "") and not label.args:
        return "F", lambda x: F(x, check=False)
    if label.op == "inv" and label.args[0].op == "name" and label.args[0].value == ("calF", ""):
        return "F^-1", lambda x: homogeneous_from_rotation4d(x, constraints=UNIT[:1])
    raise UnreadError(f"an arrow label of (33) names the map {latex(label)}; only F and F^{{-1}} are defined")


def arrow_maps(p: PrintedForms) -> tuple[tuple[str, Any], tuple[str, Any]]:
    r"""The maps of the arrow ``\xrightarrow[below]{above}`` of (33): (above, left to right), (below, back)."""
    arrows = [r for r in p[0].relations() if r.value == "->"]
    if len(arrows) != 1 or len(arrows[0].args) != 2:
        raise UnreadError(r"(33): expected exactly one \xrightarrow[...]{...} between M and F(M)")
    above, below = arrows[0].args
    p[0].mark_read(above)
    p[0].mark_read(below)
    return map_of_label(above), map_of_label(below)


@claim(
    "(33)",
    label="(33)",
    section=SEC,
    title="The map F: (R t; 0 1) -> (R eps t; -eps t^T R 1)",
    printed="(33)",
    kind="definition",
)
def _eq33(p: PrintedForms) -> Outcome:
    rot = homogeneous_from_unit_quaternion(q1)
    t = translation(s1)
    m = ImmutableMatrix(t * rot)
    image = F(m, check=False)
    g = DualMatrix.from_matrix(image)
    gram = g.T @ g
    rot3 = ImmutableMatrix(rot[:3, :3])
    mats = _block_matrices(p, _blocks(rot3, s1), 6)
    f_t, f_r = F(t), F(rot, check=False)
    printed = [
        dual_product(mats[0], mats[1]),  # (I t; 0 1)(R 0; 0 1)
        truncate(mats[2] * mats[3]),  # its image: (I eps t; -eps t^T 1)(R 0; 0 1)
        mats[4],  # (R t; 0 1)
        mats[5],  # F of it
    ]
    (_, forth), (_, back) = arrow_maps(p)
    try:
        # the arrow: its upper label maps M to F(M), its lower label maps F(M) back to M
        along_arrow = [truncate(ImmutableMatrix(f(x))) for f, x in ((forth, mats[4]), (back, mats[5]))]
    except ValueError as exc:
        raise UnreadError(f"(33): a map named on the arrow does not apply to its matrix: {exc}") from None
    return Outcome(
        image,
        against_print=[
            compare(printed, [m, dual_product(f_t, f_r), m, image], "dual", constraints=UNIT[:1]),
            compare(along_arrow, [mats[5], mats[4]], "dual", constraints=UNIT[:1]),
        ],
        printed=mats[5],
        checks=[
            prove_equal(dual_product(F(t), F(rot, check=False)), image, "dual", constraints=UNIT[:1]),
            prove_equal(gram.real, I4, "reduce", constraints=UNIT[:1]),
            prove_equal(gram.dual, sp.zeros(4, 4), "reduce", constraints=UNIT[:1]),
        ],
        note="checked: F(T) F(R) = F(T R) (the diagram of (33)) and F(M) is orthogonal modulo eps^2, for R from a "
        "generic unit quaternion",
    )


def _map_f(m: ImmutableMatrix) -> ImmutableMatrix:
    """F of (33) as the printed \\mathcal{F} applies it (to a generic motion: no domain check)."""
    return F(ImmutableMatrix(m), check=False)


@claim("F homomorphism", label="(33)", section=SEC, title="F(M1 M2) = F(M1) F(M2)", printed="F homomorphism")
def _homomorphism(p: PrintedForms) -> Outcome:
    m1, m2 = generic_motion(q1, s1), generic_motion(q2, s2)
    f1, f2, f12 = F(m1, check=False), F(m2, check=False), F(ImmutableMatrix(m1 * m2), check=False)
    rhs = dual_product(f1, f2)
    env = Env(names={"calF": _map_f, "M_1": m1, "M_2": m2}, dual=True)
    printed = [p.read(k, env) for k in range(2)]
    return Outcome(
        rhs,
        checks=[prove_equal(f12, rhs, "dual", constraints=UNIT)],
        against_print=compare(printed, [f12, f12], "dual", constraints=UNIT),
        printed=printed,
        note="generic rigid motions (unit quaternions a, b and translations u, v), modulo |a| = |b| = 1",
    )


@claim(
    "F inverse",
    label="(33)",
    section=SEC,
    title="F(I) = I, F(M^-1) = F(M)^-1 and F^-1(F(M)) = M",
    printed="F inverse",
)
def _inverse(p: PrintedForms) -> Outcome:
    m = generic_motion(q1, s1)
    rot = ImmutableMatrix(m[:3, :3])
    t = ImmutableMatrix(m[:3, 3])
    minv = homogeneous(rot.T, list(-rot.T * t))
    fm, fminv = F(m, check=False), F(minv, check=False)
    prod = dual_product(fm, fminv)
    exact = homogeneous(sp.eye(3), (1, 2, 3))
    # F(M) is orthogonal modulo eps^2 and |a| = 1 (checked below), so its inverse is its transpose
    fm_inverse = ImmutableMatrix(fm.T)
    env = Env(names={"calF": _map_f, "M": m}, dual=True, inverses={m: minv, fm: fm_inverse})
    printed = [p.read(k, env) for k in range(2)]
    return Outcome(
        prod,
        checks=[
            prove_equal(F(ImmutableMatrix(I4)), I4, "expand"),
            prove_equal(homogeneous_from_rotation4d(F(exact)), exact, "expand"),
            prove_equal(dual_product(fm.T, fm), I4, "dual", constraints=UNIT[:1]),
            prove_equal(prod, I4, "dual", constraints=UNIT[:1]),
        ],
        against_print=compare(printed, [fminv, fminv], "dual", constraints=UNIT[:1]),
        printed=printed,
        note="F(M) F(M^-1) = I modulo eps^2 and |a| = 1; the inverse map is checked on an exact motion",
    )


@claim(
    "(34)",
    label="(34)",
    section=SEC,
    title="Cayley factors of F(T_n(d)): I -+ eps d/2 (n.A), (n.B)",
    printed="(34)",
)
def _eq34(p: PrintedForms) -> Outcome:
    image = F(translation((d * n[0], d * n[1], d * n[2])))
    lq, rq = cayley_factor(image)
    left, right = left_isoclinic(lq), right_isoclinic(rq)
    printed = truncate(p.read(1))
    return Outcome(
        (left, right),
        checks=[prove_equal(dual_product(left, right), image, "dual")],
        against_print=compare(printed, image, "dual"),
        printed=printed,
        note="the factorization holds for any n (no unit norm needed); l = (1, -eps d n/2), r = (1, eps d n/2)",
    )


__all__: list[str] = ["first_order", "small", "generic_motion", "nearest_rotation_first_order", "B_"]
