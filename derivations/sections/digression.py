"""Section III: a digression, D_i, (16)-(23), the E basis and the K_i quaternions."""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy import ImmutableMatrix

from ..algebra import E_SIGNS, I4, Z4, A, B, D, E, d_in_e_basis, k_terms, left_isoclinic, q_terms, right_isoclinic
from ..claims import claim
from ..printed import DISPLAYS, TABLES
from ..transcription import evaluate_units, read, read_table, statements
from ._common import Outcome, member, members, prove_equal

SEC = "III"
R_FULL = ImmutableMatrix(
    (left_isoclinic(sp.symbols("l_0:4", real=True)) * right_isoclinic(sp.symbols("r_0:4", real=True))).expand()
)


@claim(
    "D_i",
    label="D1-D3 (Sec. III)",
    section=SEC,
    title="D1 = A1 B1^-1, D2 = -A2 B2^-1, D3 = A3 B3^-1 and their printed matrices",
    printed="DISPLAYS:D matrices",
    expect="erratum",
)
def _d_matrices() -> Outcome:
    sts = statements(DISPLAYS["D matrices"])
    formulas = [evaluate_units(read(st[1])) for st in sts]
    printed = [ImmutableMatrix(read(st[2])) for st in sts]
    return Outcome(
        list(D),
        support=[prove_equal(formulas, list(D), "expand")],
        comparison=prove_equal(list(D), printed, "expand"),
        printed=printed,
        note="the defining products (printed) computed from A_i, B_i give D1 = diag(-1,1,1,-1), "
        "D2 = diag(-1,1,-1,1), D3 = diag(1,1,-1,-1); the printed D2 and D3 matrices are their negatives",
        correction="D2 = diag(-1, 1, -1, 1) and D3 = diag(1, 1, -1, -1) (the printed matrices carry the wrong sign; "
        "the printed formulas, (16), (17) and (18) hold for the derived ones)",
    )


@claim("(16)", label="(16)", section=SEC, title="D1^2 = D2^2 = D3^2 = D1 D2 D3 = I", printed="DISPLAYS:(16)")
def _eq16() -> Outcome:
    vals = [evaluate_units(read(p)) for p in members("(16)")]
    return Outcome(
        vals[-1],
        comparison=prove_equal(vals[:-1], [vals[-1]] * (len(vals) - 1), "expand"),
        printed=vals,
        note="with D_i from their defining products",
    )


@claim("(17)", label="(17)", section=SEC, title="Product table of I, D1, D2, D3", printed="TABLES:(17)")
def _eq17() -> Outcome:
    table = read_table(TABLES["(17)"])
    names = ["I", "D1", "D2", "D3"]
    mats = dict(zip(names, (I4,) + D))
    keys = [(a, b) for a in names for b in names]
    derived = [mats[a] * mats[b] for a, b in keys]
    return Outcome(
        {f"{a}{b}": m for (a, b), m in zip(keys, derived)},
        comparison=prove_equal(derived, [evaluate_units(table[k]) for k in keys], "expand"),
        printed=table,
        note="D_i commute and square to I",
    )


@claim("D_i inverse", label="D1-D3 (Sec. III)", section=SEC, title="D_i = D_i^{-1}", printed="INLINE:D inverse")
def _d_inverse() -> Outcome:
    return Outcome([d.inv() for d in D], comparison=prove_equal([d.inv() for d in D], list(D), "expand"))


@claim(
    "B from D",
    label="D1-D3 (Sec. III)",
    section=SEC,
    title="B1 = D1 A1, B2 = -D2 A2, B3 = D3 A3",
    printed="DISPLAYS:B from D",
)
def _b_from_d() -> Outcome:
    sts = statements(DISPLAYS["B from D"])
    lhs = [evaluate_units(read(st[0])) for st in sts]
    rhs = [evaluate_units(read(st[1])) for st in sts]
    return Outcome(rhs, comparison=prove_equal(lhs, rhs, "expand"), printed=rhs)


@cache
def _printed_q() -> dict[str, ImmutableMatrix]:
    return {str(read(st[0])): evaluate_units(read(st[1])) for st in statements(DISPLAYS["Q of (18)"])}


@claim("(18)", label="(18)", section=SEC, title="R = I Q0 + D1 Q1 + D2 Q2 + D3 Q3", printed="DISPLAYS:(18)")
def _eq18() -> Outcome:
    pq = _printed_q()
    rhs = evaluate_units(read(members("(18)")[1]), extra=pq)
    derived = q_terms()
    return Outcome(
        dict(zip(("Q0", "Q1", "Q2", "Q3"), derived)),
        support=[prove_equal(sum((dd * q for dd, q in zip((I4,) + D, derived)), Z4), R_FULL, "expand")],
        comparison=prove_equal([rhs] + list(derived), [R_FULL] + [pq[k] for k in ("Q0", "Q1", "Q2", "Q3")], "expand"),
        printed=pq,
        note="Q_i = s_i r_i A_i R^L with s = (+1, -1, +1) from B_i = s_i D_i A_i; the printed Q_i rebuild R",
    )


def _e_claim(k: int) -> Outcome:
    key = f"({19 + k})"
    formula = member(key, 1)
    printed = ImmutableMatrix(member(key, 2))
    return Outcome(
        E[k],
        support=[prove_equal(formula, E[k], "expand")],
        comparison=prove_equal(E[k], printed, "expand"),
        printed=printed,
        note=f"E_{k + 1} = (1/4)(I {'+-'[E_SIGNS[k][1] < 0]} D1 {'+-'[E_SIGNS[k][2] < 0]} D2 "
        f"{'+-'[E_SIGNS[k][3] < 0]} D3) with the derived D_i",
        correction=f"E_{k + 1} is the projector onto coordinate {4 - k} (the printed matrix is that of E_{4 - k}); "
        "the E basis table, the inversion and (23) hold for the derived E_i",
    )


for _k in range(4):
    claim(
        f"({19 + _k})",
        label=f"({19 + _k})",
        section=SEC,
        title=f"E_{_k + 1} from I, D_i",
        printed=f"DISPLAYS:({19 + _k})",
        expect="erratum",
    )((lambda k: lambda: _e_claim(k))(_k))


@claim("E table", label="E-basis table", section=SEC, title="E_i E_j = delta_ij E_i", printed="TABLES:E table")
def _e_table() -> Outcome:
    table = read_table(TABLES["E table"])
    names = ["E1", "E2", "E3", "E4"]
    keys = [(a, b) for a in names for b in names]
    mats = dict(zip(names, E))
    derived = [mats[a] * mats[b] for a, b in keys]
    return Outcome(
        {f"{a}{b}": m for (a, b), m in zip(keys, derived)},
        comparison=prove_equal(derived, [evaluate_units(table[k]) for k in keys], "expand"),
        printed=table,
    )


@claim(
    "inversion of (19)-(22)",
    label="(19)-(22) inversion",
    section=SEC,
    title="I, D_i in the E basis",
    printed="DISPLAYS:inversion of (19)-(22)",
)
def _inversion() -> Outcome:
    sts = statements(DISPLAYS["inversion of (19)-(22)"])
    if len(sts) == 1:  # the extraction lays the four lines out as one chain
        chain = sts[0]
        sts = [[chain[0], chain[1]]] + [[None, c] for c in chain[2:]]
    printed = [evaluate_units(read(st[1].split(r"\mathbf{D}")[0])) for st in sts]
    derived = [sum((c * e for c, e in zip(row, E)), Z4) for row in d_in_e_basis()]
    return Outcome(
        derived,
        support=[prove_equal(derived, [I4, *D], "expand")],
        comparison=prove_equal(derived, printed, "expand"),
        printed=printed,
    )


@cache
def _printed_k() -> tuple[dict[str, ImmutableMatrix], dict[str, ImmutableMatrix]]:
    """(K_k as the printed Q combination, K_k as the printed expansion), each with the printed Q_i."""
    pq = _printed_q()
    as_q, expanded = {}, {}
    for k in range(1, 5):
        ms = members(f"K{k}")
        as_q[f"K{k}"] = evaluate_units(read(ms[1]), extra=pq)
        expanded[f"K{k}"] = evaluate_units(read(ms[2]))
    return as_q, expanded


for _k in range(1, 5):

    def _k_claim(k: int = _k) -> Outcome:
        as_q, expanded = _printed_k()
        derived = k_terms()[k - 1]
        return Outcome(
            derived,
            support=[prove_equal(as_q[f"K{k}"], derived, "expand")],
            comparison=prove_equal(derived, expanded[f"K{k}"], "expand"),
            printed=expanded[f"K{k}"],
            note=f"K_{k} from (18) and the inversion of (19)-(22); the printed Q combination agrees",
        )

    claim(f"K{_k}", label="(23)", section=SEC, title=f"K_{_k} of (23)", printed=f"DISPLAYS:K{_k}")(_k_claim)


@claim("(23)", label="(23)", section=SEC, title="R = E1 K1 + E2 K2 + E3 K3 + E4 K4", printed="DISPLAYS:(23)")
def _eq23() -> Outcome:
    _, expanded = _printed_k()
    rhs = evaluate_units(read(members("(23)")[1]), extra=expanded)
    ks = k_terms()
    return Outcome(
        rhs,
        support=[prove_equal(sum((e * k for e, k in zip(E, ks)), Z4), R_FULL, "expand")],
        comparison=prove_equal(rhs, R_FULL, "expand"),
        note="with the printed K_i expansions and the derived E_i",
    )


@claim("E_i R", label="(23)", section=SEC, title="E_i R = E_i K_i: the four quaternions act independently")
def _ei_r() -> Outcome:
    ks = k_terms()
    lhs = [e * R_FULL for e in E]
    rhs = [e * k for e, k in zip(E, ks)]
    return Outcome(rhs, comparison=prove_equal(lhs, rhs, "expand"))


__all__: list[str] = ["A", "B"]
