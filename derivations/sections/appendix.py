"""Appendix: Cayley's factorization of 4D rotation matrices, (60)-(65)."""

from __future__ import annotations

import sympy as sp
from sympy import ImmutableMatrix

from ..algebra import left_isoclinic, right_isoclinic
from ..cayley import S_SYMS, _bilinear_inverse, cayley_factor, cayley_w, cayley_w_matrix
from ..claims import claim
from ..printed import DISPLAYS
from ..transcription import pmatrices, read
from ._common import Outcome, l, matrices_of, members, prove_equal, r, unit_norm_r

SEC = "Appendix"
S_GENERIC = ImmutableMatrix((left_isoclinic(l) * right_isoclinic(r)).expand())
W_OF_LR = cayley_w(S_GENERIC)  # (61) evaluated on S = R^L R^R


@claim(
    "(60)",
    label="(60)",
    section=SEC,
    title="S = R^L R^R with the matrices of (2), (3)",
    printed="DISPLAYS:(60)",
    kind="definition",
)
def _eq60() -> Outcome:
    s_, left, right = matrices_of(DISPLAYS["(60)"])
    return Outcome(
        S_GENERIC,
        support=[prove_equal(s_, ImmutableMatrix(4, 4, S_SYMS), "expand")],
        comparison=prove_equal([left, right], [left_isoclinic(l), right_isoclinic(r)], "expand"),
        printed=(left, right),
        note="checked: the printed factors are (2) and (3)",
    )


def printed_61_entries() -> list[sp.Expr]:
    """4 x the 16 entries of the right-hand side of (61) (its 1/4 included), in the extraction's order (8 x 2)."""
    m = read(members("(61)")[1])  # (1/4) (8 x 2 matrix)
    return [sp.expand(4 * e) for e in m]  # comparable with w = 4 l r^T


@claim(
    "(61)",
    label="(61)",
    section=SEC,
    title="The products l_i r_j as linear combinations of the s_ij",
    printed="DISPLAYS:(61)",
    expect="erratum",
)
def _eq61() -> Outcome:
    lhs = ImmutableMatrix(read(pmatrices(members("(61)")[0])[0]))
    w = cayley_w_matrix()
    printed = printed_61_entries()
    derived = [w[i, j] for i in range(4) for j in range(4)]
    # layout-free comparison: the extraction's 8 x 2 arrangement of the 4 x 4 matrix is not recoverable
    # unambiguously, so the printed entries are matched to the derived ones as a multiset.
    unmatched_printed = [e for e in printed if all(sp.expand(e - x) != 0 for x in derived)]
    unmatched_derived = [x for x in derived if all(sp.expand(e - x) != 0 for e in printed)]
    holds = not unmatched_printed and not unmatched_derived
    cmp = prove_equal(len(unmatched_printed) + len(unmatched_derived), 0, "expand")
    places = {str(x): f"({k // 4 + 1},{k % 4 + 1})" for k, x in enumerate(derived)}

    def diagnose(e: sp.Expr) -> str:
        neg = [x for x in derived if sp.expand(e + x) == 0]
        return f"{e} = -w{places[str(neg[0])]}" if neg else f"{e} (matches no derived entry of either sign)"

    return Outcome(
        w,
        support=[
            prove_equal(lhs, ImmutableMatrix(4, 4, lambda i, j: l[i] * r[j]), "expand"),
            prove_equal(cayley_w(S_GENERIC), 4 * ImmutableMatrix(4, 4, lambda i, j: l[i] * r[j]), "expand"),
        ],
        comparison=cmp,
        printed=ImmutableMatrix(8, 2, printed),
        note="w = 4 l r^T derived by inverting the bilinear map (l, r) -> R^L R^R of (60); the extraction shows the "
        "4x4 matrix as 8 rows of 2, so printed and derived entries are compared as multisets (the layout is not "
        f"reconstructed); {16 - len(unmatched_printed)} of 16 printed entries match."
        + (
            ""
            if holds
            else " Derived entries with no printed match: "
            + "; ".join(f"w{places[str(x)]} = {x}" for x in unmatched_derived)
            + "."
        ),
        correction=""
        if holds
        else "printed entries that match no derived entry: "
        + "; ".join(diagnose(e) for e in unmatched_printed)
        + " (w(i,j) = 4 l_{i-1} r_{j-1}, as derived)",
    )


@claim(
    "(62)",
    label="(62)",
    section=SEC,
    title="Squaring and adding row i: l_{i-1}^2 |r|^2 = sum_j w_ij^2 / 16",
    printed="DISPLAYS:(62)",
)
def _eq62() -> Outcome:
    norm_r = sum(x**2 for x in r)
    lhs = [l[i] ** 2 * norm_r for i in range(4)]
    rhs = [sum(W_OF_LR[i, j] ** 2 for j in range(4)) / 16 for i in range(4)]
    return Outcome(rhs, comparison=prove_equal(lhs, rhs, "expand"), note="each row i = 1..4, w from the derived (61)")


@claim(
    "(63)", label="(63)", section=SEC, title="l_{i-1} = +-sqrt(sum_j w_ij^2 / 16), using (5)", printed="DISPLAYS:(63)"
)
def _eq63() -> Outcome:
    lhs = [l[i] ** 2 for i in range(4)]
    rhs = [sum(W_OF_LR[i, j] ** 2 for j in range(4)) / 16 for i in range(4)]
    return Outcome(
        rhs,
        comparison=prove_equal(lhs, rhs, "reduce", constraints=[unit_norm_r]),
        note="the square of (63), modulo r0^2 + r1^2 + r2^2 + r3^2 = 1",
    )


def _ratio_claim(key: str, solve_r: bool) -> Outcome:
    # the printed right-hand side, w_{i,j}/l_{i-1} (64) or w_{k,j}/r_{j-1} (65), is instantiated at i = j = 1
    # with w the entries of the matrix in parentheses of (61) (as (62) requires), 4 l r^T = w:
    derived = (
        [W_OF_LR[0, j] / (4 * l[0]) for j in range(4)] if solve_r else [W_OF_LR[k, 0] / (4 * r[0]) for k in range(4)]
    )
    target = list(r) if solve_r else list(l)
    printed = [W_OF_LR[0, j] / l[0] for j in range(4)] if solve_r else [W_OF_LR[k, 0] / r[0] for k in range(4)]
    return Outcome(
        derived,
        support=[prove_equal(derived, target, "cancel")],
        comparison=prove_equal(printed, target, "cancel"),
        printed=printed,
        note="w_ij as in (62) (the entries of the matrix in parentheses of (61), without its factor 1/4); "
        "checked at i = 1 (resp. j = 1), the others alike",
        correction=("r_{j-1} = w_{i,j} / (4 l_{i-1})" if solve_r else "l_{k-1} = w_{k,j} / (4 r_{j-1})")
        + ": with w as used in (62) the printed formula is off by a factor 4 (it holds only if w includes the 1/4, "
        "and then (62) would lose its 1/16)",
    )


@claim("(64)", label="(64)", section=SEC, title="r_{j-1} = w_ij / l_{i-1}", printed="DISPLAYS:(64)", expect="erratum")
def _eq64() -> Outcome:
    return _ratio_claim("(64)", True)


@claim("(65)", label="(65)", section=SEC, title="l_{k-1} = w_kj / r_{j-1}", printed="DISPLAYS:(65)", expect="erratum")
def _eq65() -> Outcome:
    return _ratio_claim("(65)", False)


@claim(
    "uniqueness",
    label="Appendix uniqueness",
    section=SEC,
    title="The factorization is unique up to (l, r) -> (-l, -r): quaternions double-cover SO(4)",
)
def _uniqueness() -> Outcome:
    neg = cayley_w(ImmutableMatrix((left_isoclinic([-x for x in l]) * right_isoclinic([-x for x in r])).expand()))
    det = _bilinear_inverse().det()
    # S determines l r^T (the 16 x 16 system is invertible); l r^T = l' r'^T with |l| = |l'| = 1 forces l' = +-l.
    return Outcome(
        det,
        support=[prove_equal(sp.Integer(det != 0), 1, "expand")],
        comparison=prove_equal(neg, W_OF_LR, "expand"),
        note=f"the linear map S -> l r^T is invertible (det {det}); (-l, -r) gives the same S",
    )


@claim(
    "round trip",
    label="Appendix uniqueness",
    section=SEC,
    title="The procedure (63)-(65) recovers (l, r) up to sign from an exact rotation",
)
def _round_trip() -> Outcome:
    lq = (sp.Rational(1, 2), sp.Rational(1, 2), sp.Rational(-1, 2), sp.Rational(1, 2))
    rq = (sp.Rational(2, 7), sp.Rational(3, 7), sp.Rational(6, 7), 0)
    s_ = left_isoclinic(lq) * right_isoclinic(rq)
    got_l, got_r = cayley_factor(s_)
    same = prove_equal([got_l, got_r], [lq, rq], "expand")
    opposite = prove_equal([got_l, got_r], [[-x for x in lq], [-x for x in rq]], "expand")
    return Outcome(
        (got_l, got_r),
        comparison=same if same.holds else opposite,
        note="l = (1, 1, -1, 1)/2, r = (2, 3, 6, 0)/7 (exact rationals)",
    )
