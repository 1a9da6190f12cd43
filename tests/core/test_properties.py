"""Property tests (hypothesis) over exact random rotations and rigid motions.

No floats enter the exact tests: unit quaternions are rational points of S^3, from the inverse stereographic
projection of a rational point x of R^3,

    q = (1 - |x|^2, 2 x) / (1 + |x|^2),     |q|^2 = ((1 - s)^2 + 4 s) / (1 + s)^2 = 1  (s = |x|^2),

with a random overall sign (the projection misses (-1, 0, 0, 0)), plus the eight units +-1, +-A_i so that zero
coefficients, hence refused pivots, are hit.  Rigid motions are T(t) R(q) with rational t and the textbook
rotation matrix of a rational unit q: every entry is rational and every identity is decided by ``==``.

Reproducible: ``derandomize=True`` (the examples are a function of the test), no example database.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from derivations import (
    cayley_factor,
    eps,
    homogeneous_from_rotation4d,
    left_isoclinic,
    right_isoclinic,
    rotation4d_from_homogeneous,
    truncate,
)
from derivations.core.algebra import quaternion_product
from derivations.core.cayley import check_rotation4d, common_sign
from derivations.core.cayley_steps import sign_distance
from derivations.core.dual import Dual, DualMatrix, dcos, dsin, dsqrt, dual_product, split_dual
from derivations.core.motions import homogeneous_from_unit_quaternion, translation

EXACT = settings(
    max_examples=40,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
FEW = settings(EXACT, max_examples=20)

# ----------------------------------------------------------------------------- strategies

rationals = st.builds(sp.Rational, st.integers(-9, 9), st.integers(1, 7))
nonzero_rationals = rationals.filter(lambda x: x != 0)


def _stereographic(x: tuple[sp.Rational, sp.Rational, sp.Rational], sign: int) -> tuple[sp.Rational, ...]:
    s = sum(c**2 for c in x)
    return tuple(sign * c / (1 + s) for c in (1 - s, 2 * x[0], 2 * x[1], 2 * x[2]))


_UNITS = [tuple(sg * int(k == m) for m in range(4)) for k in range(4) for sg in (1, -1)]
unit_quaternions = st.one_of(
    st.builds(_stereographic, st.tuples(rationals, rationals, rationals), st.sampled_from([1, -1])),
    st.sampled_from(_UNITS).map(lambda q: tuple(sp.Integer(c) for c in q)),
)
vectors3 = st.tuples(rationals, rationals, rationals)
rigid_motions = st.builds(lambda t, q: translation(t) * homogeneous_from_unit_quaternion(q), vectors3, unit_quaternions)
duals = st.builds(Dual, rationals, rationals)
nonzero_duals = st.builds(Dual, nonzero_rationals, rationals)
pivots = st.tuples(st.integers(1, 4), st.integers(1, 4))


def _same_up_to_common_sign(got, want) -> int:
    """+1 or -1 if (got_l, got_r) == sign * (want_l, want_r) exactly; 0 otherwise."""
    (gl, gr), (wl, wr) = got, want
    return common_sign((*gl, *gr), (*wl, *wr))


def _parts(q) -> tuple[list[sp.Expr], list[sp.Expr]]:
    pairs = [split_dual(x) for x in q]
    return [a for a, _ in pairs], [b for _, b in pairs]


# ----------------------------------------------------------------------------- Cayley's factorization, exact


def test_unit_quaternion_strategy_is_exactly_unit():
    for x in [(0, 0, 0), (1, 2, 3), (sp.Rational(-1, 3), 5, sp.Rational(2, 7))]:
        q = _stereographic(tuple(sp.Rational(c) for c in x), -1)
        assert sum(c**2 for c in q) == 1 and all(isinstance(c, sp.Rational) for c in q)


@EXACT
@given(unit_quaternions, unit_quaternions)
def test_cayley_factor_gives_back_l_and_r_up_to_the_common_sign(lq, rq):
    s = left_isoclinic(lq) * right_isoclinic(rq)
    got = cayley_factor(s)
    assert _same_up_to_common_sign(got, (lq, rq)) != 0, (got, lq, rq)
    assert left_isoclinic(got.l) * right_isoclinic(got.r) == s
    i = next(k for k in range(4) if lq[k] != 0)  # the appendix's pivot row: the first nonzero l_{i-1}
    assert got.l[i] > 0  # the positive root of (63)


@EXACT
@given(unit_quaternions, unit_quaternions, pivots)
def test_every_admissible_pivot_gives_the_same_factors(lq, rq, pivot):
    s = left_isoclinic(lq) * right_isoclinic(rq)
    i, j = pivot
    if lq[i - 1] == 0 or rq[j - 1] == 0:
        with pytest.raises(ValueError, match=rf"pivot (row i = {i}|column j = {j})"):
            cayley_factor(s, pivot)
        return
    got = cayley_factor(s, pivot)
    sign = _same_up_to_common_sign(got, (lq, rq))
    assert sign != 0
    assert got.l[i - 1] > 0 and sign == (1 if lq[i - 1] > 0 else -1)


@EXACT
@given(unit_quaternions, unit_quaternions, unit_quaternions)
def test_isoclinic_matrices_multiply_as_quaternions_and_commute(p, q, r):
    assert left_isoclinic(p) * left_isoclinic(q) == left_isoclinic(quaternion_product(p, q))
    assert right_isoclinic(p) * right_isoclinic(q) == right_isoclinic(quaternion_product(p, q))
    assert left_isoclinic(p) * right_isoclinic(r) == right_isoclinic(r) * left_isoclinic(p)
    s = left_isoclinic(p) * right_isoclinic(r)
    assert s.T * s == sp.eye(4) and s.det() == 1
    check_rotation4d(s)  # accepted


# ----------------------------------------------------------------------------- the map F of (33)


@EXACT
@given(rigid_motions, rigid_motions)
def test_f_is_a_homomorphism(m1, m2):
    f12 = rotation4d_from_homogeneous(m1 * m2)
    assert f12 == dual_product(rotation4d_from_homogeneous(m1), rotation4d_from_homogeneous(m2))
    assert f12 == truncate(rotation4d_from_homogeneous(m1) * rotation4d_from_homogeneous(m2))


@EXACT
@given(rigid_motions)
def test_the_inverse_of_f_undoes_f(m):
    x = rotation4d_from_homogeneous(m)
    assert homogeneous_from_rotation4d(x) == m
    assert rotation4d_from_homogeneous(homogeneous_from_rotation4d(x)) == x
    assert dual_product(rotation4d_from_homogeneous(m.inv()), x) == sp.eye(4)
    check_rotation4d(x)  # F(M) is a 4D rotation modulo eps**2


@EXACT
@given(vectors3, unit_quaternions)
def test_dual_cayley_factors_of_f_are_the_dual_quaternion(t, p):
    """F(T(t) R(p)) = R^L(l) R^R(r) with r = +-(p + eps t p / 2) and l = r with the dual part negated (48)(49)."""
    m = translation(t) * homogeneous_from_unit_quaternion(p)
    x = rotation4d_from_homogeneous(m)
    lq, rq = cayley_factor(x)
    assert truncate(left_isoclinic(lq) * right_isoclinic(rq)) == x
    (l0, l1), (r0, r1) = _parts(lq), _parts(rq)
    assert l0 == r0 and all(sp.expand(a + b) == 0 for a, b in zip(l1, r1))
    sign = 1 if all(sp.expand(a - b) == 0 for a, b in zip(r0, p)) else -1
    assert all(sp.expand(a - sign * b) == 0 for a, b in zip(r0, p))
    tp = quaternion_product((0, *t), r0)
    assert all(sp.expand(b - c / 2) == 0 for b, c in zip(r1, tp))


# ----------------------------------------------------------------------------- dual arithmetic


@EXACT
@given(duals, duals, duals)
def test_dual_ring_laws(x, y, z):
    assert x + y == y + x and x * y == y * x
    assert (x + y) + z == x + (y + z) and (x * y) * z == x * (y * z)
    assert x * (y + z) == x * y + x * z
    assert x - x == Dual(0) and x + Dual(0) == x and x * Dual(1) == x
    assert -(x - y) == y - x
    assert (x * y).expr == truncate(x.expr * y.expr)
    assert Dual(0, x.real) * Dual(0, y.real) == Dual(0, 0)  # eps**2 = 0


@EXACT
@given(nonzero_duals, duals, st.integers(0, 5))
def test_dual_division_powers_and_roots(x, y, n):
    assert x * x.inverse() == Dual(1) and (y / x) * x == y
    power = Dual(1)
    for _ in range(n):
        power = power * x
    assert x**n == power
    assert x ** (-n) * x**n == Dual(1)
    assert (x**n).expr == truncate(x.expr**n)
    root = dsqrt(x * x)
    assert root == (x if x.real > 0 else -x)  # the positive square root
    assert x.apply(lambda a: a**3 - 2 * a + 5) == x * x * x - 2 * x + 5  # f(a + eps b) = f(a) + eps b f'(a)


@EXACT
@given(st.integers(-12, 12), rationals)
def test_dual_sin_and_cos_at_exact_angles(k, b):
    x = Dual(k * sp.pi / 12, b)
    s, c = dsin(x), dcos(x)
    assert s * s + c * c == Dual(1)
    assert s == Dual(sp.sin(x.real), b * sp.cos(x.real)) and c == Dual(sp.cos(x.real), -b * sp.sin(x.real))
    assert dsin(2 * x) == 2 * s * c and dcos(2 * x) == c * c - s * s


dual_matrices = st.builds(
    lambda a, b: sp.Matrix(3, 3, a) + eps * sp.Matrix(3, 3, b),
    st.lists(rationals, min_size=9, max_size=9),
    st.lists(rationals, min_size=9, max_size=9),
)


@EXACT
@given(dual_matrices, dual_matrices, dual_matrices)
def test_dual_matrix_product_is_the_truncated_product(a, b, c):
    assert dual_product(a, b) == truncate(a * b)
    assert dual_product(a, b, c) == dual_product(dual_product(a, b), c) == truncate(a * b * c)
    da, db = DualMatrix.from_matrix(a), DualMatrix.from_matrix(b)
    assert (da @ db).to_matrix().applyfunc(sp.expand) == truncate(a * b)
    assert (da - db + db).to_matrix().applyfunc(sp.expand) == truncate(a)
    assert DualMatrix.from_matrix(truncate(a * b)).T.to_matrix() == truncate(b.T * a.T)


# ----------------------------------------------------------------------------- exact and float paths agree


@EXACT
@given(unit_quaternions, unit_quaternions)
def test_exact_and_float_factorizations_agree(lq, rq):
    s = left_isoclinic(lq) * right_isoclinic(rq)
    exact = cayley_factor(s)
    f = np.array(s, dtype=float)
    same_pivot = cayley_factor(f, "appendix")  # the exact default's pivot, so the same sign
    assert np.allclose(same_pivot.l, [float(v) for v in exact.l], atol=1e-12)
    assert np.allclose(same_pivot.r, [float(v) for v in exact.r], atol=1e-12)
    largest = cayley_factor(f)  # the float default: largest magnitude, maybe the other sign
    want = np.array([*exact.l, *exact.r], dtype=float)
    assert sign_distance(np.concatenate([largest.l, largest.r]), want) <= 1e-12  # one sign for l and r


@FEW
@given(vectors3, unit_quaternions)
def test_exact_and_numeric_dual_quaternions_agree(t, p):
    numeric = pytest.importorskip("derivations.numeric")
    m = translation(t) * homogeneous_from_unit_quaternion(p)
    _, rq = cayley_factor(rotation4d_from_homogeneous(m))
    r0, r1 = _parts(rq)
    want = np.array([float(v) for v in (*r0, *r1)])
    got = numeric.dual_quaternion_from_homogeneous(np.array(m, dtype=float))
    assert sign_distance(got, want) <= 1e-9 * max(1.0, float(np.abs(want).max()))
    s = left_isoclinic(p) * right_isoclinic(r0)
    bl, br = numeric.cayley_factors_from_rotation4d(np.array(s, dtype=float))
    fl, fr = cayley_factor(np.array(s, dtype=float), "largest")
    assert np.allclose(bl, fl, atol=1e-12) and np.allclose(br, fr, atol=1e-12)


# Determinism (report.json across hash seeds and fresh runs) is one test with the .tex files:
# tests/cli/test_build.py::test_outputs_are_identical_across_hash_seeds_and_runs.
