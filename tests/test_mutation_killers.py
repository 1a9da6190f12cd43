"""Tests written to kill the mutants of tools/mutate.py that the rest of the suite let survive.

Each test names the mutant(s) it kills (``tools/mutate.py --only <id>`` re-runs them).  See docs/mutation.md.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from derivations import cayley_factor, left_isoclinic
from derivations.core.decide import is_provably_zero
from derivations.core.dual import Dual, eps
from derivations.proof import prove_equal


def test_reflected_dual_operators():
    """Kills dual/rsub (y - x computed as x - y): the reflected operators with a plain number on the left."""
    a, b = sp.symbols("a b", nonzero=True)
    assert 1 - Dual(a, b) == Dual(1 - a, -b)
    assert 2 + Dual(a, b) == Dual(2 + a, b)
    assert 3 * Dual(a, b) == Dual(3 * a, 3 * b)
    assert 3 / Dual(2, 1) == Dual(sp.Rational(3, 2), sp.Rational(-3, 4))


def test_dual_equality_looks_at_both_parts():
    """Kills dual/eq/ignores-dual: two duals with the same real part and different dual parts differ."""
    assert Dual(1, 2) != Dual(1, 3)
    assert Dual(1, 2) != 1
    assert Dual(1, 0) == 1 and Dual(sp.Rational(1, 2), 0) == sp.Rational(1, 2)


def test_exact_pivot_row_must_be_provably_nonzero():
    """Kills cayley/exact/pivot-first-row: a row whose l_{i-1} is not provably nonzero is never the pivot.

    For R^L(q) with q = ((1 - t^2), 2t, 0, 0) / (1 + t^2), l_0 vanishes at t = 1 and l_1 at t = 0, so no
    row can be chosen without a case split; the factorization refuses rather than divide by a possible zero.
    """
    t = sp.Symbol("t", real=True)
    q = [(1 - t**2) / (1 + t**2), 2 * t / (1 + t**2), 0, 0]
    with pytest.raises(ValueError, match=r"no row with l_\{i-1\} provably nonzero"):
        cayley_factor(left_isoclinic(q))
    l, r = cayley_factor(left_isoclinic(q).subs(t, sp.Rational(1, 3)))  # any value decides it
    assert l == (sp.Rational(4, 5), sp.Rational(3, 5), 0, 0) and r == (1, 0, 0, 0)


def test_dual_atan2_is_the_first_order_taylor_expansion():
    """Kills dual/datan2/sign: the eps part of atan2(y0 + eps y1, x0 + eps x1) is its derivative at eps = 0."""
    from derivations.core.dual import datan2

    e = sp.Symbol("e")
    for (y0, y1), (x0, x1) in (((1, 2), (1, 3)), ((3, -1), (-2, 5)), ((-1, 4), (0, 1))):
        want = sp.diff(sp.atan2(y0 + e * y1, x0 + e * x1), e).subs(e, 0)
        got = datan2(Dual(y0, y1), Dual(x0, x1))
        assert got.real == sp.atan2(y0, x0)
        assert sp.cancel(got.dual - want) == 0, (got, want)


def test_an_explicit_pivot_column_is_the_column_asked_for():
    """Kills cayley/dual/pivot-col and cayley/float/pivot-col: (i, j) = (1, 2) uses column 2, not column 1.

    For a pure translation (dual) and for the identity (float) r = (1, 0, 0, 0): column 2 has r_1 = 0 and
    must be refused, while column 1 (what the mutants read from the row index) would be accepted.
    """
    import numpy as np

    from derivations import rotation4d_from_homogeneous
    from derivations.core.motions import translation

    x = rotation4d_from_homogeneous(translation((1, 2, 3)))
    with pytest.raises(ValueError, match=r"pivot column j = 2: the real part of r_1 is not provably nonzero"):
        cayley_factor(x, (1, 2))
    with pytest.raises(ValueError, match=r"pivot column j = 2: r_1 is zero"):
        cayley_factor(np.eye(4), (1, 2))
    with pytest.raises(ValueError, match=r"pivot column j = 2: r_1 is zero"):
        cayley_factor(sp.eye(4), (1, 2))


def test_float_appendix_pivot_is_the_first_nonzero_row():
    """Kills cayley/float/appendix-row: 'appendix' takes the first row with l_{i-1} != 0, as the exact path does.

    With l = (1/3, -2/3, 2/3, 0) the first nonzero row (l_0 > 0) and the largest row (l_1 < 0) give opposite
    signs, so the float result equals the exact one only with the appendix's choice.
    """
    import numpy as np

    from derivations import right_isoclinic

    lq = (sp.Rational(1, 3), sp.Rational(-2, 3), sp.Rational(2, 3), 0)
    rq = (sp.Rational(2, 7), sp.Rational(3, 7), sp.Rational(6, 7), 0)
    s = left_isoclinic(lq) * right_isoclinic(rq)
    assert cayley_factor(s) == (lq, rq)
    fl, fr = cayley_factor(np.array(s, dtype=float), "appendix")
    assert np.allclose(fl, np.array(lq, dtype=float)) and np.allclose(fr, np.array(rq, dtype=float))
    gl, gr = cayley_factor(np.array(s, dtype=float))  # 'largest': row 2, l_1 made positive
    assert np.allclose(gl, -np.array(lq, dtype=float)) and np.allclose(gr, -np.array(rq, dtype=float))


def _entries(x, where=()):  # noqa: ANN001, ANN202
    if isinstance(x, sp.MatrixBase):
        for i in range(x.shape[0]):
            for j in range(x.shape[1]):
                yield where + (i, j), x[i, j]
    elif isinstance(x, (list, tuple)):
        for k, v in enumerate(x):
            yield from _entries(v, where + (k,))
    else:
        yield where, x


#: Where each erratum's printed form differs from the derived one, every entry (not only the first).
ERRATUM_ENTRIES = {
    "D_i": {(1, k, k) for k in range(4)} | {(2, k, k) for k in range(4)},  # D2 and D3 printed negated
    "(19)": {(0, 0), (3, 3)},
    "(20)": {(1, 1), (2, 2)},
    "(21)": {(1, 1), (2, 2)},
    "(22)": {(0, 0), (3, 3)},
    "Table I R_y transformation": {(0, 2)},
    "(29)": {(2, 2)},
    "SVD of T_x": {(0, 0), (3, 3)},
    "det (50)": {()},
    "screw moment": {(0,), (1,), (2,)},
    "(64)": {(0,), (1,), (2,), (3,)},
    "(65)": {(0,), (1,), (2,), (3,)},
}


@pytest.mark.parametrize("claim_id", sorted(ERRATUM_ENTRIES))
def test_every_erratum_differs_exactly_where_it_is_known_to(records, claim_id):
    """Kills printed/DISPLAYS[D matrices]/D3/flip11 and printed/TABLE_ROWS[Table I R_y]/flip-2t-31 by the proof.

    A second wrong sign in a display that already holds an erratum keeps the status 'erratum' and the first
    differing entry (which the note reports); only comparing every entry catches it.  ((61), whose printed
    layout is scrambled, is pinned by its count of matching entries in tests/claims/test_claims.py.)
    """
    rec = records[claim_id]
    printed, derived = dict(_entries(rec.printed)), dict(_entries(rec.derived))
    assert set(printed) == set(derived)
    differ = {k for k in printed if sp.cancel(sp.expand(sp.sympify(printed[k]) - sp.sympify(derived[k]))) != 0}
    assert differ == ERRATUM_ENTRIES[claim_id]


def test_every_expected_erratum_but_61_is_pinned_entry_by_entry():
    from derivations.claims import registry

    assert {c.id for c in registry() if c.expect == "erratum"} - {"(61)"} == set(ERRATUM_ENTRIES)


# --------------------------------------------------------------------- survivors of the generic AST mutator


def test_zero_test_modulo_constraints_that_share_a_variable():
    """Kills decide/zero_reduce/cond#4 (the Groebner route and the successive division exchanged).

    x^2 + y^2 = 1 and x^2 = y^2 both lead with x^2, so dividing by one after the other cannot see that
    2y^2 - 1 = (x^2 + y^2 - 1) - (x^2 - y^2) lies in their ideal; the Groebner basis does.  A rational
    residual (not a polynomial) takes this route rather than the polynomial fast path.
    """
    x, y = sp.symbols("x y")
    cons = [x**2 + y**2 - 1, x**2 - y**2]
    assert is_provably_zero((2 * y**2 - 1) / (1 + x**2), cons) is True
    assert is_provably_zero((2 * y**2 - 3) / (1 + x**2), cons) is not True


def test_dual_proof_of_parts_that_are_not_polynomials():
    """Kills decide/dual_parts/cmp#1: eps parts with sin(a) are split without the polynomial form."""
    a, b = sp.symbols("a b", real=True)
    assert prove_equal(sp.sin(a) * (1 + eps * b), sp.sin(a) + eps * b * sp.sin(a), "dual").holds
    wrong = prove_equal(sp.sin(a) + eps * b * sp.cos(a), sp.sin(a) - eps * b * sp.cos(a), "dual")
    assert not wrong.holds
    assert sp.expand(wrong.residual - 2 * eps * b * sp.cos(a)) == 0


def test_a_decimal_that_rounds_differently_is_refused_at_its_entry():
    """Kills proof/_prove_decimal/return#1: the failing decimal comparison names the entry and the roundings."""
    wrong = prove_equal((1.0, sp.pi), (1.0, 3.15), "decimal", decimals=2)
    assert not wrong.holds
    assert wrong.where == (1,)
    assert abs(float(wrong.residual) + 0.01) < 1e-12
    assert "rounds to 3.14, printed 3.15" in wrong.detail
    assert prove_equal((1.0, sp.pi), (1.0, 3.14), "decimal", decimals=2).holds


def test_units_are_multiplied_exactly_unless_dual_is_asked_for():
    """Kills formulas/evaluate_units/truth#1 (dual=True by default): eps**2 = 0 only with dual=True."""
    from derivations.core.algebra import A_, I4
    from derivations.paper.formulas import evaluate_units, read

    e = read(r"(\mathbf{I} + \varepsilon \mathbf{A}_1)(\mathbf{I} + \varepsilon \mathbf{A}_2)")
    exact = (I4 + eps * A_[1]) * (I4 + eps * A_[2])
    assert (evaluate_units(e) - exact).applyfunc(sp.expand) == sp.zeros(4, 4)
    truncated = I4 + eps * (A_[1] + A_[2])
    assert (evaluate_units(e, dual=True) - truncated).applyfunc(sp.expand) == sp.zeros(4, 4)


def test_a_nan_is_named_at_its_batch_index():
    """Kills checks/_check_finite/binop#1 (offset - k): the refusal names the first element with a NaN."""
    import numpy as np

    import derivations.numeric as nm

    q = np.zeros((2, 3, 8))
    q[..., 0] = 1.0
    q[1, 2, 5] = np.nan
    with pytest.raises(ValueError, match=r"NaN or infinite entries at batch index \(1, 2\)"):
        nm.dual_quaternion_normalize(q)


def test_drift_is_projected_beyond_the_first_block():
    """Kills transforms/_drifted/const#2: with more elements than one block, a drifted element after the first
    block is projected like the same element alone (R replaced by the nearest rotation U V^T)."""
    import numpy as np

    import derivations.numeric as nm
    from derivations.numeric import _backend

    bent = np.eye(4)
    bent[:3, 3] = (1.0, 2.0, 3.0)
    bent[0, 1] = 1e-3
    n = _backend._BLOCK + 10
    batch = np.tile(np.eye(4), (n, 1, 1))
    batch[n - 3] = bent
    alone = nm.dual_quaternion_from_homogeneous(bent, on_drift="project")
    out = nm.dual_quaternion_from_homogeneous(batch, on_drift="project")
    assert np.allclose(out[n - 3], alone, rtol=0, atol=1e-12)
    assert np.allclose(out[: n - 3], [1, 0, 0, 0, 0, 0, 0, 0], rtol=0, atol=0)


def test_a_zero_tolerance_is_accepted():
    """Kills checks/_check_policy/cmp#2 (tol > 0): tol must be >= 0, and 0 admits exact input only."""
    import numpy as np

    import derivations.numeric as nm

    assert nm.dual_quaternion_from_homogeneous(np.eye(4), tol=0.0).tolist() == [1, 0, 0, 0, 0, 0, 0, 0]
    with pytest.raises(ValueError, match="tol must be a number >= 0"):
        nm.dual_quaternion_from_homogeneous(np.eye(4), tol=-1e-9)


def test_expand_proves_identities_with_roots():
    """Kills proof/_decide_expand/cond#1: a residual with a root is no polynomial over QQ, so the fast ring test
    cannot decide it and expand must (sqrt(3) appears throughout (55)-(59))."""
    x = sp.Symbol("x")
    assert prove_equal(sp.sqrt(3) * (x + 1), sp.sqrt(3) * x + sp.sqrt(3), "expand").holds
    assert not prove_equal(sp.sqrt(3) * (x + 1), sp.sqrt(3) * x + sp.sqrt(2), "expand").holds


def test_reduce_modulo_constraints_that_share_a_variable():
    """The Groebner route of method 'reduce' through prove_equal (both constraints lead with x^2)."""
    x, y = sp.symbols("x y")
    cons = [x**2 + y**2 - 1, x**2 - y**2]
    assert prove_equal(2 * y**2, 1, "reduce", constraints=cons).holds
    assert not prove_equal(2 * y**2, 2, "reduce", constraints=cons).holds


def test_a_method_has_a_zero_test_or_a_proof_not_both():
    from derivations.proof import Method

    with pytest.raises(ValueError, match="exactly one of decide= and prove="):
        Method("nothing", None)
    with pytest.raises(ValueError, match="exactly one of decide= and prove="):
        Method("both", lambda e, p: True, prove=lambda a, b, p: None)  # type: ignore[arg-type,return-value]


def test_numba_availability_is_a_bool():
    """Kills backend/_numba_available/return#1 (None for False): the backend choice reads a bool."""
    from derivations.numeric import _backend

    assert isinstance(_backend._numba_available(), bool)


def test_the_numba_kernel_is_cached_on_disk_and_releases_the_gil():
    """Kills backend/_numba_dq_kernel/truth#1 and truth#2 (cache=True, nogil=True made False)."""
    import importlib.util

    from derivations.numeric import _backend

    if importlib.util.find_spec("numba") is None:
        pytest.skip("numba is not installed: the numpy block path runs")
    kernel = _backend._numba_dq_kernel()
    assert kernel.stats.cache_path is not None  # compiled code is written to and read from disk
    assert kernel.targetoptions["nogil"] is True


# ----------------------------------------------------------- the fast exact zero tests of derivations.core.decide
# They decide polynomial and rational residuals (and square roots of polynomials) in sparse rings and hand
# anything else to cancel / Groebner.  A wrong fast answer is unsound; a fast test that gives up where it
# should decide is only slower, so those are pinned on the helpers themselves.


def test_fast_zero_tests_never_call_a_nonzero_sum_of_fractions_zero():
    """Kills decide/_fraction.go/binop#1: two fractions over the same denominator are added, not subtracted
    (the numerators are equal polynomials in other forms, so a difference would vanish)."""
    x, y, z = sp.symbols("x y z")
    assert not prove_equal(x * (z + 1) / (y + 1) + (x * z + x) / (y + 1), 0, "cancel").holds
    assert prove_equal(x * (z + 1) / (y + 1) + (x * z + x) / (y + 1), 2 * x * (z + 1) / (y + 1), "cancel").holds


def test_fast_zero_tests_read_only_square_roots_as_roots():
    """Kills decide/_square_roots_abstracted/bool#1 and binop#1: a cube root is no square root, and
    x**(3/2) is sqrt(x)**3, not 3 sqrt(x)."""
    x = sp.Symbol("x", positive=True)
    assert not prove_equal(sp.cbrt(x), 1, "cancel").holds
    assert not prove_equal(x ** sp.Rational(3, 2), 3 * sp.sqrt(x), "cancel").holds
    assert prove_equal((sp.sqrt(x) + 1) * (sp.sqrt(x) - 1), x - 1, "cancel").holds


def test_a_residual_that_needs_cancel_is_decided_by_cancel():
    """Kills decide/zero_cancel/return#3: what no fast test reads (a sine) is decided by cancel."""
    x = sp.Symbol("x")
    assert prove_equal(sp.sin(x) * (1 + x), sp.sin(x) + x * sp.sin(x), "cancel").holds


def test_reduce_modulo_a_constraint_that_is_no_monic_square():
    """Kills decide/_disjoint_leads/not#1: 2 x**2 - 1 is not monic, so it is no 'monic square in its own
    variable' and the division shortcut must not be taken with an empty divisor list."""
    x = sp.Symbol("x")
    assert prove_equal(4 * x**2, 2, "reduce", constraints=[2 * x**2 - 1]).holds


def test_reduce_modulo_monic_squares_whose_variables_sort_late():
    """Kills decide/_reduction_ring/cmp#1: the lead variables z, w of z**2 + a b - 1 and w**2 + a - 1 must come
    first in the lex order; with a, b first the leading monomials a b and a share a, the constraints are no
    Groebner basis, and b c_1 - c_0 = b w**2 - b - z**2 + 1 would not reduce to 0."""
    a, b, w, z = sp.symbols("a b w z")
    cons = [z**2 + a * b - 1, w**2 + a - 1]
    assert prove_equal(b * w**2 - b - z**2 + 1, 0, "reduce", constraints=cons).holds


def test_the_polynomial_fast_test_decides_a_zero_polynomial_whatever_the_constraints():
    """Kills decide/_reduction_ring/return#1 (a zero polynomial with non-monic constraints handed over)."""
    from derivations.core.decide import zero_poly_or_none

    x, y = sp.symbols("x y")
    assert zero_poly_or_none(x * (y + 1) - x * y - x, [2 * x**2 - 1]) is True
    assert zero_poly_or_none(x * (y + 1) - x * y, [2 * x**2 - 1]) is None  # nonzero: for the Groebner route


def test_the_rational_fast_test_decides_what_it_reads():
    """Kills decide/expression_kind/cond#3, decide/_fraction.go/cond#8 and decide/zero_rational/return#6: rational
    functions and square roots of polynomials are decided in the ring, without handing over to cancel."""
    from derivations.core.decide import expression_kind, zero_rational

    x, y = sp.symbols("x y")
    assert (expression_kind(x + y), expression_kind(1 / x + y), expression_kind(sp.sqrt(x))) == (
        "polynomial",
        "rational",
        None,
    )
    assert zero_rational(x / (x * y + x) - 1 / (y + 1)) is True
    assert zero_rational((sp.sqrt(2) + 1) * (sp.sqrt(2) - 1) - 1) is True
    assert zero_rational(1 / (x + 1)) is False


def test_trig_expand_with_constraints_still_needs_the_reduction():
    """Kills proof/_decide_trig_expand/bool#2: with constraints, a residual cancel cannot clear is zero only if
    it reduces to 0 modulo them."""
    x, y = sp.symbols("x y")
    assert not prove_equal(sp.sin(x), sp.cos(x), "trig-expand", constraints=[y**2 - 1]).holds
    assert prove_equal(sp.sin(x) * y**2, sp.sin(x), "trig-expand", constraints=[y**2 - 1]).holds


def test_a_shape_mismatch_names_both_shapes():
    """Kills proof/_shape/return#2: the refusal names the lengths of two lists."""
    x, y = sp.symbols("x y")
    with pytest.raises(ValueError, match=r"different shapes: \(2,\) vs \(1,\)"):
        prove_equal([x, y], [x], "expand")


def test_proofs_compare_and_print_by_verdict_not_by_certificate_or_parts():
    """Kills proof/Proof/truth#2 and truth#5: a proof prints and compares by what it says (holds, method,
    residual, where, detail); its certificate and the parts it was made of are neither printed nor compared."""
    from derivations.claims import all_of
    from derivations.proof import Proof

    x = sp.Symbol("x")
    p = prove_equal(x, x, "expand")
    assert p.certificate is not None
    assert repr(p) == "Proof(holds=True, method='expand', residual=None, where=None, detail='')"
    both = all_of(p, p)
    assert both.parts and both == Proof(True, "expand", detail="all 2 parts hold (expand)")


# ------------------------------------------------------------------------ the numeric backends and refusals


def test_the_ski_rental_rule_as_documented():
    """Kills backend/<module>/const#2 and const#3, backend/backend/not#1 and binop#1, backend/_numba_available/
    cmp#1: in a fresh process (kernel not loaded), a batch takes the numba kernel once it, added to what the
    numpy path has already done there, reaches 2**20 elements (docs/batches.md's figure); smaller ones take numpy."""
    import os
    import subprocess
    import sys

    code = (
        "import numpy as np, derivations.numeric as nm\n"
        "print(nm.NUMBA_BREAK_EVEN == 2**20, nm.backend(2**20 - 1), nm.backend(2**20), nm.backend())\n"
        "nm.dual_quaternion_from_homogeneous(np.broadcast_to(np.eye(4), (1000, 4, 4)))\n"
        "print(nm.backend(2**20 - 1000 - 1), nm.backend(2**20 - 1000))\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "DERIVATIONS_NUMERIC_BACKEND"}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    import importlib.util

    if importlib.util.find_spec("numba") is not None:  # decided here, not by the code under test
        assert done.stdout.split() == ["True", "numpy", "numba", "numba", "numpy", "numba"]
    else:
        assert done.stdout.split() == ["True", "numpy", "numpy", "numpy", "numpy", "numpy"]


def test_a_nan_in_a_4d_rotation_batch_is_named_at_its_index():
    """Kills checks/_refuse_nonfinite/const#1 (the default offset): the first element is index 0."""
    from derivations import numeric

    S = np.stack([np.eye(4), np.eye(4)])
    S[0, 1, 1] = np.nan
    with pytest.raises(ValueError, match=r"NaN or infinite entries at batch index \(0,\)"):
        numeric.cayley_factors_from_rotation4d(S)


def test_drift_counts_only_the_elements_beyond_tol():
    """Kills checks/_raise_drift/cmp#1: with tol = 0 an exact rotation (error exactly 0) is not beyond tol."""
    from derivations import numeric

    S = np.stack([np.eye(4), np.eye(4)])
    S[1, 0, 1] = 0.01
    with pytest.raises(ValueError, match=r"\(1 element\(s\) beyond tol\)"):
        numeric.cayley_factors_from_rotation4d(S, tol=0)


def test_drift_exactly_at_the_projection_limit_is_still_drift():
    """Kills checks/_raise_drift_at/cmp#1: max |R^T R - I| = 0.1 = PROJECTION_LIMIT exactly (R = I but for
    R[0, 1] = 0.1: R^T R - I has entries 0.1 and 0.01) is drift, projected on request, not refused."""
    from derivations import numeric

    T = np.eye(4)
    T[0, 1] = numeric.PROJECTION_LIMIT
    with pytest.raises(ValueError, match="drift from a rotation: max"):
        numeric.dual_quaternion_from_homogeneous(T)
    assert np.isfinite(numeric.dual_quaternion_from_homogeneous(T, on_drift="project")).all()


def test_an_overflow_is_reported_as_overflow_even_when_a_later_element_is_nan():
    """Kills transforms/_refuse_fault/const#2: the faulty element is checked alone."""
    from derivations import numeric

    T = np.stack([np.eye(4) * 1e200, np.full((4, 4), np.nan)])
    T[0, 3, 3] = 1
    with pytest.raises(ValueError, match=r"overflow \(entries too large for float64 arithmetic\)"):
        numeric.dual_quaternion_from_homogeneous(T)


def test_an_eps_squared_term_is_refused_by_the_polynomial_dual_test():
    """Kills decide/_split_eps/cond#1: an eps**2 term in a polynomial residual is refused, never dropped."""
    x, y = sp.symbols("x y")
    with pytest.raises(ValueError, match=r"eps\*\*2 term in varepsilon\*\*2\*y"):
        prove_equal(x + eps**2 * y, x, "dual")
    assert prove_equal(x + eps * y, x + y * eps, "dual").holds
