"""The generated per-element kernels: current, tied to the exact class, the same on every path (numba gufunc,
plain Python for one pose, numpy), float32, other array libraries, dask, and the algebra added with them
(product matrices, adjoint, lines, unit check, the serial chain of Section VI and its Jacobian).

Exact tests use integer inputs, on which every float operation of a polynomial kernel is exact, so the float
result must equal the exact class's value exactly; the comparisons between paths are float comparisons of two
implementations of the same generated expression.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import derivations.numeric as nm
from derivations.core.dual_quaternion import DualQuaternion
from derivations.numeric import dual_quaternion as D
from derivations.numeric import gufuncs as G
from derivations.numeric.chain import (
    chain_forward,
    chain_jacobian,
    chain_twist_jacobian,
    homogeneous_exp,
    homogeneous_log,
    homogeneous_power,
    homogeneous_sclerp,
)

ROOT = Path(__file__).resolve().parents[2]
RNG = np.random.default_rng(7)


def _unit(n: int) -> np.ndarray:
    return nm.dual_quaternion_from_homogeneous(nm.random_transforms(n, seed=3))


# ---------------------------------------------------------------- generated, current, exact


def test_generated_elements_are_current() -> None:
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        spec = importlib.util.spec_from_file_location("gen_gu", ROOT / "tools" / "gen_numeric_gufuncs.py")
        assert spec and spec.loader
        gen = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(gen)
    finally:
        sys.path.remove(str(ROOT / "tools"))
    current = (ROOT / "derivations" / "numeric" / "_dq_elements.py").read_text(encoding="utf-8")
    assert gen.generate() == current, "run python tools/gen_numeric_gufuncs.py"


INTS = [(1, 2, -3, 4, 0, 5, -6, 7), (2, 0, 1, -1, 3, 3, -2, 0), (0, 0, 0, 1, 1, -1, 2, 5)]


@pytest.mark.parametrize("how", ["python", "numba"])
def test_polynomial_kernels_equal_the_exact_class_on_integers(how: str, monkeypatch: pytest.MonkeyPatch) -> None:
    if how == "numba":
        monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", "numba")
    for a in INTS:
        for b in INTS:
            A, B = DualQuaternion(a[:4], a[4:]), DualQuaternion(b[:4], b[4:])
            ab = A * B
            want = [int(x) for x in (*ab.real, *ab.dual)]
            assert D.dual_quaternion_product(np.array(a, float), np.array(b, float)).tolist() == want
            assert (D.dual_quaternion_left_matrix(np.array(a, float)) @ np.array(b, float)).tolist() == want
            assert (D.dual_quaternion_right_matrix(np.array(b, float)) @ np.array(a, float)).tolist() == want


def test_product_matrices_are_the_isoclinic_matrices_over_dual_numbers() -> None:
    """L(a) = [[R^L(q), 0], [R^L(q_eps), R^L(q)]] with R^L the textbook quaternion matrix, likewise R(b)."""
    a = np.array([1.0, 2, -3, 4, 0, 5, -6, 7])
    L = D.dual_quaternion_left_matrix(a)
    assert (L[:4, 4:] == 0).all() and (L[4:, 4:] == L[:4, :4]).all()
    Rm = D.dual_quaternion_right_matrix(a)
    assert (Rm[:4, 4:] == 0).all() and (Rm[4:, 4:] == Rm[:4, :4]).all()
    e = np.eye(4)
    for k in range(4):  # column k of L(q) is q e_k
        qk = np.concatenate([e[k], np.zeros(4)])
        assert (L[:4, k] == D.dual_quaternion_product(a, qk)[:4]).all()


def test_unit_kernels_against_exact_rational_motions() -> None:
    M = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])  # (46)
    r = DualQuaternion.from_homogeneous(M)
    rf = np.array([float(x) for x in (*r.real, *r.dual)])
    p = (1, -2, 5)
    assert D.dual_quaternion_apply(rf, np.array(p, float)).tolist() == [float(x) for x in r.apply_point(p)]
    l3, m3 = r.apply_line((0, 0, 1), (2, -1, 0))
    got = D.dual_quaternion_apply_line(rf, np.array([0, 0, 1, 2, -1, 0], float))
    assert got.tolist() == [float(x) for x in (*l3, *m3)]
    adj = D.dual_quaternion_adjoint(rf)
    for k in range(6):
        e = np.eye(6)[k]
        lk, mk = r.apply_line(tuple(int(v) for v in e[:3]), tuple(int(v) for v in e[3:]))
        assert adj[:, k].tolist() == [float(x) for x in (*lk, *mk)]
    assert nm.homogeneous_from_dual_quaternion(rf).tolist() == np.array(M, dtype=float).tolist()


# ---------------------------------------------------------------- every path gives the same


def _calls(n: int) -> dict[str, tuple]:
    r, s = _unit(n), _unit(n + 1)[1:]
    pts = RNG.normal(size=(n, 3))
    lines = np.concatenate([RNG.normal(size=(n, 3)), RNG.normal(size=(n, 3))], axis=1)
    xi = RNG.normal(size=(n, 6))
    xi[: n // 2] *= 1e-3  # the Taylor branch too
    t = RNG.uniform(-1, 2, size=n)
    pq = D.pq_from_dual_quaternion(r)
    return {
        "product": (D.dual_quaternion_product, (r, s)),
        "apply": (D.dual_quaternion_apply, (r, pts)),
        "apply_line": (D.dual_quaternion_apply_line, (r, lines)),
        "exp": (D.dual_quaternion_exp, (xi,)),
        "log": (D.dual_quaternion_log, (r,)),
        "power": (D.dual_quaternion_power, (r, t)),
        "sclerp": (D.dual_quaternion_sclerp, (r, s, t)),
        "from_pq": (D.dual_quaternion_from_pq, (pq,)),
        "pq": (D.pq_from_dual_quaternion, (r,)),
        "homogeneous": (nm.homogeneous_from_dual_quaternion, (r,)),
        "left_matrix": (D.dual_quaternion_left_matrix, (r,)),
        "adjoint": (D.dual_quaternion_adjoint, (r,)),
        "normalize": (nm.dual_quaternion_normalize, (RNG.normal(size=(n, 8)),)),
    }


@pytest.mark.parametrize("name", sorted(_calls(4)))
def test_numba_numpy_and_python_paths_agree(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    fn, args = _calls(40)[name]
    monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", "numba")
    fast = fn(*args)
    monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", "numpy")
    slow = fn(*args)
    np.testing.assert_allclose(fast, slow, rtol=1e-12, atol=1e-12)
    monkeypatch.delenv("DERIVATIONS_NUMERIC_BACKEND")
    for k in (0, 39):  # one pose: the plain-Python path of the same generated function
        one = fn(*(a[k] for a in args))
        np.testing.assert_allclose(one, fast[k], rtol=1e-12, atol=1e-12)


def test_one_pose_runs_without_array_machinery() -> None:
    assert G.choose("product", 1) in ("python", "numba")
    if not G.loaded("product") and not os.environ.get("DERIVATIONS_NUMERIC_BACKEND"):
        assert G.choose("product", 1) == "python"


def test_rule_for_loading_numba(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DERIVATIONS_NUMERIC_BACKEND", raising=False)
    monkeypatch.setattr(G, "_LOADED", set())
    monkeypatch.setattr(G, "_numpy_elements", 0)
    assert G.choose("exp", 1000) == "numpy"
    assert G.choose("exp", nm.NUMBA_BREAK_EVEN) == "numba"
    monkeypatch.setattr(G, "_numpy_elements", nm.NUMBA_BREAK_EVEN - 10)
    assert G.choose("exp", 10) == "numba"
    monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", "numpy")
    assert G.choose("exp", 10**9) == "numpy"
    monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", "fast")
    with pytest.raises(ValueError, match="DERIVATIONS_NUMERIC_BACKEND"):
        G.choose("exp", 1)


# ---------------------------------------------------------------- refusals on every path


@pytest.mark.parametrize("backend", ["numba", "numpy", ""])
def test_refusals_name_the_batch_index(backend: str, monkeypatch: pytest.MonkeyPatch) -> None:
    if backend:
        monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", backend)
    r = np.tile(np.eye(8)[0], (3, 1))
    bad = r.copy()
    bad[2] = [1, 0, 0, 0, 1e200, 0, 0, 0]
    with pytest.raises(ValueError, match=r"not a unit dual quaternion at batch index \(2,\)"):
        D.dual_quaternion_log(bad)
    bad[2] = [0, 0, 0, 0, 0, 0, 0, 0]
    with pytest.raises(ValueError, match=r"zero real part at batch index \(2,\)"):
        D.dual_quaternion_apply(bad, [1.0, 0, 0])
    bad[2] = [np.nan, 0, 0, 0, 0, 0, 0, 0]
    with pytest.raises(ValueError, match=r"NaN or infinite"):
        D.dual_quaternion_product(bad, r)
    xi = np.zeros((2, 6))
    xi[1] = [1e160, 0, 0, 1e160, 0, 0]
    with pytest.raises(ValueError, match=r"overflow at batch index \(1,\)"):
        D.dual_quaternion_exp(xi)
    with pytest.raises(ValueError, match=r"overflow at batch index \(\)"):
        D.dual_quaternion_power([np.cos(0.1), np.sin(0.1), 0, 0, 0, 0, 0, 0], 1e300)
    with pytest.raises(ValueError, match=r"b: not a unit dual quaternion at batch index \(\)"):
        D.dual_quaternion_sclerp(r[0], [2.0, 0, 0, 0, 0, 0, 0, 0], 0.5)


def test_batch_unit_check() -> None:
    dq = np.array([np.eye(8)[0], 2 * np.eye(8)[0], [1, 0, 0, 0, 1e200, 0, 0, 0], [np.nan] * 8])
    assert D.is_unit_dual_quaternion(dq).tolist() == [True, False, False, False]
    with pytest.raises(ValueError, match=r"batch index \(1,\)"):
        D.check_unit_dual_quaternion(dq[:3])
    assert D.check_unit_dual_quaternion(_unit(10)) is None


# ---------------------------------------------------------------- dtypes and out=


@pytest.mark.parametrize("backend", ["numba", "numpy", ""])
def test_float32_in_float32_out(backend: str, monkeypatch: pytest.MonkeyPatch) -> None:
    if backend:
        monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", backend)
    T = nm.random_transforms(50, seed=5).astype(np.float32)  # |R^T R - I| ~ 1e-7: refused at 1e-9
    r = nm.dual_quaternion_from_homogeneous(T)
    assert r.dtype == np.float32
    for fn, args in _calls(50).items():
        f, a = args
        a32 = tuple(x.astype(np.float32) for x in a)
        if fn in ("apply", "apply_line", "log", "power", "sclerp", "pq", "homogeneous", "adjoint"):
            a32 = (r,) + a32[1:] if fn != "sclerp" else (r, r[::-1].copy(), a32[2])
        out = f(*a32)
        assert out.dtype == np.float32, fn
    assert D.dual_quaternion_power(r, 0.5).dtype == np.float32  # a Python number is weak
    assert D.dual_quaternion_sclerp(r, r, 0.25).dtype == np.float32
    assert D.dual_quaternion_power(r, np.float64(0.5)).dtype == np.float64  # a float64 array is not
    back = nm.homogeneous_from_dual_quaternion(r)
    assert back.dtype == np.float32
    np.testing.assert_allclose(back, T, atol=1e-5)
    with pytest.raises(ValueError, match="not a unit"):
        D.dual_quaternion_log(r, tol=1e-12)


@pytest.mark.parametrize("dtype", [np.longdouble, np.float16])
def test_other_float_types_are_refused_not_cut(dtype: type) -> None:
    if dtype == np.longdouble and np.finfo(np.longdouble).eps == np.finfo(np.float64).eps:
        pytest.skip("longdouble is float64 on this platform")
    x = np.eye(8)[0].astype(dtype)
    with pytest.raises(TypeError, match="not supported"):
        D.dual_quaternion_product(x, x)
    with pytest.raises(TypeError, match="not supported"):
        nm.dual_quaternion_from_homogeneous(np.eye(4).astype(dtype))
    for f in (nm.screw_parameters_from_dual_quaternion, nm.homogeneous_from_dual_quaternion, D.dual_quaternion_log):
        with pytest.raises(TypeError, match="not supported"):
            f(x)
    with pytest.raises(TypeError, match="not supported"):
        nm.cayley_factors_from_rotation4d(np.eye(4).astype(dtype))


def test_out_argument(monkeypatch: pytest.MonkeyPatch) -> None:
    r = _unit(20)
    for backend in ("numba", "numpy"):
        monkeypatch.setenv("DERIVATIONS_NUMERIC_BACKEND", backend)
        out = np.empty((20, 8))
        assert D.dual_quaternion_product(r, r, out=out) is out
        np.testing.assert_allclose(out, D.dual_quaternion_product(r, r))
        m = np.empty((20, 6, 6))
        assert D.dual_quaternion_adjoint(r, out=m) is m
    with pytest.raises(ValueError, match="out must be"):
        D.dual_quaternion_product(r, r, out=np.empty((20, 8), np.float32))
    with pytest.raises(ValueError, match="out must be"):
        D.dual_quaternion_product(r, r, out=np.empty((8, 20)).T)


# ---------------------------------------------------------------- other array libraries


def test_torch_tensors_come_back_as_tensors() -> None:
    torch = pytest.importorskip("torch")
    r = torch.tensor(_unit(6), dtype=torch.float32)
    out = D.dual_quaternion_product(r, r)
    assert isinstance(out, torch.Tensor) and out.dtype == torch.float32
    np.testing.assert_allclose(out.numpy(), D.dual_quaternion_product(r.numpy(), r.numpy()))
    T = nm.homogeneous_from_dual_quaternion(r)
    assert isinstance(T, torch.Tensor) and T.shape == (6, 4, 4)
    assert isinstance(nm.dual_quaternion_from_homogeneous(T), torch.Tensor)
    assert isinstance(D.dual_quaternion_conjugate(r), torch.Tensor)
    assert isinstance(D.is_unit_dual_quaternion(r), torch.Tensor)
    with pytest.raises(TypeError, match="DLPack"):
        D.dual_quaternion_product(r.requires_grad_(True), r)


def test_array_api_strict_arrays_come_back_as_such() -> None:
    xp = pytest.importorskip("array_api_strict")
    r = xp.asarray(_unit(5))
    for out in (
        D.dual_quaternion_log(r),
        D.dual_quaternion_sclerp(r, r, xp.asarray(0.3)),
        D.dual_quaternion_conjugate(r),
    ):
        assert type(out).__module__.startswith("array_api_strict")
    np.testing.assert_allclose(np.asarray(D.dual_quaternion_log(r)), D.dual_quaternion_log(_unit(5)))


# ---------------------------------------------------------------- dask


def test_dask_arrays_stay_lazy_and_agree() -> None:
    da = pytest.importorskip("dask.array")
    T = nm.random_transforms(1000, seed=2)
    lazy_T = da.from_array(T, chunks=(250, 4, 4))
    r = nm.dual_quaternion_from_homogeneous(lazy_T)
    assert isinstance(r, da.Array) and r.chunks[0] == (250,) * 4
    fixed = np.array([np.cos(0.2), 0, np.sin(0.2), 0, 0, 0.3, 0, -0.1])
    s = D.dual_quaternion_sclerp(r, D.dual_quaternion_product(r, fixed), 0.25)
    back = nm.homogeneous_from_dual_quaternion(s)
    assert isinstance(back, da.Array)
    r0 = nm.dual_quaternion_from_homogeneous(T)
    want = nm.homogeneous_from_dual_quaternion(D.dual_quaternion_sclerp(r0, D.dual_quaternion_product(r0, fixed), 0.25))
    np.testing.assert_allclose(back.compute(), want, rtol=0, atol=1e-13)
    bad = da.from_array(np.concatenate([r0, [[2.0, 0, 0, 0, 0, 0, 0, 0]]]), chunks=(500, 8))
    lazy = D.dual_quaternion_log(bad)  # refused on compute, not before
    with pytest.raises(ValueError, match="not a unit dual quaternion"):
        lazy.compute()
    flags = D.is_unit_dual_quaternion(bad)
    assert isinstance(flags, da.Array) and flags.compute().tolist() == [True] * 1000 + [False]
    with pytest.raises(TypeError, match="is_unit_dual_quaternion"):
        D.check_unit_dual_quaternion(bad)


def _pipeline_on_cluster(n: int, chunk: int) -> None:
    da = pytest.importorskip("dask.array")
    distributed = pytest.importorskip("distributed")

    def make(block_id: tuple[int, ...] | None = None) -> np.ndarray:
        return nm.random_transforms(chunk, seed=block_id[0] if block_id else 0)

    fixed = np.array([np.cos(0.2), 0, np.sin(0.2), 0, 0, 0.3, 0, -0.1])

    def pipeline(T):  # T -> dq, product with a fixed motion, ScLERP, back to T
        r = nm.dual_quaternion_from_homogeneous(T)
        return nm.homogeneous_from_dual_quaternion(
            D.dual_quaternion_sclerp(r, D.dual_quaternion_product(r, fixed), 0.5)
        )

    blocks = n // chunk
    T = da.map_blocks(make, chunks=((chunk,) * blocks, (4,), (4,)), dtype=np.float64, meta=np.empty((0, 4, 4)))
    lazy = pipeline(T)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster):
            got = lazy.compute()
    want = pipeline(np.concatenate([make((k,)) for k in range(blocks)]))
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-13)  # the workers may run another path (rounding)


def test_dask_pipeline_on_a_local_cluster() -> None:
    _pipeline_on_cluster(200_000, 50_000)


@pytest.mark.slow
def test_dask_pipeline_of_ten_million_poses_on_a_local_cluster() -> None:
    _pipeline_on_cluster(10_000_000, 1_000_000)


# ---------------------------------------------------------------- the serial chain of Section VI


def _kuka():
    robots = pytest.importorskip("dqrobotics.robots")
    robot = robots.KukaLw4Robot.kinematics()
    n = robot.get_dim_configuration_space()
    q0 = np.zeros(n)
    screws = []
    for k in range(n):  # joint k turns about the z axis of frame k - 1 (DH)
        frame = robot.fkm(q0, k - 1).vec8() if k else np.eye(8)[0]
        p = D.pq_from_dual_quaternion(frame)[:3]
        z = D.dual_quaternion_apply(frame, [0, 0, 1.0]) - p
        screws.append([*z, *np.cross(p, z)])
    return robot, np.array(screws), robot.fkm(q0).vec8()


def test_chain_against_dqrobotics_serial_manipulator() -> None:
    robot, screws, home = _kuka()
    q = np.random.default_rng(11).uniform(-2, 2, size=(5, screws.shape[0]))
    x = chain_forward(screws, q, home)
    J = chain_jacobian(screws, q, home)
    for k in range(5):
        np.testing.assert_allclose(x[k], robot.fkm(q[k]).vec8(), atol=1e-14)
        np.testing.assert_allclose(J[k], np.asarray(robot.pose_jacobian(q[k])), atol=1e-14)


def test_chain_against_the_exact_class_on_rational_input() -> None:
    """x(theta) = prod exp(theta_k xi_k / 2) home with the exact screws of (55), and its derivative by sympy."""
    screws = [(0, 0, 1, 0, 0, 0), (1, 0, 0, 0, 2, 0), (0, 0, 0, 0, 0, 1)]  # revolute, revolute, prismatic
    home = DualQuaternion.from_translation((1, 2, 0))
    th = sp.symbols("th0:3", real=True)
    x = home
    for k in range(2, -1, -1):
        w, v = screws[k][:3], screws[k][3:]
        if any(w):
            x = DualQuaternion.from_screw(th[k], 0, w, v) * x
        else:
            x = DualQuaternion.from_screw(0, th[k], v, (0, 0, 0)) * x
    vals = {th[0]: sp.Rational(1, 3), th[1]: sp.Rational(-5, 4), th[2]: sp.Rational(7, 2)}
    exact = [sp.N(e.subs(vals), 30) for e in (*x.real, *x.dual)]
    jac = [[sp.N(sp.diff(e, t).subs(vals), 30) for t in th] for e in (*x.real, *x.dual)]
    hf = np.array([float(v) for v in (*home.real, *home.dual)])
    angles = np.array([float(vals[t]) for t in th])
    np.testing.assert_allclose(chain_forward(screws, angles, hf), np.array(exact, dtype=float), atol=1e-15)
    np.testing.assert_allclose(chain_jacobian(screws, angles, hf), np.array(jac, dtype=float), atol=1e-15)


def test_twist_jacobian_columns_are_the_moved_screws() -> None:
    _, screws, home = _kuka()
    q = np.random.default_rng(2).uniform(-1, 1, size=screws.shape[0])
    Jt = chain_twist_jacobian(screws, q)
    x = chain_forward(screws, q, home)
    J = chain_jacobian(screws, q, home)
    # dx/dtheta_k = (twist_k / 2) x with the twist as a pure dual quaternion
    for k in range(screws.shape[0]):
        pure = np.array([0, *Jt[:3, k] / 2, 0, *Jt[3:, k] / 2])
        np.testing.assert_allclose(D.dual_quaternion_product(pure, x), J[:, k], atol=1e-14)


def test_chain_refuses_bad_input() -> None:
    with pytest.raises(ValueError, match="one value per joint"):
        chain_forward([[0, 0, 1, 0, 0, 0]], [0.1, 0.2])
    with pytest.raises(ValueError, match="unit vector"):
        chain_forward([[0, 0, 2, 0, 0, 0]], [0.1])
    with pytest.raises(TypeError):
        chain_forward([[0, 0, 1, 0, 0, 0]], ["0.1"])


# ---------------------------------------------------------------- matrix level


def test_homogeneous_level_functions() -> None:
    T = nm.random_transforms(30, seed=9)
    S = homogeneous_log(T)
    np.testing.assert_allclose(homogeneous_exp(S), T, atol=1e-12)
    np.testing.assert_allclose(homogeneous_power(T, 2.0), T @ T, atol=1e-11)
    np.testing.assert_allclose(homogeneous_sclerp(T, T[::-1], 0.0), T, atol=1e-12)
    np.testing.assert_allclose(homogeneous_sclerp(T, T[::-1], 1.0), T[::-1], atol=1e-11)
    half = homogeneous_sclerp(np.eye(4), T, 0.5)
    np.testing.assert_allclose(half @ half, T, atol=1e-11)


def test_one_pose_switches_to_numba_once_it_pays(monkeypatch: pytest.MonkeyPatch) -> None:
    a, b = _unit(2)
    monkeypatch.delenv("DERIVATIONS_NUMERIC_BACKEND", raising=False)
    monkeypatch.setattr(G, "SINGLE_BREAK_EVEN", 3)
    monkeypatch.setattr(G, "_SINGLE", {})
    monkeypatch.setattr(G, "_single_calls", {})
    monkeypatch.setattr(G, "_LOADED", set())
    first = D.dual_quaternion_sclerp(a, b, 0.3)
    assert "sclerp" not in G._SINGLE  # plain Python while loading numba would not pay
    D.dual_quaternion_sclerp(a, b, 0.3)
    later = D.dual_quaternion_sclerp(a, b, 0.3)
    assert "sclerp" in G._SINGLE
    np.testing.assert_allclose(later, first, rtol=1e-15, atol=1e-15)
    with pytest.raises(ValueError, match="b: not a unit dual quaternion"):  # refusals through the general path
        D.dual_quaternion_sclerp(a, 2 * b, 0.3)
    a32 = a.astype(np.float32)
    assert D.dual_quaternion_product(a32, a32).dtype == np.float32  # float32 stays on the plain-Python path
