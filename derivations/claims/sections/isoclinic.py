"""Section II: 4D rotations and double quaternions, (1)-(15) and the product tables (12), (13)."""

from __future__ import annotations

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Fix, claim
from derivations.core.algebra import (
    A_,
    B_,
    I4,
    PaperIndexed,
    left_isoclinic,
    quaternion_product,
    right_coefficients,
    right_isoclinic,
)
from derivations.core.terms import Env, key
from derivations.paper import UnreadError

from ._common import L_SYMS, R_SYMS, Outcome, PrintedForms, compare, prove_equal, sym, unit_norm_l, unit_norm_r

SEC = "II"
a1, a2 = sym("alpha_1"), sym("alpha_2")
u, v = sp.symbols("u v", real=True)


@claim(
    "(1)",
    label="(1)",
    section=SEC,
    title="A 4D rotation in its two invariant planes",
    printed="(1)",
    kind="definition",
)
def _eq1(p: PrintedForms) -> Outcome:
    m = ImmutableMatrix(p.read(0))
    return Outcome(
        m,
        against_print=[compare(m.T * m, I4, "trig-expand"), compare(m.det(), 1, "trig-expand")],
        printed=m,
        note="checked: the printed (1) is orthogonal with determinant +1",
    )


@claim(
    "(1) isoclinic",
    label="(1)",
    section=SEC,
    title="alpha_1 = alpha_2 is left-isoclinic (A_3), alpha_1 = -alpha_2 right-isoclinic (B_3); (1) = R^L R^R",
    printed="(1)",
)
def _eq1_isoclinic(p: PrintedForms) -> Outcome:
    m = ImmutableMatrix(p.read(0))
    left = m.subs(a2, a1)
    right = m.subs(a2, -a1)
    # (1) with alpha_1 = u + v, alpha_2 = u - v factors as R^L(cos u, 0, 0, sin u) R^R(cos v, 0, 0, sin v)
    fact = left_isoclinic((sp.cos(u), 0, 0, sp.sin(u))) * right_isoclinic((sp.cos(v), 0, 0, sp.sin(v)))
    derived = fact
    return Outcome(
        derived,
        checks=[
            prove_equal(left, sp.cos(a1) * I4 + sp.sin(a1) * A_[3], "expand"),
            prove_equal(right, sp.cos(a1) * I4 + sp.sin(a1) * B_[3], "expand"),
        ],
        against_print=compare(m.subs({a1: u + v, a2: u - v}), derived, "trig-expand"),
        printed=m,
        note="with alpha_1 = u + v, alpha_2 = u - v: l = (cos u, 0, 0, sin u), r = (cos v, 0, 0, sin v)",
    )


def _isoclinic_definition(p: PrintedForms, core: ImmutableMatrix, norm: sp.Expr) -> Outcome:
    printed = ImmutableMatrix(p.read(1))
    return Outcome(
        core,
        checks=[prove_equal(core.T * core, I4, "reduce", constraints=[norm])],
        against_print=compare(printed, core, "expand"),
        fixes=[Fix(matrix=0, derived=core)],
        printed=printed,
        note="checked: orthogonal modulo the unit norm; the core's matrix equals the printed one",
    )


@claim(
    "(2)",
    label="(2)",
    section=SEC,
    title="Left-isoclinic rotation matrix R^L",
    printed="(2)",
    kind="definition",
)
def _eq2(p: PrintedForms) -> Outcome:
    return _isoclinic_definition(p, left_isoclinic(L_SYMS), unit_norm_l)


@claim(
    "(3)",
    label="(3)",
    section=SEC,
    title="Right-isoclinic rotation matrix R^R",
    printed="(3)",
    kind="definition",
)
def _eq3(p: PrintedForms) -> Outcome:
    return _isoclinic_definition(p, right_isoclinic(R_SYMS), unit_norm_r)


def _unit_rows(p: PrintedForms, m: ImmutableMatrix, coeffs: tuple) -> Outcome:
    lhs, rhs = p.read(0), p.read(1)
    gram = m * m.T
    norm = sum(x**2 for x in coeffs)
    # every row (and column) has squared norm equal to the sum of squares of the coefficients
    checks = [prove_equal(gram[i, i], norm, "expand") for i in range(4)]
    checks += [prove_equal((m.T * m)[i, i], norm, "expand") for i in range(4)]
    return Outcome(
        sp.Eq(norm, 1),
        checks=checks,
        against_print=compare([lhs, rhs], [norm, 1], "expand"),
        printed=sp.Eq(lhs, rhs),
        note="each row and column of the matrix has squared norm equal to it",
    )


@claim("(4)", label="(4)", section=SEC, title="Unit norm of the left coefficients", printed="(4)")
def _eq4(p: PrintedForms) -> Outcome:
    return _unit_rows(p, left_isoclinic(L_SYMS), L_SYMS)


@claim("(5)", label="(5)", section=SEC, title="Unit norm of the right coefficients", printed="(5)")
def _eq5(p: PrintedForms) -> Outcome:
    return _unit_rows(p, right_isoclinic(R_SYMS), R_SYMS)


@claim("(6)", label="(6)", section=SEC, title="R = R^L R^R = R^R R^L", printed="(6)")
def _eq6(p: PrintedForms) -> Outcome:
    RL, RR = left_isoclinic(L_SYMS), right_isoclinic(R_SYMS)
    lr = RL * RR
    names = {r"\mathbf{R}^L": RL, r"\mathbf{R}^R": RR, r"\mathbf{R}": lr}
    members = [p.read_with(k, names) for k in range(3)]
    return Outcome(
        lr,
        against_print=compare(members, [lr] * 3, "expand"),
        printed=members,
        note="with R := R^L R^R for generic l, r, every member of the printed chain equals it: "
        "left- and right-isoclinic matrices commute (property 2)",
    )


def _basis_combination(p: PrintedForms, core: ImmutableMatrix) -> Outcome:
    printed = p.read(1)
    return Outcome(
        core,
        against_print=compare(printed, core, "expand"),
        printed=printed,
        note="the printed combination, with the units of the printed A_i/B_i display, rebuilds (2)/(3)",
    )


@claim("(7)", label="(7)", section=SEC, title="R^L = l0 I + l1 A1 + l2 A2 + l3 A3", printed="(7)")
def _eq7(p: PrintedForms) -> Outcome:
    return _basis_combination(p, left_isoclinic(L_SYMS))


@claim("(8)", label="(8)", section=SEC, title="R^R = r0 I + r1 B1 + r2 B2 + r3 B3", printed="(8)")
def _eq8(p: PrintedForms) -> Outcome:
    return _basis_combination(p, right_isoclinic(R_SYMS))


@claim(
    "A_i, B_i",
    label="(7)-(8) bases",
    section=SEC,
    title="The printed matrices A_1..A_3, B_1..B_3 are the coefficient matrices of (2), (3)",
    printed="A, B matrices",
)
def _bases(p: PrintedForms) -> Outcome:
    printed: dict[str, ImmutableMatrix] = {}
    for st in p.statements():  # A_1 = matrix, A_2 = matrix, ...
        if len(st) != 2 or st[0].op != "name":
            raise UnreadError(f"A, B matrices: expected 'A_i = matrix' statements, found {len(st)} members")
        p[0].mark_read(st[0])
        printed[key(st[0])] = ImmutableMatrix(p.value(st[1]))
    derived = {"A_1": A_[1], "A_2": A_[2], "A_3": A_[3], "B_1": B_[1], "B_2": B_[2], "B_3": B_[3]}
    if set(printed) != set(derived):
        raise UnreadError(f"A, B matrices: the display names {sorted(printed)}, expected {sorted(derived)}")
    order = list(derived)
    return Outcome(
        derived,
        against_print=compare([printed[k] for k in order], [derived[k] for k in order], "expand"),
        printed=printed,
        note="A_i = d R^L / d l_i, B_i = d R^R / d r_i",
    )


def _chain(p: PrintedForms, product: ImmutableMatrix) -> Outcome:
    vals = [p.read(k) for k in range(len(p.members()))]
    derived = product
    return Outcome(
        derived,
        against_print=compare(vals, [derived] * len(vals), "expand"),
        printed=vals,
        note="every member of the chain, computed with the matrices, equals -I (the product A_1 A_2 A_3 "
        "computed from the matrices of (7)/(8))",
    )


@claim("(9)", label="(9)", section=SEC, title="A1^2 = A2^2 = A3^2 = A1 A2 A3 = -I", printed="(9)")
def _eq9(p: PrintedForms) -> Outcome:
    return _chain(p, ImmutableMatrix(A_[1] * A_[2] * A_[3]))


@claim("(10)", label="(10)", section=SEC, title="B1^2 = B2^2 = B3^2 = B1 B2 B3 = -I", printed="(10)")
def _eq10(p: PrintedForms) -> Outcome:
    return _chain(p, ImmutableMatrix(B_[1] * B_[2] * B_[3]))


@claim("(11)", label="(11)", section=SEC, title="The products A_i A_j", printed="(11)")
def _eq11(p: PrintedForms) -> Outcome:
    pairs = p.statements()  # A1 A2 = A3, A2 A3 = A1, ...
    if any(len(st) != 2 for st in pairs):
        raise UnreadError("(11): expected statements 'A_i A_j = A_k'")
    lhs = [p.value(a) for a, _ in pairs]
    rhs = [p.value(b) for _, b in pairs]
    return Outcome(
        lhs,
        against_print=compare(rhs, lhs, "expand"),
        printed=rhs,
        note=f"{len(pairs)} products, each computed from the matrices",
    )


def _product_table(p: PrintedForms, units: PaperIndexed, prefix: str) -> Outcome:
    table = p.table()
    names = ["I"] + [f"{prefix}_{i}" for i in (1, 2, 3)]
    mats = dict(zip(names, (I4, *units)))
    derived = {(a, b): mats[a] * mats[b] for a in names for b in names}
    keys = sorted(derived)
    if set(table) != set(derived):
        raise UnreadError(f"{p[0].key}: the table has entries {sorted(table)}, expected {keys}")
    return Outcome(
        {f"{a}{b}".replace("_", ""): derived[(a, b)] for a, b in keys},
        against_print=compare([p.value(table[k]) for k in keys], [derived[k] for k in keys], "expand"),
        printed={
            (a.replace("_", ""), b.replace("_", "")): p[0].value(v, Env(units=False)) for (a, b), v in table.items()
        },
        note="row unit times column unit, each product computed from the matrices",
    )


@claim("(12)", label="(12)", section=SEC, title="Product table of I, A1, A2, A3", printed="(12)")
def _eq12(p: PrintedForms) -> Outcome:
    return _product_table(p, A_, "A")


@claim("(13)", label="(13)", section=SEC, title="Product table of I, B1, B2, B3", printed="(13)")
def _eq13(p: PrintedForms) -> Outcome:
    return _product_table(p, B_, "B")


@claim("(14)", label="(14)", section=SEC, title="A_i B_j = B_j A_i", printed="(14)")
def _eq14(p: PrintedForms) -> Outcome:
    lhs, rhs = [], []
    for i in (1, 2, 3):
        for j in (1, 2, 3):
            at = Env(indices={"i": i, "j": j})
            lhs.append(p.read(0, at))
            rhs.append(p.read(1, at))
    products = [A_[i] * B_[j] for i in (1, 2, 3) for j in (1, 2, 3)]
    return Outcome(
        lhs,
        checks=[prove_equal(products, [B_[j] * A_[i] for i in (1, 2, 3) for j in (1, 2, 3)], "expand")],
        against_print=compare([lhs, rhs], [products, products], "expand"),
        printed=rhs,
        note="both members read for all nine pairs (i, j) and computed with the matrices",
    )


L1, L2 = sp.symbols("a_0:4", real=True), sp.symbols("b_0:4", real=True)
R1, R2 = sp.symbols("c_0:4", real=True), sp.symbols("e_0:4", real=True)


@claim("(15)", label="(15)", section=SEC, title="R1 R2 = (R1^L R2^L)(R1^R R2^R)", printed="(15)")
def _eq15(p: PrintedForms) -> Outcome:
    f1l, f1r, f2l, f2r = left_isoclinic(L1), right_isoclinic(R1), left_isoclinic(L2), right_isoclinic(R2)
    product = f1l * f1r * f2l * f2r
    names = {
        r"\mathbf{R}_1^L": f1l,
        r"\mathbf{R}_1^R": f1r,
        r"\mathbf{R}_2^L": f2l,
        r"\mathbf{R}_2^R": f2r,
        r"\mathbf{R}_1": f1l * f1r,
        r"\mathbf{R}_2": f2l * f2r,
    }
    members = [p.read_with(k, names) for k in range(3)]
    return Outcome(
        product,
        against_print=compare(members, [product] * 3, "expand"),
        printed=members,
        note="R_k := R_k^L R_k^R with generic coefficients: R_1^L, R_1^R of the quaternions a, c, R_2^L, R_2^R "
        "of b, e (no constraint needed); each printed member equals R_1 R_2",
    )


@claim(
    "property 1",
    label="Sec. II properties",
    section=SEC,
    title="1) products of left- (right-) isoclinic matrices are left- (right-) isoclinic",
    no_print="a property stated in words",
)
def _prop1(p: PrintedForms) -> Outcome:
    ll = left_isoclinic(L1) * left_isoclinic(L2)
    rr = right_isoclinic(R1) * right_isoclinic(R2)
    rc = right_coefficients(rr)
    return Outcome(
        (ll, rr),
        checks=prove_equal(
            [ll, rr],
            [left_isoclinic(quaternion_product(L1, L2)), right_isoclinic(quaternion_product(R1, R2))],
            "expand",
        ),
        note="R^L(a) R^L(b) = R^L(a b) and R^R(c) R^R(e) = R^R(c e), Hamilton products (the same order for both); "
        f"right coefficients read off: {len(rc)}",
    )


@claim(
    "property 2",
    label="Sec. II properties",
    section=SEC,
    title="2) a right- and a left-isoclinic matrix commute",
    no_print="a property stated in words",
)
def _prop2(p: PrintedForms) -> Outcome:
    lr = left_isoclinic(L1) * right_isoclinic(R1)
    return Outcome(lr, checks=prove_equal(lr, right_isoclinic(R1) * left_isoclinic(L1), "expand"))


@claim(
    "property 3",
    label="Sec. II properties",
    section=SEC,
    title="3) every 4D rotation is R^L R^R (Cayley): the A_i, B_i span so(4)",
    no_print="a property stated in words",
)
def _prop3(p: PrintedForms) -> Outcome:
    gens = list(A_) + list(B_)
    skew = [prove_equal(g.T, -g, "expand") for g in gens]
    rank = sp.Matrix([list(g) for g in gens]).rank()
    # the image of (l, r) -> R^L R^R is a compact connected subgroup of SO(4) whose Lie algebra
    # contains the six independent skew matrices A_i, B_i: all of so(4) (dimension 6), hence all of SO(4).
    return Outcome(
        rank,
        checks=[*skew, prove_equal(rank, 6, "expand")],
        note="the six A_i, B_i are skew and independent (rank 6 = dim so(4)); the appendix constructs the factors",
    )
