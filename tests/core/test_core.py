"""Unit tests of the core: algebra, dual numbers, the prover, Cayley's factorization and the map F."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from sympy.algebras.quaternion import Quaternion

from derivations import (
    A_,
    B_,
    D_,
    E_,
    I4,
    cayley_factor,
    eps,
    homogeneous_from_rotation4d,
    left_isoclinic,
    right_isoclinic,
    rotation4d_from_homogeneous,
    truncate,
)
from derivations.core.algebra import left_coefficients, quaternion_product, right_coefficients
from derivations.core.cayley import (
    cayley_w,
    cayley_w_matrix,
    check_rotation4d,
    common_sign,
    factors_equal_up_to_sign,
)
from derivations.core.cayley_steps import sign_distance
from derivations.core.dual import Dual, DualMatrix, dacos, datan2, dcos, dsin, dsqrt, dual_product, split_dual
from derivations.core.motions import (
    half_angle,
    homogeneous,
    homogeneous_from_unit_quaternion,
    rotation_about_axis,
    rotation_x,
    rotation_y,
    translation,
)
from derivations.proof import is_provably_zero, prove_equal

R = sp.Rational
L_EX = (R(1, 2), R(1, 2), R(-1, 2), R(1, 2))
R_EX = (R(2, 7), R(3, 7), R(6, 7), 0)
M46 = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])


# ----------------------------------------------------------------------------- algebra


def test_bases_are_read_off_the_isoclinic_matrices():
    l = sp.symbols("x0:4")
    assert left_isoclinic(l) == l[0] * I4 + sum((c * a for c, a in zip(l[1:], A_)), sp.zeros(4))
    assert right_isoclinic(l) == l[0] * I4 + sum((c * b for c, b in zip(l[1:], B_)), sp.zeros(4))


def test_quaternion_relations_and_commutation():
    for units in (A_, B_):
        for u in units:
            assert u * u == -I4
        assert units[1] * units[2] * units[3] == -I4  # A_1 A_2 A_3 = -I of (9), B_1 B_2 B_3 = -I of (10)
    for a in A_:
        for b in B_:
            assert a * b == b * a


def test_d_and_e_units_from_their_definitions():
    assert D_[1] == sp.diag(-1, 1, 1, -1)
    assert D_[2] == sp.diag(-1, 1, -1, 1)  # -A2 B2^-1 (the paper prints its negative)
    assert D_[3] == sp.diag(1, 1, -1, -1)
    assert [list(sp.Matrix(e).diagonal()) for e in E_] == [[0, 0, 0, 1], [0, 0, 1, 0], [0, 1, 0, 0], [1, 0, 0, 0]]


def test_coefficients_round_trip_and_refuse_other_spans():
    assert left_coefficients(left_isoclinic((1, 2, 3, 4))) == (1, 2, 3, 4)
    assert right_coefficients(right_isoclinic((1, 2, 3, 4))) == (1, 2, 3, 4)
    with pytest.raises(ValueError, match="not left-isoclinic"):
        left_coefficients(B_[1])
    with pytest.raises(ValueError, match="4 coefficients"):
        left_isoclinic((1, 2, 3))


def test_hamilton_product_agrees_with_sympy_quaternion():
    p, q = (1, 2, -3, 4), (R(1, 2), -2, 5, 7)
    ours = quaternion_product(p, q)
    theirs = Quaternion(*p) * Quaternion(*q)
    assert ours == (theirs.a, theirs.b, theirs.c, theirs.d)
    assert left_isoclinic(p) * left_isoclinic(q) == left_isoclinic(ours)


def test_commutative_product_is_sympy_rotation_matrix():
    """(29): the 3x3 block of R^L(p) R^R(p) is sympy's Quaternion.to_rotation_matrix for unit p."""
    for q in ((1, 1, 1, 1), (1, 2, 4, 2), (2, 3, 6, 0), (0, 1, 0, 0)):
        norm = sp.sqrt(sum(x**2 for x in q))
        p = [sp.Integer(x) / norm for x in q]
        ours = (left_isoclinic(p) * right_isoclinic(p))[:3, :3]
        theirs = Quaternion(*p).to_rotation_matrix()
        assert (ours - theirs).applyfunc(sp.simplify) == sp.zeros(3)
        assert homogeneous_from_unit_quaternion(p)[:3, :3] == ours


# ----------------------------------------------------------------------------- dual numbers


def test_dual_arithmetic_laws():
    a, b, c, d = sp.symbols("a b c d", nonzero=True)
    x, y = Dual(a, b), Dual(c, d)
    assert x * y == y * x
    assert (x * y).dual == a * d + b * c
    assert x / x == Dual(1, 0)
    assert (x**3).dual == 3 * a**2 * b
    assert Dual(0, 1) * Dual(0, 1) == Dual(0, 0)


def test_dual_functions_are_first_order_taylor():
    a, b = sp.symbols("a b", positive=True)
    assert dsin(Dual(a, b)) == Dual(sp.sin(a), b * sp.cos(a))
    assert dcos(Dual(a, b)) == Dual(sp.cos(a), -b * sp.sin(a))
    assert dsqrt(Dual(a, b)) == Dual(sp.sqrt(a), b / (2 * sp.sqrt(a)))
    assert dacos(Dual(R(1, 2), -2)) == Dual(sp.pi / 3, 4 * sp.sqrt(3) / 3)
    assert datan2(Dual(1, 0), Dual(1, 1)).real == sp.pi / 4


def test_dual_refuses_eps_squared_and_zero_division():
    with pytest.raises(ValueError, match=r"eps\*\*2 term"):
        split_dual(1 + eps**2)
    with pytest.raises(ValueError, match=r"entry \(1, 2\)"):
        DualMatrix.from_matrix(sp.Matrix([[1, eps**2]]))
    with pytest.raises(ValueError, match="not a polynomial"):
        split_dual(1 / (1 + eps))
    with pytest.raises(ZeroDivisionError):
        Dual(0, 1).inverse()
    with pytest.raises(ValueError, match="not provably nonzero"):
        dsqrt(Dual(0, 1))


def test_dual_product_equals_truncated_product():
    x = sp.Matrix([[1, eps], [-eps, 1]])
    assert dual_product(x, x, x) == truncate(x * x * x)


# ----------------------------------------------------------------------------- the prover


def test_prover_decides_both_ways():
    x, y = sp.symbols("x y")
    assert prove_equal((x + y) ** 2, x**2 + 2 * x * y + y**2, "expand").holds
    assert not prove_equal((x + y) ** 2, x**2 + y**2, "expand").holds
    assert prove_equal(x**2, 1 - y**2, "reduce", constraints=[x**2 + y**2 - 1]).holds
    assert not prove_equal(x**2, 1 + y**2, "reduce", constraints=[x**2 + y**2 - 1]).holds
    assert not prove_equal(1 + eps, 1 - eps, "dual").holds
    assert is_provably_zero(sp.Symbol("z")) is None


def test_prover_refuses_mismatched_shapes_and_unknown_methods():
    with pytest.raises(ValueError, match="different shapes"):
        prove_equal(sp.eye(2), sp.eye(3), "expand")
    with pytest.raises(ValueError, match="unknown proof method"):
        prove_equal(1, 1, "simplify")


# ----------------------------------------------------------------------------- Cayley's factorization


def test_cayley_round_trip_exact_and_sign_convention():
    s = left_isoclinic(L_EX) * right_isoclinic(R_EX)
    lq, rq = cayley_factor(s)
    assert lq == L_EX and rq == R_EX  # pivot l_0 > 0
    assert left_isoclinic(lq) * right_isoclinic(rq) == s
    lq2, rq2 = cayley_factor(left_isoclinic([-x for x in L_EX]) * right_isoclinic(R_EX))
    assert factors_equal_up_to_sign(lq2, [-x for x in L_EX]) and lq2[0] > 0


@pytest.mark.parametrize("pivot", [(i, j) for i in range(1, 5) for j in range(1, 5)])
def test_every_valid_pivot_gives_the_same_factorization_up_to_sign(pivot):
    s = left_isoclinic(L_EX) * right_isoclinic(R_EX)
    if L_EX[pivot[0] - 1] == 0 or R_EX[pivot[1] - 1] == 0:
        with pytest.raises(ValueError, match="pivot"):
            cayley_factor(s, pivot)
        return
    lq, rq = cayley_factor(s, pivot)
    assert common_sign((*lq, *rq), (*L_EX, *R_EX)) == (1 if L_EX[pivot[0] - 1] > 0 else -1)  # one sign for both
    assert lq[pivot[0] - 1] > 0


def test_the_double_cover_comparison_can_fail():
    assert common_sign((1, 2), (1, 2)) == 1 and common_sign((1, 2), (-1, -2)) == -1
    assert common_sign((1, 2), (1, -2)) == 0 and not factors_equal_up_to_sign((1, 2), (-1, 2))


def test_cayley_dual_reproduces_48_49_and_float_agrees():
    x = rotation4d_from_homogeneous(M46)
    lq, rq = cayley_factor(x)
    assert truncate(left_isoclinic(lq) * right_isoclinic(rq)) == x
    xf = np.array(x.subs(eps, 0), dtype=float)
    lf, rf = cayley_factor(xf)
    assert np.allclose(lf, [float(sp.sympify(v).subs(eps, 0)) for v in lq])
    assert np.allclose(rf, [float(sp.sympify(v).subs(eps, 0)) for v in rq])


def test_float_factorization_round_trip():
    rng = np.random.default_rng(0)
    for _ in range(20):
        lq = rng.normal(size=4)
        rq = rng.normal(size=4)
        lq /= np.linalg.norm(lq)
        rq /= np.linalg.norm(rq)
        s = np.array(left_isoclinic(lq) * right_isoclinic(rq), dtype=float)
        gl, gr = cayley_factor(s)
        assert np.allclose(np.array(left_isoclinic(gl) * right_isoclinic(gr), dtype=float), s, atol=1e-12)
        assert sign_distance(np.concatenate([gl, gr]), np.concatenate([lq, rq])) < 1e-12  # one sign for both


def test_w_matrix_is_derived_and_linear():
    w = cayley_w_matrix()
    assert w[0, 0] == sum(sp.Symbol(f"s_{k}{k}", real=True) for k in range(1, 5))
    assert np.allclose(cayley_w(np.eye(4)), 4 * np.outer([1, 0, 0, 0], [1, 0, 0, 0]))


@pytest.mark.parametrize(
    "bad,exc,match",
    [
        (sp.eye(3), ValueError, "4x4"),
        (np.eye(5), ValueError, "4x4"),
        (sp.diag(1, 1, 1, -1), ValueError, "determinant is -1"),
        (np.diag([1.0, 1.0, 1.0, -1.0]), ValueError, "determinant is -1"),
        (2 * sp.eye(4), ValueError, "not orthogonal"),
        (np.full((4, 4), np.nan), ValueError, "NaN or infinite"),
        (np.eye(4) * 1.001, ValueError, "not orthogonal"),
        (sp.Matrix(4, 4, lambda i, j: sp.Symbol(f"x{i}{j}") if i == j else 0), ValueError, "cannot decide"),
        (np.array([["a"] * 4] * 4), TypeError, "expected a sympy Matrix or a numeric array"),
        (sp.Matrix([[1, eps**2, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), ValueError, r"eps\*\*2"),
    ],
)
def test_cayley_refuses_bad_input(bad, exc, match):
    with pytest.raises(exc, match=match):
        cayley_factor(bad)


def test_bad_pivots_are_refused():
    with pytest.raises(ValueError, match="pivot must be"):
        cayley_factor(sp.eye(4), (0, 1))
    with pytest.raises(ValueError, match="pivot must be"):
        cayley_factor(sp.eye(4), "middle")
    with pytest.raises(ValueError, match="float input"):
        cayley_factor(sp.eye(4), "largest")
    check_rotation4d(sp.eye(4))  # no exception


# ----------------------------------------------------------------------------- motions and F


def test_f_homomorphism_and_inverse_on_exact_motions():
    m1 = translation((1, 2, 3)) * homogeneous_from_unit_quaternion((R(1, 2),) * 4)
    m2 = translation((-2, 0, 5)) * homogeneous_from_unit_quaternion((R(2, 7), R(3, 7), R(6, 7), 0))
    assert rotation4d_from_homogeneous(m1 * m2) == truncate(
        rotation4d_from_homogeneous(m1) * rotation4d_from_homogeneous(m2)
    )
    assert homogeneous_from_rotation4d(rotation4d_from_homogeneous(m1)) == m1
    inv = rotation4d_from_homogeneous(m1.inv())
    assert truncate(inv * rotation4d_from_homogeneous(m1)) == sp.eye(4)


def test_half_angle_and_axis_angle():
    t, phi = sp.symbols("t phi", real=True)
    assert prove_equal(half_angle(rotation_x(phi), phi, t)[1, 1], (1 - t**2) / (1 + t**2), "cancel").holds
    assert rotation_about_axis((0, 1, 0), phi) == rotation_y(phi)


@pytest.mark.parametrize(
    "bad,match",
    [
        (sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]), "last row"),
        (homogeneous(sp.diag(1, 1, -1)), "not a rotation"),
        (homogeneous(2 * sp.eye(3)), "not a rotation"),
        (sp.eye(3), "4x4"),
        (rotation4d_from_homogeneous(M46), "no eps entries"),
    ],
)
def test_f_refuses_non_rigid_matrices(bad, match):
    with pytest.raises(ValueError, match=match):
        rotation4d_from_homogeneous(bad)


def test_f_inverse_refuses_matrices_outside_the_image():
    x = rotation4d_from_homogeneous(M46)
    bad = sp.Matrix(x)
    bad[3, 0] += eps
    with pytest.raises(ValueError, match="not in the image of F"):
        homogeneous_from_rotation4d(bad)
    with pytest.raises(TypeError):
        homogeneous_from_rotation4d(np.eye(4))
    with pytest.raises(TypeError):
        rotation4d_from_homogeneous(np.eye(4))
