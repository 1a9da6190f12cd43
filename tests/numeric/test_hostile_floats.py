"""derivations.numeric under hostile float input: no mutation, tolerances that scale, overflow refused, and
projection only for drift.

Each test failed before the fix it pins:
(a) no public function writes into its input (``dual_quaternion_normalize`` overwrote a single (8,) or (1, 8)
    float64 input and failed on a read-only one);
(b) the unit check of the inverse direction accepts every output of the forward map, for |t| up to 1e12 (a
    fixed 1e-9 on |q . q_eps| refused |t| >= 1e7);
(c) overflow in the inverse direction is refused (it gave zeros, a zero rotation block, infinite translations);
(d) ``on_drift='project'`` is offered and applied only within PROJECTION_LIMIT (it turned 1.5 I into the
    identity, and a homogeneous matrix passed as a 4D rotation into a 68 degree rotation).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from derivations import numeric as nm
from derivations.numeric import (
    cayley_factors_from_rotation4d,
    dual_quaternion_from_homogeneous,
    dual_quaternion_normalize,
    homogeneous_from_dual_quaternion,
    random_transforms,
    screw_parameters_from_dual_quaternion,
)


@pytest.fixture(autouse=True)
def _warnings_are_errors():
    """A RuntimeWarning (overflow, invalid) is a silent garbage result: make it fail the test."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


# --------------------------------------------------------------------------- (a) inputs are never written


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@pytest.mark.parametrize("shape", [(8,), (1, 8), (3, 8)])
def test_normalize_does_not_write_its_input(shape: tuple[int, ...]) -> None:
    dq = np.resize(np.array([2.0, 0, 0, 0, 0, 2.0, 0, 0]), shape).astype(float)
    before = dq.copy()
    out = dual_quaternion_normalize(dq)
    np.testing.assert_array_equal(dq, before)  # the caller's array is untouched
    np.testing.assert_array_equal(out.reshape(-1, 8), np.resize([1.0, 0, 0, 0, 0, 1.0, 0, 0], (out.size // 8, 8)))
    np.testing.assert_array_equal(dual_quaternion_normalize(_frozen(before)), out)  # read-only input is fine


def test_no_public_function_writes_its_input() -> None:
    t = random_transforms(20, seed=3)
    t[4, :3, :3] *= 1 + 1e-6  # drift, so that on_drift="project" has work to do
    dq = dual_quaternion_from_homogeneous(t, on_drift="project")
    dq_off = dq * 1.001  # off the unit conditions
    s = np.einsum("nij,njk->nik", t, t)  # not a 4D rotation; only read
    for fn, arg, kwargs in [
        (dual_quaternion_from_homogeneous, t, {"on_drift": "project"}),
        (homogeneous_from_dual_quaternion, dq_off, {"on_drift": "project"}),
        (screw_parameters_from_dual_quaternion, dq_off, {"on_drift": "project"}),
        (dual_quaternion_normalize, dq_off, {}),
        (cayley_factors_from_rotation4d, np.eye(4)[None].repeat(3, axis=0) * 1.001, {"on_drift": "project"}),
    ]:
        frozen = _frozen(arg)
        fn(frozen, **kwargs)  # a read-only array is accepted ...
        writable = np.array(arg)
        fn(writable, **kwargs)
        np.testing.assert_array_equal(writable, arg)  # ... and a writable one is not modified
    assert s.shape == (20, 4, 4)


# --------------------------------------------------------------------------- (b) the unit check scales with |t|


@pytest.mark.parametrize("size", [1e6, 1e8, 1e12])
def test_forward_output_is_accepted_back_for_large_translations(size: float) -> None:
    t = random_transforms(2000, seed=int(np.log10(size)))
    direction = t[:, :3, 3] / np.linalg.norm(t[:, :3, 3], axis=1, keepdims=True)
    t[:, :3, 3] = size * direction
    dq = dual_quaternion_from_homogeneous(t)
    back = homogeneous_from_dual_quaternion(dq)  # refused before for |t| >= 1e7
    np.testing.assert_allclose(back[:, :3, :3], t[:, :3, :3], atol=1e-14)
    np.testing.assert_allclose(back[:, :3, 3], t[:, :3, 3], rtol=0, atol=size * 1e-14)
    p = screw_parameters_from_dual_quaternion(dq)  # the same unit check
    assert np.isfinite(p.theta).all()


def test_unit_check_still_refuses_a_dual_part_off_the_unit_conditions() -> None:
    t = random_transforms(1, seed=0)[0]
    t[:3, 3] = (1e8, 0, 0)
    dq = dual_quaternion_from_homogeneous(t)
    bad = dq.copy()
    bad[4:] += 1e-3 * np.abs(bad[4:]).max() * bad[:4]  # q . q_eps = 1e-3 |q_eps|: no rounding error
    with pytest.raises(ValueError, match=r"not a unit dual quaternion: .* = 0\.001 at batch index \(\) exceeds tol"):
        homogeneous_from_dual_quaternion(bad)


# --------------------------------------------------------------------------- (c) overflow in the inverse direction


@pytest.mark.parametrize("big", [1e155, 1e200, 1e300])
def test_normalize_refuses_overflow(big: float) -> None:
    with pytest.raises(ValueError, match=r"dual quaternion: overflow at batch index \(\): \|q\|\^2 is beyond float64"):
        dual_quaternion_normalize([big, 0, 0, 0, 0, 0, 0, 0])


def test_inverse_direction_refuses_overflow() -> None:
    with pytest.raises(ValueError, match=r"not a unit dual quaternion: .* and the projection limit"):
        homogeneous_from_dual_quaternion([1e155, 0, 0, 0, 0, 0, 0, 0], on_drift="project")  # was a zero block
    with pytest.raises(ValueError, match=r"overflow at batch index \(1,\): the translation 2 q_eps q\* is beyond"):
        homogeneous_from_dual_quaternion([[1.0, 0, 0, 0, 0, 0, 0, 0], [1.0, 0, 0, 0, 0, 1e308, 0, 0]])
    with pytest.raises(ValueError, match=r"overflow at batch index \(\)"):
        screw_parameters_from_dual_quaternion([1.0, 0, 0, 0, 0, 1e308, 0, 0])
    with pytest.raises(ValueError, match=r"overflow at batch index \(\): the normalized dual part"):
        dual_quaternion_normalize([1e-160, 0, 0, 0, 0, 1e200, 0, 0])  # p_eps / |p| overflows


def test_large_but_representable_dual_parts_are_exact() -> None:
    out = homogeneous_from_dual_quaternion([1.0, 0, 0, 0, 0, 1e300, 0, 0])
    assert out[0, 3] == 2e300


# --------------------------------------------------------------------------- (d) projection only for drift


def test_gross_non_rotation_is_not_offered_projection() -> None:
    t = np.eye(4)
    t[:3, :3] *= 1.5  # max |R^T R - I| = 1.25
    for policy in ("raise", "project"):
        with pytest.raises(
            ValueError, match=r"not a rotation: max \|R\^T R - I\| = 1\.25 .*projection limit 0\.1"
        ) as e:
            dual_quaternion_from_homogeneous(t, on_drift=policy)
        assert "pass on_drift" not in str(e.value)


def test_homogeneous_matrix_is_not_projected_as_a_4d_rotation() -> None:
    t = np.eye(4)
    t[0, 3] = 5.0  # a translation: not a 4D rotation at all
    for policy in ("raise", "project"):
        with pytest.raises(ValueError, match=r"not a rotation: max \|S\^T S - I\| = 25 .*either on_drift policy"):
            cayley_factors_from_rotation4d(t, on_drift=policy)


def test_dual_quaternion_far_from_unit_is_not_normalized_silently() -> None:
    with pytest.raises(
        ValueError, match=r"not a unit dual quaternion: max\(\| \|q\|\^2 - 1 \|.* = 24 .*projection limit"
    ):
        homogeneous_from_dual_quaternion([5.0, 0, 0, 0, 0, 0, 0, 0], on_drift="project")
    # within the limit, "project" still normalizes
    m = homogeneous_from_dual_quaternion([1.01, 0, 0, 0, 0, 0, 0, 0], on_drift="project")
    np.testing.assert_allclose(m, np.eye(4), atol=1e-15)


def test_drift_within_the_limit_is_offered_and_projected() -> None:
    t = random_transforms(3, seed=1)
    t[1, :3, :3] *= 1.04  # max |R^T R - I| = 0.0816 < 0.1
    with pytest.raises(ValueError, match=r"drift from a rotation: .* pass on_drift='project'"):
        dual_quaternion_from_homogeneous(t)
    dq = dual_quaternion_from_homogeneous(t, on_drift="project")
    t[1, :3, :3] /= 1.04
    np.testing.assert_allclose(dq, dual_quaternion_from_homogeneous(t), atol=1e-14)
    assert nm.PROJECTION_LIMIT == 0.1  # the documented limit (docs/numeric.md)
