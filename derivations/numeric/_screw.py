"""Screw parameters of unit dual quaternions: the identification of (55), (56)-(59), in dual arithmetic."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from . import _generated as _gen
from . import gufuncs as _gu
from ._checks import DEFAULT_TOL, DriftPolicy, FloatArray, _as_batch, _check_policy, _refuse_overflow
from ._normalize import _check_unit
from ._transforms import _back_kernel

_SPEC_SCREW = _gu.Spec(
    "screw_parameters_from_dual_quaternion", "screw", ((8,),), ("dual quaternion",), (8,), "the screw axis"
)


class ScrewParameters(NamedTuple):
    """Screw parameters in pytransform3d's convention (``screw_parameters_from_dual_quaternion``).

    q : (..., 3) the point of the screw axis nearest the origin (q p of Fig. 1, moved along the axis)
    s_axis : (..., 3) the unit direction n
    h : (...,) pitch d / theta (inf for a pure translation)
    theta : (...,) rotation angle in [0, pi]; for a pure translation pytransform3d stores the distance
        |t| here (with h = inf), and so do we.
    """

    q: FloatArray
    s_axis: FloatArray
    h: FloatArray
    theta: FloatArray

    @property
    def d(self) -> FloatArray:
        """The translation d along the axis: the dual part of theta^ = theta + eps d."""
        return np.where(np.isinf(self.h), self.theta, self.h * self.theta)

    @property
    def moment(self) -> FloatArray:
        """The moment m = q x n of the axis: the dual part of n^ = n + eps m in (55)."""
        return np.cross(self.q, self.s_axis)


def screw_parameters_from_dual_quaternion(
    dq: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise", out: np.ndarray | None = None
) -> ScrewParameters:
    """Screw parameters by identifying the dual quaternion with (55): cos(theta^/2), n^ sin(theta^/2), (56)-(59).

    theta^ = theta + eps d and n^ = n + eps m follow in dual arithmetic (sqrt, atan2 and division of dual
    numbers; the expressions of :meth:`derivations.core.dual_quaternion.DualQuaternion.screw`):
    theta^/2 = atan2(|q_vec + eps e_vec|, q0 + eps e0) and n^ = (q_vec + eps e_vec) / sin(theta^/2).  The sign of
    dq is chosen so that q0 >= 0 (theta in [0, pi]); the point of the axis nearest the origin is n x m.  A pure
    translation (theta below machine epsilon) gets pytransform3d's convention: s_axis = t / |t|, q = 0,
    h = inf, theta = |t|.

    One pass per element (the generated kernel ``screw`` of :mod:`derivations.numeric.gufuncs`: unit check, sign,
    the parameters and the overflow check); ``on_drift="project"`` runs the numpy path.

    Parameters
    ----------
    dq : array_like, shape (..., 8)
        unit dual quaternions, real part then dual part, scalar first.
    tol, on_drift :
        as for :func:`homogeneous_from_dual_quaternion`.
    out : ndarray, shape (..., 8), optional
        C-contiguous, of the result's dtype: receives (q, s_axis, h, theta) packed, and the fields of the result
        are views of it (``q = out[..., 0:3]``, ``s_axis = out[..., 3:6]``, ``h = out[..., 6]``,
        ``theta = out[..., 7]``).

    Returns
    -------
    ScrewParameters
        (q, s_axis, h, theta), with properties ``d`` and ``moment``; float32 for float32 input, else float64 (a
        dask array stays lazy, an array of another library comes back in that library).

    Examples
    --------
    >>> import numpy as np
    >>> p = screw_parameters_from_dual_quaternion([0.5, 0.5, 0.5, 0.5, -2, -1.5, 0, 3.5])   # (49)
    >>> float(p.theta / np.pi), round(float(p.d * np.sqrt(3)), 12)                        # 2 pi / 3, 8 / sqrt(3)
    (0.6666666666666666, 8.0)
    >>> np.round(p.s_axis * np.sqrt(3), 12)
    array([1., 1., 1.])
    """
    _check_policy(tol, on_drift)
    res = _screw_packed(dq, tol=tol, on_drift=on_drift, out=out)
    return ScrewParameters(res[..., 0:3], res[..., 3:6], res[..., 6], res[..., 7])


def _screw_packed(
    dq: ArrayLike, *, tol: float = DEFAULT_TOL, on_drift: DriftPolicy = "raise", out: np.ndarray | None = None
) -> Any:
    """(q, s_axis, h, theta) packed, (..., 8): the kernel for ``on_drift="raise"``, else the numpy path."""
    return _gu.packed(_SPEC_SCREW, dq, _screw_numpy, _screw_packed, tol=tol, on_drift=on_drift, out=out)


def _screw_numpy(dq: ArrayLike, tol: float, on_drift: DriftPolicy = "raise") -> FloatArray:
    """The numpy path of :func:`screw_parameters_from_dual_quaternion`: (q, s_axis, h, theta) packed, (..., 8)."""
    flat, batch = _as_batch(dq, (8,), "dual quaternion")
    flat = _check_unit(flat, batch, tol, on_drift)
    flat = np.where(flat[:, :1] < 0, -flat, flat)  # q0 >= 0: theta in [0, pi]
    s = np.sqrt(np.einsum("nk,nk->n", flat[:, 1:4], flat[:, 1:4]))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # overflow is refused below
        theta, d, *nm = (np.asarray(v, dtype=float) for v in _gen.screw_map(*flat.T, s))  # type: ignore[call-arg]
    n = np.stack(np.broadcast_arrays(*nm[:3]), axis=-1)
    m = np.stack(np.broadcast_arrays(*nm[3:]), axis=-1)
    q = np.cross(n, m)
    theta = np.broadcast_to(theta, s.shape).copy()
    pure = theta < np.finfo(float).eps
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        h = np.asarray(d, dtype=float) / np.where(pure, 1.0, theta)
    if pure.any():
        with np.errstate(over="ignore", invalid="ignore"):  # overflow is refused below
            t = _back_kernel(flat[pure])[:, [3, 7, 11]]  # the translation, read through F^{-1}
            dist = np.linalg.norm(t, axis=-1)
            tiny = dist < np.finfo(float).eps
            axis = np.where(tiny[:, None], np.array([1.0, 0.0, 0.0]), t / np.where(tiny, 1.0, dist)[:, None])
        n[pure], q[pure], h[pure], theta[pure] = axis, 0.0, np.inf, dist
    finite = np.isfinite(q).all(axis=1) & np.isfinite(n).all(axis=1) & ~np.isnan(h)
    _refuse_overflow(~finite, batch, "dual quaternion", "the screw axis")
    out = np.concatenate([q, n, h[:, None], theta[:, None]], axis=1)
    return out.reshape(batch + (8,))
