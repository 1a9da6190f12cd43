"""Section III: a digression, D_i, (16)-(23), the E basis and the K_i quaternions."""

from __future__ import annotations

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Fix, claim
from derivations.core.algebra import (
    A_,
    B_,
    D_,
    E_,
    E_SIGNS,
    I4,
    K_,
    Z4,
    d_in_e_basis,
    left_isoclinic,
    q_terms,
    right_isoclinic,
)
from derivations.core.terms import Env, key
from derivations.paper import UnreadError
from derivations.paper.forms import PrintedForm

from ._common import Outcome, PrintedForms, compare, prove_equal, unit_table

SEC = "III"
R_FULL = ImmutableMatrix(
    (left_isoclinic(sp.symbols("l_0:4", real=True)) * right_isoclinic(sp.symbols("r_0:4", real=True))).expand()
)


@claim(
    "D_i",
    label="D1-D3 (Sec. III)",
    section=SEC,
    title="D1 = A1 B1^-1, D2 = -A2 B2^-1, D3 = A3 B3^-1 and their printed matrices",
    printed="D matrices",
    expect="erratum",
)
def _d_matrices(p: PrintedForms) -> Outcome:
    sts = p.statements()  # D_1 = A_1 B_1^{-1} = matrix, ...
    if len(sts) != 3 or any(len(st) != 3 for st in sts):
        raise UnreadError("D matrices: expected three statements 'D_i = formula = matrix'")
    for st in sts:
        p[0].mark_read(st[0])
    formulas = [p.value(st[1]) for st in sts]
    printed = [ImmutableMatrix(p.value(st[2])) for st in sts]
    derived = [
        ImmutableMatrix(A_[1] * B_[1].inv()),
        ImmutableMatrix(-A_[2] * B_[2].inv()),
        ImmutableMatrix(A_[3] * B_[3].inv()),
    ]
    return Outcome(
        list(D_),
        checks=[prove_equal(derived, list(D_), "expand")],
        against_print=[compare(formulas, derived, "expand"), compare(printed, derived, "expand")],
        printed=printed,
        note="the defining products (printed) computed from A_i, B_i give D1 = diag(-1,1,1,-1), "
        "D2 = diag(-1,1,-1,1), D3 = diag(1,1,-1,-1); the printed D2 and D3 matrices are their negatives",
        correction="D2 = diag(-1, 1, -1, 1) and D3 = diag(1, 1, -1, -1) (the printed matrices carry the wrong sign; "
        "the printed formulas, (16), (17) and (18) hold for the derived ones)",
        fixes=[Fix(matrix=k, derived=derived[k]) for k in range(3)],
    )


@claim("(16)", label="(16)", section=SEC, title="D1^2 = D2^2 = D3^2 = D1 D2 D3 = I", printed="(16)")
def _eq16(p: PrintedForms) -> Outcome:
    vals = [p.read(k) for k in range(len(p.members()))]
    derived = ImmutableMatrix(D_[1] * D_[2] * D_[3])
    return Outcome(
        derived,
        against_print=compare(vals, [derived] * len(vals), "expand"),
        printed=vals,
        note="with D_i from their defining products; every member equals D1 D2 D3 = I",
    )


@claim("(17)", label="(17)", section=SEC, title="Product table of I, D1, D2, D3", printed="(17)")
def _eq17(p: PrintedForms) -> Outcome:
    table = p.table()
    names = ["I", "D_1", "D_2", "D_3"]
    mats = dict(zip(names, (I4, *D_)))
    keys = [(a, b) for a in names for b in names]
    if set(keys) != set(table):
        raise UnreadError(f"(17): the table has entries {sorted(table)}, expected {sorted(keys)}")
    derived = [mats[a] * mats[b] for a, b in keys]
    return Outcome(
        {f"{a}{b}".replace("_", ""): m for (a, b), m in zip(keys, derived)},
        against_print=compare([p.value(table[k]) for k in keys], derived, "expand"),
        printed=unit_table(p, table),
        note="D_i commute and square to I",
    )


@claim("D_i inverse", label="D1-D3 (Sec. III)", section=SEC, title="D_i = D_i^{-1}", printed="D inverse")
def _d_inverse(p: PrintedForms) -> Outcome:
    inverses = [ImmutableMatrix(d.inv()) for d in D_]
    lhs, rhs = [], []
    for i in (1, 2, 3):
        at = Env(indices={"i": i})
        lhs.append(p.read(0, at))
        rhs.append(p.read(1, at))
    return Outcome(
        inverses,
        checks=[prove_equal([d * d for d in D_], [I4] * 3, "expand")],
        against_print=compare([lhs, rhs], [list(D_), inverses], "expand"),
        printed=rhs,
        note="read for i = 1, 2, 3 with the derived D_i and their inverses",
    )


@claim(
    "B from D", label="D1-D3 (Sec. III)", section=SEC, title="B1 = D1 A1, B2 = -D2 A2, B3 = D3 A3", printed="B from D"
)
def _b_from_d(p: PrintedForms) -> Outcome:
    sts = p.statements()
    if any(len(st) != 2 for st in sts):
        raise UnreadError("B from D: expected statements 'B_i = D_i A_i'")
    lhs = [p.value(st[0]) for st in sts]
    rhs = [p.value(st[1]) for st in sts]
    return Outcome(rhs, against_print=compare(rhs, lhs, "expand"), printed=rhs)


def _printed_q(p: PrintedForm) -> dict[str, ImmutableMatrix]:
    """The Q_i of (18) as printed (the display of their definitions), by key: Q_0, ..., Q_3."""
    out = {}
    for st in p.statements():
        if len(st) != 2 or st[0].op != "name":
            raise UnreadError(f"{p.key}: expected statements 'Q_i = ...'")
        p.mark_read(st[0])
        out[key(st[0])] = p.value(st[1])
    return out


@claim("(18)", label="(18)", section=SEC, title="R = I Q0 + D1 Q1 + D2 Q2 + D3 Q3", printed=("(18)", "Q of (18)"))
def _eq18(p: PrintedForms) -> Outcome:
    pq = _printed_q(p[1])
    names = ("Q_0", "Q_1", "Q_2", "Q_3")
    if sorted(pq) != list(names):
        raise UnreadError(f"Q of (18): defines {sorted(pq)}, expected Q_0..Q_3")
    lhs = p.read(0, Env(names={"R": R_FULL}))
    rhs = p.read(1, Env(names=pq))
    derived = q_terms()
    return Outcome(
        dict(zip(("Q0", "Q1", "Q2", "Q3"), derived)),
        checks=[prove_equal(sum((dd * q for dd, q in zip((I4, *D_), derived)), Z4), R_FULL, "expand")],
        against_print=compare([lhs, rhs] + [pq[k] for k in names], [R_FULL, R_FULL] + list(derived), "expand"),
        printed={k.replace("_", ""): v for k, v in pq.items()},
        note="Q_i = s_i r_i A_i R^L with s = (+1, -1, +1) from B_i = s_i D_i A_i; the printed Q_i rebuild R",
    )


def _e_claim(p: PrintedForms, k: int) -> Outcome:
    formula = p.read(1)
    printed = ImmutableMatrix(p.read(2))
    return Outcome(
        E_[k + 1],
        against_print=[compare(formula, E_[k + 1], "expand"), compare(printed, E_[k + 1], "expand")],
        printed=printed,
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


@claim("E table", label="E-basis table", section=SEC, title="E_i E_j = delta_ij E_i", printed="E table")
def _e_table(p: PrintedForms) -> Outcome:
    table = p.table()
    names = ["E_1", "E_2", "E_3", "E_4"]
    keys = [(a, b) for a in names for b in names]
    if set(keys) != set(table):
        raise UnreadError(f"E table: the table has entries {sorted(table)}, expected {sorted(keys)}")
    mats = dict(zip(names, E_))
    derived = [mats[a] * mats[b] for a, b in keys]
    return Outcome(
        {f"{a}{b}".replace("_", ""): m for (a, b), m in zip(keys, derived)},
        against_print=compare([p.value(table[k]) for k in keys], derived, "expand"),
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
    sts = p.statements()  # I = E_1 + ..., D_1 = -E_1 + ..., one statement a line
    if len(sts) != 4 or any(len(st) != 2 for st in sts):
        raise UnreadError("inversion of (19)-(22): expected four statements 'I = ...', 'D_i = ...'")
    lhs = [p.value(st[0]) for st in sts]
    printed = [p.value(st[1]) for st in sts]
    derived = [sum((c * e for c, e in zip(row, E_)), Z4) for row in d_in_e_basis()]
    return Outcome(
        derived,
        checks=[prove_equal(derived, [I4, *D_], "expand")],
        against_print=[compare(lhs, [I4, *D_], "expand"), compare(printed, derived, "expand")],
        printed=printed,
    )


def _printed_k(p: PrintedForms, k: int) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    """K_k as the printed Q combination (with the printed Q_i) and as the printed expansion."""
    pq = _printed_q(p[1])
    return p.read(1, Env(names=pq)), p.read(2)


for _k in range(1, 5):

    def _k_claim(p: PrintedForms, k: int = _k) -> Outcome:
        as_q, expanded = _printed_k(p, k)
        derived = K_[k]
        return Outcome(
            derived,
            against_print=[compare(as_q, derived, "expand"), compare(expanded, derived, "expand")],
            printed=expanded,
            note=f"K_{k} from (18) and the inversion of (19)-(22); the printed Q combination agrees",
        )

    claim(f"K{_k}", label="(23)", section=SEC, title=f"K_{_k} of (23)", printed=(f"K{_k}", "Q of (18)"))(_k_claim)


@claim(
    "(23)",
    label="(23)",
    section=SEC,
    title="R = E1 K1 + E2 K2 + E3 K3 + E4 K4",
    printed=("(23)", "K1", "K2", "K3", "K4"),
)
def _eq23(p: PrintedForms) -> Outcome:
    expanded = {f"K_{k}": p[k].read(2) for k in range(1, 5)}
    rhs = p.read(1, Env(names=expanded))
    return Outcome(
        rhs,
        checks=[prove_equal(sum((e * k for e, k in zip(E_, K_)), Z4), R_FULL, "expand")],
        against_print=compare(rhs, R_FULL, "expand"),
        note="with the printed K_i expansions and the derived E_i",
    )


@claim(
    "E_i R",
    label="(23)",
    section=SEC,
    title="E_i R = E_i K_i: the four quaternions act independently",
    no_print="a statement of the text (the K_i operate independently), not a display",
)
def _ei_r(p: PrintedForms) -> Outcome:
    lhs = [e * R_FULL for e in E_]
    rhs = [e * k for e, k in zip(E_, K_)]
    return Outcome(rhs, checks=prove_equal(lhs, rhs, "expand"))


__all__: list[str] = ["A_", "B_"]
