"""The bold units (derivations.core.units), the paper's numbering of A_i, B_i, D_i, E_i, and the earlier names."""

from __future__ import annotations

import re

import pytest
import sympy as sp

from derivations.core.algebra import (
    A_,
    B_,
    D_,
    E_,
    I4,
    K_,
    L_SYMS,
    R_SYMS,
    Z4,
    k_terms,
    left_isoclinic,
    right_isoclinic,
)
from derivations.core.units import Unit, signed_unit, unit, units
from derivations.paper.formulas import PLACEHOLDERS, UNITS, evaluate_units, read
from derivations.render.latex import derived_latex, quaternion_latex, unit_name

#: every unit of the paper and its LaTeX as the transcription prints it (typed here, not computed)
PRINTED = {
    "I": r"\mathbf{I}",
    "0": r"\mathbf{0}",
    **{f"{x}{i}": rf"\mathbf{{{x}}}_{i}" for x in "ABD" for i in (1, 2, 3)},
    **{f"E{i}": rf"\mathbf{{E}}_{i}" for i in (1, 2, 3, 4)},
    **{f"Q{i}": rf"\mathbf{{Q}}_{i}" for i in (0, 1, 2, 3)},
    **{f"K{i}": rf"\mathbf{{K}}_{i}" for i in (1, 2, 3, 4)},
}


@pytest.mark.parametrize("name", sorted(PRINTED))
def test_each_unit_prints_as_the_paper_and_reads_back(name: str) -> None:
    u = unit(name)
    assert isinstance(u, Unit) and not u.is_commutative
    assert sp.latex(u) == PRINTED[name]
    assert read(PRINTED[name]) == u


def test_an_expression_in_units_prints_with_no_post_processing_and_reads_back() -> None:
    a1, b2, d3 = unit("A1"), unit("B2"), unit("D3")
    expr = 2 * a1 * b2 - sp.Rational(1, 2) * d3 * a1 + unit("0")
    assert sp.latex(a1 * b2) == r"\mathbf{A}_1 \mathbf{B}_2"
    assert sp.latex(b2 * a1) == r"\mathbf{B}_2 \mathbf{A}_1"  # the printed order of a product is kept
    assert derived_latex(-a1) == r"- \mathbf{A}_1"
    assert read(sp.latex(expr)) == expr


def test_the_reader_and_the_printers_share_one_set_of_units() -> None:
    assert set(UNITS.values()) == set(units())
    assert set(PLACEHOLDERS.values()) == {unit(n) for n in PRINTED if n[0] in "QK"}
    assert UNITS["Zero"] == unit("0") and UNITS["Zero"].name == "Zero"


def test_a_unit_evaluates_to_its_matrix() -> None:
    assert evaluate_units(read(r"\mathbf{A}_1 \mathbf{B}_2")) == A_[1] * B_[2]
    assert unit("0").matrix == Z4 and unit("I").matrix == I4 and unit("E4").matrix == E_[4]


def test_units_sort_where_plain_symbols_of_their_name_did() -> None:
    x = sp.Symbol("x")
    for name in ("A1", "I", "Zero"):
        assert Unit(name).sort_key() == sp.Symbol(name, commutative=False).sort_key()
    assert str(x + unit("A1")) == str(x + sp.Symbol("A1", commutative=False))


def test_srepr_of_a_unit_rebuilds_it() -> None:
    expr = 3 * unit("A2") * unit("0")
    assert eval(sp.srepr(expr), {**vars(sp), "Unit": Unit}) == expr  # noqa: S307 - sympy's own srepr


def test_bad_unit_names_are_refused() -> None:
    for bad in ("A0", "A4", "E5", "Q4", "K0", "X1", "0 ", ""):
        with pytest.raises(ValueError, match="unit"):
            unit(bad)
    with pytest.raises(ValueError, match="not a unit of the paper"):
        Unit("A1x")
    with pytest.raises(TypeError, match="noncommutative"):
        Unit("A1", commutative=True)


def test_signed_unit_names_a_matrix_or_its_negative() -> None:
    assert signed_unit(-D_[2]) == (-1, unit("D2"))
    assert signed_unit(Z4) == (1, unit("0"))
    assert signed_unit(2 * I4) is None
    assert unit_name(-A_[3]) == r"-\mathbf{A}_3"
    assert unit_name(2 * I4).startswith(r"\begin{pmatrix}")


def test_quaternion_latex_reads_a_matrix_or_coefficients() -> None:
    t = sp.Symbol("t")
    assert quaternion_latex(left_isoclinic((1, 0, t, 0)), "A") == r"\mathbf{I} + t \mathbf{A}_2"
    assert quaternion_latex((0, 0, 0, 0), "B") == "0"
    assert quaternion_latex((1, -1, 0, t + 1), "B") == r"\mathbf{I} - \mathbf{B}_1 + \left(t + 1\right) \mathbf{B}_3"
    with pytest.raises(ValueError, match="letter"):
        quaternion_latex((1, 0, 0, 0), "C")


# ----------------------------------------------------------------------------- the paper's numbering


@pytest.mark.parametrize("i", [1, 2, 3])
def test_a_i_and_b_i_are_the_coefficients_of_l_i_and_r_i(i: int) -> None:
    """(7), (8): A_i is the coefficient matrix of l_i in (2), B_i that of r_i in (3), numbered as printed."""
    assert A_[i] == left_isoclinic(L_SYMS).diff(L_SYMS[i])
    assert B_[i] == right_isoclinic(R_SYMS).diff(R_SYMS[i])


def test_d_i_follow_their_definitions_in_the_papers_numbering() -> None:
    assert D_[1] == A_[1] * B_[1].inv() and D_[2] == -A_[2] * B_[2].inv() and D_[3] == A_[3] * B_[3].inv()
    assert D_[1] == sp.diag(-1, 1, 1, -1)  # Section III, typed from the paper's D_1
    assert [len(f) for f in (A_, B_, D_, E_)] == [3, 3, 3, 4]
    assert tuple(A_) == (A_[1], A_[2], A_[3]) and A_[-1] == A_[3]


def test_k_i_are_numbered_as_in_23_and_derived_on_first_use() -> None:
    """K_1..K_4 of (23): K_[i] is the i-th, the same matrices as k_terms() (numbered from 0)."""
    assert len(K_) == 4 and tuple(K_) == k_terms() and K_[1] == k_terms()[0] and K_[4] == k_terms()[3]
    # (23) with the E basis of (19)-(22): E_i K_i is the part of R^L R^R that E_i projects out
    lr = left_isoclinic(L_SYMS) * right_isoclinic(R_SYMS)
    assert all((E_[i] * K_[i] - E_[i] * lr).expand() == sp.zeros(4, 4) for i in range(1, 5))


@pytest.mark.parametrize("family", [A_, B_, D_, E_, K_], ids=lambda f: f.letter)
def test_index_0_and_past_the_end_say_how_the_paper_numbers(family) -> None:
    n = len(family)
    for bad in (0, n + 1, -n - 1):
        with pytest.raises(IndexError, match=re.escape(f"the paper numbers {family.letter}_1..{family.letter}_{n}")):
            family[bad]
    for bad in (slice(1, 2), "1", 1.0, None, True):
        with pytest.raises(TypeError, match="paper's number"):
            family[bad]
