"""pytransform3d's own dual-quaternion tests, adapted to call this toolkit; then cross-checks on 10^4 pairs.

Source: the pytransform3d 3.18.0 source distribution, ``pytransform3d/transformations/test/
test_dual_quaternion.py``, ``test_pq.py``, ``test_screws.py``, ``test_transform.py`` and
``pytransform3d/trajectories/test/test_trajectories.py`` (the tests that mention dual quaternions; same
names, same seeds).  pytransform3d still builds the random inputs, the ground truths that are not dual
quaternions (``transform_sclerp``, ``transform_power``, exponential coordinates of matrices) and its assertion
helpers; the functions under test are ours:

=================================================  ====================================================
pytransform3d                                      this toolkit
=================================================  ====================================================
concatenate_dual_quaternions, batch_concatenate_*  numeric_dq.dual_quaternion_product
dq_q_conj, batch_dq_q_conj / dq_conj               numeric_dq.dual_quaternion_conjugate(kind=...)
dq_prod_vector, batch_dq_prod_vector               numeric_dq.dual_quaternion_apply
dual_quaternion_sclerp, dual_quaternions_sclerp    numeric_dq.dual_quaternion_sclerp
dual_quaternion_power, dual_quaternions_power      numeric_dq.dual_quaternion_power
dual_quaternion(s)_from_pq(s), pq(s)_from_*        numeric_dq.dual_quaternion_from_pq, pq_from_dual_quaternion
dual_quaternion(s)_from_screw_parameters           numeric_dq.dual_quaternion_from_screw_parameters
screw_parameters_from_dual_quaternion(s)           numeric.screw_parameters_from_dual_quaternion
dual_quaternion(s)_from_transform(s), transform*   numeric.dual_quaternion_from_homogeneous, homogeneous_*
norm_dual_quaternion, dual_quaternion_squared_norm numeric.dual_quaternion_normalize, product with conjugate
=================================================  ====================================================

Design differences, on purpose (each test that meets one says so):

1. The zero dual quaternion, or any dual quaternion with a zero real part, is refused with ValueError;
   pytransform3d's ``check_dual_quaternion`` turns it into the identity (1, 0, 0, 0) + eps (its dual part).
2. A dual quaternion that is not unit (beyond tol = 1e-9: | |q|^2 - 1 |, and |q . q_eps| relative to
   max(1, |q_eps|)) is refused by the motion functions; pytransform3d silently divides by |q| (and keeps a
   non-orthogonal dual part).  Normalizing is explicit: ``numeric.dual_quaternion_normalize`` (the dual norm).
3. Batched functions broadcast their leading dimensions (numpy rules) instead of requiring equal shapes:
   ``dual_quaternions_sclerp(dqs, dqs[:-1], ts)`` with shapes (2, 8), (1, 8) raises in pytransform3d and
   broadcasts here; incompatible shapes still raise ValueError.
4. One function per operation, batched or not: no ``batch_`` twins.
5. The sign of ``dual_quaternion_from_homogeneous`` is the positive root of (63) at Cayley's pivot row (the
   largest |q_k| is positive), pytransform3d's the sign of its rotation-matrix conversion; both are the same
   motion, compared up to sign.
6. There is no ``dual_quaternion_requires_renormalization``; the unit check raises, naming the defect.
7. ``dual_quaternion_from_screw_parameters`` requires a unit ``s_axis`` and ``dual_quaternion_from_pq`` a unit
   quaternion (within 1e-9); pytransform3d normalizes both.  The 8-digit axes printed in
   ``test_dual_quaternions_from_screw_parameters`` are unit to 1e-8 only and are normalized in the test.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_array_almost_equal

from derivations.numeric import (
    dual_quaternion_from_homogeneous,
    dual_quaternion_normalize,
    homogeneous_from_dual_quaternion,
    random_transforms,
    screw_parameters_from_dual_quaternion,
)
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

pt = pytest.importorskip("pytransform3d.transformations")
pr = pytest.importorskip("pytransform3d.rotations")
ptr = pytest.importorskip("pytransform3d.trajectories")


def squared_norm(dq: np.ndarray) -> np.ndarray:
    """(|q|^2, 2 q . q_eps): the real and dual scalar parts of dq dq* (pytransform3d's dual_quaternion_squared_norm)."""
    prod = dual_quaternion_product(dq, dual_quaternion_conjugate(dq))
    return prod[..., [0, 4]]


# ---------------------------------------------------------------- transformations/test/test_dual_quaternion.py


def test_check_dual_quaternion():
    with pytest.raises(ValueError, match="expected shape"):
        dual_quaternion_log([0, 0])
    with pytest.raises(ValueError, match="expected shape"):
        dual_quaternion_log([[0, 0]])
    # difference 1: pytransform3d's check_dual_quaternion([0] * 8) returns the identity; refused here
    with pytest.raises(ValueError, match="zero real part"):
        dual_quaternion_log([0] * 8)
    dq5 = np.array([0.94508498, 0.0617101, -0.06483886, 0.31432811, -0.07743254, 0.04985168, -0.26119618, 0.1691491])
    dq5_not_orthogonal = np.copy(dq5)
    dq5_not_orthogonal[4:] = np.round(dq5_not_orthogonal[4:], 1)
    # difference 6: "requires renormalization" is the unit check raising
    with pytest.raises(ValueError, match="not a unit dual quaternion"):
        dual_quaternion_apply(dq5_not_orthogonal, [0, 0, 0])


def test_normalize_dual_quaternion():
    dq = np.array([1.0, 0, 0, 0, 0, 0, 0, 0])
    assert_array_almost_equal(squared_norm(dq), [1, 0])
    assert_array_almost_equal(dq, dual_quaternion_normalize(dq))

    # difference 1: pytransform3d normalizes the zero dual quaternion (and a zero real part) to the identity
    for dq in ([0] * 8, [0, 0, 0, 0, 0.3, 0.5, 0, 0.2]):
        assert_array_almost_equal(squared_norm(np.asarray(dq, float)), [0, 0])
        with pytest.raises(ValueError, match="zero real part"):
            dual_quaternion_normalize(dq)

    rng = np.random.default_rng(999)
    for _ in range(5):  # real norm != 1
        A2B = pt.random_transform(rng)
        dq = rng.standard_normal() * dual_quaternion_from_homogeneous(A2B)
        dq_norm = dual_quaternion_normalize(dq)
        pt.assert_unit_dual_quaternion(dq_norm)
        assert_array_almost_equal(dq_norm, pt.norm_dual_quaternion(dq))

    for _ in range(5):  # real and dual quaternion are not orthogonal
        A2B = pt.random_transform(rng)
        dq = dual_quaternion_from_homogeneous(A2B)
        dq_roundoff_error = np.copy(dq)
        dq_roundoff_error[4:] = np.round(dq_roundoff_error[4:], 3)
        with pytest.raises(ValueError, match="not a unit"):  # difference 2 / 6
            dual_quaternion_apply(dq_roundoff_error, [0, 0, 0])
        dq_norm = dual_quaternion_normalize(dq_roundoff_error)
        pt.assert_unit_dual_quaternion(dq_norm)
        assert_array_almost_equal(squared_norm(dq_norm), [1, 0])
        dual_quaternion_apply(dq_norm, [0, 0, 0])  # accepted: unit
        assert_array_almost_equal(dq, dq_norm, decimal=3)

    for _ in range(50):
        dq = rng.standard_normal(size=8)
        dq_norm = dual_quaternion_normalize(dq)
        assert_array_almost_equal(squared_norm(dq_norm), [1, 0])
        pt.assert_unit_dual_quaternion(dq_norm)


def test_dual_quaternion_double():
    rng = np.random.default_rng(4183)
    A2B = pt.random_transform(rng)
    dq = dual_quaternion_from_homogeneous(A2B)
    dq_double = -dq  # pytransform3d's dual_quaternion_double
    pt.assert_unit_dual_quaternion_equal(dq, dq_double)
    assert_array_almost_equal(A2B, homogeneous_from_dual_quaternion(dq_double))


def test_dual_quaternion_concatenation():
    rng = np.random.default_rng(1000)
    for _ in range(5):
        A2B = pt.random_transform(rng)
        B2C = pt.random_transform(rng)
        A2C = pt.concat(A2B, B2C)
        dq1 = dual_quaternion_from_homogeneous(A2B)
        dq2 = dual_quaternion_from_homogeneous(B2C)
        dq3 = dual_quaternion_product(dq2, dq1)
        A2C2 = homogeneous_from_dual_quaternion(dq3)
        assert_array_almost_equal(A2C, A2C2)


def test_dual_quaternion_applied_to_point():
    rng = np.random.default_rng(1000)
    for _ in range(5):
        p_A = pr.random_vector(rng, 3)
        A2B = pt.random_transform(rng)
        dq = dual_quaternion_from_homogeneous(A2B)
        p_B = dual_quaternion_apply(dq, p_A)
        assert_array_almost_equal(p_B, pt.transform(A2B, pt.vector_to_point(p_A))[:3])


def test_dual_quaternion_sclerp_same_dual_quaternions():
    rng = np.random.default_rng(19)
    pose = pt.random_transform(rng)
    dq = dual_quaternion_from_homogeneous(pose)
    dq2 = dual_quaternion_sclerp(dq, dq, 0.5)
    assert_array_almost_equal(dq, dq2)


def test_dual_quaternion_sclerp():
    rng = np.random.default_rng(22)
    pose1 = pt.random_transform(rng)
    pose2 = pt.random_transform(rng)
    dq1 = dual_quaternion_from_homogeneous(pose1)
    dq2 = dual_quaternion_from_homogeneous(pose2)

    n_steps = 100

    # Ground truth: screw linear interpolation (pytransform3d, on matrices)
    pose12pose2 = pt.concat(pose2, pt.invert_transform(pose1))
    Stheta = pt.exponential_coordinates_from_transform(pose12pose2)
    offsets = np.array([pt.transform_from_exponential_coordinates(Stheta * t) for t in np.linspace(0, 1, n_steps)])
    interpolated_poses = np.array([pt.concat(offset, pose1) for offset in offsets])

    # Dual quaternion ScLERP (ours), batched over t
    sclerp_interpolated_dqs = dual_quaternion_sclerp(dq1, dq2, np.linspace(0, 1, n_steps))
    sclerp_interpolated_poses_from_dqs = homogeneous_from_dual_quaternion(sclerp_interpolated_dqs)

    # Transformation matrix ScLERP (pytransform3d)
    sclerp_interpolated_transforms = np.array(
        [pt.transform_sclerp(pose1, pose2, t) for t in np.linspace(0, 1, n_steps)]
    )

    for t in range(n_steps):
        assert_array_almost_equal(interpolated_poses[t], sclerp_interpolated_poses_from_dqs[t])
        assert_array_almost_equal(interpolated_poses[t], sclerp_interpolated_transforms[t])


def test_dual_quaternion_sclerp_sign_ambiguity():
    n_steps = 10
    rng = np.random.default_rng(2323)
    T1 = pt.random_transform(rng)
    dq1 = dual_quaternion_from_homogeneous(T1)
    dq2 = np.copy(dq1)

    if np.sign(dq1[0]) != np.sign(dq2[0]):
        dq2 *= -1.0
    traj_q = dual_quaternion_sclerp(dq1, dq2, np.linspace(0, 1, n_steps))
    path_length = np.sum([np.linalg.norm(r - s) for r, s in zip(traj_q[:-1], traj_q[1:])])

    dq2 *= -1.0
    traj_q_opposing = dual_quaternion_sclerp(dq1, dq2, np.linspace(0, 1, n_steps))
    path_length_opposing = np.sum([np.linalg.norm(r - s) for r, s in zip(traj_q_opposing[:-1], traj_q_opposing[1:])])

    assert path_length_opposing == path_length


def test_compare_dual_quaternion_and_transform_power():
    rng = np.random.default_rng(44329)
    for _ in range(20):
        t = rng.normal()
        A2B = pt.random_transform(rng)
        dq = dual_quaternion_from_homogeneous(A2B)
        assert_array_almost_equal(
            pt.transform_power(A2B, t), homogeneous_from_dual_quaternion(dual_quaternion_power(dq, t))
        )


def test_screw_parameters_from_dual_quaternion():
    dq = np.array([1, 0, 0, 0, 0, 0, 0, 0])
    q, s_axis, h, theta = screw_parameters_from_dual_quaternion(dq)
    assert_array_almost_equal(q, np.zeros(3))
    assert_array_almost_equal(s_axis, np.array([1, 0, 0]))
    assert np.isinf(h)
    assert pytest.approx(theta) == 0

    dq = dual_quaternion_from_pq(np.array([1.2, 1.3, 1.4, 1, 0, 0, 0]))
    q, s_axis, h, theta = screw_parameters_from_dual_quaternion(dq)
    assert_array_almost_equal(q, np.zeros(3))
    assert_array_almost_equal(s_axis, pr.norm_vector(np.array([1.2, 1.3, 1.4])))
    assert np.isinf(h)
    assert pytest.approx(theta) == np.linalg.norm(np.array([1.2, 1.3, 1.4]))

    rng = np.random.default_rng(1001)
    quat = pr.random_quaternion(rng)
    a = pr.axis_angle_from_quaternion(quat)
    dq = dual_quaternion_from_pq(np.r_[0, 0, 0, quat])
    q, s_axis, h, theta = screw_parameters_from_dual_quaternion(dq)
    assert_array_almost_equal(q, np.zeros(3))
    assert_array_almost_equal(s_axis, a[:3])
    assert_array_almost_equal(h, 0)
    assert_array_almost_equal(theta, a[3])

    for _ in range(5):
        A2B = pt.random_transform(rng)
        dq = dual_quaternion_from_homogeneous(A2B)
        Stheta = pt.exponential_coordinates_from_transform(A2B)
        S, theta = pt.screw_axis_from_exponential_coordinates(Stheta)
        q, s_axis, h = pt.screw_parameters_from_screw_axis(S)
        q2, s_axis2, h2, theta2 = screw_parameters_from_dual_quaternion(dq)
        pt.assert_screw_parameters_equal(q, s_axis, h, theta, q2, s_axis2, float(h2), float(theta2))


# ---------------------------------------------------------------- transformations/test/test_pq.py, test_screws.py,
# ---------------------------------------------------------------- test_transform.py


def test_conversions_between_dual_quternion_and_pq():
    rng = np.random.default_rng(1000)
    for _ in range(5):
        pq = pr.random_vector(rng, 7)
        pq[3:] /= np.linalg.norm(pq[3:])
        dq = dual_quaternion_from_pq(pq)
        pq2 = pq_from_dual_quaternion(dq)
        assert_array_almost_equal(pq, pq2)
        dq2 = dual_quaternion_from_pq(pq2)
        pt.assert_unit_dual_quaternion_equal(dq, dq2)


def test_dual_quaternion_from_screw_parameters():
    dq = dual_quaternion_from_screw_parameters(np.zeros(3), np.array([1, 0, 0]), np.inf, 0.0)
    assert_array_almost_equal(dq, np.array([1, 0, 0, 0, 0, 0, 0, 0]))

    s_axis = pr.norm_vector(np.array([2.3, 2.4, 2.5]))
    dq = dual_quaternion_from_screw_parameters(np.zeros(3), s_axis, np.inf, 3.6)
    pq = pq_from_dual_quaternion(dq)
    assert_array_almost_equal(pq, np.r_[s_axis * 3.6, 1, 0, 0, 0])

    s_axis = pr.norm_vector(np.array([2.4, 2.5, 2.6]))
    dq = dual_quaternion_from_screw_parameters(np.zeros(3), s_axis, 0.0, 4.1)
    pq = pq_from_dual_quaternion(dq)
    assert_array_almost_equal(pq[:3], [0, 0, 0])
    assert_array_almost_equal(pr.axis_angle_from_quaternion(pq[3:]), pr.norm_axis_angle(np.r_[s_axis, 4.1]))

    rng = np.random.default_rng(1001)
    for _ in range(5):
        A2B = pt.random_transform(rng)
        Stheta = pt.exponential_coordinates_from_transform(A2B)
        S, theta = pt.screw_axis_from_exponential_coordinates(Stheta)
        q, s_axis, h = pt.screw_parameters_from_screw_axis(S)
        dq = dual_quaternion_from_screw_parameters(q, s_axis, h, theta)
        pt.assert_unit_dual_quaternion(dq)
        dq_expected = dual_quaternion_from_homogeneous(A2B)
        pt.assert_unit_dual_quaternion_equal(dq, dq_expected)


def test_conversions_between_dual_quaternion_and_transform():
    rng = np.random.default_rng(1000)
    for _ in range(5):
        A2B = pt.random_transform(rng)
        dq = dual_quaternion_from_homogeneous(A2B)
        A2B2 = homogeneous_from_dual_quaternion(dq)
        assert_array_almost_equal(A2B, A2B2)
        dq2 = dual_quaternion_from_homogeneous(A2B2)
        pt.assert_unit_dual_quaternion_equal(dq, dq2)
    for _ in range(5):
        p = pr.random_vector(rng, 3)
        q = pr.random_quaternion(rng)
        dq = dual_quaternion_from_pq(np.hstack((p, q)))
        A2B = homogeneous_from_dual_quaternion(dq)
        dq2 = dual_quaternion_from_homogeneous(A2B)
        pt.assert_unit_dual_quaternion_equal(dq, dq2)  # difference 5: equal up to sign
        A2B2 = homogeneous_from_dual_quaternion(dq2)
        assert_array_almost_equal(A2B, A2B2)


# ---------------------------------------------------------------- trajectories/test/test_trajectories.py


@pytest.mark.parametrize(("seed", "shape"), [(844, ()), (845, (20,)), (846, (5, 5))])
def test_dual_quaternions_from_pqs(seed, shape):
    rng = np.random.default_rng(seed)
    pqs = rng.standard_normal(size=(*shape, 7))
    pqs[..., 3:] /= np.linalg.norm(pqs[..., 3:], axis=-1)[..., np.newaxis]
    dqs = dual_quaternion_from_pq(pqs)
    pqs2 = pq_from_dual_quaternion(dqs)
    for pq, pq2 in zip(pqs.reshape(-1, 7), pqs2.reshape(-1, 7)):
        assert_array_almost_equal(pq[:3], pq2[:3])
        pr.assert_quaternion_equal(pq[3:], pq2[3:])


@pytest.mark.parametrize(("seed", "shape"), [(847, ()), (848, (2, 2))])
def test_batch_concatenate_dual_quaternions(seed, shape):
    rng = np.random.default_rng(seed)
    pqs = rng.standard_normal(size=(2, *shape, 7))
    pqs[..., 3:] /= np.linalg.norm(pqs[..., 3:], axis=-1)[..., np.newaxis]
    dqs = dual_quaternion_from_pq(pqs)
    dqs_result = dual_quaternion_product(dqs[0], dqs[1])  # difference 4: one function, batched
    for dq_result, dq1, dq2 in zip(dqs_result.reshape(-1, 8), dqs[0].reshape(-1, 8), dqs[1].reshape(-1, 8)):
        assert_array_almost_equal(pt.concatenate_dual_quaternions(dq1, dq2), dq_result)


@pytest.mark.parametrize(("seed", "shape"), [(849, ()), (850, (3, 4))])
def test_batch_dual_quaternion_vector_product(seed, shape):
    rng = np.random.default_rng(seed)
    pqs = rng.standard_normal(size=(*shape, 7))
    pqs[..., 3:] /= np.linalg.norm(pqs[..., 3:], axis=-1)[..., np.newaxis]
    dqs = dual_quaternion_from_pq(pqs)
    V = rng.standard_normal(size=(*shape, 3))
    V_transformed = dual_quaternion_apply(dqs, V)
    assert V_transformed.shape == (*shape, 3)
    for v_t, dq, v in zip(V_transformed.reshape(-1, 3), dqs.reshape(-1, 8), V.reshape(-1, 3)):
        assert_array_almost_equal(v_t, pt.dq_prod_vector(dq, v))


@pytest.mark.parametrize(("seed", "shape"), [(851, ()), (852, (3, 4, 5))])
def test_batch_conversions_dual_quaternions_transforms(seed, shape):
    rng = np.random.default_rng(seed)
    pqs = rng.standard_normal(size=(*shape, 7))
    pqs[..., 3:] /= np.linalg.norm(pqs[..., 3:], axis=-1)[..., np.newaxis]
    dqs = dual_quaternion_from_pq(pqs)
    A2Bs = homogeneous_from_dual_quaternion(dqs)
    dqs2 = dual_quaternion_from_homogeneous(A2Bs)
    for dq1, dq2 in zip(dqs.reshape(-1, 8), dqs2.reshape(-1, 8)):
        pt.assert_unit_dual_quaternion_equal(dq1, dq2)
    assert_array_almost_equal(A2Bs, homogeneous_from_dual_quaternion(dqs2))


def test_screw_parameters_from_dual_quaternions():
    case_idx0 = np.array([1, 0, 0, 0, 0, 0, 0, 0])
    case_idx1 = np.array([[1.0, 0.0, 0.0, 0.0, 0.0, 0.6, 0.65, 0.7]])
    dqs = np.vstack([case_idx0, case_idx1])
    q, s_axis, h, theta = screw_parameters_from_dual_quaternion(dqs)
    assert_array_almost_equal(q[0], np.zeros(3))
    assert_array_almost_equal(s_axis[0], np.array([1, 0, 0]))
    assert np.isinf(h[0])
    assert pytest.approx(theta[0]) == 0
    assert_array_almost_equal(q[1], np.zeros(3))
    assert_array_almost_equal(s_axis[1], pr.norm_vector(np.array([1.2, 1.3, 1.4])))
    assert np.isinf(h[1])
    assert pytest.approx(theta[1]) == np.linalg.norm(np.array([1.2, 1.3, 1.4]))

    rng = np.random.default_rng(83343)
    dqs = dual_quaternion_from_homogeneous(np.array([pt.random_transform(rng) for _ in range(10)])).reshape(5, 2, -1)
    qs, s_axes, hs, thetas = screw_parameters_from_dual_quaternion(dqs)
    for q, s_axis, h, theta, dq in zip(
        qs.reshape(10, -1), s_axes.reshape(10, -1), hs.reshape(10), thetas.reshape(10), dqs.reshape(10, -1)
    ):
        q2, s_axis2, h2, theta2 = pt.screw_parameters_from_dual_quaternion(dq)
        assert_array_almost_equal(q, q2)
        assert_array_almost_equal(s_axis, s_axis2)
        assert pytest.approx(h) == h2
        assert pytest.approx(theta) == theta2


def test_dual_quaternions_from_screw_parameters():
    qs = np.zeros((3, 3))
    s_axis = np.array([[1, 0, 0], [0.55297409, 0.57701644, 0.6010588], [0.55396089, 0.5770426, 0.6001243]])
    s_axis /= np.linalg.norm(s_axis, axis=1, keepdims=True)  # difference 7: the printed 8 digits are unit to 1e-8
    hs = np.array([np.inf, np.inf, 0.0])
    thetas = np.array([0.0, 3.6, 4.1])
    dqs = dual_quaternion_from_screw_parameters(qs, s_axis, hs, thetas)
    pqs = pq_from_dual_quaternion(dqs)
    assert_array_almost_equal(dqs[0], np.array([1, 0, 0, 0, 0, 0, 0, 0]))
    assert_array_almost_equal(pqs[1], np.r_[s_axis[1] * thetas[1], 1, 0, 0, 0])
    assert_array_almost_equal(pqs[2, :3], [0, 0, 0])

    rng = np.random.default_rng(83323)
    dqs = np.array([dual_quaternion_from_homogeneous(pt.random_transform(rng)) for _ in range(18)])
    for batch in (dqs[0], dqs, dqs.reshape(6, 3, 8)):
        dqs2 = dual_quaternion_from_screw_parameters(*screw_parameters_from_dual_quaternion(batch))
        for dq1, dq2 in zip(batch.reshape(-1, 8), dqs2.reshape(-1, 8)):
            pt.assert_unit_dual_quaternion_equal(dq1, dq2)


def test_dual_quaternions_sclerp_same_dual_quaternions():
    rng = np.random.default_rng(19)
    dq0 = dual_quaternion_from_homogeneous(pt.random_transform(rng))
    dq1 = dual_quaternion_from_homogeneous(pt.random_transform(rng))
    dqs = np.vstack([dq0, dq1])
    ts = np.array([0.5, 0.8])
    assert_array_almost_equal(dqs, dual_quaternion_sclerp(dqs, dqs, ts))
    # difference 3: (2, 8) with (1, 8) broadcasts; pytransform3d raises "must have the same shape"
    assert dual_quaternion_sclerp(dqs, dqs[:-1], ts).shape == (2, 8)
    with pytest.raises(ValueError, match="shape mismatch"):
        dual_quaternion_sclerp(np.vstack([dqs, dqs[:1]]), dqs, ts)
    # a scalar t broadcasts too (pytransform3d: "same number of elements")
    assert dual_quaternion_sclerp(dqs, dqs, ts[0]).shape == (2, 8)


def test_dual_quaternions_sclerp():
    rng = np.random.default_rng(4832238)
    Ts = np.array([pt.random_transform(rng) for _ in range(20)])
    dqs_start = dual_quaternion_from_homogeneous(Ts).reshape(5, 4, -1)
    dqs_end = dual_quaternion_from_homogeneous(Ts).reshape(5, 4, -1)
    ts = np.linspace(0, 1, 20).reshape(5, 4)
    dqs_int = dual_quaternion_sclerp(dqs_start, dqs_end, ts)
    assert dqs_int.shape == (5, 4, 8)
    for dq_start, dq_end, t, dq_int in zip(
        dqs_start.reshape(-1, 8), dqs_end.reshape(-1, 8), ts.reshape(-1), dqs_int.reshape(-1, 8)
    ):
        pt.assert_unit_dual_quaternion_equal(dq_int, pt.dual_quaternion_sclerp(dq_start, dq_end, t))
    pt.assert_unit_dual_quaternion_equal(
        pt.dual_quaternion_sclerp(dqs_start[0, 0], dqs_end[0, 0], ts[0, 0]),
        dual_quaternion_sclerp(dqs_start[0, 0], dqs_end[0, 0], ts[0, 0]),
    )


def test_batch_dq_q_conj():
    rng = np.random.default_rng(48338)
    Ts = np.array([pt.random_transform(rng) for _ in range(20)])
    dqs = dual_quaternion_from_homogeneous(Ts).reshape(5, 4, -1)
    assert_array_almost_equal(
        homogeneous_from_dual_quaternion(dual_quaternion_product(dqs[0, 0], dual_quaternion_conjugate(dqs[0, 0]))),
        np.eye(4),
    )
    dqs_id = dual_quaternion_product(dqs, dual_quaternion_conjugate(dqs))
    for ident in homogeneous_from_dual_quaternion(dqs_id).reshape(-1, 4, 4):
        assert_array_almost_equal(ident, np.eye(4))


# ---------------------------------------------------------------- cross-checks on 10^4 random pairs

N = 10_000
REL = 1e-12


def _rel(ours: np.ndarray, theirs: np.ndarray, *, up_to_sign: bool = False) -> float:
    """max |ours - theirs| / max(1, max |theirs|), per element up to the sign of the double cover if asked."""
    ours, theirs = np.asarray(ours), np.asarray(theirs)
    if up_to_sign:
        s = np.where(np.sum(ours * theirs, axis=-1) < 0, -1.0, 1.0)[..., None]
        theirs = theirs * s
    scale = np.maximum(1.0, np.max(np.abs(theirs), axis=-1))
    return float(np.max(np.max(np.abs(ours - theirs), axis=-1) / scale))


@pytest.fixture(scope="module")
def pairs() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    a = dual_quaternion_from_homogeneous(random_transforms(N, seed=101))
    b = dual_quaternion_from_homogeneous(random_transforms(N, seed=202))
    points = np.random.default_rng(303).normal(scale=3.0, size=(N, 3))
    return a, b, points


def test_cross_check_product_and_apply(pairs) -> None:
    a, b, points = pairs
    assert _rel(dual_quaternion_product(a, b), ptr.batch_concatenate_dual_quaternions(a, b)) < REL
    assert _rel(dual_quaternion_apply(a, points), ptr.batch_dq_prod_vector(a, points)) < REL
    assert _rel(dual_quaternion_conjugate(a), ptr.batch_dq_q_conj(a)) == 0.0
    assert _rel(dual_quaternion_conjugate(a, "combined"), ptr.batch_dq_conj(a)) == 0.0


@pytest.mark.parametrize("t", [0.0, 0.25, 0.5, 1.0])
def test_cross_check_sclerp(pairs, t: float) -> None:
    a, b, _ = pairs
    ts = np.full(N, t)
    assert _rel(dual_quaternion_sclerp(a, b, ts), ptr.dual_quaternions_sclerp(a, b, ts), up_to_sign=True) < REL


def test_cross_check_exp_log_and_screw_parameters(pairs) -> None:
    a, _, _ = pairs
    assert _rel(dual_quaternion_exp(dual_quaternion_log(a)), a, up_to_sign=True) < REL
    # screw parameters from the log: theta = |omega theta|, s = omega, d = s . v theta, point = s x moment
    q, s_axis, h, theta = ptr.screw_parameters_from_dual_quaternions(a)
    log = dual_quaternion_log(a)
    th = np.linalg.norm(log[:, :3], axis=1)
    s = log[:, :3] / th[:, None]
    d = np.einsum("nk,nk->n", s, log[:, 3:])
    moment = (log[:, 3:] - d[:, None] * s) / th[:, None]
    assert np.max(np.abs(th - theta)) < REL * np.pi
    assert _rel(s, s_axis) < REL
    assert _rel(d / th, h) < REL * 1e2  # pitch: d / theta, conditioned by 1 / theta
    assert _rel(np.cross(s, moment), q) < REL * 1e2
    assert _rel(dual_quaternion_from_screw_parameters(q, s_axis, h, theta), a, up_to_sign=True) < REL
    assert _rel(dual_quaternion_power(a, 0.3), ptr.dual_quaternions_power(a, np.full(N, 0.3)), up_to_sign=True) < REL


def test_cross_check_pq(pairs) -> None:
    a, _, _ = pairs
    pqs = ptr.pqs_from_dual_quaternions(a)
    ours = pq_from_dual_quaternion(a)
    assert _rel(ours[:, :3], pqs[:, :3]) < REL
    assert _rel(ours[:, 3:], pqs[:, 3:], up_to_sign=True) < REL
    assert _rel(dual_quaternion_from_pq(pqs), ptr.dual_quaternions_from_pqs(pqs)) < REL


def test_cross_check_dqrobotics(pairs) -> None:
    """dqrobotics (C++, test-only): product, conjugate, translation, the rotation part of log, on 10^4 pairs."""
    dqr = pytest.importorskip("dqrobotics")
    a, b, _ = pairs
    a = np.where(a[:, :1] < 0, -a, a)  # dqrobotics' log does not take the short way: give it w >= 0
    prod, prod_aa, conj, trans, log, pw = [], [], [], [], [], []
    for x, y in zip(a, b):
        dx, dy = dqr.DQ(x), dqr.DQ(y)
        prod.append(dqr.vec8(dx * dy))
        conj.append(dqr.vec8(dqr.conj(dx)))
        trans.append(dqr.vec4(dqr.translation(dx))[1:])
        log.append(dqr.vec8(dqr.log(dx)))
        pw.append(dqr.vec8(dqr.pow(dx, 1.0)))
        prod_aa.append(dqr.vec8(dx * dx))
    assert _rel(dual_quaternion_product(a, b), np.array(prod)) < REL
    assert _rel(dual_quaternion_conjugate(a), np.array(conj)) == 0.0
    assert _rel(pq_from_dual_quaternion(a)[:, :3], np.array(trans)) < REL
    log = np.array(log)
    # dqrobotics' log is (theta n + eps t) / 2, not the screw log (theta^ n^) / 2 of (55): the real parts agree
    assert _rel(dual_quaternion_log(a)[:, :3] / 2, log[:, 1:4]) < REL
    assert _rel(pq_from_dual_quaternion(a)[:, :3] / 2, log[:, 5:]) < REL
    # dqrobotics' pow(x, t) is exp(t log x) with that log, which is not the group power (pow(x, 2) != x x for
    # a general screw): compared where the two agree, at t = 1, and ours is checked to be the group power
    assert _rel(dual_quaternion_power(a, 1.0), np.array(pw), up_to_sign=True) < REL
    assert _rel(dual_quaternion_power(a, 2.0), np.array(prod_aa), up_to_sign=True) < REL
