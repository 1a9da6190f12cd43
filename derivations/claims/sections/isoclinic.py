"""Section II: 4D rotations and double quaternions, (1)-(15) and the product tables (12), (13)."""

from __future__ import annotations

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Fix, claim
from derivations.core.algebra import (
    A_,
    B_,
    I4,
    left_isoclinic,
    quaternion_product,
    right_coefficients,
    right_isoclinic,
)
from derivations.core.evaluate import Env
from derivations.core.terms import Term, key, substitute

from ._common import (
    L_SYMS,
    PAPER,
    R_SYMS,
    RL_L,
    RR_R,
    Hypotheses,
    Outcome,
    PrintedForms,
    call,
    compare_terms,
    members,
    named,
    product_table,
    prove,
    prove_terms,
    read_chain,
    statements,
    sym,
    symbol,
    term_of,
    unit_norm_l,
    unit_norm_r,
)

SEC = "II"
a1, a2 = sym("alpha_1"), sym("alpha_2")
u, v = sp.symbols("u v", real=True)
I_ = named("I")
#: R^L of (2) and R^R of (3), as the terms RL(l_0, ..., l_3), RR(r_0, ..., r_3)
ISOCLINIC = PAPER.with_(names={"R^L": RL_L, "R^R": RR_R})


@claim(
    "(1)",
    section=SEC,
    title="A 4D rotation in its two invariant planes",
    kind="definition",
)
def _eq1(p: PrintedForms) -> Outcome:
    (m,) = members(p[0], 1, "a matrix")
    value = ImmutableMatrix(p.value(m))
    return Outcome(
        value,
        against_print=[
            compare_terms(p[0], Term("mul", (m.T, m)), I_, "trig-expand"),
            compare_terms(p[0], Term.fn("det", m), Term.num(1), "trig-expand"),
        ],
        printed=value,
        note="checked: the printed (1) is orthogonal with determinant +1",
    )


@claim(
    "(1) isoclinic",
    label="(1)",
    section=SEC,
    title="alpha_1 = alpha_2 is left-isoclinic (A_3), alpha_1 = -alpha_2 right-isoclinic (B_3); (1) = R^L R^R",
)
def _eq1_isoclinic(p: PrintedForms) -> Outcome:
    (m,) = members(p[0], 1, "a matrix")
    alpha_1 = symbol(a1)
    left = substitute(m, {"alpha_2": alpha_1})
    right = substitute(m, {"alpha_2": -alpha_1})
    both = substitute(m, {"alpha_1": symbol(u) + symbol(v), "alpha_2": symbol(u) - symbol(v)})
    cos_, sin_ = (lambda x: Term.fn("cos", x)), (lambda x: Term.fn("sin", x))
    # (1) with alpha_1 = u + v, alpha_2 = u - v factors as R^L(cos u, 0, 0, sin u) R^R(cos v, 0, 0, sin v)
    fact = call("RL", cos_(symbol(u)), 0, 0, sin_(symbol(u))) * call("RR", cos_(symbol(v)), 0, 0, sin_(symbol(v)))
    return Outcome(
        left_isoclinic((sp.cos(u), 0, 0, sp.sin(u))) * right_isoclinic((sp.cos(v), 0, 0, sp.sin(v))),
        against_print=[
            compare_terms(p[0], left, cos_(alpha_1) * I_ + sin_(alpha_1) * named("A", 3), "expand", PAPER),
            compare_terms(p[0], right, cos_(alpha_1) * I_ + sin_(alpha_1) * named("B", 3), "expand", PAPER),
            compare_terms(p[0], both, fact, "trig-expand", PAPER),
        ],
        printed=ImmutableMatrix(p.value(m)),
        note="with alpha_1 = u + v, alpha_2 = u - v: l = (cos u, 0, 0, sin u), r = (cos v, 0, 0, sin v)",
    )


def _isoclinic_definition(p: PrintedForms, core: Term, name: str) -> Outcome:
    lhs, matrix = members(p[0], 2, f"{name} = a matrix")
    value = ImmutableMatrix(p.value(matrix))
    derived = _value(core)
    return Outcome(
        derived,
        checks=[prove(derived.T * derived, I4, "expand")],
        against_print=compare_terms(p[0], [lhs, matrix], [core, core], "expand", ISOCLINIC),
        fixes=[Fix(matrix=0, derived=derived)],
        printed=value,
        note="checked: orthogonal modulo the unit norm; the core's matrix equals the printed one",
    )


def _value(t: Term) -> ImmutableMatrix:
    from derivations.core.evaluate import evaluate

    return ImmutableMatrix(evaluate(t, ISOCLINIC))


@claim(
    "(2)",
    section=SEC,
    title="Left-isoclinic rotation matrix R^L",
    kind="definition",
    given=Hypotheses(constraints=(unit_norm_l,)),
)
def _eq2(p: PrintedForms) -> Outcome:
    return _isoclinic_definition(p, RL_L, "R^L")


@claim(
    "(3)",
    section=SEC,
    title="Right-isoclinic rotation matrix R^R",
    kind="definition",
    given=Hypotheses(constraints=(unit_norm_r,)),
)
def _eq3(p: PrintedForms) -> Outcome:
    return _isoclinic_definition(p, RR_R, "R^R")


def _unit_rows(p: PrintedForms, core: Term, coeffs: tuple) -> Outcome:
    lhs, rhs = members(p[0], 2, "a sum of squares = 1")
    norm = sum(x**2 for x in coeffs)
    # every row (and column) has squared norm equal to the sum of squares of the coefficients
    norm_t = Term("add", tuple(symbol(x) ** Term.num(2) for x in coeffs))
    rows, cols = Term("mul", (core, core.T)), Term("mul", (core.T, core))
    checks = [prove_terms(rows.entry(i, i), norm_t, "expand", ISOCLINIC) for i in range(4)]
    checks += [prove_terms(cols.entry(i, i), norm_t, "expand", ISOCLINIC) for i in range(4)]
    gram_11 = Term("mul", (core.T, core)).entry(0, 0)  # the squared norm of the first column of (2) or (3)
    return Outcome(
        sp.Eq(norm, 1),
        checks=checks,
        against_print=compare_terms(p[0], [lhs, rhs], [gram_11, I_.entry(0, 0)], "expand", ISOCLINIC),
        printed=sp.Eq(p.value(lhs), p.value(rhs)),
        note="each row and column of the matrix has squared norm equal to it",
    )


@claim(
    "(4)",
    section=SEC,
    title="Unit norm of the left coefficients",
)
def _eq4(p: PrintedForms) -> Outcome:
    return _unit_rows(p, RL_L, L_SYMS)


@claim(
    "(5)",
    section=SEC,
    title="Unit norm of the right coefficients",
)
def _eq5(p: PrintedForms) -> Outcome:
    return _unit_rows(p, RR_R, R_SYMS)


@claim(
    "(6)",
    section=SEC,
    title="R = R^L R^R = R^R R^L",
)
def _eq6(p: PrintedForms) -> Outcome:
    product = named("R", sup="L") * named("R", sup="R")
    members(p[0], 3, "R = R^L R^R = R^R R^L")
    env = ISOCLINIC.with_(names={"R": product})
    return Outcome(
        _value(RL_L * RR_R),
        against_print=read_chain(p[0], product, "expand", env),
        printed=[p.value(m, env) for m in p.members()],
        note="with R := R^L R^R for generic l, r, every member of the printed chain equals it: "
        "left- and right-isoclinic matrices commute (property 2)",
    )


def _basis_combination(p: PrintedForms, core: Term, name: str) -> Outcome:
    members(p[0], 2, f"{name} = a combination of the units")
    return Outcome(
        _value(core),
        against_print=read_chain(p[0], core, "expand", ISOCLINIC),
        printed=p.read(1),
        note="the printed combination, with the units of the printed A_i/B_i display, rebuilds (2)/(3)",
    )


@claim(
    "(7)",
    section=SEC,
    title="R^L = l0 I + l1 A1 + l2 A2 + l3 A3",
)
def _eq7(p: PrintedForms) -> Outcome:
    return _basis_combination(p, RL_L, "R^L")


@claim(
    "(8)",
    section=SEC,
    title="R^R = r0 I + r1 B1 + r2 B2 + r3 B3",
)
def _eq8(p: PrintedForms) -> Outcome:
    return _basis_combination(p, RR_R, "R^R")


@claim(
    "A_i, B_i",
    label="(7)-(8) bases",
    section=SEC,
    title="The printed matrices A_1..A_3, B_1..B_3 are the coefficient matrices of (2), (3)",
    printed="A, B matrices",
)
def _bases(p: PrintedForms) -> Outcome:
    sts = statements(p[0], 6, 2, "A_1 = matrix, ..., B_3 = matrix")
    order = [named(x, i) for x in "AB" for i in (1, 2, 3)]
    lhs, rhs = [st[0] for st in sts], [st[1] for st in sts]
    return Outcome(
        {key(t): _value(t) for t in order},
        against_print=compare_terms(p[0], lhs + rhs, order + order, "expand"),
        printed={key(t): ImmutableMatrix(p.value(m)) for t, m in zip(order, rhs)},
        note="A_i = d R^L / d l_i, B_i = d R^R / d r_i",
    )


def _chain(p: PrintedForms, letter: str) -> Outcome:
    product = named(letter, 1) * named(letter, 2) * named(letter, 3)
    members(p[0], 5, f"{letter}_1^2 = {letter}_2^2 = {letter}_3^2 = {letter}_1 {letter}_2 {letter}_3 = -I")
    return Outcome(
        _value(product),
        against_print=read_chain(p[0], product, "expand"),
        printed=[p.value(m) for m in p.members()],
        note=f"every member of the chain, computed with the matrices, equals {letter}_1 {letter}_2 {letter}_3 = -I "
        "(the product computed from the matrices of (7)/(8))",
    )


@claim(
    "(9)",
    section=SEC,
    title="A1^2 = A2^2 = A3^2 = A1 A2 A3 = -I",
)
def _eq9(p: PrintedForms) -> Outcome:
    return _chain(p, "A")


@claim(
    "(10)",
    section=SEC,
    title="B1^2 = B2^2 = B3^2 = B1 B2 B3 = -I",
)
def _eq10(p: PrintedForms) -> Outcome:
    return _chain(p, "B")


@claim(
    "(11)",
    section=SEC,
    title="The products A_i A_j",
)
def _eq11(p: PrintedForms) -> Outcome:
    pairs = statements(p[0], 6, 2, "A_i A_j = A_k")
    lhs = [a for a, _ in pairs]
    rhs = [b for _, b in pairs]
    return Outcome(
        [p.value(a) for a in lhs],
        against_print=compare_terms(p[0], rhs, lhs, "expand"),
        printed=[p.value(b) for b in rhs],
        note=f"{len(pairs)} products, each computed from the matrices",
    )


@claim(
    "(12)",
    section=SEC,
    title="Product table of I, A1, A2, A3",
)
def _eq12(p: PrintedForms) -> Outcome:
    return product_table(p, A_, "A")


@claim(
    "(13)",
    section=SEC,
    title="Product table of I, B1, B2, B3",
)
def _eq13(p: PrintedForms) -> Outcome:
    return product_table(p, B_, "B")


@claim(
    "(14)",
    section=SEC,
    title="A_i B_j = B_j A_i",
)
def _eq14(p: PrintedForms) -> Outcome:
    lhs, rhs = members(p[0], 2, "A_i B_j = B_j A_i")
    printed, derived = [], []
    comparisons = []
    for i in (1, 2, 3):
        for j in (1, 2, 3):
            at = Env(indices={"i": i, "j": j})
            product = named("A", i) * named("B", j)
            comparisons.append(compare_terms(p[0], [lhs, rhs], [product, product], "expand", at))
            printed.append(p.value(rhs, at))
            derived.append(_value(product))
    return Outcome(
        derived,
        checks=[
            prove_terms(
                [named("A", i) * named("B", j) for i in (1, 2, 3) for j in (1, 2, 3)],
                [named("B", j) * named("A", i) for i in (1, 2, 3) for j in (1, 2, 3)],
                "expand",
            )
        ],
        against_print=comparisons,
        printed=printed,
        note="both members read for all nine pairs (i, j) and computed with the matrices",
    )


L1, L2 = sp.symbols("a_0:4", real=True), sp.symbols("b_0:4", real=True)
R1, R2 = sp.symbols("c_0:4", real=True), sp.symbols("e_0:4", real=True)


@claim(
    "(15)",
    section=SEC,
    title="R1 R2 = (R1^L R2^L)(R1^R R2^R)",
)
def _eq15(p: PrintedForms) -> Outcome:
    f1l, f1r, f2l, f2r = call("RL", *L1), call("RR", *R1), call("RL", *L2), call("RR", *R2)
    env = PAPER.with_(
        names={
            "R_1^L": f1l,
            "R_1^R": f1r,
            "R_2^L": f2l,
            "R_2^R": f2r,
            "R_1": named("R", 1, sup="L") * named("R", 1, sup="R"),
            "R_2": named("R", 2, sup="L") * named("R", 2, sup="R"),
        }
    )
    product = f1l * f1r * f2l * f2r
    members(p[0], 3, "R_1 R_2 = (R_1^L R_1^R)(R_2^L R_2^R) = (R_1^L R_2^L)(R_1^R R_2^R)")
    return Outcome(
        _value(product),
        against_print=read_chain(p[0], product, "expand", env),
        printed=[p.value(m, env) for m in p.members()],
        note="R_k := R_k^L R_k^R with generic coefficients: R_1^L, R_1^R of the quaternions a, c, R_2^L, R_2^R "
        "of b, e (no constraint needed); each printed member equals R_1 R_2",
    )


@claim(
    "property 1",
    label="Sec. II properties",
    section=SEC,
    title="1) products of left- (right-) isoclinic matrices are left- (right-) isoclinic",
    printed="sentence: property 1",
)
def _prop1(p: PrintedForms) -> Outcome:
    ll = left_isoclinic(L1) * left_isoclinic(L2)
    rr = right_isoclinic(R1) * right_isoclinic(R2)
    rc = right_coefficients(rr)
    return Outcome(
        (ll, rr),
        checks=prove_terms(
            [call("RL", *L1) * call("RL", *L2), call("RR", *R1) * call("RR", *R2)],
            [
                call("RL", *(term_of(x) for x in quaternion_product(L1, L2))),
                call("RR", *(term_of(x) for x in quaternion_product(R1, R2))),
            ],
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
    printed="sentence: property 2",
)
def _prop2(p: PrintedForms) -> Outcome:
    lr = left_isoclinic(L1) * right_isoclinic(R1)
    return Outcome(
        lr, checks=prove_terms(call("RL", *L1) * call("RR", *R1), call("RR", *R1) * call("RL", *L1), "expand")
    )


@claim(
    "property 3",
    label="Sec. II properties",
    section=SEC,
    title="3) every 4D rotation is R^L R^R (Cayley): the A_i, B_i span so(4)",
    printed="sentence: property 3",
)
def _prop3(p: PrintedForms) -> Outcome:
    gens = list(A_) + list(B_)
    skew = [prove_terms(named(x, i).T, -named(x, i), "expand") for x in "AB" for i in (1, 2, 3)]
    rank = sp.Matrix([list(g) for g in gens]).rank()
    # the image of (l, r) -> R^L R^R is a compact connected subgroup of SO(4) whose Lie algebra
    # contains the six independent skew matrices A_i, B_i: all of so(4) (dimension 6), hence all of SO(4).
    return Outcome(
        rank,
        checks=[*skew, prove(rank, 6, "expand")],
        note="the six A_i, B_i are skew and independent (rank 6 = dim so(4)); the appendix constructs the factors",
    )
