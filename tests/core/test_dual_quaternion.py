"""The exact DualQuaternion: algebra, action, conversions through F and Cayley, screws (55)-(59), exp/log.

Expected values are either hand-computed (written out below) or independent constructions of the core
(the textbook quaternion matrix of [7], the homogeneous matrix product, F of (33)); identities on symbols are
proved by :func:`derivations.proof.prove_equal`.
"""

from __future__ import annotations

import pytest
import sympy as sp
from sympy.algebras.quaternion import Quaternion

from derivations.core.dual import eps, truncate
from derivations.core.dual_quaternion import DualQuaternion, sclerp
from derivations.core.motions import (
    general_screw,
    homogeneous,
    homogeneous_from_unit_quaternion,
    rotation4d_from_homogeneous,
    rotation_x,
    translation,
)
from derivations.proof import prove_equal

M46 = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])
R49 = DualQuaternion((sp.S.Half,) * 4, (-2, sp.Rational(-3, 2), 0, sp.Rational(7, 2)))  # (49), as printed
HALF_TURN_X = sp.Matrix([[1, 0, 0, 1], [0, -1, 0, 2], [0, 0, -1, 3], [0, 0, 0, 1]])
#: rational rotations from integer quaternions, with translations
MOTIONS = [
    M46,
    HALF_TURN_X,
    sp.eye(4),
    translation((5, -1, 2)),
    homogeneous(homogeneous_from_unit_quaternion([sp.Rational(x, 5) for x in (1, 2, 4, 2)])[:3, :3], (1, 0, -2)),
    homogeneous(homogeneous_from_unit_quaternion([sp.Rational(x, 7) for x in (2, 3, 6, 0)])[:3, :3], (0, 3, 1)),
]

q = sp.symbols("q0:4", real=True)
tv = sp.symbols("t0:3", real=True)
pv = sp.symbols("p0:3", real=True)
UNIT_Q = sum(x**2 for x in q) - 1


def generic() -> DualQuaternion:
    """The generic unit dual quaternion q + eps (0, t) q / 2, |q| = 1 a side constraint."""
    return DualQuaternion.from_pq(tv, q)


def generic_matrix() -> sp.Matrix:
    return homogeneous(homogeneous_from_unit_quaternion(q)[:3, :3], tv)


# ---------------------------------------------------------------- the algebra


def test_paper_example_46_gives_49() -> None:
    assert DualQuaternion.from_homogeneous(M46) == R49
    assert R49.to_homogeneous() == M46
    assert R49.to_rotation4d() == rotation4d_from_homogeneous(M46)  # (47)


@pytest.mark.parametrize("k", range(len(MOTIONS)))
def test_homogeneous_round_trip(k: int) -> None:
    m = MOTIONS[k]
    r = DualQuaternion.from_homogeneous(m)
    assert r.is_unit() is True
    assert r.to_homogeneous() == m
    assert DualQuaternion.from_rotation4d(rotation4d_from_homogeneous(m)) == r


def test_half_turn_is_exact() -> None:
    """sympy's Quaternion.from_rotation_matrix is not used: the half-turn about x is (0, 1, 0, 0) exactly."""
    r = DualQuaternion.from_homogeneous(HALF_TURN_X)
    assert r.equals_up_to_sign(DualQuaternion((0, 1, 0, 0), (-sp.S.Half, 0, sp.Rational(3, 2), -1)))


def test_product_is_composition_of_motions() -> None:
    for a in MOTIONS:
        for b in MOTIONS[:4]:
            ra, rb = DualQuaternion.from_homogeneous(a), DualQuaternion.from_homogeneous(b)
            assert (ra * rb).equals_up_to_sign(DualQuaternion.from_homogeneous(a * b))
            assert (ra * rb).to_homogeneous() == a * b


def test_product_generic_agrees_with_matrices() -> None:
    """to_homogeneous(r1 r2) = M1 M2 for the generic unit r1 and a second generic motion, modulo |q| = 1."""
    q2 = sp.symbols("s0:4", real=True)
    t2 = sp.symbols("u0:3", real=True)
    r1, r2 = generic(), DualQuaternion.from_pq(t2, q2)
    m1, m2 = generic_matrix(), homogeneous(homogeneous_from_unit_quaternion(q2)[:3, :3], t2)
    lhs = (r1 * r2).to_homogeneous(check=False)
    cons = [UNIT_Q, sum(x**2 for x in q2) - 1]
    assert prove_equal(lhs, m1 * m2, "reduce", constraints=cons)


def test_hand_computed_product_and_conjugates() -> None:
    i = DualQuaternion((0, 1, 0, 0))
    j = DualQuaternion((0, 0, 1, 0))
    e = DualQuaternion((0, 0, 0, 0), (1, 0, 0, 0))  # eps
    assert i * j == DualQuaternion((0, 0, 0, 1))
    assert j * i == DualQuaternion((0, 0, 0, -1))
    assert e * e == DualQuaternion((0, 0, 0, 0))
    x = DualQuaternion((1, 2, 3, 4), (5, 6, 7, 8))
    assert x.conjugate() == DualQuaternion((1, -2, -3, -4), (5, -6, -7, -8))
    assert x.dual_conjugate() == DualQuaternion((1, 2, 3, 4), (-5, -6, -7, -8))
    assert x.combined_conjugate() == DualQuaternion((1, -2, -3, -4), (-5, 6, 7, 8))
    # |q|^2 = 30, 2 q . q_eps = 2 (5 + 12 + 21 + 32) = 140
    n2 = x.norm_squared()
    assert (n2.real, n2.dual) == (30, 140)
    n = x.norm()
    assert (n.real, sp.radsimp(n.dual)) == (sp.sqrt(30), sp.radsimp(70 / sp.sqrt(30)))
    assert x * x.inverse() == DualQuaternion.identity()
    assert x.inverse() * x == DualQuaternion.identity()
    assert x.normalized().is_unit() is True


def test_unit_conditions() -> None:
    assert R49.is_unit() is True
    assert DualQuaternion((1, 1, 0, 0)).is_unit() is False
    assert DualQuaternion((1, 0, 0, 0), (1, 0, 0, 0)).is_unit() is False  # q . q_eps = 1
    assert generic().is_unit() is None
    assert generic().is_unit([UNIT_Q]) is True
    th, d = sp.symbols("theta d", real=True)
    assert DualQuaternion.from_screw(th, d, (0, 0, 1), (1, 0, 0)).is_unit() is True


def test_inverse_motion_is_the_quaternion_conjugate() -> None:
    for m in MOTIONS:
        r = DualQuaternion.from_homogeneous(m)
        assert r * r.conjugate() == DualQuaternion.identity()
        assert r.conjugate().to_homogeneous() == m.inv()
        assert r.inverse() == r.conjugate()


def test_equality_and_sign() -> None:
    assert R49 == DualQuaternion((sp.sqrt(4) / 4,) * 4, R49.dual)
    assert R49 != -R49
    assert R49.equals_up_to_sign(-R49)
    assert not R49.equals_up_to_sign(R49.conjugate())
    with pytest.raises(TypeError):
        hash(R49)


# ---------------------------------------------------------------- action on points and lines


def test_apply_point_agrees_with_matrix_generic() -> None:
    moved = generic().apply_point(pv, constraints=[UNIT_Q])
    want = (generic_matrix() * sp.Matrix([*pv, 1]))[:3, :]
    assert prove_equal(list(moved), list(want), "reduce", constraints=[UNIT_Q])


@pytest.mark.parametrize("k", range(len(MOTIONS)))
def test_apply_point_agrees_with_matrix(k: int) -> None:
    m = MOTIONS[k]
    r = DualQuaternion.from_homogeneous(m)
    for p in [(1, 0, 0), (0, 2, -3), (sp.Rational(1, 2), 5, 7)]:
        assert list(r.apply_point(p)) == list((m * sp.Matrix([*p, 1]))[:3, 0])


def test_apply_line_agrees_with_matrix() -> None:
    """The image of the line through points a, b is the line through M a, M b: direction and moment p x l."""

    def plucker(a, b):
        l = [y - x for x, y in zip(a, b)]
        return l, [sp.expand(v) for v in sp.Matrix(a).cross(sp.Matrix(l))]

    for m in MOTIONS:
        r = DualQuaternion.from_homogeneous(m)
        a, b = (1, 2, 3), (-1, 0, 4)
        ma = list((m * sp.Matrix([*a, 1]))[:3, 0])
        mb = list((m * sp.Matrix([*b, 1]))[:3, 0])
        l2, m2 = r.apply_line(*plucker(a, b))
        want_l, want_m = plucker(ma, mb)
        assert [sp.expand(x) for x in l2] == want_l
        assert [sp.expand(x) for x in m2] == want_m


# ---------------------------------------------------------------- screws (55)-(59), exp, log, power, ScLERP


def test_screw_of_49_is_56_to_59() -> None:
    theta, d, n, m = R49.screw()
    assert theta == 2 * sp.pi / 3
    assert sp.radsimp(d - 8 / sp.sqrt(3)) == 0
    assert [sp.radsimp(x - 1 / sp.sqrt(3)) for x in n] == [0, 0, 0]
    assert [sp.radsimp(x - y / (3 * sp.sqrt(3))) for x, y in zip(m, (-13, -4, 17))] == [0, 0, 0]
    assert DualQuaternion.from_screw(theta, d, n, m) == R49


def test_screw_of_the_other_sign() -> None:
    """-r is the same motion: theta^ becomes 2 pi - theta about the axis -n (cos and n^ sin change sign)."""
    theta, d, n, m = (-R49).screw()
    assert theta == 4 * sp.pi / 3
    assert DualQuaternion.from_screw(theta, d, n, m) == -R49
    assert DualQuaternion.from_screw(theta, d, n, m).to_homogeneous() == M46
    minus_t = -DualQuaternion.from_translation((0, 3, 4))
    t_theta, t_d, t_n, t_m = minus_t.screw()
    assert DualQuaternion.from_screw(t_theta, t_d, t_n, t_m) == minus_t
    assert (t_theta, t_d, t_n) == (2 * sp.pi, 5, (0, sp.Rational(3, 5), sp.Rational(4, 5)))


def test_from_screw_is_general_screw_53() -> None:
    """(55) for the axis through q p with direction n equals (53), read through F and Cayley."""
    n = (0, 0, 1)
    p = (1, 0, 0)
    qq, theta, d = 2, sp.pi / 2, 3
    m53 = general_screw(n, p, qq, theta, d)
    moment = list(sp.Matrix([2, 0, 0]).cross(sp.Matrix(n)))  # (q p) x n
    r = DualQuaternion.from_screw(theta, d, n, moment)
    assert r.to_homogeneous() == m53


def test_pure_translation_screw_and_identity() -> None:
    r = DualQuaternion.from_translation((0, 3, 4))
    theta, d, n, m = r.screw()
    assert (theta, d, n, m) == (0, 5, (0, sp.Rational(3, 5), sp.Rational(4, 5)), (0, 0, 0))
    with pytest.raises(ValueError, match="identity has no screw axis"):
        DualQuaternion.identity().screw()


def test_exp_log_exact() -> None:
    for m in MOTIONS:
        r = DualQuaternion.from_homogeneous(m)
        assert DualQuaternion.exp(r.log()).equals_up_to_sign(r)
    # hand values: log(1 + eps t/2) = eps t/2; log of the half-turn about z is (0, 0, 0, pi/2)
    assert DualQuaternion.from_translation((2, 4, 6)).log() == DualQuaternion((0, 0, 0, 0), (0, 1, 2, 3))
    assert DualQuaternion((0, 0, 0, 1)).log() == DualQuaternion((0, 0, 0, sp.pi / 2))
    assert DualQuaternion.identity().log() == DualQuaternion((0, 0, 0, 0))
    assert DualQuaternion.exp((0, 0, 0, 0, 0, 0)) == DualQuaternion.identity()


def test_log_is_half_dual_angle_times_dual_axis() -> None:
    """log r = (theta^/2) n^, (55), with theta^ and n^ from (56)-(59)."""
    theta, d, n, m = R49.screw()
    want = [sp.radsimp(truncate((theta + eps * d) / 2 * (a + eps * b))) for a, b in zip(n, m)]
    got = R49.log()
    assert [sp.radsimp(sp.expand(a + eps * b)) for a, b in zip(got.real[1:], got.dual[1:])] == want


def test_exp_of_symbolic_twist_is_55() -> None:
    th = sp.Symbol("theta", positive=True)
    d = sp.Symbol("d", real=True)
    r = DualQuaternion.exp((0, 0, th / 2, 0, 0, d / 2))  # axis z through the origin
    assert r == DualQuaternion.from_screw(th, d, (0, 0, 1))


def test_power_and_sclerp() -> None:
    assert R49.power(3).equals_up_to_sign(R49 * R49 * R49)
    assert R49.power(3).to_homogeneous() == M46**3
    half = R49.power(sp.Rational(1, 2))
    assert (half * half).equals_up_to_sign(R49)
    a = DualQuaternion.from_homogeneous(HALF_TURN_X)
    assert sclerp(a, R49, 0) == a
    assert sclerp(a, R49, 1).equals_up_to_sign(R49)
    mid = sclerp(a, R49, sp.Rational(1, 2))
    # the midpoint, applied twice as the relative motion, reaches R49: a (a* mid)^2 = R49
    rel = a.conjugate() * mid
    assert (a * rel * rel).equals_up_to_sign(R49)


# ---------------------------------------------------------------- interop, printing, bad input


def test_sympy_quaternion_interop() -> None:
    qa, qb = Quaternion(1, 2, 3, 4), Quaternion(0, 1, -1, 2)
    prod = DualQuaternion.from_quaternion(qa) * DualQuaternion.from_quaternion(qb)
    assert prod.to_quaternions()[0] == qa * qb  # sympy's own Hamilton product
    r = DualQuaternion(Quaternion(0, 1, 0, 0), Quaternion(1, 2, 3, 4))
    assert r.real == (0, 1, 0, 0) and r.dual == (1, 2, 3, 4)
    with pytest.raises(TypeError):
        DualQuaternion.from_quaternion((1, 0, 0, 0))


def test_latex() -> None:
    assert sp.latex(R49) == (
        r"\left(\frac{1}{2} + \frac{1}{2} i + \frac{1}{2} j + \frac{1}{2} k\right) + \varepsilon "
        r"\left(-2 - \frac{3}{2} i + \frac{7}{2} k\right)"
    )


@pytest.mark.parametrize(
    ("call", "exc", "match"),
    [
        (lambda: DualQuaternion((1, 0, 0)), ValueError, "real part must be 4 coefficients"),
        (lambda: DualQuaternion((1, 0, 0, eps)), ValueError, "free of eps"),
        (lambda: DualQuaternion((1, 0, 0, sp.nan)), ValueError, "NaN or infinite"),
        (lambda: DualQuaternion((0, 0, 0, 0)).inverse(), ValueError, "no inverse"),
        (lambda: DualQuaternion((0, 0, 0, 0)).norm(), ValueError, "not provably nonzero"),
        (lambda: DualQuaternion((2, 0, 0, 0)).to_homogeneous(), ValueError, "not a unit"),
        (lambda: DualQuaternion((2, 0, 0, 0)).log(), ValueError, "not a unit"),
        (lambda: DualQuaternion.exp(DualQuaternion((1, 0, 0, 0))), ValueError, "pure dual quaternions"),
        (lambda: DualQuaternion.from_homogeneous(rotation_x(1) + sp.ones(4, 4)), ValueError, "last row"),
        (lambda: DualQuaternion.from_rotation4d(sp.eye(4) * 2), ValueError, "not in the image of F"),
    ],
)
def test_bad_input(call, exc, match) -> None:
    with pytest.raises(exc, match=match):
        call()
