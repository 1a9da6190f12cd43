"""Section III: a digression, D_i, (16)-(23), the E basis and the K_i quaternions."""

from __future__ import annotations

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Fix, claim
from derivations.core.algebra import D_, E_, E_SIGNS, K_, L_SYMS, R_SYMS, Z4, d_in_e_basis, q_terms
from derivations.core.evaluate import evaluate
from derivations.core.terms import Term

from ._common import (
    PAPER,
    RL_L,
    RR_R,
    Outcome,
    PrintedForms,
    call,
    compare_terms,
    members,
    named,
    product_table,
    prove_terms,
    read_chain,
    statements,
    symbol,
    unit_table,
)

SEC = "III"
#: R = R^L R^R of (6), generic l and r
R_GENERIC = RL_L * RR_R
R_FULL = ImmutableMatrix(evaluate(R_GENERIC, PAPER).expand())
#: Q_i = s_i r_i A_i R^L (s = +1, -1, +1: B_i = s_i D_i A_i), the derivation of (18); Q_0 = r_0 R^L
Q_TERMS = (symbol(R_SYMS[0]) * RL_L,) + tuple(
    Term.num(s) * symbol(R_SYMS[i]) * named("A", i) * RL_L for i, s in zip((1, 2, 3), (1, -1, 1))
)
#: K_k = sum_m c[m][k] Q_m with D_m = sum_k c[m][k] E_k (the inversion of (19)-(22)), the derivation of (23)
K_TERMS = tuple(Term("add", tuple(Term.num(d_in_e_basis()[m][k]) * named("Q", m) for m in range(4))) for k in range(4))
#: I, D_1, D_2, D_3 and E_1..E_4 as terms (the units of (18) and of (19)-(22))
IDS = (named("I"), *(named("D", i) for i in (1, 2, 3)))
ES = tuple(named("E", k) for k in (1, 2, 3, 4))
Q_ENV = PAPER.with_(names={f"Q_{m}": q for m, q in enumerate(Q_TERMS)})


@claim(
    "D_i",
    label="D1-D3 (Sec. III)",
    section=SEC,
    title="D1 = A1 B1^-1, D2 = -A2 B2^-1, D3 = A3 B3^-1 and their printed matrices",
    printed="D matrices",
    expect="erratum",
)
def _d_matrices(p: PrintedForms) -> Outcome:
    sts = statements(p[0], 3, 3, "D_i = formula = matrix")
    names, formulas, printed = ([st[k] for st in sts] for k in range(3))
    d = [named("D", i) for i in (1, 2, 3)]  # the core's D_i, from the definitions A_1 B_1^{-1}, ...
    derived = [ImmutableMatrix(evaluate(t, PAPER)) for t in d]
    return Outcome(
        list(D_),
        against_print=[
            compare_terms(p[0], names + formulas, d + d, "expand"),
            compare_terms(p[0], printed, d, "expand"),
        ],
        printed=[ImmutableMatrix(p.value(m)) for m in printed],
        note="the defining products (printed) computed from A_i, B_i give D1 = diag(-1,1,1,-1), "
        "D2 = diag(-1,1,-1,1), D3 = diag(1,1,-1,-1); the printed D2 and D3 matrices are their negatives",
        correction="D2 = diag(-1, 1, -1, 1) and D3 = diag(1, 1, -1, -1) (the printed matrices carry the wrong sign; "
        "the printed formulas, (16), (17) and (18) hold for the derived ones)",
        fixes=[Fix(matrix=k, derived=derived[k]) for k in range(3)],
    )


@claim(
    "(16)",
    section=SEC,
    title="D1^2 = D2^2 = D3^2 = D1 D2 D3 = I",
)
def _eq16(p: PrintedForms) -> Outcome:
    product = named("D", 1) * named("D", 2) * named("D", 3)
    members(p[0], 5, "D_1^2 = D_2^2 = D_3^2 = D_1 D_2 D_3 = I")
    return Outcome(
        ImmutableMatrix(evaluate(product, PAPER)),
        against_print=read_chain(p[0], product, "expand"),
        printed=[p.value(m) for m in p.members()],
        note="with D_i from their defining products; every member equals D1 D2 D3 = I",
    )


@claim(
    "(17)",
    section=SEC,
    title="Product table of I, D1, D2, D3",
)
def _eq17(p: PrintedForms) -> Outcome:
    out = product_table(p, D_, "D")
    out.note = "D_i commute and square to I"
    return out


@claim("D_i inverse", label="D1-D3 (Sec. III)", section=SEC, title="D_i = D_i^{-1}", printed="D inverse")
def _d_inverse(p: PrintedForms) -> Outcome:
    lhs, rhs = members(p[0], 2, "D_i = D_i^{-1}")
    comparisons = []
    for i in (1, 2, 3):
        at = PAPER.with_(indices={"i": i})
        comparisons.append(compare_terms(p[0], [lhs, rhs], [named("D", i)] * 2, "expand", at))
    return Outcome(
        [ImmutableMatrix(d.inv()) for d in D_],
        checks=[prove_terms([named("D", i) * named("D", i) for i in (1, 2, 3)], [named("I")] * 3, "expand")],
        against_print=comparisons,
        printed=[p.value(rhs, PAPER.with_(indices={"i": i})) for i in (1, 2, 3)],
        note="read for i = 1, 2, 3: each inverse, computed, is D_i itself",
    )


@claim(
    "B from D", label="D1-D3 (Sec. III)", section=SEC, title="B1 = D1 A1, B2 = -D2 A2, B3 = D3 A3", printed="B from D"
)
def _b_from_d(p: PrintedForms) -> Outcome:
    sts = statements(p[0], 3, 2, "B_i = D_i A_i")
    b = [named("B", i) for i in (1, 2, 3)]
    return Outcome(
        [p.value(st[1]) for st in sts],
        against_print=compare_terms(p[0], [st[0] for st in sts] + [st[1] for st in sts], b + b, "expand"),
        printed=[p.value(st[1]) for st in sts],
    )


def _printed_q(p: PrintedForms, k: int) -> dict[str, Term]:
    """The Q_i of (18) as printed (the display of their definitions), by key: Q_0, ..., Q_3."""
    sts = statements(p[k], 4, 2, "Q_i = ...")
    return {f"Q_{m}": st[1] for m, st in enumerate(sts)}


@claim(
    "(18)",
    section=SEC,
    title="R = I Q0 + D1 Q1 + D2 Q2 + D3 Q3",
    printed=("(18)", "Q of (18)"),
)
def _eq18(p: PrintedForms) -> Outcome:
    sts = statements(p[1], 4, 2, "Q_0 = ..., Q_3 = ...")
    names = [named("Q", m) for m in range(4)]
    env = PAPER.with_(names={"R": R_GENERIC, **_printed_q(p, 1)})
    members(p[0], 2, "R = I Q_0 + D_1 Q_1 + D_2 Q_2 + D_3 Q_3")
    return Outcome(
        dict(zip(("Q0", "Q1", "Q2", "Q3"), q_terms())),
        checks=[
            prove_terms(
                Term(
                    "add",
                    tuple(u * named("Q", m) for m, u in enumerate((named("I"), *(named("D", i) for i in (1, 2, 3))))),
                ),
                R_GENERIC,
                "expand",
                Q_ENV,
            )
        ],
        against_print=[
            read_chain(p[0], R_GENERIC, "expand", env),
            compare_terms(p[1], [st[0] for st in sts] + [st[1] for st in sts], names + list(Q_TERMS), "expand", Q_ENV),
        ],
        printed={f"Q{m}": ImmutableMatrix(p[1].value(st[1])) for m, st in enumerate(sts)},
        note="Q_i = s_i r_i A_i R^L with s = (+1, -1, +1) from B_i = s_i D_i A_i; the printed Q_i rebuild R",
    )


def _e_claim(p: PrintedForms, k: int) -> Outcome:
    e = named("E", k + 1)  # the core's E_k, from its definition (19)-(22) with the derived D_i
    lhs, formula, matrix = members(p[0], 3, f"E_{k + 1} = formula = matrix")
    return Outcome(
        E_[k + 1],
        against_print=[
            compare_terms(p[0], [lhs, formula], [e, e], "expand"),
            compare_terms(p[0], matrix, e, "expand"),
        ],
        printed=ImmutableMatrix(p.value(matrix)),
        note=f"E_{k + 1} = (1/4)(I {'+-'[E_SIGNS[k][1] < 0]} D1 {'+-'[E_SIGNS[k][2] < 0]} D2 "
        f"{'+-'[E_SIGNS[k][3] < 0]} D3) with the derived D_i",
        correction=f"E_{k + 1} is the projector onto coordinate {4 - k} (the printed matrix is that of E_{4 - k}); "
        "the E basis table, the inversion and (23) hold for the derived E_i",
        fixes=[Fix(matrix=0, derived=E_[k + 1])],
    )


for _k in range(4):
    claim(
        f"({19 + _k})",
        label=f"({19 + _k})",
        section=SEC,
        title=f"E_{_k + 1} from I, D_i",
        printed=f"({19 + _k})",
        expect="erratum",
    )((lambda k: lambda p: _e_claim(p, k))(_k))


@claim("E-basis table", section=SEC, title="E_i E_j = delta_ij E_i")
def _e_table(p: PrintedForms) -> Outcome:
    table = p.table()
    names = [f"E_{i}" for i in (1, 2, 3, 4)]
    keys = [(a, b) for a in names for b in names]
    if set(keys) != set(table):
        from derivations.paper import UnreadError

        raise UnreadError(f"E-basis table: the table has entries {sorted(table)}, expected {sorted(keys)}")
    products = [named("E", int(a[2])) * named("E", int(b[2])) for a, b in keys]
    return Outcome(
        {f"{a}{b}".replace("_", ""): E_[int(a[2])] * E_[int(b[2])] for a, b in keys},
        against_print=compare_terms(p[0], [table[k] for k in keys], products, "expand"),
        printed=unit_table(p, table),
    )


@claim(
    "inversion of (19)-(22)",
    label="(19)-(22) inversion",
    section=SEC,
    title="I, D_i in the E basis",
    printed="inversion of (19)-(22)",
)
def _inversion(p: PrintedForms) -> Outcome:
    sts = statements(p[0], 4, 2, "I = ..., D_i = ... in the E_i")
    units = [named("I"), *(named("D", i) for i in (1, 2, 3))]
    derived = [sum((c * e for c, e in zip(row, E_)), Z4) for row in d_in_e_basis()]
    return Outcome(
        derived,
        checks=[
            prove_terms(
                [
                    Term("add", tuple(Term.num(c) * named("E", k) for k, c in enumerate(row, 1)))
                    for row in d_in_e_basis()
                ],
                units,
                "expand",
            )
        ],
        against_print=compare_terms(p[0], [st[0] for st in sts] + [st[1] for st in sts], units + units, "expand"),
        printed=[p.value(st[1]) for st in sts],
    )


for _k in range(1, 5):

    def _k_claim(p: PrintedForms, k: int = _k) -> Outcome:
        members(p[0], 3, f"K_{k} = Q combination = expansion")
        derived = Term("add", tuple(Term.num(d_in_e_basis()[m][k - 1]) * Q_TERMS[m] for m in range(4)))
        env = PAPER.with_(names={f"K_{k}": derived, **_printed_q(p, 1)})
        return Outcome(
            K_[k],
            against_print=read_chain(p[0], derived, "expand", env),
            printed=p.read(2),
            note=f"K_{k} from (18) and the inversion of (19)-(22); the printed Q combination agrees",
        )

    claim(
        f"K{_k}",
        label="(23)",
        section=SEC,
        title=f"K_{_k} of (23)",
        printed=(f"K{_k}", "Q of (18)"),
        auxiliary=("Q of (18)",),
    )(_k_claim)


@claim(
    "(23)",
    section=SEC,
    title="R = E1 K1 + E2 K2 + E3 K3 + E4 K4",
    printed=("(23)", "K1", "K2", "K3", "K4"),
    auxiliary=("K1", "K2", "K3", "K4"),
)
def _eq23(p: PrintedForms) -> Outcome:
    expanded = {f"K_{k}": members(p[k], 3, f"K_{k} = ... = expansion")[2] for k in range(1, 5)}
    env = PAPER.with_(names={"R": R_GENERIC, **expanded})
    members(p[0], 2, "R = E_1 K_1 + ... + E_4 K_4")
    return Outcome(
        p.read(1, env),
        checks=[
            prove_terms(
                Term("add", tuple(named("E", k) * named("K", k) for k in (1, 2, 3, 4))),
                R_GENERIC,
                "expand",
                Q_ENV.with_(names={f"K_{k + 1}": t for k, t in enumerate(K_TERMS)}),
            )
        ],
        against_print=read_chain(p[0], R_GENERIC, "expand", env),
        note="with the printed K_i expansions and the derived E_i",
    )


@claim(
    "E_i R",
    label="(23)",
    section=SEC,
    title="E_i R = E_i K_i: the four quaternions act independently",
    printed="sentence: E_i R",
)
def _ei_r(p: PrintedForms) -> Outcome:
    rhs = [e * k for e, k in zip(E_, K_)]
    k_env = Q_ENV.with_(names={f"K_{k + 1}": t for k, t in enumerate(K_TERMS)})
    es = [named("E", k) for k in (1, 2, 3, 4)]
    lhs_t = [e * R_GENERIC for e in es]
    rhs_t = [e * named("K", k) for k, e in enumerate(es, 1)]
    return Outcome(rhs, checks=prove_terms(lhs_t, rhs_t, "expand", k_env))


__all__ = ["R_FULL", "Q_TERMS", "K_TERMS", "call", "sp", "L_SYMS"]
