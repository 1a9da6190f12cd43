"""The batched float dual quaternions of derivations.numeric.dual_quaternion, tied to the exact DualQuaternion.

(a) the generated kernels are current (tools/gen_numeric_dq.py regenerates them byte for byte);
(b) on exact input each float function equals the exact result (evaluated to 30 digits);
(c) edge cases: identity, half-turns, angles below 1e-8 (series branches), pure translations, |t| = 1e8,
    both sides of the series thresholds;
(d) broadcasting and bad input (the zero dual quaternion is refused).
The peers (pytransform3d, dqrobotics) are in tests/numeric/test_pytransform3d_adapted.py.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derivations.core.cayley_steps import sign_distance
from derivations.core.dual_quaternion import DualQuaternion, sclerp
from derivations.numeric import _dq_kernels as K
from derivations.numeric import dual_quaternion_from_homogeneous, homogeneous_from_dual_quaternion, random_transforms
from derivations.numeric.dual_quaternion import (
    dual_quaternion_apply,
    dual_quaternion_conjugate,
    dual_quaternion_exp,
    dual_quaternion_from_pq,
    dual_quaternion_from_screw_parameters,
    dual_quaternion_log,
    dual_quaternion_power,
    dual_quaternion_product,
    dual_quaternion_sclerp,
    pq_from_dual_quaternion,
)

ROOT = Path(__file__).resolve().parents[2]
M46 = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])


def _exact_motions() -> list[DualQuaternion]:
    """Exact unit dual quaternions: (49), a half-turn, the identity, a pure translation, rational rotations."""
    out = [DualQuaternion.from_homogeneous(M46), DualQuaternion((0, 1, 0, 0), (-sp.S.Half, 0, sp.Rational(3, 2), -1))]
    out += [DualQuaternion.identity(), DualQuaternion.from_translation((5, -1, 2))]
    for quat, t in (((1, 2, 4, 2), (1, 0, -2)), ((2, 3, 6, 0), (0, 3, 1)), ((3, 0, 0, 4), (-7, 2, 9))):
        n = sp.sqrt(sum(x**2 for x in quat))
        out.append(DualQuaternion.from_pq(t, [sp.Integer(x) / n for x in quat]))
    return out


EXACT = _exact_motions()


def _f(dq: DualQuaternion) -> np.ndarray:
    return np.array([float(sp.N(x, 30)) for x in (*dq.real, *dq.dual)])


def _close(a: np.ndarray, b: np.ndarray, tol: float = 1e-14) -> bool:
    return bool(np.max(np.abs(np.asarray(a) - np.asarray(b))) <= tol * max(1.0, float(np.max(np.abs(b)))))


def _close_up_to_sign(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    """Per element a = +-b (the double cover), within tol relative to the largest |b|."""
    return bool(np.max(sign_distance(a, b)) <= tol * max(1.0, float(np.max(np.abs(b)))))


# ---------------------------------------------------------------- (a) generated code is current


def test_generated_kernels_are_current() -> None:
    spec = importlib.util.spec_from_file_location("gen_numeric_dq", ROOT / "tools" / "gen_numeric_dq.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)  # type: ignore[union-attr]
    assert gen.generate() == (ROOT / "derivations" / "numeric" / "_dq_kernels.py").read_text(encoding="utf-8"), (
        "derivations/numeric/_dq_kernels.py is stale: run python tools/gen_numeric_dq.py"
    )


def test_numeric_dq_imports_no_sympy(modules_loaded_by) -> None:
    code = (
        "import numpy as np\n"
        "import derivations.numeric.dual_quaternion as d\n"
        "r = np.eye(8)[0]; d.dual_quaternion_sclerp(r, r, 0.5); d.dual_quaternion_conjugate(r, 'combined')\n"
    )
    assert modules_loaded_by(code) == [
        "derivations.core",
        "derivations.core.cayley_steps",
        "derivations.numeric",
        "derivations.numeric._backend",
        "derivations.numeric._checks",
        "derivations.numeric._dq_elements",
        "derivations.numeric._dq_kernels",
        "derivations.numeric._dq_numpy",
        "derivations.numeric._generated",
        "derivations.numeric._normalize",
        "derivations.numeric._rotation4d",
        "derivations.numeric._screw",
        "derivations.numeric._transforms",
        "derivations.numeric.dual_quaternion",
        "derivations.numeric.gufuncs",
    ]  # the package (its __init__ imports its modules) and the sympy-free core module they import, no sympy


# ---------------------------------------------------------------- (b) tied to the exact algebra


def test_product_conjugates_apply_equal_exact() -> None:
    for a in EXACT:
        for b in EXACT:
            assert _close(dual_quaternion_product(_f(a), _f(b)), _f(a * b))
        assert _close(dual_quaternion_conjugate(_f(a)), _f(a.conjugate()))
        assert _close(dual_quaternion_conjugate(_f(a), "dual"), _f(a.dual_conjugate()))
        assert _close(dual_quaternion_conjugate(_f(a), "combined"), _f(a.combined_conjugate()))
        p = (sp.Rational(1, 3), -2, 5)
        want = np.array([float(x) for x in a.apply_point(p)])
        assert _close(dual_quaternion_apply(_f(a), [float(x) for x in p]), want)


def test_pq_equal_exact() -> None:
    for a in EXACT:
        t = a.translation()
        pq = np.array([float(sp.N(x, 30)) for x in (*t, *a.real)])
        assert _close(pq_from_dual_quaternion(_f(a)), pq)
        assert _close(dual_quaternion_from_pq(pq), _f(a))


def test_log_exp_power_sclerp_equal_exact() -> None:
    for a in EXACT:
        log = a.log()
        want = 2 * np.array([float(sp.N(x, 30)) for x in (*log.real[1:], *log.dual[1:])])
        assert _close(dual_quaternion_log(_f(a)), want)
        assert _close(dual_quaternion_exp(want), _f(DualQuaternion.exp(log)))
        third = sp.Rational(1, 3)
        got = dual_quaternion_power(_f(a), 1 / 3)
        assert _close(got, _f(a.power(third))) or _close(got, -_f(a.power(third)))
    a, b = EXACT[1], EXACT[0]
    for t in (0, sp.Rational(1, 4), sp.Rational(1, 2), 1):
        exact = sclerp(a, b, t)
        got = dual_quaternion_sclerp(_f(a), _f(b), float(t))
        assert _close(got, _f(exact)) or _close(got, -_f(exact))


def test_exp_equals_exact_at_tiny_angles() -> None:
    """The series branch: exact exp of xi = (theta/2) n^ for theta = 10^-k, evaluated to 30 digits."""
    for k in (3, 6, 8, 9, 12, 15):
        th = sp.Rational(1, 10**k)
        xi = [th * sp.Rational(2, 7), th * sp.Rational(3, 7), th * sp.Rational(6, 7), 1, -2, sp.Rational(1, 2)]
        exact = DualQuaternion.exp(xi)
        assert _close(dual_quaternion_exp([2 * float(x) for x in xi]), _f(exact), 1e-15)
        back = exact.log()
        want = 2 * np.array([float(sp.N(x, 30)) for x in (*back.real[1:], *back.dual[1:])])
        assert _close(dual_quaternion_log(_f(exact)), want, 1e-15)


def test_from_screw_parameters_equal_exact() -> None:
    theta, d, n, m = EXACT[0].screw()  # (56)-(59)
    nf = np.array([float(x) for x in n])
    mf = np.array([float(x) for x in m])
    point = np.cross(nf, mf)  # the point of the axis nearest the origin: m = point x n
    got = dual_quaternion_from_screw_parameters(point, nf, float(d / theta), float(theta))
    assert _close(got, _f(EXACT[0]))


# ---------------------------------------------------------------- (c) edge cases


def test_identity_and_half_turns() -> None:
    ident = np.array([1.0, 0, 0, 0, 0, 0, 0, 0])
    assert dual_quaternion_log(ident).tolist() == [0.0] * 6
    assert dual_quaternion_exp(np.zeros(6)).tolist() == ident.tolist()
    assert dual_quaternion_power(ident, 0.3).tolist() == ident.tolist()
    for axis in np.eye(3):
        half = np.r_[0.0, axis, 0.0, 0.0, 0.0, 0.0]
        log = dual_quaternion_log(half)
        assert _close(log, np.r_[np.pi * axis, 0, 0, 0])
        assert _close(dual_quaternion_exp(log), half)
        assert _close(dual_quaternion_power(half, 2.0), -ident) or _close(dual_quaternion_power(half, 2.0), ident)
        quarter = dual_quaternion_power(half, 0.5)
        assert _close(dual_quaternion_product(quarter, quarter), half)


def test_tiny_angles_are_smooth() -> None:
    """Below 1e-8 the log and exp are the series: exp(log r) = r and log of a tiny screw is its coordinates."""
    rng = np.random.default_rng(5)
    for k in (4, 8, 10, 12, 16, 20):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        stheta = np.r_[10.0**-k * axis, rng.normal(size=3)]
        r = dual_quaternion_exp(stheta)
        assert np.isfinite(r).all()
        assert _close(dual_quaternion_log(r), stheta, 1e-15)
        assert _close(dual_quaternion_sclerp(r, r, 0.5), r, 1e-15)
        s = dual_quaternion_sclerp(np.r_[1.0, 0, 0, 0, 0, 0, 0, 0], r, 0.5)
        assert _close(dual_quaternion_product(s, s), r, 1e-15)


def test_both_sides_of_the_series_thresholds() -> None:
    for x in (K.EXP_X_MAX * (1 - 1e-12), K.EXP_X_MAX * (1 + 1e-12)):
        arr = np.array([x])
        for name in ("C", "Cp", "S", "Sp"):
            closed = getattr(K, f"closed_{name}")(arr)[0]
            series = np.polynomial.polynomial.polyval(arr, getattr(K, f"SERIES_{name}"))
            assert _close(series, closed, 1e-14), name
    for phi in (K.LOG_PHI_MAX * (1 - 1e-12), K.LOG_PHI_MAX * (1 + 1e-12)):
        arr = np.array([phi])
        for name in ("G", "H"):
            closed = getattr(K, f"closed_{name}")(arr)[0]
            series = np.polynomial.polynomial.polyval(arr**2, getattr(K, f"SERIES_{name}"))
            assert _close(series, closed, 1e-14), name


def test_pure_translations() -> None:
    t = np.array([3.0, -4.0, 12.0])
    r = dual_quaternion_from_pq(np.r_[t, 1.0, 0, 0, 0])
    assert r.tolist() == [1.0, 0, 0, 0, 0, 1.5, -2.0, 6.0]
    assert dual_quaternion_log(r).tolist() == [0.0, 0.0, 0.0, *t.tolist()]
    assert _close(dual_quaternion_power(r, 0.25), dual_quaternion_from_pq(np.r_[t / 4, 1.0, 0, 0, 0]))
    assert _close(dual_quaternion_from_screw_parameters([0, 0, 0], t / 13, np.inf, 13.0), r)
    assert _close(dual_quaternion_apply(r, [1.0, 1.0, 1.0]), t + 1)


def test_large_translations() -> None:
    """|t| = 1e8: relative accuracy is kept (the unit check is relative in the dual part)."""
    rng = np.random.default_rng(7)
    T = random_transforms(50, seed=3)
    T[:, :3, 3] *= 1e8 / np.linalg.norm(T[:, :3, 3], axis=1, keepdims=True)
    r = dual_quaternion_from_homogeneous(T)
    p = rng.normal(size=(50, 3))
    want = np.einsum("nij,nj->ni", T[:, :3, :3], p) + T[:, :3, 3]
    assert _close(dual_quaternion_apply(r, p), want, 1e-15)
    assert _close(pq_from_dual_quaternion(r)[:, :3], T[:, :3, 3], 1e-15)
    back = dual_quaternion_exp(dual_quaternion_log(r))
    assert _close_up_to_sign(back, r, 1e-14)
    s = dual_quaternion_sclerp(r[:-1], r[1:], 1.0)
    assert _close_up_to_sign(s, r[1:], 1e-13)


def test_composition_agrees_with_matrices() -> None:
    T1, T2 = random_transforms(200, seed=11), random_transforms(200, seed=12)
    prod = dual_quaternion_product(dual_quaternion_from_homogeneous(T1), dual_quaternion_from_homogeneous(T2))
    assert _close(homogeneous_from_dual_quaternion(prod), T1 @ T2, 1e-14)


# ---------------------------------------------------------------- (d) broadcasting, bad input


def test_broadcasting() -> None:
    a = dual_quaternion_from_homogeneous(random_transforms(5, seed=1)).reshape(5, 1, 8)
    b = dual_quaternion_from_homogeneous(random_transforms(4, seed=2)).reshape(1, 4, 8)
    prod = dual_quaternion_product(a, b)
    assert prod.shape == (5, 4, 8)
    assert _close(prod[3, 2], dual_quaternion_product(a[3, 0], b[0, 2]))
    t = np.linspace(0, 1, 4)
    s = dual_quaternion_sclerp(a, b, t)
    assert s.shape == (5, 4, 8)
    assert _close(s[1, 3], dual_quaternion_sclerp(a[1, 0], b[0, 3], t[3]))
    assert dual_quaternion_apply(a, np.zeros((7, 1, 1, 3))).shape == (7, 5, 1, 3)
    assert dual_quaternion_log(a).shape == (5, 1, 6)
    assert dual_quaternion_power(a[0, 0], t).shape == (4, 8)
    assert dual_quaternion_from_pq(np.tile([0, 0, 0, 1.0, 0, 0, 0], (2, 3, 1))).shape == (2, 3, 8)


@pytest.mark.parametrize(
    ("call", "exc", "match"),
    [
        (lambda: dual_quaternion_log(np.zeros(8)), ValueError, "zero real part"),
        (lambda: dual_quaternion_apply(np.zeros(8), [0, 0, 0]), ValueError, "zero real part"),
        (lambda: dual_quaternion_sclerp(np.zeros(8), np.r_[1.0, np.zeros(7)], 0.5), ValueError, "zero real part"),
        (lambda: dual_quaternion_log(np.r_[2.0, np.zeros(7)]), ValueError, "not a unit dual quaternion"),
        (lambda: dual_quaternion_log([1.0, 0, 0, 0, 1.0, 0, 0, 0]), ValueError, "not a unit dual quaternion"),
        (lambda: dual_quaternion_product(np.zeros(7), np.zeros(8)), ValueError, r"shape \(\.\.\., 8\)"),
        (lambda: dual_quaternion_product([np.nan] * 8, np.zeros(8)), ValueError, "NaN or infinite"),
        (lambda: dual_quaternion_product("abc", np.zeros(8)), TypeError, "numeric array"),
        (lambda: dual_quaternion_product(np.zeros(8, complex), np.zeros(8)), TypeError, "real numeric"),
        (lambda: dual_quaternion_conjugate(np.zeros(8), "both"), ValueError, "kind must be"),
        (lambda: dual_quaternion_from_pq([0, 0, 0, 2.0, 0, 0, 0]), ValueError, "must be unit"),
        (lambda: dual_quaternion_from_screw_parameters([0, 0, 0], [2.0, 0, 0], 0.0, 1.0), ValueError, "unit vectors"),
        (lambda: dual_quaternion_from_screw_parameters([0, 0, 0], [1.0, 0, 0], np.nan, 1.0), ValueError, "NaN"),
    ],
)
def test_bad_input(call, exc, match) -> None:
    with pytest.raises(exc, match=match):
        call()
