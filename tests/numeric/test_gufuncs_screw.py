"""The fused kernels of the screw parameters (56)-(59), of the screw motion (55) from them and of Cayley's
factorization (60)-(65): tied to the exact results on rational input, the same on every path (numba gufunc,
numba per element, plain Python for one element, the numpy path), float32, out=, other array libraries, dask,
and the refusals worded as before.

Exact references are the exact class and the exact factorization evaluated to 30 digits (never the code under
test); the comparisons between paths are float comparisons of two implementations.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import derivations.numeric as nm
from derivations.core.algebra import left_isoclinic, right_isoclinic
from derivations.core.cayley import cayley_factor
from derivations.core.dual_quaternion import DualQuaternion
from derivations.core.motions import homogeneous, homogeneous_from_unit_quaternion
from derivations.numeric import _backend
from derivations.numeric import dual_quaternion as D
from derivations.numeric import gufuncs as G

BACKENDS = ["numba", "numpy"]


def _n(e: object) -> float:
    return float(sp.N(e, 30))


@pytest.fixture(params=BACKENDS)
def backend(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", request.param)
    return request.param


# ---------------------------------------------------------------- exact rational input

#: Pythagorean quadruples over their norm: rational unit quaternions (a negative scalar part included).
RATIONAL_UNIT = [
    ((1, 2, 2, 4), 5),
    ((2, 3, 6, 0), 7),
    ((1, 4, 8, 0), 9),
    ((2, 4, 5, 6), 9),
    ((1, 1, 1, 1), 2),
    ((0, 0, 3, 4), 5),
    ((-6, 2, 3, 0), 7),
    ((1, 0, 0, 0), 1),
]
TRANSLATIONS = [(sp.Rational(1, 3), -2, sp.Rational(7, 5)), (4, -3, 7), (0, 0, 0)]


def _unit(k: int) -> tuple[sp.Rational, ...]:
    q, n = RATIONAL_UNIT[k]
    return tuple(sp.Rational(x, n) for x in q)


def _exact_motions() -> list[DualQuaternion]:
    out = []
    for k in range(len(RATIONAL_UNIT)):
        for t in TRANSLATIONS:
            rot = homogeneous_from_unit_quaternion(_unit(k))[:3, :3]
            r = DualQuaternion.from_homogeneous(homogeneous(rot, t))
            if r.real[0] < 0 or (k == 6 and t == TRANSLATIONS[1]):
                r = -r  # both signs of the double cover reach the kernel
            out.append(r)
    out.append(-DualQuaternion.from_translation((2, -1, 2)))  # a pure translation with q0 = -1
    return out


def _floats(r: DualQuaternion) -> list[float]:
    return [_n(x) for x in (*r.real, *r.dual)]


def _exact_screw(r: DualQuaternion) -> list[float]:
    """(q, s_axis, h, theta) from DualQuaternion.screw, theta in [0, pi] (the sign with q0 >= 0), and
    pytransform3d's convention for a pure translation."""
    if r.real[0] < 0:
        r = -r
    if all(x == 0 for x in r.real[1:]):
        t = r.translation()
        dist = sp.sqrt(sum(x * x for x in t))
        return [0.0, 0.0, 0.0, *(_n(x / dist) for x in t), np.inf, _n(dist)]
    theta, d, n, m = r.screw()
    q = [n[1] * m[2] - n[2] * m[1], n[2] * m[0] - n[0] * m[2], n[0] * m[1] - n[1] * m[0]]
    return [*(_n(x) for x in q), *(_n(x) for x in n), _n(d / theta), _n(theta)]


def test_screw_parameters_equal_the_exact_class_on_rational_motions(backend: str) -> None:
    motions = _exact_motions()
    dq = np.array([_floats(r) for r in motions])
    want = np.array([_exact_screw(r) for r in motions])
    got = nm.screw_parameters_from_dual_quaternion(dq)
    packed = np.concatenate([got.q, got.s_axis, got.h[:, None], got.theta[:, None]], axis=1)
    assert (np.isinf(packed) == np.isinf(want)).all()
    fin = np.isfinite(want)
    np.testing.assert_allclose(packed[fin], want[fin], rtol=1e-13, atol=1e-13)
    for k in (0, 5, len(motions) - 1):  # one element: plain Python (numpy) or numba per element (numba)
        one = nm.screw_parameters_from_dual_quaternion(dq[k])
        np.testing.assert_allclose(one.q, want[k, :3], atol=1e-13)
        np.testing.assert_allclose(one.s_axis, want[k, 3:6], atol=1e-13)
        assert float(one.theta) == pytest.approx(want[k, 7], abs=1e-13)


def test_paper_screw_parameters_56_59_on_every_path(backend: str) -> None:
    r = DualQuaternion.from_homogeneous(sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]]))
    rf = np.array(_floats(r))
    for x in (rf, np.stack([rf, rf])):
        p = nm.screw_parameters_from_dual_quaternion(x)
        np.testing.assert_allclose(p.theta, 2 * np.pi / 3, atol=1e-15)  # (56)
        np.testing.assert_allclose(p.d, 8 / np.sqrt(3), atol=1e-14)
        np.testing.assert_allclose(
            p.moment, np.broadcast_to([-13.0, -4.0, 17.0], p.q.shape) / (3 * np.sqrt(3)), atol=1e-14
        )


def test_from_screw_parameters_equal_the_exact_class(backend: str) -> None:
    """(55) by DualQuaternion.from_screw at rational theta, d, n, m = q x n, evaluated to 30 digits."""
    n = (sp.Rational(2, 3), sp.Rational(1, 3), sp.Rational(-2, 3))
    cases = [((1, -2, sp.Rational(1, 2)), sp.Rational(3, 4), sp.Rational(5, 2)), ((0, 3, -1), 0, sp.Rational(-7, 3))]
    cases.append(((2, 0, 1), sp.oo, sp.Rational(9, 2)))  # h = inf: a translation by theta along n
    qs, hs, ths, want = [], [], [], []
    for q, h, th in cases:
        m = (q[1] * n[2] - q[2] * n[1], q[2] * n[0] - q[0] * n[2], q[0] * n[1] - q[1] * n[0])
        r = DualQuaternion.from_screw(0, th, n, m) if h == sp.oo else DualQuaternion.from_screw(th, h * th, n, m)
        want.append(_floats(r))
        qs.append([float(x) for x in q])
        hs.append(np.inf if h == sp.oo else float(h))
        ths.append(float(th))
    nf = np.array([float(x) for x in n])
    got = D.dual_quaternion_from_screw_parameters(np.array(qs), nf, np.array(hs), np.array(ths))
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)
    for k in range(3):
        one = D.dual_quaternion_from_screw_parameters(np.array(qs[k]), nf, hs[k], ths[k])
        np.testing.assert_allclose(one, want[k], rtol=0, atol=1e-15)


def _rotations4d() -> tuple[list[sp.Matrix], list[tuple[int, int]]]:
    mats, pairs = [], []
    for a in range(len(RATIONAL_UNIT)):
        for b in (0, 3, 6, 7):
            mats.append(left_isoclinic(_unit(a)) * right_isoclinic(_unit(b)))  # an exact 4D rotation, (60)
            pairs.append((a, b))
    return mats, pairs


def test_cayley_factors_equal_the_exact_factorization(backend: str) -> None:
    """The exact (62)-(65) with the pivot the kernel chose: the row of largest norm, then the largest |r_{j-1}|."""
    mats, _ = _rotations4d()
    S = np.array([np.array(m, dtype=float) for m in mats])
    l_num, r_num = nm.cayley_factors_from_rotation4d(S)
    for k, m in enumerate(mats):
        i = int(np.argmax(np.abs(l_num[k])))  # the row norms of (61) are |l_{i-1}| |r| = |l_{i-1}|
        j = int(np.argmax(np.abs(r_num[k])))
        l_ex, r_ex = cayley_factor(m, pivot=(i + 1, j + 1))
        np.testing.assert_allclose(l_num[k], [_n(x) for x in l_ex], rtol=0, atol=1e-15)
        np.testing.assert_allclose(r_num[k], [_n(x) for x in r_ex], rtol=0, atol=1e-15)
        assert l_num[k, i] > 0  # (63), the positive root
    for k in (0, 9, len(mats) - 1):  # one matrix: plain Python or numba per element
        l1, r1 = nm.cayley_factors_from_rotation4d(S[k])
        np.testing.assert_allclose(np.concatenate([l1, r1]), np.concatenate([l_num[k], r_num[k]]), atol=1e-15)


def test_cayley_factors_pivot_on_ties_is_the_first(backend: str) -> None:
    """l = (1, -1, -1, -1) / 2, r = (1, 1, -1, 1) / 2: every p_ij = l_{i-1} r_{j-1} is +-1/4, exact in floats, so the
    four rows of W tie; the first row is the pivot, l_0 > 0 (the exact factorization with pivot (1, 1)), where
    any other would give (-l, -r).  (Ties between columns change only the rounding.)"""
    half = sp.Rational(1, 2)
    lq, rq = (half, -half, -half, -half), (half, half, -half, half)
    m = left_isoclinic(lq) * right_isoclinic(rq)
    l_ex, r_ex = cayley_factor(m, pivot=(1, 1))
    want = [float(x) for x in (*l_ex, *r_ex)]
    assert want == [0.5, -0.5, -0.5, -0.5, 0.5, 0.5, -0.5, 0.5]
    S = np.array(m, dtype=float)
    for x in (S, np.stack([S, S])):  # one matrix (plain Python, or numba per element) and a batch
        l, r = nm.cayley_factors_from_rotation4d(x)
        np.testing.assert_array_equal(np.concatenate([l, r], axis=-1), np.broadcast_to(want, l.shape[:-1] + (8,)))
    l, r = nm.cayley_factors_from_rotation4d(np.stack([np.eye(4), -np.eye(4)]))
    assert l.tolist() == [[1.0, 0, 0, 0], [1.0, 0, 0, 0]]
    assert r.tolist() == [[1.0, 0, 0, 0], [-1.0, 0, 0, 0]]


# ---------------------------------------------------------------- every path gives the same


def _random_unit(n: int) -> np.ndarray:
    r = nm.dual_quaternion_from_homogeneous(nm.random_transforms(n, seed=11))
    r[::3] *= -1  # both signs
    r[1] = [1, 0, 0, 0, 0, 0.5, -1, 2]  # a pure translation
    r[2] = [1, 0, 0, 0, 0, 0, 0, 0]  # the identity
    r[4, 1:4] = [1e-9, 0, 0]  # a tiny rotation: the closed forms, not the translation branch
    r[4] = nm.dual_quaternion_normalize(r[4])
    return r


def _random_rotations4d(n: int) -> np.ndarray:
    q = np.random.default_rng(5).normal(size=(n, 2, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    ls = np.array([np.array(left_isoclinic(v[0]), dtype=float) for v in q])
    rs = np.array([np.array(right_isoclinic(v[1]), dtype=float) for v in q])
    return ls @ rs


def _args(n: int) -> dict[str, tuple]:
    r = _random_unit(n)
    p = nm.screw_parameters_from_dual_quaternion(r)
    return {
        "screw": (r,),
        "from_screw": (p.q.copy(), p.s_axis.copy(), p.h.copy(), p.theta.copy()),
        "cayley": (_random_rotations4d(n),),
    }


def _call(name: str, args: tuple) -> np.ndarray:
    if name == "screw":
        p = nm.screw_parameters_from_dual_quaternion(*args)
        return np.concatenate([p.q, p.s_axis, np.asarray(p.h)[..., None], np.asarray(p.theta)[..., None]], axis=-1)
    if name == "from_screw":
        return np.asarray(D.dual_quaternion_from_screw_parameters(*args))
    return np.concatenate(nm.cayley_factors_from_rotation4d(*args), axis=-1)


def _same(a: np.ndarray, b: np.ndarray, tol: float = 1e-12) -> None:
    assert (np.isinf(a) == np.isinf(b)).all()
    np.testing.assert_allclose(np.where(np.isinf(a), 0, a), np.where(np.isinf(b), 0, b), rtol=tol, atol=tol)


@pytest.mark.parametrize("name", ["screw", "from_screw", "cayley"])
def test_numba_numpy_and_python_paths_agree(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    args = _args(60)[name]
    monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", "numba")
    fast = _call(name, args)
    assert G.loaded(name)
    monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", "numpy")
    slow = _call(name, args)
    _same(fast, slow)
    for k in (0, 1, 2, 4, 59):  # one element, plain Python (the numpy setting) and numba per element
        one = tuple(a[k] if np.ndim(a) else a for a in args)
        one = tuple(float(a) if np.ndim(a) == 0 else a for a in one)
        _same(_call(name, one), fast[k])
        monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", "numba")
        _same(_call(name, one), fast[k])
        monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", "numpy")


def test_the_rule_for_loading_numba(monkeypatch: pytest.MonkeyPatch) -> None:
    """A small batch in a fresh process runs the numpy path; once the numpy path has done NUMBA_BREAK_EVEN
    elements (the ski-rental rule of derivations.numeric.backend) the kernel's gufunc is loaded."""
    if not _backend._numba_available():  # pragma: no cover - numba is a test dependency
        pytest.fail("numba is not installed")
    r, S = _random_unit(100), _random_rotations4d(100)
    monkeypatch.delenv("DERIVATIONS_NUMERIC_BACKEND", raising=False)
    monkeypatch.setattr(G, "_LOADED", set())
    monkeypatch.setattr(G, "_numpy_elements", 0)
    nm.screw_parameters_from_dual_quaternion(r)
    nm.cayley_factors_from_rotation4d(S)
    assert not G.loaded("screw") and not G.loaded("cayley")
    assert G._numpy_elements == 200
    monkeypatch.setattr(G, "_numpy_elements", nm.NUMBA_BREAK_EVEN - 50)
    nm.screw_parameters_from_dual_quaternion(r)
    nm.cayley_factors_from_rotation4d(S)
    assert G.loaded("screw") and G.loaded("cayley")


def test_against_pytransform3d() -> None:
    ptr = pytest.importorskip("pytransform3d.trajectories")
    r = nm.dual_quaternion_from_homogeneous(nm.random_transforms(2000, seed=8))
    ours = nm.screw_parameters_from_dual_quaternion(r)
    q, s, h, theta = ptr.screw_parameters_from_dual_quaternions(r)
    np.testing.assert_allclose(ours.theta, theta, atol=1e-12)
    np.testing.assert_allclose(ours.s_axis, s, atol=1e-10)
    back = D.dual_quaternion_from_screw_parameters(ours.q, ours.s_axis, ours.h, ours.theta)
    ref = ptr.dual_quaternions_from_screw_parameters(ours.q, ours.s_axis, ours.h, ours.theta)
    np.testing.assert_allclose(back, ref, atol=1e-10)
    assert (np.minimum(np.abs(back - r).max(axis=1), np.abs(back + r).max(axis=1)) < 1e-9).all()


def test_broadcasting_of_screw_parameters() -> None:
    q = np.zeros((5, 1, 3))
    out = D.dual_quaternion_from_screw_parameters(q, [0, 0, 1.0], np.linspace(0, 1, 4), 0.5)
    assert out.shape == (5, 4, 8)
    np.testing.assert_allclose(out[0, 2], D.dual_quaternion_from_screw_parameters([0, 0, 0], [0, 0, 1.0], 2 / 3, 0.5))


# ---------------------------------------------------------------- dtypes and out=


def test_float32_in_float32_out(backend: str) -> None:
    r = _random_unit(20).astype(np.float32)
    p = nm.screw_parameters_from_dual_quaternion(r, tol=1e-5)
    assert p.q.dtype == p.h.dtype == np.float32
    back = D.dual_quaternion_from_screw_parameters(p.q, p.s_axis, p.h, p.theta)
    assert back.dtype == np.float32
    assert D.dual_quaternion_from_screw_parameters(p.q, p.s_axis, np.inf, 0.5).dtype == np.float32  # weak floats
    S = _random_rotations4d(10).astype(np.float32)
    l, rr = nm.cayley_factors_from_rotation4d(S, tol=1e-5)
    assert l.dtype == rr.dtype == np.float32
    l64, r64 = nm.cayley_factors_from_rotation4d(S.astype(np.float64), tol=1e-5)
    np.testing.assert_allclose(l, l64, atol=1e-5)
    with pytest.raises(ValueError, match="not a unit dual quaternion"):
        nm.screw_parameters_from_dual_quaternion(_random_unit(20)[3:].astype(np.float32))  # the default 1e-9


def test_out_argument(backend: str) -> None:
    r = _random_unit(12)
    out = np.empty((12, 8))
    p = nm.screw_parameters_from_dual_quaternion(r, out=out)
    assert np.shares_memory(p.q, out) and np.shares_memory(p.theta, out)
    _same(out, _call("screw", (r,)))
    o2 = np.empty((12, 8))
    assert D.dual_quaternion_from_screw_parameters(p.q, p.s_axis, p.h, p.theta, out=o2) is o2
    S = _random_rotations4d(12)
    o3 = np.empty((12, 8))
    l, rr = nm.cayley_factors_from_rotation4d(S, out=o3)
    assert np.shares_memory(l, o3) and np.shares_memory(rr, o3)
    np.testing.assert_allclose(o3, _call("cayley", (S,)))
    with pytest.raises(ValueError, match="out must be"):
        nm.cayley_factors_from_rotation4d(S, out=np.empty((12, 8), np.float32))
    drifted = S.copy()
    drifted[3] *= 1.001
    o4 = np.empty((12, 8))
    l, rr = nm.cayley_factors_from_rotation4d(drifted, on_drift="project", out=o4)  # the numpy path honours out=
    assert np.shares_memory(l, o4)
    np.testing.assert_allclose(np.delete(o4, 3, axis=0), np.delete(o3, 3, axis=0), atol=1e-15)


# ---------------------------------------------------------------- other array libraries, dask


def test_torch_and_array_api_strict_come_back_as_such() -> None:
    torch = pytest.importorskip("torch")
    r = _random_unit(6)
    p = nm.screw_parameters_from_dual_quaternion(torch.tensor(r))
    assert isinstance(p.q, torch.Tensor) and isinstance(p.theta, torch.Tensor)
    np.testing.assert_allclose(p.q.numpy(), nm.screw_parameters_from_dual_quaternion(r).q)
    S = _random_rotations4d(6)
    l, rr = nm.cayley_factors_from_rotation4d(torch.tensor(S))
    assert isinstance(l, torch.Tensor)
    xp = pytest.importorskip("array_api_strict")
    out = D.dual_quaternion_from_screw_parameters(
        xp.asarray(np.zeros((3, 3))), xp.asarray([0.0, 0, 1]), xp.asarray([0.1, 0.2, 0.3]), xp.asarray(1.0)
    )
    assert type(out).__module__.startswith("array_api_strict")
    l, _ = nm.cayley_factors_from_rotation4d(xp.asarray(S))
    assert type(l).__module__.startswith("array_api_strict")


def test_dask_arrays_stay_lazy_and_agree() -> None:
    da = pytest.importorskip("dask.array")
    r = _random_unit(400)
    lazy = nm.screw_parameters_from_dual_quaternion(da.from_array(r, chunks=(100, 8)))
    assert isinstance(lazy.q, da.Array) and lazy.q.chunks[0] == (100,) * 4
    want = nm.screw_parameters_from_dual_quaternion(r)
    np.testing.assert_allclose(lazy.q.compute(), want.q, atol=1e-15)
    np.testing.assert_array_equal(lazy.h.compute(), want.h)
    back = D.dual_quaternion_from_screw_parameters(lazy.q, lazy.s_axis, lazy.h, lazy.theta)
    assert isinstance(back, da.Array)
    _same(back.compute(), D.dual_quaternion_from_screw_parameters(want.q, want.s_axis, want.h, want.theta))
    S = _random_rotations4d(300)
    l, rr = nm.cayley_factors_from_rotation4d(da.from_array(S, chunks=(100, 4, 4)))
    assert isinstance(l, da.Array)
    np.testing.assert_allclose(np.concatenate([l.compute(), rr.compute()], -1), _call("cayley", (S,)), atol=1e-15)
    bad = S.copy()
    bad[250] *= 1.01
    lazy_bad = nm.cayley_factors_from_rotation4d(da.from_array(bad, chunks=(100, 4, 4)))[0]
    with pytest.raises(ValueError, match=r"max \|S\^T S - I\|"):  # refused on compute, not before
        lazy_bad.compute()
    fixed = nm.cayley_factors_from_rotation4d(da.from_array(bad, chunks=(100, 4, 4)), on_drift="project")[0]
    np.testing.assert_allclose(fixed.compute()[:250], l.compute()[:250], atol=1e-15)


# ---------------------------------------------------------------- refusals, worded as the numpy path words them


def test_refusals_name_the_batch_index(backend: str) -> None:
    r = _random_unit(5)
    bad = r.copy()
    bad[3, 0] += 1e-3
    with pytest.raises(ValueError, match=r"not a unit dual quaternion: .* at batch index \(3,\)"):
        nm.screw_parameters_from_dual_quaternion(bad)
    bad[3] = np.nan
    with pytest.raises(ValueError, match=r"NaN or infinite entries at batch index \(3,\)"):
        nm.screw_parameters_from_dual_quaternion(bad)
    with pytest.raises(ValueError, match=r"overflow at batch index \(\): the screw axis"):
        nm.screw_parameters_from_dual_quaternion([np.cos(1e-8), np.sin(1e-8), 0, 0, 0, 0, 1e308, 0])
    with pytest.raises(ValueError, match="expected shape"):
        nm.screw_parameters_from_dual_quaternion(np.zeros(7))
    with pytest.raises(ValueError, match="unit vectors"):
        D.dual_quaternion_from_screw_parameters([0, 0, 0], [[1.0, 0, 0], [2.0, 0, 0]], 0.0, 1.0)
    with pytest.raises(ValueError, match="h: NaN"):
        D.dual_quaternion_from_screw_parameters([0, 0, 0], [1.0, 0, 0], [0.0, np.nan], 1.0)
    with pytest.raises(ValueError, match="NaN or infinite"):
        D.dual_quaternion_from_screw_parameters([0, 0, np.inf], [1.0, 0, 0], 0.0, 1.0)
    with pytest.raises(ValueError, match=r"overflow at batch index \(1,\)"):
        D.dual_quaternion_from_screw_parameters([0, 0, 0], [1.0, 0, 0], [1.0, 1e300], [1.0, 1e300])
    S = _random_rotations4d(6)
    S[4] *= 1.001
    with pytest.raises(ValueError, match=r"max \|S\^T S - I\| = .* at batch index \(4,\)"):
        nm.cayley_factors_from_rotation4d(S)
    S[4] = np.diag([1.0, 1.0, 1.0, -1.0])
    with pytest.raises(ValueError, match=r"det S = -1 at batch index \(4,\): a reflection"):
        nm.cayley_factors_from_rotation4d(S)
    S[4, 0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN or infinite"):
        nm.cayley_factors_from_rotation4d(S)
    with pytest.raises(TypeError, match="not supported"):
        nm.cayley_factors_from_rotation4d(np.eye(4, dtype=np.float16))
