"""The numpy path of the dual-quaternion batch algebra of :mod:`derivations.numeric.dual_quaternion`.

Whole-array numpy code over the generated kernels of :mod:`derivations.numeric._dq_kernels` (conjugates, product,
sandwich, (55), exp, log): the path :func:`derivations.numeric.gufuncs.run` takes when numba does not run, and the
wording of every refusal.
"""

from __future__ import annotations

from functools import cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _dq_kernels as K
from ._checks import DEFAULT_TOL, FloatArray, real_array


def _array(x: ArrayLike, last: int, what: str) -> FloatArray:
    """float64 array with last axis ``last``; TypeError for non-real input, ValueError for shape or NaN/inf."""
    arr = real_array(x, what, f"(..., {last})")
    if last and (arr.ndim < 1 or arr.shape[-1] != last):
        raise ValueError(f"{what}: expected shape (..., {last}); got {arr.shape}")
    arr = arr.astype(np.float64, copy=False)
    if not np.isfinite(arr).all():
        raise ValueError(f"{what}: NaN or infinite entries")
    return arr


def _first_bad(bad: NDArray[np.bool_]) -> tuple[int, ...]:
    return tuple(int(i) for i in np.unravel_index(int(np.argmax(bad)), bad.shape)) if bad.ndim else ()


def _unit(dq: ArrayLike, tol: float, what: str = "dual quaternion") -> FloatArray:
    """The unit conditions in a form that cannot overflow: | |q|^2 - 1 | <= tol and |q . (q_eps / s)| <= tol with
    s = max(1, max_k |q_eps,k|) (the dual part scaled before the product, so that |q_eps| = 1e200 is measured,
    not lost to an infinite norm)."""
    arr = _array(dq, 8, what)
    q, e = arr[..., :4], arr[..., 4:]
    with np.errstate(over="ignore"):
        qq = np.einsum("...k,...k->...", q, q)
    zero = ~(qq > 0)
    if zero.any():
        raise ValueError(f"{what}: zero real part at batch index {_first_bad(zero)} (not a rigid motion)")
    err_real = np.abs(qq - 1.0)
    scale = np.maximum(1.0, np.abs(e).max(axis=-1))
    err_dual = np.abs(np.einsum("...k,...k->...", q, e / scale[..., None]))
    bad = ~((err_real <= tol) & (err_dual <= tol))
    if bad.any():
        k = _first_bad(bad)
        raise ValueError(
            f"{what}: not a unit dual quaternion at batch index {k}: | |q|^2 - 1 | = {float(err_real[k]):.3g}, "
            f"|q . q_eps| / max(1, max_k |q_eps,k|) = {float(err_dual[k]):.3g}, tol = {tol:g} "
            "(normalize with derivations.numeric.dual_quaternion_normalize)"
        )
    return arr


def _finite(out: FloatArray, what: str, quantity: str) -> FloatArray:
    """``out`` (..., k) if every entry is finite; else ValueError naming the first batch index (the inputs were
    checked finite, so a NaN or infinity here is an overflow of float64)."""
    bad = np.asarray(~np.isfinite(out).all(axis=-1))
    if bad.any():
        raise ValueError(
            f"{what}: overflow at batch index {_first_bad(bad)}: {quantity} is beyond float64 (the result would "
            "be NaN or infinite)"
        )
    return out


def _split(a: FloatArray) -> list[FloatArray]:
    return [a[..., k] for k in range(a.shape[-1])]


def _stack(parts: tuple[object, ...], shape: tuple[int, ...]) -> FloatArray:
    out = np.stack([np.broadcast_to(np.asarray(p, dtype=float), shape) for p in parts], axis=-1)
    out += 0.0  # -0.0 -> 0.0
    return out


# --------------------------------------------------------------------------- the numpy path


def _np_product(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """a b: Hamilton's product on both parts, eps**2 = 0 (pytransform3d's concatenate_dual_quaternions(a, b)).

    r(M1 M2) = r(M1) r(M2): apply b first, then a.  Defined for any dual quaternions (no unit check).
    """
    x, y = _array(a, 8, "a"), _array(b, 8, "b")
    shape = np.broadcast_shapes(x.shape[:-1], y.shape[:-1])
    with np.errstate(over="ignore", invalid="ignore"):
        out = _stack(K.product(*_split(x), *_split(y)), shape)
    return _finite(out, "dual_quaternion_product", "the product")


@cache
def _conjugate_signs(kind: str) -> FloatArray:
    """The signs of a conjugate, generated from the exact conjugates of a dual quaternion of symbols."""
    out = np.array(K.CONJUGATE_SIGNS[kind], dtype=float)
    out.setflags(write=False)
    return out


def _np_conjugate(dq: ArrayLike, kind: str = "quaternion") -> FloatArray:
    """A conjugate: ``"quaternion"`` q* + eps q_eps* (the inverse motion; pytransform3d's dq_q_conj),
    ``"dual"`` q - eps q_eps (the left factor l of (48)) or ``"combined"`` q* - eps q_eps* (dq_conj).
    """
    if kind not in ("quaternion", "dual", "combined"):
        raise ValueError(f"kind must be 'quaternion', 'dual' or 'combined'; got {kind!r}")
    return _array(dq, 8, "dual quaternion") * _conjugate_signs(kind)


def _np_apply(dq: ArrayLike, points: ArrayLike, *, tol: float = DEFAULT_TOL) -> FloatArray:
    """M p = R p + t for unit dq: the sandwich r (1 + eps p) (q* - eps q_eps*) (pytransform3d's dq_prod_vector)."""
    r, p = _unit(dq, tol), _array(points, 3, "points")
    shape = np.broadcast_shapes(r.shape[:-1], p.shape[:-1])
    with np.errstate(over="ignore", invalid="ignore"):
        out = _stack(K.apply_point(*_split(r), *_split(p)), shape)
    return _finite(out, "dual_quaternion_apply", "the moved point R p + t")


# --------------------------------------------------------------------------- exp, log, power, ScLERP


def _horner(coeffs: tuple[float, ...], x: FloatArray) -> FloatArray:
    out = np.full_like(x, coeffs[-1])
    for c in coeffs[-2::-1]:
        out = out * x + c
    return out


def _scalar(closed: object, series: tuple[float, ...], arg: FloatArray, small: NDArray[np.bool_], sx: FloatArray):
    """closed(arg) where not small, the Taylor polynomial in sx where small (arg replaced there by a safe 1)."""
    safe = np.where(small, 1.0, arg)
    return np.where(small, _horner(series, sx), closed(safe)[0])  # type: ignore[operator]


def _np_exp(Stheta: ArrayLike) -> FloatArray:
    """exp(xi) with xi = (S theta) / 2 as a pure dual quaternion: C(x^) + S(x^) xi, x^ = -xi**2, (55).

    ``Stheta`` (..., 6) are exponential coordinates (omega theta, v theta); Taylor polynomials of C, S for
    |omega theta| / 2 < 0.5.
    """
    w = _array(Stheta, 6, "exponential coordinates") / 2.0
    with np.errstate(over="ignore", invalid="ignore"):
        x = np.einsum("...k,...k->...", w[..., :3], w[..., :3])
        small = x < K.EXP_X_MAX
        c0 = _scalar(K.closed_C, K.SERIES_C, x, small, x)
        c1 = _scalar(K.closed_Cp, K.SERIES_Cp, x, small, x)
        s0 = _scalar(K.closed_S, K.SERIES_S, x, small, x)
        s1 = _scalar(K.closed_Sp, K.SERIES_Sp, x, small, x)
        out = _stack(K.exp(*_split(w), c0, c1, s0, s1), w.shape[:-1])  # type: ignore[call-arg]
    return _finite(out, "dual_quaternion_exp", "exp(S theta / 2)")


def _np_log(dq: ArrayLike, *, tol: float = DEFAULT_TOL) -> FloatArray:
    """Exponential coordinates 2 log(r) = theta^ n^ (..., 6) of unit dq, (55): theta in [0, pi] (sign w >= 0).

    log r = G(phi^) u^ with phi^ = atan2(|u^|, w^); Taylor polynomials of G, H for phi < 0.5.
    """
    r = _unit(dq, tol)
    r = np.where(r[..., :1] < 0, -r, r)
    sigma = np.linalg.norm(r[..., 1:4], axis=-1)
    phi = np.arctan2(sigma, r[..., 0])
    small = phi < K.LOG_PHI_MAX
    y = phi * phi
    g0 = _scalar(K.closed_G, K.SERIES_G, phi, small, y)
    h0 = _scalar(K.closed_H, K.SERIES_H, phi, small, y)
    with np.errstate(over="ignore", invalid="ignore"):
        out = 2.0 * _stack(K.log(*_split(r), g0, h0), r.shape[:-1])  # type: ignore[call-arg]
    return _finite(out, "dual_quaternion_log", "2 log r")


def _np_power(dq: ArrayLike, t: ArrayLike, *, tol: float = DEFAULT_TOL) -> FloatArray:
    """r**t = exp(t log r): the screw of r with theta and d scaled by t (pytransform3d's dual_quaternion_power)."""
    tt = _array(t, 0, "t")
    with np.errstate(over="ignore", invalid="ignore"):
        scaled = _np_log(dq, tol=tol) * tt[..., None]
    _finite(scaled, "dual_quaternion_power", "t log r")
    try:
        return _np_exp(scaled)
    except ValueError as exc:
        raise ValueError(str(exc).replace("dual_quaternion_exp", "dual_quaternion_power", 1)) from None


def _np_sclerp(a: ArrayLike, b: ArrayLike, t: ArrayLike, *, tol: float = DEFAULT_TOL) -> FloatArray:
    """ScLERP a (a* b)**t: from a (t = 0) to b (t = 1) along the screw, the shorter way (a* b with w >= 0)."""
    x, y = _unit(a, tol, "a"), _unit(b, tol, "b")
    rel = _np_product(_np_conjugate(x), y)
    try:
        return _np_product(x, _np_power(rel, t, tol=np.inf))
    except ValueError as exc:
        raise ValueError(str(exc).replace("dual_quaternion_power", "dual_quaternion_sclerp", 1)) from None


# --------------------------------------------------------------------------- conversions


def _np_from_screw_parameters(
    q: ArrayLike, s_axis: ArrayLike, h: ArrayLike, theta: ArrayLike, tol: float = DEFAULT_TOL
) -> FloatArray:
    """(55) from pytransform3d's screw parameters: point q, unit direction s_axis, pitch h, angle theta.

    d = h theta, the moment is q x s_axis; h = inf is a pure translation by theta along s_axis; | |s| - 1 | <= tol.
    """
    qq, ss = _array(q, 3, "q"), _array(s_axis, 3, "s_axis")
    hh = real_array(h, "h", "(...)").astype(np.float64)
    th = _array(theta, 0, "theta")
    if np.isnan(hh).any():
        raise ValueError("h: NaN entries")
    norms = np.linalg.norm(ss, axis=-1)
    if not (np.abs(norms - 1.0) <= tol).all():
        raise ValueError(f"s_axis must be unit vectors; | |s| - 1 | up to {float(np.max(np.abs(norms - 1))):.3g}")
    pure = np.isinf(hh)
    with np.errstate(over="ignore", invalid="ignore"):  # an infinite d is refused below, naming the index
        d = np.where(pure, th, np.where(pure, 0.0, hh) * th)
    angle = np.where(pure, 0.0, th)
    shape = np.broadcast_shapes(qq.shape[:-1], ss.shape[:-1], d.shape)
    with np.errstate(over="ignore", invalid="ignore"):
        parts = K.from_screw(*_split(qq), *_split(ss), d, np.cos(angle / 2), np.sin(angle / 2))  # type: ignore[call-arg]
        out = _stack(parts, shape)
    return _finite(out, "dual_quaternion_from_screw_parameters", "the translation d = h theta or the moment q x s")


def _np_from_pq(pq: ArrayLike, tol: float = 1e-9) -> FloatArray:
    """(t, q) (..., 7), q unit scalar first -> q + eps (0, t) q / 2 (pytransform3d's dual_quaternion_from_pq)."""
    arr = _array(pq, 7, "pq")
    n = np.linalg.norm(arr[..., 3:], axis=-1)
    if not (np.abs(n - 1.0) <= tol).all():
        raise ValueError(f"pq: the quaternion part must be unit; | |q| - 1 | up to {float(np.max(np.abs(n - 1))):.3g}")
    with np.errstate(over="ignore", invalid="ignore"):
        out = _stack(K.from_pq(*_split(arr)), arr.shape[:-1])
    return _finite(out, "dual_quaternion_from_pq", "the dual part (0, t) q / 2")


def _np_pq(dq: ArrayLike, *, tol: float = DEFAULT_TOL) -> FloatArray:
    """(t, q) with t = 2 q_eps q* (vector part) from unit dq (pytransform3d's pq_from_dual_quaternion)."""
    r = _unit(dq, tol)
    with np.errstate(over="ignore", invalid="ignore"):
        out = _stack(K.pq(*_split(r)), r.shape[:-1])
    return _finite(out, "pq_from_dual_quaternion", "the translation 2 q_eps q*")
