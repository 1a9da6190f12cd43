"""Tests of derivations.numeric: the generated batch kernels against the exact core and against pytransform3d.

(a) tie: on exact rational input the generated numeric functions equal the exact symbolic results;
(b) the paper's example (46) -> (49);
(c) 10^4 random transforms against pytransform3d (and scipy for the rotation part);
(d) round trips;
(e) drift policy and input validation.
No timed tests: timings live in benchmarks/.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from derivations import numeric as nm
from derivations.core.algebra import left_isoclinic, right_isoclinic
from derivations.core.cayley import cayley_factor, cayley_w
from derivations.core.cayley_steps import DEFAULT_TOL, sign_distance
from derivations.core.dual import DualMatrix, eps, split_dual, truncate
from derivations.core.motions import homogeneous, homogeneous_from_unit_quaternion, rotation4d_from_homogeneous
from derivations.numeric import (
    _backend,
    cayley_factors_from_rotation4d,
    dual_quaternion_from_homogeneous,
    dual_quaternion_normalize,
    homogeneous_from_dual_quaternion,
    random_transforms,  # noqa: F401
    screw_parameters_from_dual_quaternion,
)
from derivations.numeric.codegen import M_SYMS

pt = pytest.importorskip("pytransform3d.transformations")
ptr = pytest.importorskip("pytransform3d.trajectories")
Rotation = pytest.importorskip("scipy.spatial.transform").Rotation

BACKENDS = ["numpy"] + (["numba"] if _backend._numba_available() else [])


@pytest.fixture(autouse=True, params=BACKENDS)
def backend(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """Every test runs with each backend of the T -> dq pass: the numba kernel and the numpy block code."""
    monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", request.param)
    return request.param


#: Integer quaternions (a, b, c, d): the rotation of (a, b, c, d)/|.| has rational entries.
INTEGER_QUATERNIONS = [
    (1, 0, 0, 0),
    (0, 1, 0, 0),
    (0, 0, 0, 1),
    (1, 1, 1, 1),
    (1, 2, 3, 4),
    (3, -1, 2, 5),
    (-2, 1, 0, 3),
    (0, 1, -1, 0),
    (1, -3, 1, 1),
    (5, 0, -2, 1),
]
#: Pythagorean quadruples / their square root: rational unit quaternions.
RATIONAL_UNIT = [(1, 0, 0, 0), (1, 2, 2, 4), (2, 3, 6, 0), (1, 4, 8, 0), (2, 4, 5, 6), (1, 1, 1, 1), (0, 0, 3, 4)]
NORMS = {(1, 0, 0, 0): 1, (1, 2, 2, 4): 5, (2, 3, 6, 0): 7, (1, 4, 8, 0): 9, (2, 4, 5, 6): 9, (1, 1, 1, 1): 2}
NORMS[(0, 0, 3, 4)] = 5
TRANSLATIONS = [(0, 0, 0), (sp.Rational(1, 3), -2, sp.Rational(7, 5)), (4, -3, 7), (-1, sp.Rational(1, 2), 0)]

PAPER_M = np.array([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]], dtype=float)  # (46)
PAPER_R = np.array([0.5, 0.5, 0.5, 0.5, -2.0, -1.5, 0.0, 3.5])  # (49): 1/2 - 2 eps, 1/2 - 3/2 eps, 1/2, 1/2 + 7/2 eps


def exact_transform(p: tuple[int, ...], t: tuple[object, ...]) -> sp.ImmutableMatrix:
    n = sp.sqrt(sum(x * x for x in p))
    rot = homogeneous_from_unit_quaternion([sp.Integer(x) / n for x in p])[:3, :3]
    return homogeneous(rot, t)


def dual_to_float(coeffs: tuple[sp.Expr, ...]) -> np.ndarray:
    parts = [split_dual(x) for x in coeffs]
    return np.array([float(a) for a, _ in parts] + [float(b) for _, b in parts])


def equal_up_to_sign(a: np.ndarray, b: np.ndarray, tol: float) -> np.ndarray:
    """Per element (last axis) a == b or a == -b within tol."""
    return sign_distance(a, b) <= tol


# --------------------------------------------------------------------------- (a) tie to the exact core


@pytest.mark.parametrize("p", INTEGER_QUATERNIONS)
@pytest.mark.parametrize("t", TRANSLATIONS[:3])
def test_dual_quaternion_equals_exact_cayley_factor(p: tuple[int, ...], t: tuple[object, ...]) -> None:
    m = exact_transform(p, t)
    x = rotation4d_from_homogeneous(m)  # exact F(M), (33)
    num = dual_quaternion_from_homogeneous(m)  # sympy matrix of rationals accepted
    # the exact factorization with its own (appendix) pivot: equal up to the common sign
    _, r = cayley_factor(x)
    assert equal_up_to_sign(num, dual_to_float(r), 1e-12)
    # with the numeric pivot row (the largest |q_i|, positive), the signs agree too
    i = int(np.argmax(np.abs(num[:4])))
    _, r = cayley_factor(x, pivot=(i + 1, i + 1))
    np.testing.assert_allclose(num, dual_to_float(r), rtol=0, atol=1e-12)


@pytest.mark.parametrize("lq", RATIONAL_UNIT)
@pytest.mark.parametrize("rq", RATIONAL_UNIT[1:5])
def test_cayley_factors_from_rotation4d_equals_exact(lq: tuple[int, ...], rq: tuple[int, ...]) -> None:
    lv = [sp.Rational(x, NORMS[lq]) for x in lq]
    rv = [sp.Rational(x, NORMS[rq]) for x in rq]
    s = left_isoclinic(lv) * right_isoclinic(rv)  # an exact 4D rotation, (60)
    l_num, r_num = cayley_factors_from_rotation4d(s)
    l_ex, r_ex = cayley_factor(s)
    both_num = np.concatenate([l_num, r_num])
    both_ex = np.array([float(v) for v in (*l_ex, *r_ex)])
    assert equal_up_to_sign(both_num, both_ex, 1e-12)
    i = int(np.argmax(np.abs(l_num)))  # pivot row: largest |l_{i-1}| (row norms of (61) are |l_{i-1}|)
    j = int(np.argmax(np.abs(r_num)))
    l_ex, r_ex = cayley_factor(s, pivot=(i + 1, j + 1))
    np.testing.assert_allclose(l_num, [float(v) for v in l_ex], atol=1e-12)
    np.testing.assert_allclose(r_num, [float(v) for v in r_ex], atol=1e-12)
    assert l_num[i] > 0


def test_cayley_factors_from_rotation4d_matches_float_core_and_rebuilds() -> None:
    """Same pivots and signs as cayley.cayley_factor on floats (pivot 'largest'); S = R^L(l) R^R(r)."""
    rng = np.random.default_rng(5)
    q = rng.normal(size=(200, 2, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    ls = np.array([np.array(left_isoclinic(v[0]), dtype=float) for v in q])
    rs = np.array([np.array(right_isoclinic(v[1]), dtype=float) for v in q])
    s = ls @ rs
    l_num, r_num = cayley_factors_from_rotation4d(s)
    for k in range(0, 200, 7):
        l_core, r_core = cayley_factor(s[k])
        np.testing.assert_allclose(l_num[k], l_core, atol=1e-13)
        np.testing.assert_allclose(r_num[k], r_core, atol=1e-13)
    rebuilt = np.array(
        [
            np.array(left_isoclinic(a), dtype=float) @ np.array(right_isoclinic(b), dtype=float)
            for a, b in zip(l_num, r_num)
        ]
    )
    np.testing.assert_allclose(rebuilt, s, atol=1e-13)


@pytest.mark.parametrize("qq", RATIONAL_UNIT)
@pytest.mark.parametrize("t", TRANSLATIONS)
def test_homogeneous_from_dual_quaternion_equals_exact_product(qq: tuple[int, ...], t: tuple[object, ...]) -> None:
    """The back map against F^{-1}(R^L(l) R^R(r)), l = (q, -q_eps), r = (q, q_eps), computed exactly."""
    q = [sp.Rational(x, NORMS[qq]) for x in qq]
    from derivations.core.algebra import quaternion_product

    qd = [x / 2 for x in quaternion_product((0, *t), q)]  # q_eps = t q / 2: rational
    lq = [a - eps * b for a, b in zip(q, qd)]
    rq = [a + eps * b for a, b in zip(q, qd)]
    x = DualMatrix.from_matrix(truncate(left_isoclinic(lq) * right_isoclinic(rq)))
    exact = np.array(homogeneous(x.real[:3, :3], list(x.dual[:3, 3])), dtype=float)
    num = homogeneous_from_dual_quaternion(np.array([float(v) for v in (*q, *qd)]))
    np.testing.assert_allclose(num, exact, atol=1e-12)
    np.testing.assert_allclose(exact[:3, 3], [float(v) for v in t], atol=1e-12)  # and it is T(t) R


def test_generated_program_equals_symbolic_expressions_on_rationals() -> None:
    """The generated code for W(F(M)) against sympy's exact evaluation of the same expressions."""
    rng = np.random.default_rng(11)
    vals = [[sp.Rational(int(rng.integers(-50, 50)), int(rng.integers(1, 20))) for _ in range(16)] for _ in range(5)]
    m = sp.Matrix(4, 4, M_SYMS)
    w = cayley_w(DualMatrix.from_matrix(rotation4d_from_homogeneous(m, check=False)))
    exprs = [*w.real, *w.dual]
    prog = _backend._dq_program()
    a = np.array(vals, dtype=float).T.copy()
    got = prog.fn(a, prog.buffer(a.shape[1]))
    for col, v in enumerate(vals):
        sub = dict(zip(M_SYMS, v))
        want = np.array([float(e.xreplace(sub)) for e in exprs])
        np.testing.assert_allclose(got[:, col], want, rtol=1e-15, atol=1e-12)


def test_pivot_from_diagonal_is_row_of_largest_norm() -> None:
    """For F(M) the real part of (61) is 4 q q^T, so the diagonal picks the row of largest norm."""
    t = random_transforms(2000, seed=3)
    prog = _backend._dq_program()
    a = np.ascontiguousarray(t.reshape(-1, 16).T)
    p0 = prog.fn(a, prog.buffer(a.shape[1]))[:16].reshape(4, 4, -1)
    norms = np.sqrt((p0**2).sum(axis=1))
    diag = np.stack([p0[i, i] for i in range(4)])
    np.testing.assert_allclose(norms**2, 4 * diag, atol=1e-12)
    ok = np.argmax(norms, axis=0) == np.argmax(diag, axis=0)
    near_tie = np.sort(diag, axis=0)[-1] - np.sort(diag, axis=0)[-2] < 1e-12
    assert np.all(ok | near_tie)


# --------------------------------------------------------------------------- (b) the paper's example


def test_paper_example_46_to_49() -> None:
    dq = dual_quaternion_from_homogeneous(PAPER_M)
    np.testing.assert_allclose(dq, PAPER_R, rtol=0, atol=1e-15)
    # (48): the left factor is (q, -q_eps): 1/2 + 2 eps, 1/2 + 3/2 eps, 1/2, 1/2 - 7/2 eps
    lq = [sp.Float(a) - eps * sp.Float(b) for a, b in zip(dq[:4], dq[4:])]
    rq = [sp.Float(a) + eps * sp.Float(b) for a, b in zip(dq[:4], dq[4:])]
    x = truncate(left_isoclinic(lq) * right_isoclinic(rq))
    want = rotation4d_from_homogeneous(sp.Matrix(PAPER_M.astype(int)))  # (47)
    assert all(abs(complex(e)) < 1e-15 for e in sp.expand(x - want))
    np.testing.assert_allclose(homogeneous_from_dual_quaternion(PAPER_R), PAPER_M, atol=1e-15)


def test_paper_screw_parameters_56_59() -> None:
    p = screw_parameters_from_dual_quaternion(PAPER_R)
    assert p.theta == pytest.approx(2 * np.pi / 3, abs=1e-15)  # from (56)
    assert p.d == pytest.approx(8 / np.sqrt(3), abs=1e-14)
    np.testing.assert_allclose(p.s_axis, np.ones(3) / np.sqrt(3), atol=1e-15)
    # the moment m = (q p) x n is orthogonal to n, and a point of the axis is mapped onto the axis by M
    assert abs(np.dot(p.moment, p.s_axis)) < 1e-14
    # the moment derived in Section VII's claims (the printed one is an erratum): (-13, -4, 17) / (3 sqrt(3))
    np.testing.assert_allclose(p.moment, np.array([-13.0, -4.0, 17.0]) / (3 * np.sqrt(3)), atol=1e-14)
    c = p.q
    moved = PAPER_M[:3, :3] @ c + PAPER_M[:3, 3]
    np.testing.assert_allclose(np.cross(moved - c, p.s_axis), 0, atol=1e-13)
    np.testing.assert_allclose(moved - c, p.d * p.s_axis, atol=1e-13)  # a screw: translation d along n


# --------------------------------------------------------------------------- (c) against pytransform3d / scipy


def test_against_pytransform3d_10k() -> None:
    t = random_transforms(10_000, seed=2024)
    ours = dual_quaternion_from_homogeneous(t)
    ref = ptr.dual_quaternions_from_transforms(t)
    assert equal_up_to_sign(ours, ref, 1e-12).all()
    np.testing.assert_allclose(np.abs(ours).max(axis=1), np.abs(ours).max(axis=1))  # sanity
    # our sign convention: the largest |q_k| is positive
    q = ours[:, :4]
    assert (np.take_along_axis(q, np.argmax(np.abs(q), axis=1)[:, None], axis=1) > 0).all()
    # rotation part against scipy (scalar last)
    qs = Rotation.from_matrix(t[:, :3, :3]).as_quat()[:, [3, 0, 1, 2]]
    assert equal_up_to_sign(q, qs, 1e-12).all()
    # back again with pytransform3d
    np.testing.assert_allclose(ptr.transforms_from_dual_quaternions(ours), t, atol=1e-12)


def test_screw_parameters_against_pytransform3d_10k() -> None:
    t = random_transforms(10_000, seed=7)
    dq = dual_quaternion_from_homogeneous(t)
    ours = screw_parameters_from_dual_quaternion(dq)
    q_ref, s_ref, h_ref, theta_ref = ptr.screw_parameters_from_dual_quaternions(dq)
    np.testing.assert_allclose(ours.theta, theta_ref, atol=1e-12)
    np.testing.assert_allclose(ours.s_axis, s_ref, atol=1e-10)
    np.testing.assert_allclose(ours.h, h_ref, rtol=1e-9, atol=1e-9)
    scale = 1 + np.abs(q_ref).max(axis=1, keepdims=True)  # the point is ill-conditioned for small theta
    np.testing.assert_allclose(ours.q / scale, q_ref / scale, atol=1e-10)
    # and pytransform3d rebuilds the same dual quaternion from our parameters
    back = ptr.dual_quaternions_from_screw_parameters(ours.q, ours.s_axis, ours.h, ours.theta)
    assert equal_up_to_sign(back, dq, 1e-9).all()


def test_screw_parameters_pure_translation_convention() -> None:
    t = np.eye(4)
    t[:3, 3] = (0.0, 3.0, 4.0)
    dq = dual_quaternion_from_homogeneous(t)
    ours = screw_parameters_from_dual_quaternion(dq)
    ref = pt.screw_parameters_from_dual_quaternion(dq)
    np.testing.assert_allclose(ours.q, ref[0])
    np.testing.assert_allclose(ours.s_axis, ref[1])
    assert ours.h == ref[2] == np.inf and ours.theta == pytest.approx(ref[3]) and ours.d == pytest.approx(5.0)
    ident = screw_parameters_from_dual_quaternion(dual_quaternion_from_homogeneous(np.eye(4)))
    np.testing.assert_allclose(ident.s_axis, [1, 0, 0])
    assert ident.theta == 0


# --------------------------------------------------------------------------- (d) round trips and shapes


def test_round_trips_and_shapes() -> None:
    t = random_transforms(1000, seed=1).reshape(10, 100, 4, 4)
    dq = dual_quaternion_from_homogeneous(t)
    assert dq.shape == (10, 100, 8)
    back = homogeneous_from_dual_quaternion(dq)
    assert back.shape == (10, 100, 4, 4)
    np.testing.assert_allclose(back, t, atol=1e-13)
    np.testing.assert_allclose(dual_quaternion_from_homogeneous(back), dq, atol=1e-13)
    assert dual_quaternion_from_homogeneous(t[0, 0]).shape == (8,)
    assert dual_quaternion_from_homogeneous(np.zeros((0, 4, 4))).shape == (0, 8)
    assert homogeneous_from_dual_quaternion(np.zeros((0, 8))).shape == (0, 4, 4)
    l, r = cayley_factors_from_rotation4d(np.eye(4)[None].repeat(3, axis=0).reshape(3, 1, 4, 4))
    assert l.shape == r.shape == (3, 1, 4)
    # integer input and lists
    np.testing.assert_allclose(dual_quaternion_from_homogeneous(PAPER_M.astype(int).tolist()), PAPER_R)
    # blocks: more elements than one block, and a partial last block
    many = random_transforms(2 * _backend._BLOCK + 3, seed=9)
    np.testing.assert_allclose(
        homogeneous_from_dual_quaternion(dual_quaternion_from_homogeneous(many)), many, atol=1e-13
    )


def test_dual_quaternion_normalize() -> None:
    dq = dual_quaternion_from_homogeneous(random_transforms(50, seed=4))
    scaled = dq * np.linspace(0.5, 3, 50)[:, None]
    scaled[:, 4:] += 0.1 * scaled[:, :4]  # breaks q . q_eps = 0
    n = dual_quaternion_normalize(scaled)
    np.testing.assert_allclose(np.einsum("nk,nk->n", n[:, :4], n[:, :4]), 1, atol=1e-15)
    np.testing.assert_allclose(np.einsum("nk,nk->n", n[:, :4], n[:, 4:]), 0, atol=1e-14)
    np.testing.assert_allclose(n[:, :4], dq[:, :4], atol=1e-15)
    with pytest.raises(ValueError, match="zero real part"):
        dual_quaternion_normalize(np.zeros(8))


# --------------------------------------------------------------------------- (e) drift policy and validation


def test_drift_raise_names_worst_element() -> None:
    t = random_transforms(5, seed=0)
    t[1, 0, 0] += 1e-6
    t[3, 1, 2] += 2e-3
    with pytest.raises(
        ValueError, match=r"max \|R\^T R - I\| = 0\.00\d+ at batch index \(3,\) exceeds tol = 1e-09 \(2 element\(s\)"
    ):
        dual_quaternion_from_homogeneous(t)
    # within tol: accepted as given (and the result is a unit dual quaternion)
    t2 = random_transforms(5, seed=0)
    t2[2, 0, 1] += 1e-12
    dq = dual_quaternion_from_homogeneous(t2)
    np.testing.assert_allclose(np.linalg.norm(dq[:, :4], axis=1), 1, atol=1e-15)
    # a looser tol accepts the drifted batch
    dual_quaternion_from_homogeneous(t, tol=1e-2)


def test_drift_project_uses_nearest_rotation() -> None:
    t = random_transforms(6, seed=8)
    drifted = t.copy()
    drifted[:, :3, :3] *= 1 + np.linspace(0, 1e-3, 6)[:, None, None]  # scaled: nearest rotation is the original
    drifted[4, :3, :3] += 1e-3 * np.arange(9).reshape(3, 3)
    dq = dual_quaternion_from_homogeneous(drifted, on_drift="project")
    np.testing.assert_allclose(dq[[0, 1, 2, 3, 5]], dual_quaternion_from_homogeneous(t[[0, 1, 2, 3, 5]]), atol=1e-13)
    u, _, vt = np.linalg.svd(drifted[4, :3, :3])
    want = t[4].copy()
    want[:3, :3] = u @ vt
    np.testing.assert_allclose(dq[4], dual_quaternion_from_homogeneous(want), atol=1e-13)
    np.testing.assert_allclose(np.linalg.norm(dq[:, :4], axis=1), 1, atol=1e-15)


def test_one_default_tolerance_for_float_input() -> None:
    """cayley_factor, check_rotation4d and every numeric function take the same default tol."""
    import inspect

    from derivations.core.cayley import check_rotation4d

    fns = [cayley_factor, check_rotation4d, cayley_factors_from_rotation4d, screw_parameters_from_dual_quaternion]
    assert {inspect.signature(f).parameters["tol"].default for f in fns} == {DEFAULT_TOL}
    fns = [dual_quaternion_from_homogeneous, homogeneous_from_dual_quaternion]  # None: the dtype's default
    assert nm.DEFAULT_TOL is DEFAULT_TOL
    fns += [nm.dual_quaternion_apply, nm.dual_quaternion_log, nm.pq_from_dual_quaternion]
    assert {inspect.signature(f).parameters["tol"].default for f in fns} == {None}
    from derivations.numeric.gufuncs import default_tol

    assert default_tol(np.float64) == DEFAULT_TOL


def test_cayley_factors_from_rotation4d_drift_and_reflection() -> None:
    s = np.eye(4)[None].repeat(3, axis=0)
    s[2] *= 1.001
    with pytest.raises(ValueError, match=r"max \|S\^T S - I\| = 0\.002 at batch index \(2,\)"):
        cayley_factors_from_rotation4d(s)
    l, r = cayley_factors_from_rotation4d(s, on_drift="project")
    np.testing.assert_allclose(l, [[1, 0, 0, 0]] * 3, atol=1e-15)
    np.testing.assert_allclose(r, [[1, 0, 0, 0]] * 3, atol=1e-15)
    with pytest.raises(ValueError, match=r"det S = -1 at batch index \(\): a reflection"):
        cayley_factors_from_rotation4d(np.diag([1.0, 1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match="reflection"):
        cayley_factors_from_rotation4d(np.diag([1.0, 1.0, 1.0, -1.0]), on_drift="project")


def test_dual_quaternion_input_drift() -> None:
    dq = PAPER_R.copy()
    dq[0] += 1e-4  # | |q|^2 - 1 | = 1e-4; |q . q_eps| = 2e-4 relative to max(1, max|q_eps,k|) = 3.5: 5.7e-5
    with pytest.raises(ValueError, match=r"not a unit dual quaternion: .* = 0\.0001 at batch index \(\)"):
        homogeneous_from_dual_quaternion(dq)
    with pytest.raises(ValueError, match="not a unit dual quaternion"):
        screw_parameters_from_dual_quaternion(dq)
    m = homogeneous_from_dual_quaternion(dq, on_drift="project")
    r = m[:3, :3]
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-15)


@pytest.mark.parametrize(
    ("bad", "error", "match"),
    [
        (np.eye(3), ValueError, r"expected shape \(\.\.\., 4, 4\); got \(3, 3\)"),
        (np.zeros((2, 4, 3)), ValueError, r"expected shape \(\.\.\., 4, 4\)"),
        (np.zeros(16), ValueError, r"expected shape"),
        ("eye", TypeError, "expected a numeric array"),
        (np.eye(4, dtype=complex), TypeError, "real numeric array"),
        (np.eye(4, dtype=bool), TypeError, "real numeric array"),
        (sp.Matrix(4, 4, M_SYMS), TypeError, "entries must be real numbers"),
        ([[1, 0], [0, 1, 2]], ValueError, "cannot read as an array"),
    ],
)
def test_bad_input_types_and_shapes(bad: object, error: type[Exception], match: str) -> None:
    with pytest.raises(error, match=match):
        dual_quaternion_from_homogeneous(bad)
    with pytest.raises(error, match=match.replace("4, 4", "4, 4")):
        cayley_factors_from_rotation4d(bad)


def test_bad_values_name_their_index() -> None:
    t = random_transforms(_backend._BLOCK + 10, seed=6)
    for entry, value in (((0, 1), np.nan), ((1, 3), np.inf), ((3, 3), -np.inf)):
        bad = t.copy()
        bad[(_backend._BLOCK + 4, *entry)] = value
        with pytest.raises(ValueError, match=rf"NaN or infinite entries at batch index \({_backend._BLOCK + 4},\)"):
            dual_quaternion_from_homogeneous(bad)
    bad = t.copy()
    bad[7, 3, 2] = 0.5
    with pytest.raises(
        ValueError, match=r"last row .* must be \(0, 0, 0, 1\); at batch index \(7,\) it is \(0\.0, 0\.0, 0\.5, 1\.0\)"
    ):
        dual_quaternion_from_homogeneous(bad)
    bad = t.copy()
    bad[9, :3, :3] = -bad[9, :3, :3]  # det -1: a reflection
    for policy in ("raise", "project"):
        with pytest.raises(ValueError, match=r"det R = -1 at batch index \(9,\): a reflection"):
            dual_quaternion_from_homogeneous(bad, on_drift=policy)
    bad = t.copy()
    bad[2, :3, :3] = 0.0
    with pytest.raises(ValueError, match=r"det R = 0 at batch index \(2,\)"):
        dual_quaternion_from_homogeneous(bad, on_drift="project")
    with pytest.raises(ValueError, match=r"overflow"):
        huge = t[:2].copy()
        huge[0, :3, :3] *= 1e300
        dual_quaternion_from_homogeneous(huge)
    with pytest.raises(ValueError, match="NaN or infinite"):
        homogeneous_from_dual_quaternion([np.nan, 0, 0, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError, match="NaN or infinite"):
        cayley_factors_from_rotation4d(np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match=r"expected shape \(\.\.\., 8\)"):
        homogeneous_from_dual_quaternion(np.zeros(7))


@pytest.mark.parametrize(("kwargs", "match"), [({"on_drift": "ignore"}, "on_drift must be"), ({"tol": -1}, "tol")])
def test_bad_policy(kwargs: dict[str, object], match: str) -> None:
    for fn in (dual_quaternion_from_homogeneous, cayley_factors_from_rotation4d):
        with pytest.raises(ValueError, match=match):
            fn(np.eye(4), **kwargs)
    with pytest.raises(ValueError, match=match):
        homogeneous_from_dual_quaternion(PAPER_R, **kwargs)


def test_generated_source_is_inspectable() -> None:
    src = nm.generated_source()
    for name in ("w_of_f", "check_homogeneous", "w_of_s", "check_rotation4d", "homogeneous_of_dq"):
        assert f"def {name}(a, o):" in src
