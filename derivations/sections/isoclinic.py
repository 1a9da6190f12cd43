"""Section II: 4D rotations and double quaternions, (1)-(15) and the product tables (12), (13)."""

from __future__ import annotations

import sympy as sp
from sympy import ImmutableMatrix

from ..algebra import I4, A, B, left_isoclinic, quaternion_product, right_coefficients, right_isoclinic
from ..claims import claim
from ..printed import TABLES
from ..transcription import evaluate_units, read, read_table
from ._common import Outcome, l, member, members, prove_equal, r, sym, unit_norm_l, unit_norm_r

SEC = "II"
a1, a2 = sym("alpha_1"), sym("alpha_2")
u, v = sp.symbols("u v", real=True)


def _is_rotation(m: ImmutableMatrix, method: str, **kw: object) -> list:
    return [
        prove_equal(m.T * m, I4, method, **kw),
        prove_equal(m.det(), 1, method, **kw),
    ]


@claim(
    "(1)",
    label="(1)",
    section=SEC,
    title="A 4D rotation in its two invariant planes",
    printed="DISPLAYS:(1)",
    kind="definition",
)
def _eq1() -> Outcome:
    m = ImmutableMatrix(member("(1)", 0))
    return Outcome(
        m, support=_is_rotation(m, "trig-expand"), printed=m, note="checked: (1) is orthogonal with determinant +1"
    )


@claim(
    "(1) isoclinic",
    label="(1)",
    section=SEC,
    title="alpha_1 = alpha_2 is left-isoclinic (A_3), alpha_1 = -alpha_2 right-isoclinic (B_3); (1) = R^L R^R",
    printed="DISPLAYS:(1)",
)
def _eq1_isoclinic() -> Outcome:
    m = ImmutableMatrix(member("(1)", 0))
    left = m.subs(a2, a1)
    right = m.subs(a2, -a1)
    # (1) with alpha_1 = u + v, alpha_2 = u - v factors as R^L(cos u, 0, 0, sin u) R^R(cos v, 0, 0, sin v)
    fact = left_isoclinic((sp.cos(u), 0, 0, sp.sin(u))) * right_isoclinic((sp.cos(v), 0, 0, sp.sin(v)))
    derived = fact
    return Outcome(
        derived,
        support=[
            prove_equal(left, sp.cos(a1) * I4 + sp.sin(a1) * A[2], "expand"),
            prove_equal(right, sp.cos(a1) * I4 + sp.sin(a1) * B[2], "expand"),
        ],
        comparison=prove_equal(derived, m.subs({a1: u + v, a2: u - v}), "trig-expand"),
        printed=m,
        note="with alpha_1 = u + v, alpha_2 = u - v: l = (cos u, 0, 0, sin u), r = (cos v, 0, 0, sin v)",
    )


def _isoclinic_definition(key: str, core: ImmutableMatrix, norm: sp.Expr) -> Outcome:
    printed = ImmutableMatrix(member(key, 1))
    return Outcome(
        core,
        support=[prove_equal(core.T * core, I4, "reduce", constraints=[norm])],
        comparison=prove_equal(core, printed, "expand"),
        printed=printed,
        note="checked: orthogonal modulo the unit norm; the core's matrix equals the printed one",
    )


@claim(
    "(2)",
    label="(2)",
    section=SEC,
    title="Left-isoclinic rotation matrix R^L",
    printed="DISPLAYS:(2)",
    kind="definition",
)
def _eq2() -> Outcome:
    return _isoclinic_definition("(2)", left_isoclinic(l), unit_norm_l)


@claim(
    "(3)",
    label="(3)",
    section=SEC,
    title="Right-isoclinic rotation matrix R^R",
    printed="DISPLAYS:(3)",
    kind="definition",
)
def _eq3() -> Outcome:
    return _isoclinic_definition("(3)", right_isoclinic(r), unit_norm_r)


def _unit_rows(key: str, m: ImmutableMatrix) -> Outcome:
    lhs, rhs = (read(p) for p in members(key))
    gram = m * m.T
    # every row (and column) has squared norm equal to the left-hand side of (4)/(5)
    support = [prove_equal(gram[i, i], lhs, "expand") for i in range(4)]
    support += [prove_equal((m.T * m)[i, i], lhs, "expand") for i in range(4)]
    return Outcome(
        sp.Eq(gram[0, 0], 1),
        support=support,
        comparison=prove_equal(gram[0, 0] - rhs, lhs - 1, "expand"),
        printed=sp.Eq(lhs, rhs),
        note="each row and column of the matrix has squared norm equal to it",
    )


@claim("(4)", label="(4)", section=SEC, title="Unit norm of the left coefficients", printed="DISPLAYS:(4)")
def _eq4() -> Outcome:
    return _unit_rows("(4)", left_isoclinic(l))


@claim("(5)", label="(5)", section=SEC, title="Unit norm of the right coefficients", printed="DISPLAYS:(5)")
def _eq5() -> Outcome:
    return _unit_rows("(5)", right_isoclinic(r))


@claim("(6)", label="(6)", section=SEC, title="R = R^L R^R = R^R R^L", printed="DISPLAYS:(6)")
def _eq6() -> Outcome:
    lr = left_isoclinic(l) * right_isoclinic(r)
    rl = right_isoclinic(r) * left_isoclinic(l)
    return Outcome(
        lr, comparison=prove_equal(lr, rl, "expand"), note="left- and right-isoclinic matrices commute (property 2)"
    )


def _basis_combination(key: str, core: ImmutableMatrix) -> Outcome:
    printed = member(key, 1)
    return Outcome(
        core,
        comparison=prove_equal(core, printed, "expand"),
        printed=printed,
        note="the printed combination, with the units of the printed A_i/B_i display, rebuilds (2)/(3)",
    )


@claim("(7)", label="(7)", section=SEC, title="R^L = l0 I + l1 A1 + l2 A2 + l3 A3", printed="DISPLAYS:(7)")
def _eq7() -> Outcome:
    return _basis_combination("(7)", left_isoclinic(l))


@claim("(8)", label="(8)", section=SEC, title="R^R = r0 I + r1 B1 + r2 B2 + r3 B3", printed="DISPLAYS:(8)")
def _eq8() -> Outcome:
    return _basis_combination("(8)", right_isoclinic(r))


@claim(
    "A_i, B_i",
    label="(7)-(8) bases",
    section=SEC,
    title="The printed matrices A_1..A_3, B_1..B_3 are the coefficient matrices of (2), (3)",
    printed="DISPLAYS:A, B matrices",
)
def _bases() -> Outcome:
    ms = members("A, B matrices")  # 'A_1', 'matrix, A_2', 'matrix, B_1', ..., 'matrix'
    names, mats = [ms[0].strip()], []
    end = r"\end{pmatrix}"
    for m in ms[1:]:
        cut = m.rindex(end) + len(end)
        mats.append(ImmutableMatrix(read(m[:cut])))
        if m[cut:].strip(" ,."):
            names.append(m[cut:].strip(" ,."))
    derived = {
        r"\mathbf{A}_1": A[0],
        r"\mathbf{A}_2": A[1],
        r"\mathbf{A}_3": A[2],
        r"\mathbf{B}_1": B[0],
        r"\mathbf{B}_2": B[1],
        r"\mathbf{B}_3": B[2],
    }
    printed = dict(zip(names, mats))
    if set(printed) != set(derived):
        raise ValueError(f"printed display names {sorted(printed)}, expected {sorted(derived)}")
    order = list(derived)
    return Outcome(
        derived,
        comparison=prove_equal([derived[k] for k in order], [printed[k] for k in order], "expand"),
        printed=printed,
        note="A_i = d R^L / d l_i, B_i = d R^R / d r_i",
    )


def _chain(key: str) -> Outcome:
    vals = [evaluate_units(read(p)) for p in members(key)]
    derived = vals[-1]
    return Outcome(
        derived,
        comparison=prove_equal(vals[:-1], [derived] * (len(vals) - 1), "expand"),
        printed=vals,
        note="every member of the chain, computed with the matrices, equals the last",
    )


@claim("(9)", label="(9)", section=SEC, title="A1^2 = A2^2 = A3^2 = A1 A2 A3 = -I", printed="DISPLAYS:(9)")
def _eq9() -> Outcome:
    return _chain("(9)")


@claim("(10)", label="(10)", section=SEC, title="B1^2 = B2^2 = B3^2 = B1 B2 B3 = -I", printed="DISPLAYS:(10)")
def _eq10() -> Outcome:
    return _chain("(10)")


@claim("(11)", label="(11)", section=SEC, title="The products A_i A_j", printed="DISPLAYS:(11)")
def _eq11() -> Outcome:
    ms = members("(11)")  # 'A1 A2', 'A3, A2 A3', ... : each middle member holds 'rhs, next lhs'
    flat: list[str] = [ms[0]]
    for m in ms[1:]:
        flat.extend(x.strip() for x in m.split(",") if x.strip())
    pairs = list(zip(flat[0::2], flat[1::2]))
    lhs = [evaluate_units(read(a)) for a, _ in pairs]
    rhs = [evaluate_units(read(b)) for _, b in pairs]
    return Outcome(
        lhs,
        comparison=prove_equal(lhs, rhs, "expand"),
        printed=rhs,
        note=f"{len(pairs)} products, each computed from the matrices",
    )


def _product_table(key: str, units: tuple, prefix: str) -> Outcome:
    table = read_table(TABLES[key])
    names = ["I"] + [f"{prefix}{i}" for i in (1, 2, 3)]
    mats = dict(zip(names, (I4,) + units))
    derived = {(a, b): mats[a] * mats[b] for a in names for b in names}
    keys = sorted(derived)
    if set(table) != set(derived):
        raise ValueError(f"table {key} has entries {sorted(table)}, expected {keys}")
    return Outcome(
        {f"{a}{b}": derived[(a, b)] for a, b in keys},
        comparison=prove_equal([derived[k] for k in keys], [evaluate_units(table[k]) for k in keys], "expand"),
        printed=table,
        note="row unit times column unit, each product computed from the matrices",
    )


@claim("(12)", label="(12)", section=SEC, title="Product table of I, A1, A2, A3", printed="TABLES:(12)")
def _eq12() -> Outcome:
    return _product_table("(12)", A, "A")


@claim("(13)", label="(13)", section=SEC, title="Product table of I, B1, B2, B3", printed="TABLES:(13)")
def _eq13() -> Outcome:
    return _product_table("(13)", B, "B")


@claim("(14)", label="(14)", section=SEC, title="A_i B_j = B_j A_i", printed="DISPLAYS:(14)")
def _eq14() -> Outcome:
    lhs = [a * b for a in A for b in B]
    rhs = [b * a for a in A for b in B]
    return Outcome(lhs, comparison=prove_equal(lhs, rhs, "expand"), note="all nine pairs (i, j)")


L1, L2 = sp.symbols("a_0:4", real=True), sp.symbols("b_0:4", real=True)
R1, R2 = sp.symbols("c_0:4", real=True), sp.symbols("e_0:4", real=True)


@claim("(15)", label="(15)", section=SEC, title="R1 R2 = (R1^L R2^L)(R1^R R2^R)", printed="DISPLAYS:(15)")
def _eq15() -> Outcome:
    lhs = left_isoclinic(L1) * right_isoclinic(R1) * left_isoclinic(L2) * right_isoclinic(R2)
    rhs = (left_isoclinic(L1) * left_isoclinic(L2)) * (right_isoclinic(R1) * right_isoclinic(R2))
    return Outcome(rhs, comparison=prove_equal(lhs, rhs, "expand"), note="generic coefficients, no constraint needed")


@claim(
    "property 1",
    label="Sec. II properties",
    section=SEC,
    title="1) products of left- (right-) isoclinic matrices are left- (right-) isoclinic",
)
def _prop1() -> Outcome:
    ll = left_isoclinic(L1) * left_isoclinic(L2)
    rr = right_isoclinic(R1) * right_isoclinic(R2)
    rc = right_coefficients(rr)
    return Outcome(
        (ll, rr),
        comparison=prove_equal(
            [ll, rr],
            [left_isoclinic(quaternion_product(L1, L2)), right_isoclinic(quaternion_product(R1, R2))],
            "expand",
        ),
        note="R^L(a) R^L(b) = R^L(a b) and R^R(c) R^R(e) = R^R(c e), Hamilton products (the same order for both); "
        f"right coefficients read off: {len(rc)}",
    )


@claim("property 2", label="Sec. II properties", section=SEC, title="2) a right- and a left-isoclinic matrix commute")
def _prop2() -> Outcome:
    lr = left_isoclinic(L1) * right_isoclinic(R1)
    return Outcome(lr, comparison=prove_equal(lr, right_isoclinic(R1) * left_isoclinic(L1), "expand"))


@claim(
    "property 3",
    label="Sec. II properties",
    section=SEC,
    title="3) every 4D rotation is R^L R^R (Cayley): the A_i, B_i span so(4)",
)
def _prop3() -> Outcome:
    gens = list(A) + list(B)
    skew = [prove_equal(g.T, -g, "expand") for g in gens]
    rank = sp.Matrix([list(g) for g in gens]).rank()
    # the image of (l, r) -> R^L R^R is a compact connected subgroup of SO(4) whose Lie algebra
    # contains the six independent skew matrices A_i, B_i: all of so(4) (dimension 6), hence all of SO(4).
    return Outcome(
        rank,
        support=skew,
        comparison=prove_equal(rank, 6, "expand"),
        note="the six A_i, B_i are skew and independent (rank 6 = dim so(4)); the appendix constructs the factors",
    )
