"""The serial chain of Section VI as a product of screw motions, (38)-(39), and its Jacobian; exp, log, power and
ScLERP of homogeneous transforms.

A chain of n joints is given by the screws xi_k = (omega_k, v_k) of its joints in the base frame at the zero
configuration (pytransform3d's screw axes, (..., n, 6): a revolute joint about the line through p with unit
direction omega has v = p x omega, the moment of the line; a prismatic joint along omega has (0, omega)), and
the pose of the end at the zero configuration, ``home`` (8,).  Its pose at joint values theta is the product
of the screw motions of (38):

    x(theta) = exp(theta_1 xi_1 / 2) exp(theta_2 xi_2 / 2) ... exp(theta_n xi_n / 2) home,

each factor the dual quaternion (55) of a screw by theta_k about (or along) its axis.  Since
d/dtheta exp(theta xi / 2) = (xi / 2) exp(theta xi / 2),

    dx/dtheta_k = P_{k-1} (xi_k / 2) P_{k-1}* x,   P_{k-1} = exp(theta_1 xi_1 / 2) ... exp(theta_{k-1} xi_{k-1} / 2),

the 8 x n pose Jacobian (dqrobotics' ``pose_jacobian``); the columns Ad(P_{k-1}) xi_k form the spatial
(twist) Jacobian.  Every product, exp and adjoint is a generated kernel of :mod:`derivations.numeric.dual_quaternion`.

>>> import numpy as np
>>> screws = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]])     # two revolute joints, a planar arm
>>> home = np.array([1, 0, 0, 0, 0, 1, 0, 0])                        # the end at (2, 0, 0)
>>> x = chain_forward(screws, [np.pi / 2, 0.0], home)
>>> pq_from_dual_quaternion(x)[:3].round(12).tolist()               # turned to (0, 2, 0)
[0.0, 2.0, 0.0]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import real_array
from ._transforms import dual_quaternion_from_homogeneous, homogeneous_from_dual_quaternion
from .dual_quaternion import (
    dual_quaternion_adjoint,
    dual_quaternion_conjugate,
    dual_quaternion_exp,
    dual_quaternion_log,
    dual_quaternion_power,
    dual_quaternion_product,
    dual_quaternion_sclerp,
    pq_from_dual_quaternion,
)

__all__ = [
    "chain_forward",
    "chain_jacobian",
    "chain_twist_jacobian",
    "homogeneous_exp",
    "homogeneous_log",
    "homogeneous_power",
    "homogeneous_sclerp",
    "pq_from_dual_quaternion",
]

FloatArray = NDArray[np.float64]
_IDENTITY = np.array([1.0, 0, 0, 0, 0, 0, 0, 0])


def _chain_inputs(screws: ArrayLike, angles: ArrayLike, home: ArrayLike | None) -> tuple[FloatArray, ...]:
    s = real_array(screws, "screws", "(n, 6)").astype(np.float64)
    if s.ndim != 2 or s.shape[1] != 6:
        raise ValueError(f"screws: expected shape (n, 6), one screw (omega, v) per joint; got {s.shape}")
    th = real_array(angles, "angles", "(..., n)").astype(np.float64)
    if th.ndim < 1 or th.shape[-1] != s.shape[0]:
        raise ValueError(f"angles: expected shape (..., {s.shape[0]}), one value per joint; got {th.shape}")
    if not (np.isfinite(s).all() and np.isfinite(th).all()):
        raise ValueError("screws and angles must be finite")
    norms = np.linalg.norm(s[:, :3], axis=1)
    revolute = norms > 0
    if (
        not (np.abs(norms[revolute] - 1) <= 1e-9).all()
        or not (np.abs(np.linalg.norm(s[~revolute, 3:], axis=1) - 1) <= 1e-9).all()
    ):
        raise ValueError("screws: omega must be a unit vector (revolute) or zero with v unit (prismatic)")
    m = _IDENTITY if home is None else real_array(home, "home", "(8,)").astype(np.float64)
    if m.shape != (8,):
        raise ValueError(f"home: expected one dual quaternion, shape (8,); got {m.shape}")
    return s, th, m


def _factors(s: FloatArray, th: FloatArray) -> FloatArray:
    """exp(theta_k xi_k / 2), (..., n, 8): the screw motions of (38)."""
    return dual_quaternion_exp(th[..., None] * s)


def chain_forward(screws: ArrayLike, angles: ArrayLike, home: ArrayLike | None = None) -> FloatArray:
    """The pose x(theta) = exp(theta_1 xi_1 / 2) ... exp(theta_n xi_n / 2) home of a serial chain, (38)-(39).

    Parameters
    ----------
    screws : array_like, shape (n, 6)
        the joints' screws (omega, v) in the base frame at theta = 0 (see the module docstring).
    angles : array_like, shape (..., n)
        joint values (radians for revolute joints, lengths for prismatic ones); leading axes are a batch.
    home : array_like, shape (8,), optional
        the end's pose at theta = 0 (default: the identity).

    Returns
    -------
    ndarray, shape (..., 8)

    Examples
    --------
    >>> chain_forward([[0, 0, 0, 1, 0, 0]], [[0.5], [2.0]])[:, 5].tolist()    # a prismatic joint along x
    [0.25, 1.0]
    """
    s, th, m = _chain_inputs(screws, angles, home)
    e = _factors(s, th)
    x = e[..., 0, :]
    for k in range(1, s.shape[0]):
        x = dual_quaternion_product(x, e[..., k, :])
    return dual_quaternion_product(x, m)


def chain_jacobian(screws: ArrayLike, angles: ArrayLike, home: ArrayLike | None = None) -> FloatArray:
    """The pose Jacobian dx/dtheta (..., 8, n) of :func:`chain_forward` (dqrobotics' ``pose_jacobian``):
    column k is P_{k-1} (xi_k / 2) P_{k-1}* x (the module docstring).

    >>> J = chain_jacobian([[0, 0, 1, 0, 0, 0]], [0.0], [1, 0, 0, 0, 0, 1, 0, 0])
    >>> J[:, 0].round(12).tolist()
    [0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.5, 0.0]
    """
    s, th, m = _chain_inputs(screws, angles, home)
    e = _factors(s, th)
    x = chain_forward(s, th, m)
    pure = np.zeros((s.shape[0], 8))
    pure[:, 1:4], pure[:, 5:8] = s[:, :3] / 2, s[:, 3:] / 2  # xi_k / 2 as a pure dual quaternion
    cols = []
    p = np.broadcast_to(_IDENTITY, th.shape[:-1] + (8,))
    for k in range(s.shape[0]):
        moved = dual_quaternion_product(dual_quaternion_product(p, pure[k]), dual_quaternion_conjugate(p))
        cols.append(dual_quaternion_product(moved, x))
        p = dual_quaternion_product(p, e[..., k, :])
    return np.stack(cols, axis=-1)


def chain_twist_jacobian(screws: ArrayLike, angles: ArrayLike) -> FloatArray:
    """The spatial Jacobian (..., 6, n): column k is Ad(P_{k-1}) xi_k, the twist of joint k in the base frame.

    >>> chain_twist_jacobian([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]], [np.pi / 2, 0])[:, 1].round(12) + 0.0
    array([0., 0., 1., 1., 0., 0.])
    """
    s, th, _ = _chain_inputs(screws, angles, None)
    e = _factors(s, th)
    p = np.broadcast_to(_IDENTITY, th.shape[:-1] + (8,))
    cols = []
    for k in range(s.shape[0]):
        cols.append(np.einsum("...ij,j->...i", dual_quaternion_adjoint(p), s[k]))
        p = dual_quaternion_product(p, e[..., k, :])
    return np.stack(cols, axis=-1)


# --------------------------------------------------------------------------- at the matrix level


def homogeneous_exp(Stheta: ArrayLike) -> FloatArray:
    """The homogeneous transform (..., 4, 4) of exponential coordinates (..., 6): F^{-1} of exp (55).

    >>> homogeneous_exp([0, 0, 0, 1.0, 2.0, 3.0])[:3, 3].tolist()
    [1.0, 2.0, 3.0]
    """
    return homogeneous_from_dual_quaternion(dual_quaternion_exp(Stheta))


def homogeneous_log(T: ArrayLike) -> FloatArray:
    """Exponential coordinates (..., 6) of homogeneous transforms: 2 log r of r = (49)(T), theta in [0, pi].

    >>> homogeneous_log(np.diag([1.0, -1, -1, 1]))[:3].round(12).tolist()      # a half turn about x
    [3.14159265359, 0.0, 0.0]
    """
    return dual_quaternion_log(dual_quaternion_from_homogeneous(T))


def homogeneous_power(T: ArrayLike, t: ArrayLike) -> FloatArray:
    """T**t along its screw: F^{-1}(r**t) (..., 4, 4).

    >>> T = np.eye(4); T[0, 3] = 4.0
    >>> homogeneous_power(T, 0.25)[0, 3]
    np.float64(1.0)
    """
    return homogeneous_from_dual_quaternion(dual_quaternion_power(dual_quaternion_from_homogeneous(T), t))


def homogeneous_sclerp(T1: ArrayLike, T2: ArrayLike, t: ArrayLike) -> FloatArray:
    """ScLERP of homogeneous transforms, from T1 (t = 0) to T2 (t = 1) along the screw.

    >>> T2 = np.eye(4); T2[1, 3] = 2.0
    >>> homogeneous_sclerp(np.eye(4), T2, 0.5)[:3, 3].tolist()
    [0.0, 1.0, 0.0]
    """
    a, b = dual_quaternion_from_homogeneous(T1), dual_quaternion_from_homogeneous(T2)
    return homogeneous_from_dual_quaternion(dual_quaternion_sclerp(a, b, t))
