"""Section V: 3D translations and dual quaternions: the SVD, Table II, (31)-(34) and the map F.

Statements "as delta -> oo" are checked as exact first-order expansions in x = 1/delta (method ``series``);
statements with eps are checked modulo eps**2 (method ``dual``).  In (31) and Table II a translation T_x(a)
names the 4D rotation that approximates it (the nearest rotation to first order in a), as the paper writes.
"""

from __future__ import annotations

from functools import cache
from typing import Any

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Comparison, Fix, claim
from derivations.core.algebra import A_, B_, I4, left_isoclinic, right_isoclinic
from derivations.core.cayley import cayley_factor
from derivations.core.dual import DualMatrix, dual_product, eps, truncate
from derivations.core.evaluate import Env, evaluate
from derivations.core.motions import (
    homogeneous,
    homogeneous_from_rotation4d,
    homogeneous_from_unit_quaternion,
    translation,
    translation_along,
)
from derivations.core.motions import rotation4d_from_homogeneous as F
from derivations.core.terms import Term
from derivations.paper import UnreadError
from derivations.paper.tex import latex

from ._common import (
    PAPER,
    Hypotheses,
    Outcome,
    PrintedForms,
    call,
    compare,
    compare_terms,
    members,
    named,
    prove,
    read_chain,
    sym,
    symbol,
    syms,
    unit_norm,
)

SEC = "V"
d, delta = sym("d"), sym("delta")
x = sp.Symbol("x", positive=True)  # x = 1/delta, the small parameter
tx, ty, tz = syms("t_x", "t_y", "t_z")
n = syms("n_x", "n_y", "n_z")
AXIS = {"x": 0, "y": 1, "z": 2}
FIRST_ORDER = Hypotheses(small=x)


def small(e: object) -> object:
    """Rewrite delta as 1/x, so that 'delta -> oo' becomes a first-order expansion at x = 0."""
    if isinstance(e, (list, tuple)):
        return [small(v) for v in e]
    if isinstance(e, sp.MatrixBase):
        return ImmutableMatrix(e).subs(delta, 1 / x)
    return sp.sympify(e, strict=True).subs(delta, 1 / x)


def first_order(lhs: object, rhs: object):  # noqa: ANN201
    """lhs == rhs to first order in 1/delta (a proof about the derivation)."""
    return prove(small(lhs), small(rhs), "series", small=x)


def first_order_terms(form: Any, printed: Any, derived: Any, env: Env = PAPER) -> Comparison:
    """printed == derived to first order in 1/delta (a comparison with the paper, as terms)."""
    return compare_terms(form, printed, derived, "series", env, transform=small, small=x)


def nearest_rotation_first_order(m: ImmutableMatrix) -> ImmutableMatrix:
    """The polar (nearest, Frobenius) rotation of m = I + N to first order: I + (N - N^T)/2."""
    nn = ImmutableMatrix(m - I4)
    return ImmutableMatrix(I4 + (nn - nn.T) / 2)


def _translation_axis(axis: str, amount: object) -> ImmutableMatrix:
    t: list[object] = [0, 0, 0]
    t[AXIS[axis]] = amount
    return translation(t)


def _approximating(axis: str):  # noqa: ANN202
    """T_axis(a) as (31) and Table II use it: the nearest 4D rotation to the translation, to first order in a."""
    return lambda a: nearest_rotation_first_order(_translation_axis(axis, a))


#: the translations of (31), Table II as the 4D rotations that approximate them
APPROXIMATIONS = PAPER.with_(names={f"T_{a}": _approximating(a) for a in "xyz"})
H = symbol(d) / symbol(delta)  # d/delta


@claim(
    "SVD of T_x",
    label="Sec. V SVD",
    section=SEC,
    title="The SVD of the infinitesimal translation T_x(d/delta)",
    printed="SVD of T_x",
    expect="erratum",
    given=FIRST_ORDER,
)
def _svd(p: PrintedForms) -> Outcome:
    lhs, product = members(p[0], 2, "T_x = U Sigma V^T")
    if product.op != "mul" or len(product.args) != 3:
        raise UnreadError(f"SVD of T_x ({p[0].where()}): expected U Sigma V^T, three matrices")
    u, sigma, vt = product.args
    h = d / delta
    sigma_ok = ImmutableMatrix(sp.diag(1 + h / 2, 1, 1, 1 - h / 2))
    tx_h = call("T_x", H)
    half = H / 2
    diag = [Term.num(1) + half, Term.num(1), Term.num(1), Term.num(1) - half]
    sigma_t = Term(
        "matrix", tuple(Term("row", tuple(diag[i] if i == j else Term.num(0) for j in range(4))) for i in range(4))
    )
    with_sigma = Term("mul", (u, sigma_t, vt))
    return Outcome(
        sigma_ok,
        against_print=[
            compare_terms(p[0], lhs, tx_h, "expand"),
            compare_terms(p[0], Term("mul", (u.T, u)), named("I"), "cancel"),
            compare_terms(p[0], Term("mul", (vt, vt.T)), named("I"), "cancel"),
            # with the derived Sigma, the printed U and V^T rebuild T_x to first order
            first_order_terms(p[0], with_sigma, tx_h),
            first_order_terms(p[0], product, tx_h),
        ],
        printed=ImmutableMatrix(p.value(sigma)),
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
    given=FIRST_ORDER,
    auxiliary=("SVD of T_x",),
)
def _nearest(p: PrintedForms) -> Outcome:
    lhs, rot = members(p[0], 2, "T_x ~ R")
    svd = members(p[1], 2, "T_x = U Sigma V^T")[1]
    if svd.op != "mul" or len(svd.args) != 3:
        raise UnreadError(f"SVD of T_x ({p[1].where()}): expected U Sigma V^T, three matrices")
    u, _, vt = svd.args
    h = d / delta
    # exact polar factor of the shear [[1, h], [0, 1]]: the rotation by a with tan a = h/2
    c, s = 2 / sp.sqrt(4 + h**2), h / sp.sqrt(4 + h**2)
    exact = ImmutableMatrix([[c, 0, 0, s], [0, 1, 0, 0], [0, 0, 1, 0], [-s, 0, 0, c]])
    m = evaluate(call("T_x", H), PAPER)
    sym_part = exact.T * m
    return Outcome(
        exact,
        checks=[
            prove(exact.T * exact, I4, "cancel"),
            prove(sym_part, sym_part.T, "cancel"),  # m = R P with P symmetric: R is the polar factor
        ],
        against_print=[
            compare_terms(p[0], lhs, call("T_x", H), "expand"),
            first_order_terms(p[1], Term("mul", (u, vt)), exact),
            first_order_terms(p[0], rot, exact),
        ],
        printed=ImmutableMatrix(p.value(rot)),
        note="exact polar factor: rotation by atan(d/2delta) in the (x, w) plane; R^T T_x is symmetric",
    )


@cache
def _table_ii_factors(axis: str, amount: sp.Expr = d / delta) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    """Cayley factors of the approximating rotation, computed with the amount as eps and read back (a/eps -> a)."""
    approx = nearest_rotation_first_order(_translation_axis(axis, eps * amount))
    lq, rq = cayley_factor(approx)
    return left_isoclinic(lq).subs(eps, 1), right_isoclinic(rq).subs(eps, 1)


def _table_ii_factor(axis: str, which: int):  # noqa: ANN202
    return lambda a: _table_ii_factors(axis, a)[which]


#: T_x^L, T_x^R, ...: the Cayley factors of the approximating rotations of Table II
TABLE_II = PAPER.with_(names={f"T_{a}^{lr}": _table_ii_factor(a, k) for a in "xyz" for k, lr in enumerate("LR")})


def _table_ii(p: PrintedForms, axis: str, column: str) -> Outcome:
    t_call, t_matrix, approx, lr, dq = members(p[0], 5, "T = matrix ~ approximation = L . R = quaternions")
    if not (lr.op == dq.op == "mul" and lr.value == dq.value == "cdot" and len(lr.args) == len(dq.args) == 2):
        raise UnreadError(f"{p[0].key}: expected two factors separated by \\cdot in the last two members")
    exact = call(f"T_{axis}", H)
    approximation = ImmutableMatrix(nearest_rotation_first_order(_translation_axis(axis, d / delta)))
    left, right = _table_ii_factors(axis)
    note = ""
    if axis == "z":
        note = "the printed row writes the limit as d -> 0 where the others write delta -> oo: both mean d/delta -> 0"
    if column == "transformation":
        return Outcome(
            approximation,
            against_print=[
                compare_terms(p[0], [t_call, t_matrix], [exact, exact], "cancel"),
                first_order_terms(p[0], approx, exact, APPROXIMATIONS),
            ],
            printed=ImmutableMatrix(p.value(approx)),
            note=(note + "; " if note else "") + "nearest rotation to first order: I + (N - N^T)/2, N = T - I",
        )
    factors = [call(f"T_{axis}^{x_}", H) for x_ in "LR"]
    if column in ("left", "right"):
        which = 0 if column == "left" else 1
        return Outcome(
            (left, right)[which],
            against_print=compare_terms(p[0], lr.args[which], factors[which], "cancel", TABLE_II),
            fixes=[Fix(matrix=2 + which, derived=(left, right)[which])],
            printed=ImmutableMatrix(p.value(lr.args[which])),
            note="Cayley's factorization (appendix) of the approximating rotation, d/delta as eps d",
        )
    k = AXIS[axis]
    return Outcome(
        (left, right),
        checks=[
            first_order(left * right, approximation),
            prove([left, right], [I4 - d / (4 * delta) * A_[k + 1], I4 + d / (4 * delta) * B_[k + 1]], "cancel"),
        ],
        against_print=compare_terms(p[0], list(dq.args), factors, "cancel", TABLE_II),
        printed=tuple(p.value(a) for a in dq.args),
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
            given=FIRST_ORDER,
            # each column's claim reads its own cells of the row (the four together read all of it)
            auxiliary=(f"Table II T_{_axis}",),
            cell=("Table II", f"T_{_axis}", _col),
        )((lambda a, col: lambda p: _table_ii(p, a, col))(_axis, _col))


@cache
def _translation_factors_dual(scale: object) -> tuple[ImmutableMatrix, ImmutableMatrix, ImmutableMatrix]:
    """The approximating rotation of T(eps t * scale) and its Cayley factors (dual)."""
    approx = nearest_rotation_first_order(translation((eps * tx * scale, eps * ty * scale, eps * tz * scale)))
    lq, rq = cayley_factor(approx)
    return approx, left_isoclinic(lq), right_isoclinic(rq)


#: T_x(t_x/delta) T_y(t_y/delta) T_z(t_z/delta): the product of the translations, exactly
TTT = (
    call("T_x", symbol(tx) / symbol(delta))
    * call("T_y", symbol(ty) / symbol(delta))
    * call("T_z", symbol(tz) / symbol(delta))
)


@claim(
    "infinitesimal translation",
    label="(31)",
    section=SEC,
    title="T_x(t_x/delta) T_y(t_y/delta) T_z(t_z/delta) as a product of Table II factors, to first order",
    printed=("infinitesimal translation product", "infinitesimal translation result"),
    given=FIRST_ORDER,
)
def _infinitesimal(p: PrintedForms) -> Outcome:
    first = members(p[0], 2, "T T T ~ six factors")
    res = members(p[1], 3, "T T T ~ bracket = matrix")
    derived = nearest_rotation_first_order(translation((tx / delta, ty / delta, tz / delta)))
    return Outcome(
        derived,
        against_print=[
            compare_terms(p[0], first[0], TTT, "cancel"),
            compare_terms(p[1], res[0], TTT, "cancel"),
            first_order_terms(p[0], first[1], TTT, APPROXIMATIONS),
            first_order_terms(p[1], res[1:], [TTT, TTT], APPROXIMATIONS),
        ],
        printed=ImmutableMatrix(p[1].value(res[2])),
        note="product of the six printed factors, the bracket and the matrix all agree to first order in 1/delta",
    )


TTT_EPS = (
    call("T_x", Term("eps") * symbol(tx))
    * call("T_y", Term("eps") * symbol(ty))
    * call("T_z", Term("eps") * symbol(tz))
)


@claim(
    "(31)",
    section=SEC,
    title="T_x(eps t_x) T_y(eps t_y) T_z(eps t_z) with the dual unit",
)
def _eq31(p: PrintedForms) -> Outcome:
    members(p[0], 3, "T T T = bracket = matrix")
    approx, left, right = _translation_factors_dual(1)
    env = APPROXIMATIONS.with_(dual=True)
    return Outcome(
        approx,
        checks=[prove(dual_product(left, right), approx, "dual")],
        against_print=read_chain(p[0], TTT_EPS, "dual", env),
        printed=ImmutableMatrix(p.read(2)),
        note="the nearest rotation of T(eps t), and its Cayley factors (I - eps t.A/4)(I + eps t.B/4), modulo eps^2",
    )


def _is_dual_rotation(m: ImmutableMatrix) -> list:
    dm = DualMatrix.from_matrix(m)
    g = dm.T @ dm
    return [
        prove(g.real, I4, "cancel"),
        prove(g.dual, sp.zeros(4, 4), "cancel"),
        prove(dm.real.det(), 1, "cancel"),
    ]


def _blocks(rot: ImmutableMatrix, t: tuple) -> dict[str, object]:
    """The block names of (32), (33): I_3x3, R_3x3, t, 0 (a column; 0^T and t^T their transposes)."""
    return {
        "I_3x3": ImmutableMatrix(sp.eye(3)),
        "R_3x3": rot,
        "t": ImmutableMatrix(t),
        "0": ImmutableMatrix(sp.zeros(3, 1)),
    }


@claim(
    "(32)",
    section=SEC,
    title="Translations (I t; 0 1) <-> (I eps t; -eps t^T 1)",
    kind="definition",
)
def _eq32(p: PrintedForms) -> Outcome:
    left, right = members(p[0], 2, "(I t; 0 1) <=> (I eps t; -eps t^T 1)")
    image = F(translation((tx, ty, tz)))
    approx, _, _ = _translation_factors_dual(1)
    env = PAPER.with_(names=_blocks(ImmutableMatrix(sp.eye(3)), (tx, ty, tz)), dual=True)
    t_ = call("T", tx, ty, tz)
    return Outcome(
        image,
        checks=_is_dual_rotation(image) + [prove(image - I4, 2 * (approx - I4), "dual")],
        against_print=compare_terms(p[0], [left, right], [t_, call("calF", t_)], "dual", env.with_(names=_MAP_F)),
        printed=ImmutableMatrix(p.value(right, env)),
        note="checked: the image is a 4D rotation modulo eps^2, and is (31) with the factor 1/2 dropped",
    )


q1, q2 = syms("a_0", "a_1", "a_2", "a_3"), syms("b_0", "b_1", "b_2", "b_3")
s1, s2 = syms("u_x", "u_y", "u_z"), syms("v_x", "v_y", "v_z")
UNIT = [unit_norm(q1), unit_norm(q2)]


def generic_motion(q: tuple, t: tuple) -> ImmutableMatrix:
    """T(t) R(q) with R from the unit quaternion q (|q| = 1 is imposed by reduction, never assumed)."""
    return ImmutableMatrix(translation(t) * homogeneous_from_unit_quaternion(q))


def _map_f(m: ImmutableMatrix) -> ImmutableMatrix:
    """F of (33) as the printed \\mathcal{F} applies it (to a generic motion: no domain check)."""
    return F(ImmutableMatrix(m), check=False)


_MAP_F = {"calF": _map_f}


def map_of_label(label: Term) -> tuple[str, Any]:
    r"""The map an arrow label of (33) names: ``\mathcal{F}`` is F, ``\mathcal{F}^{-1}`` its inverse.

    >>> from derivations.paper.tex import parse_expression
    >>> map_of_label(parse_expression(r"\mathcal{F}^{-1}"))[0]
    'F^-1'
    >>> map_of_label(parse_expression(r"\mathcal{G}"))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    derivations.paper.manuscript.UnreadError: an arrow label of (33) names the map \mathcal{G}; only F and F^{-1} ...
    """
    if label.op == "pow" and label.args[1].op == "num" and label.args[1].value == 1:
        label = label.args[0]  # F^1 is F
    if label.op == "name" and label.value == ("calF", "") and not label.args:
        return "F", lambda x_: F(x_, check=False)
    if label.op == "inv" and label.args[0].op == "name" and label.args[0].value == ("calF", ""):
        return "F^-1", lambda x_: homogeneous_from_rotation4d(x_, constraints=UNIT[:1])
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
    section=SEC,
    title="The map F: (R t; 0 1) -> (R eps t; -eps t^T R 1)",
    kind="definition",
    given=Hypotheses(constraints=(UNIT[0],)),
)
def _eq33(p: PrintedForms) -> Outcome:
    ab, cd, e_, g_ = members(p[0], 4, "(I t; 0 1)(R 0; 0 1) <=> ... || (R t; 0 1) -> F(M)")
    rels = [r.value for r in p[0].relations()]
    if rels != ["<=>", "||", "->"]:
        raise UnreadError(f"(33) ({p[0].where()}): expected the relations <=>, || and ->, found {rels}")
    rot = homogeneous_from_unit_quaternion(q1)
    t = translation(s1)
    m = ImmutableMatrix(t * rot)
    image = F(m, check=False)
    g = DualMatrix.from_matrix(image)
    gram = g.T @ g
    rot3 = ImmutableMatrix(rot[:3, :3])
    env = PAPER.with_(names={**_blocks(rot3, s1), **_MAP_F}, dual=True)
    f_t, f_r = F(t), F(rot, check=False)
    (_, forth), (_, back) = arrow_maps(p)
    mats = [ImmutableMatrix(p.value(x_, env)) for x_ in (e_, g_)]
    try:
        # the arrow: its upper label maps M to F(M), its lower label maps F(M) back to M
        along_arrow = [truncate(ImmutableMatrix(f(x_))) for f, x_ in ((forth, mats[0]), (back, mats[1]))]
    except ValueError as exc:
        raise UnreadError(f"(33): a map named on the arrow does not apply to its matrix: {exc}") from None
    return Outcome(
        image,
        against_print=[
            compare(
                [ImmutableMatrix(p.value(x_, env)) for x_ in (ab, cd, e_, g_)],
                [m, dual_product(f_t, f_r), m, image],
                "dual",
            ),
            compare(along_arrow, mats[::-1], "dual"),
        ],
        printed=mats[1],
        checks=[
            prove(dual_product(F(t), F(rot, check=False)), image, "dual"),
            prove(gram.real, I4, "reduce"),
            prove(gram.dual, sp.zeros(4, 4), "reduce"),
        ],
        note="checked: F(T) F(R) = F(T R) (the diagram of (33)) and F(M) is orthogonal modulo eps^2, for R from a "
        "generic unit quaternion; the || is read as the equality of the two homogeneous products (reconstructed)",
    )


@claim(
    "F homomorphism",
    label="(33)",
    section=SEC,
    title="F(M1 M2) = F(M1) F(M2)",
    printed="F homomorphism",
    given=Hypotheses(constraints=tuple(UNIT)),
)
def _homomorphism(p: PrintedForms) -> Outcome:
    m1, m2 = generic_motion(q1, s1), generic_motion(q2, s2)
    f1, f2, f12 = F(m1, check=False), F(m2, check=False), F(ImmutableMatrix(m1 * m2), check=False)
    rhs = dual_product(f1, f2)
    members(p[0], 2, "F(M_1 M_2) = F(M_1) F(M_2)")
    env = PAPER.with_(names={**_MAP_F, "M_1": m1, "M_2": m2}, dual=True)
    f_12 = call("calF", named("M", 1) * named("M", 2))
    return Outcome(
        rhs,
        checks=[prove(f12, rhs, "dual")],
        against_print=read_chain(p[0], f_12, "dual", env),
        printed=[p.value(m_, env) for m_ in p.members()],
        note="generic rigid motions (unit quaternions a, b and translations u, v), modulo |a| = |b| = 1",
    )


@claim(
    "F inverse",
    label="(33)",
    section=SEC,
    title="F(I) = I, F(M^-1) = F(M)^-1 and F^-1(F(M)) = M",
    printed="F inverse",
    given=Hypotheses(constraints=(UNIT[0],)),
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
    members(p[0], 2, "F(M^{-1}) = (F(M))^{-1}")
    env = PAPER.with_(names={**_MAP_F, "M": m}, dual=True, inverses={m: minv, fm: fm_inverse})
    return Outcome(
        prod,
        checks=[
            prove(F(ImmutableMatrix(I4)), I4, "expand"),
            prove(homogeneous_from_rotation4d(F(exact)), exact, "expand"),
            prove(dual_product(fm.T, fm), I4, "dual"),
            prove(prod, I4, "dual"),
        ],
        against_print=read_chain(p[0], call("calF", Term("inv", (named("M"),))), "dual", env),
        printed=[p.value(m_, env) for m_ in p.members()],
        note="F(M) F(M^-1) = I modulo eps^2 and |a| = 1; the inverse map is checked on an exact motion",
    )


@claim(
    "(34)",
    section=SEC,
    title="Cayley factors of F(T_n(d)): I -+ eps d/2 (n.A), (n.B)",
)
def _eq34(p: PrintedForms) -> Outcome:
    members(p[0], 2, "T~_n(d) = bracket")
    image = F(translation((d * n[0], d * n[1], d * n[2])))
    lq, rq = cayley_factor(image)
    left, right = left_isoclinic(lq), right_isoclinic(rq)
    # T~_n(d) = F(T_n(d)): the 4D rotation of the translation by d along n
    env = PAPER.with_(names={"T~_n": lambda a: F(translation_along(n, a))}, dual=True)
    return Outcome(
        (left, right),
        checks=[prove(dual_product(left, right), image, "dual")],
        against_print=read_chain(p[0], call("T~_n", d), "dual", env),
        printed=truncate(p.read(1, env)),
        note="the factorization holds for any n (no unit norm needed); l = (1, -eps d n/2), r = (1, eps d n/2)",
    )


__all__: list[str] = ["first_order", "small", "generic_motion", "nearest_rotation_first_order", "B_"]
