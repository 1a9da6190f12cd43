"""Appendix: Cayley's factorization of 4D rotation matrices, (60)-(65)."""

from __future__ import annotations

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import Comparison, Fix, claim
from derivations.core.algebra import left_isoclinic, right_isoclinic
from derivations.core.cayley import S_SYMS, bilinear_inverse, cayley_factor, cayley_w, cayley_w_matrix
from derivations.core.evaluate import Env
from derivations.core.terms import Term, substitute
from derivations.paper import UnreadError
from derivations.paper.tex import latex

from ._common import (
    L_SYMS,
    PAPER,
    R_SYMS,
    Outcome,
    PrintedForms,
    call,
    compare,
    compare_terms,
    members,
    named,
    prove_equal,
    prove_terms,
    symbol,
    unit_norm_r,
    up_to_sign,
)

SEC = "Appendix"
S_GENERIC = ImmutableMatrix((left_isoclinic(L_SYMS) * right_isoclinic(R_SYMS)).expand())
W_OF_LR = cayley_w(S_GENERIC)  # (61) evaluated on S = R^L R^R


@claim(
    "(60)",
    section=SEC,
    title="S = R^L R^R with the matrices of (2), (3)",
    kind="definition",
)
def _eq60(p: PrintedForms) -> Outcome:
    name, s_matrix, product = members(p[0], 3, "S = (s_ij) = R^L R^R")
    s_ = ImmutableMatrix(4, 4, S_SYMS)
    env = PAPER.with_(names={"S": s_})
    return Outcome(
        S_GENERIC,
        against_print=[
            compare_terms(p[0], [name, s_matrix], [named("S"), named("S")], "expand", env),
            compare_terms(p[0], product, call("RL", *L_SYMS) * call("RR", *R_SYMS), "expand", env),
        ],
        printed=tuple(ImmutableMatrix(p.value(f)) for f in (product.args if product.op == "mul" else [product])),
        note="checked: S is the matrix of the s_ij, and the printed product is R^L R^R of (2) and (3) (they commute)",
    )


#: the s_ij of (60)-(61) as terms: the entries of S = R^L R^R
S_ENTRIES = PAPER.with_(
    names={"S": call("RL", *L_SYMS) * call("RR", *R_SYMS)},
    scalars={f"s_{i + 1}{j + 1}": named("S").entry(i, j) for i in range(4) for j in range(4)},
)

#: the matrix (l_i r_j) of (61) as a term
OUTER = Term(
    "matrix",
    tuple(Term("row", tuple(symbol(L_SYMS[i]) * symbol(R_SYMS[j]) for j in range(4))) for i in range(4)),
    "pmatrix",
)

#: w_{i,j} of (62)-(65) as terms: the entries of (61)'s matrix in parentheses, w = W(S) (W the linear map of
#: (61)), and the names (61)-(65) are read under
W_TERMS = {f"w_{i + 1},{j + 1}": call("W", named("S")).entry(i, j) for i in range(4) for j in range(4)}
APPENDIX = S_ENTRIES.with_(names={"W": cayley_w}, scalars=W_TERMS)


def _matrix_of(t: Term) -> Term:
    """The matrix of the right-hand side of (61), (1/4)(matrix), as read."""
    while t.op == "paren":
        t = t.args[0]
    mats = [a for a in t.args if a.op == "matrix"] if t.op == "mul" else []
    if len(mats) != 1:
        raise UnreadError("(61): expected (1/4) times a matrix on the right-hand side")
    return mats[0]


# a rotation with rational factors, where the printed and derived (61) are compared by value
_L_POINT = tuple(sp.Rational(x, 11) for x in (1, 2, 4, 10))
_R_POINT = tuple(sp.Rational(x, 13) for x in (2, 4, 7, 10))


@claim(
    "(61)",
    section=SEC,
    title="The products l_i r_j as linear combinations of the s_ij",
    expect="erratum",
)
def _eq61(p: PrintedForms) -> Outcome:
    ms = p.members()
    if len(ms) != 2 or ms[0].op != "matrix":
        raise UnreadError("(61): expected (l_i r_j) = (1/4)(matrix of the s_ij)")
    w = cayley_w_matrix()
    printed = [sp.expand(4 * e) for e in p.read(1)]  # 4 x the 16 printed entries, comparable with w = 4 l r^T
    if len(printed) != 16:
        raise UnreadError(f"(61): expected 16 entries on the right-hand side, found {len(printed)}")
    derived = [w[i, j] for i in range(4) for j in range(4)]
    # layout-free comparison: the extraction's 8 x 2 arrangement of the 4 x 4 matrix is not recoverable
    # unambiguously, so the printed entries are matched to the derived ones as a multiset.
    unmatched_printed = [e for e in printed if all(sp.expand(e - x) != 0 for x in derived)]
    unmatched_derived = [x for x in derived if all(sp.expand(e - x) != 0 for e in printed)]
    holds = not unmatched_printed and not unmatched_derived
    places = {str(x): (k // 4, k % 4) for k, x in enumerate(derived)}

    def diagnose(e: sp.Expr) -> str:
        neg = [x for x in derived if sp.expand(e + x) == 0]
        if neg:
            i, j = places[str(neg[0])]
            return f"{e} = -w({i + 1},{j + 1})"
        return f"{e} (matches no derived entry of either sign)"

    cmp = Comparison(
        prove_equal(len(unmatched_printed) + len(unmatched_derived), 0, "expand"),
        printed,
        derived,
        matching="multiset",
    )
    # the same as terms, for the certificate: each printed (1/4)(cell), s_ij the entries of S = R^L R^R, against
    # each l_i r_j
    cells = [c for row in _matrix_of(ms[1]).args for c in row.args]
    quarter = Term.num(sp.Rational(1, 4))
    cmp.terms = ([quarter * c for c in cells], [c for row in OUTER.args for c in row.args], S_ENTRIES)
    if not holds:
        s_value = ImmutableMatrix(left_isoclinic(_L_POINT) * right_isoclinic(_R_POINT))
        at = dict(zip(S_SYMS, s_value))
        e = unmatched_printed[0] if unmatched_printed else unmatched_derived[0]
        neg = [x for x in derived if sp.expand(e + x) == 0]
        i, j = places[str(neg[0])] if neg else places[str(unmatched_derived[0])]
        printed_value = sp.expand(e / 4)
        cmp.counterexample = {
            "where": [i, j],
            "point": {"l": str(_L_POINT), "r": str(_R_POINT), "S": "R^L(l) R^R(r)"},
            "printed": f"{printed_value} = {printed_value.xreplace(at)}",
            "derived": f"l_{i} r_{j} = {_L_POINT[i] * _R_POINT[j]}",
            "constraints": ["|l| = 1", "|r| = 1"],
            "decided": "exactly",
            "values": {
                "point": {sp.Symbol("l"): sp.Tuple(*_L_POINT), sp.Symbol("r"): sp.Tuple(*_R_POINT)},
                "member": printed.index(e) if e in printed else None,
                "coordinates": dict(zip((*L_SYMS, *R_SYMS), (*_L_POINT, *_R_POINT))),
                "printed": sp.Eq(printed_value, printed_value.xreplace(at), evaluate=False),
                "derived": sp.Eq(L_SYMS[i] * R_SYMS[j], _L_POINT[i] * _R_POINT[j], evaluate=False),
                "constraints": [sum(x**2 for x in L_SYMS) - 1, sum(x**2 for x in R_SYMS) - 1],
            },
        }
    return Outcome(
        w,
        checks=[prove_terms(call("W", named("S")), 4 * OUTER, "expand", APPENDIX)],
        against_print=[compare_terms(p[0], ms[0], OUTER, "expand", S_ENTRIES), cmp],
        printed=ImmutableMatrix(8, 2, printed),
        note="w = 4 l r^T derived by inverting the bilinear map (l, r) -> R^L R^R of (60); the extraction shows the "
        "4x4 matrix as 8 rows of 2, so printed and derived entries are compared as multisets (the layout is not "
        f"reconstructed); {16 - len(unmatched_printed)} of 16 printed entries match."
        + (
            ""
            if holds
            else " Derived entries with no printed match: "
            + "; ".join(f"w({places[str(x)][0] + 1},{places[str(x)][1] + 1}) = {x}" for x in unmatched_derived)
            + "."
        ),
        correction=""
        if holds
        else "printed entries that match no derived entry: "
        + "; ".join(diagnose(e) for e in unmatched_printed)
        + " (w(i,j) = 4 l_{i-1} r_{j-1}, as derived)",
        fixes=[Fix(matrix=1, derived=ImmutableMatrix(8, 2, _corrected_61(printed, derived)))],
    )


def _corrected_61(printed: list[sp.Expr], derived: list[sp.Expr]) -> list[sp.Expr]:
    """The printed (61) entries (its 8 x 2 layout kept) with each one that matches no derived entry replaced:
    by the derived entry it negates, else by the derived entry no printed one matches."""
    free = [x for x in derived if all(sp.expand(e - x) != 0 for e in printed)]
    out = []
    for e in printed:
        if any(sp.expand(e - x) == 0 for x in derived):
            out.append(e)
            continue
        neg = [x for x in free if sp.expand(e + x) == 0]
        pick = neg[0] if neg else next((x for x in free if all(sp.expand(y + x) != 0 for y in printed)), free[0])
        free.remove(pick)
        out.append(pick)
    return out


W_NAMES = {f"w_{i + 1},{j + 1}": W_OF_LR[i, j] for i in range(4) for j in range(4)}


def _read_instance(p: PrintedForms, index: int, values: dict[str, int], **options: object) -> sp.Expr:
    """Member ``index`` of the printed formula at the indices ``values`` (i, j, k), w_{i,j} read as the
    derived (61) and a sum written out term by term."""
    return p.read(index, Env(scalars=W_NAMES, indices=values, **options))  # type: ignore[arg-type]


@claim(
    "(62)",
    section=SEC,
    title="Squaring and adding row i: l_{i-1}^2 |r|^2 = sum_j w_ij^2 / 16",
)
def _eq62(p: PrintedForms) -> Outcome:
    norm_r = sum(x**2 for x in R_SYMS)
    lhs = [L_SYMS[i] ** 2 * norm_r for i in range(4)]
    rhs = [sum(W_OF_LR[i, j] ** 2 for j in range(4)) / 16 for i in range(4)]
    printed = [[_read_instance(p, k, {"i": i + 1}) for k in range(2)] for i in range(4)]
    # both members at each row i against l_{i-1}^2 |r|^2, w_{i,j} the entries of W(S): Coq computes them
    norm_r_term = sum((symbol(x) ** 2 for x in R_SYMS[1:]), symbol(R_SYMS[0]) ** 2)
    rows = [[substitute(p.member(k), indices={"i": i + 1}) for k in range(2)] for i in range(4)]
    targets = [[symbol(L_SYMS[i]) ** 2 * norm_r_term] * 2 for i in range(4)]
    return Outcome(
        lhs,
        checks=[prove_equal(lhs, rhs, "expand")],
        against_print=compare_terms(p[0], rows, targets, "expand", APPENDIX),
        printed=printed,
        note="read at each row i = 1..4 (the sum written out), with w from the derived (61), w = 4 l r^T; shown: "
        "l_{i-1}^2 |r|^2 for i = 1..4, which the sums equal",
    )


@claim(
    "(63)",
    section=SEC,
    title="l_{i-1} = +-sqrt(sum_j w_ij^2 / 16), using (5)",
)
def _eq63(p: PrintedForms) -> Outcome:
    lhs = [L_SYMS[i] ** 2 for i in range(4)]
    rhs = [sum(W_OF_LR[i, j] ** 2 for j in range(4)) / 16 for i in range(4)]
    ms = p.members()
    if len(ms) != 2 or ms[1].op != "pm":
        raise UnreadError(r"(63): expected l_{i-1} = \pm (a square root)")
    squares = []
    for i in range(4):
        a = _read_instance(p, 0, {"i": i + 1})
        b = _read_instance(p, 1, {"i": i + 1}, pm=1)
        squares.append([a**2, sp.expand(b**2)])
    return Outcome(
        [sp.sqrt(x) for x in rhs],
        checks=[prove_equal(lhs, rhs, "reduce", constraints=[unit_norm_r])],
        against_print=compare(squares, [[a, b] for a, b in zip(lhs, rhs)], "reduce", constraints=[unit_norm_r]),
        printed=squares,
        note="the printed +- read as 'up to sign': both sides squared, at each row i = 1..4, modulo "
        "r0^2 + r1^2 + r2^2 + r3^2 = 1; shown: the positive roots sqrt(sum_j w_ij^2 / 16), i = 1..4",
    )


def _ratio_claim(p: PrintedForms, solve_r: bool) -> Outcome:
    # the printed right-hand side, w_{i,j}/l_{i-1} (64) or w_{k,j}/r_{j-1} (65), read at every pivot,
    # with w the entries of the matrix in parentheses of (61) (as (62) requires), w = 4 l r^T
    printed, members, targets = [], [], []
    for a in range(1, 5):
        for b in range(1, 5):
            values = {"i": a, "j": b} if solve_r else {"k": a, "j": b}
            lhs, rhs = _read_instance(p, 0, values), _read_instance(p, 1, values)
            printed.append([lhs, rhs])
            members.append([substitute(p.member(k), indices=values) for k in range(2)])
            target = symbol(R_SYMS[b - 1] if solve_r else L_SYMS[a - 1])
            targets.append([target, target])
    derived = (
        [W_OF_LR[0, j] / (4 * L_SYMS[0]) for j in range(4)]
        if solve_r
        else [W_OF_LR[k, 0] / (4 * R_SYMS[0]) for k in range(4)]
    )
    # what the corrected formula rests on, as terms: w_{1,j} = 4 l_0 r_{j-1} (w_{k,1} = 4 l_{k-1} r_0), w the
    # entries of W(S) (so r_{j-1} = w_{1,j} / (4 l_0) wherever l_0 is nonzero)
    w_row = [W_TERMS[f"w_1,{j + 1}" if solve_r else f"w_{j + 1},1"] for j in range(4)]
    pivot, other = (L_SYMS[0], R_SYMS) if solve_r else (R_SYMS[0], L_SYMS)
    products = [4 * symbol(pivot) * symbol(x) if solve_r else 4 * symbol(x) * symbol(pivot) for x in other]
    rhs = p.member(1)
    fixes = []
    if rhs.op == "div":  # the corrected formula: the printed w / l (or w / r) with the factor 4 of (62)
        corrected = Term("div", (rhs.args[0], Term("mul", (Term.num(4), rhs.args[1]))), rhs.value)
        fixes = [Fix(span=p[0].span_of(rhs), new=latex(corrected))]
    return Outcome(
        derived,
        checks=[prove_terms(w_row, products, "expand", APPENDIX)],
        against_print=compare_terms(p[0], members, targets, "cancel", APPENDIX),
        fixes=fixes,
        printed=[rhs for _, rhs in (printed[:4] if solve_r else printed[0::4])],
        note="w_ij as in (62) (the entries of the matrix in parentheses of (61), without its factor 1/4); "
        "read at every "
        + ("i, j" if solve_r else "k, j")
        + " = 1..4 (shown: the printed right-hand sides at "
        + ("i = 1" if solve_r else "j = 1")
        + ")",
        correction=("r_{j-1} = w_{i,j} / (4 l_{i-1})" if solve_r else "l_{k-1} = w_{k,j} / (4 r_{j-1})")
        + ": with w as used in (62) the printed formula is off by a factor 4 (it holds only if w includes the 1/4, "
        "and then (62) would lose its 1/16)",
    )


@claim("(64)", section=SEC, title="r_{j-1} = w_ij / l_{i-1}", expect="erratum")
def _eq64(p: PrintedForms) -> Outcome:
    return _ratio_claim(p, True)


@claim("(65)", section=SEC, title="l_{k-1} = w_kj / r_{j-1}", expect="erratum")
def _eq65(p: PrintedForms) -> Outcome:
    return _ratio_claim(p, False)


@claim(
    "uniqueness",
    label="Appendix uniqueness",
    section=SEC,
    title="The factorization is unique up to (l, r) -> (-l, -r): quaternions double-cover SO(4)",
    printed="sentence: uniqueness",
)
def _uniqueness(p: PrintedForms) -> Outcome:
    det = bilinear_inverse().det()
    # S determines l r^T: W of (61) recovers 4 l r^T from S = R^L R^R (so the bilinear map (l, r) -> S is
    # injective on the products l r^T, and its 16 x 16 system invertible); l r^T = l' r'^T with |l| = |l'| = 1
    # forces l' = +-l.  And (-l, -r) gives the same S.
    negated = call("RL", *(-symbol(x) for x in L_SYMS)) * call("RR", *(-symbol(x) for x in R_SYMS))
    return Outcome(
        det,
        checks=[
            prove_terms(call("W", named("S")), 4 * OUTER, "expand", APPENDIX),
            prove_terms(negated, named("S"), "expand", APPENDIX),
        ],
        note=f"W of (61) recovers 4 l r^T from S = R^L R^R (the linear map S -> l r^T, det {det}); (-l, -r) "
        "gives the same S",
    )


@claim(
    "round trip",
    label="Appendix uniqueness",
    section=SEC,
    title="The procedure (63)-(65) recovers (l, r) up to sign from an exact rotation",
    printed="sentence: two factorizations",
)
def _round_trip(p: PrintedForms) -> Outcome:
    lq = (sp.Rational(1, 2), sp.Rational(1, 2), sp.Rational(-1, 2), sp.Rational(1, 2))
    rq = (sp.Rational(2, 7), sp.Rational(3, 7), sp.Rational(6, 7), 0)
    s_ = left_isoclinic(lq) * right_isoclinic(rq)
    got_l, got_r = cayley_factor(s_)
    proof, _sign = up_to_sign([list(got_l), list(got_r)], [list(lq), list(rq)], "expand")
    return Outcome(
        (got_l, got_r),
        checks=proof,
        note="l = (1, 1, -1, 1)/2, r = (2, 3, 6, 0)/7 (exact rationals)",
    )
