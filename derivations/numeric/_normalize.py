"""The dual normalization dq / |dq| of (63)-(64), and the unit conditions of a dual quaternion.

The same normalization turns a pivot row of (61) into the right factor r, and repairs a drifted unit dual
quaternion with ``on_drift="project"``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from . import gufuncs as _gu
from ._checks import (
    PROJECTION_LIMIT,
    FloatArray,
    _as_batch,
    _check_finite,
    _index,
    _refuse_beyond_limit,
    _refuse_overflow,
)

_SPEC_NORMALIZE = _gu.Spec("dual_quaternion_normalize", "normalize", ((8,),), ("dq",), (8,), "the normalized dual part")


def _dual_normalize_into(g: FloatArray, out: FloatArray) -> None:
    """Rows g[:4] + eps g[4:] (component-major) divided by their dual norm, written to out (n, 8).

    |p + eps p_eps| = a + eps b with a = |p|, b = p . p_eps / a (sqrt(a + eps b) = sqrt a + eps b / (2 sqrt a),
    the expansion quoted after (41)); the quotient is r0 + eps r1, r0 = p / a, r1 = (p_eps - r0 (r0 . p_eps)) / a.
    """
    g0, g1 = g[:4], g[4:]
    a = g0[0] * g0[0]
    for k in (1, 2, 3):
        a += g0[k] * g0[k]
    np.sqrt(a, out=a)
    np.divide(1.0, a, out=a)
    g0 *= a
    b = g0[0] * g1[0]
    for k in (1, 2, 3):
        b += g0[k] * g1[k]
    g1 -= g0 * b
    g1 *= a
    out[...] = g.T


def dual_quaternion_normalize(dq: ArrayLike) -> FloatArray:
    """The unit dual quaternion dq / |dq| (dual division by the dual norm), shape (..., 8).

    With dq = p + eps p_eps, |dq| = |p| + eps (p . p_eps) / |p| (the dual square root of (41)'s expansion); the
    result has |q| = 1 and q . q_eps = 0, the unit conditions.  The same normalization turns a pivot row of
    (61) into r in (63)-(64).

    The input is not modified.  Refused (ValueError): NaN/inf, a zero real part, and |p|**2 or a result
    beyond float64 (overflow: |p| >= 1e154 or so).

    >>> dual_quaternion_normalize([2.0, 0, 0, 0, 0, 2.0, 0, 0])
    array([1., 0., 0., 0., 0., 1., 0., 0.])
    """
    try:  # the generated kernel (gufunc, or plain Python for one pose); float32 stays float32
        return _gu.run(  # type: ignore[no-any-return]
            _SPEC_NORMALIZE, (dq,), numpy_impl=lambda x, t: _normalize_numpy(x), public=dual_quaternion_normalize
        )
    except ValueError:  # the numpy path words the refusal as ever
        _normalize_numpy(_gu._to_numpy(dq))  # type: ignore[arg-type]
        raise


def _normalize_numpy(dq: ArrayLike) -> FloatArray:
    """The numpy path of :func:`dual_quaternion_normalize`."""
    flat, batch = _as_batch(dq, (8,), "dual quaternion")
    _check_finite(flat, batch, "dual quaternion")
    with np.errstate(over="ignore"):
        sq = np.einsum("nk,nk->n", flat[:, :4], flat[:, :4])
    zero = ~(sq > 0)
    if zero.any():
        raise ValueError(f"dual quaternion with zero real part at batch index {_index(int(np.argmax(zero)), batch)}")
    _refuse_overflow(~np.isfinite(sq), batch, "dual quaternion", "|q|^2")
    out = np.empty_like(flat)
    with np.errstate(over="ignore", invalid="ignore"):
        _dual_normalize_into(flat.T.copy(), out)  # a copy: the caller's array is never written
    _refuse_overflow(~np.isfinite(out).all(axis=1), batch, "dual quaternion", "the normalized dual part")
    return out.reshape(batch + (8,))


def _check_unit(flat: FloatArray, batch: tuple[int, ...], tol: float, on_drift: str) -> FloatArray:
    """The unit conditions | |q|^2 - 1 | <= tol and |q . q_eps| <= tol max(1, max_k |q_eps,k|).

    The second is relative to the size of the dual part (q_eps = t q / 2 grows with the translation, and so
    does the rounding of q . q_eps), so every output of :func:`dual_quaternion_from_homogeneous` is accepted.
    """
    _check_finite(flat, batch, "dual quaternion")
    q, e = flat[:, :4], flat[:, 4:]
    with np.errstate(over="ignore", invalid="ignore"):
        scale = np.maximum(1.0, np.abs(e).max(axis=1))
        err = np.maximum(
            np.abs(np.einsum("nk,nk->n", q, q) - 1.0), np.abs(np.einsum("nk,nk->n", q, e / scale[:, None]))
        )
    bad = ~(err <= tol)
    if not bad.any():
        return flat
    k = int(np.argmax(np.where(bad, np.nan_to_num(err, nan=np.inf), -1.0)))
    where = f"max(| |q|^2 - 1 |, |q . q_eps| / max(1, |q_eps|)) = {err[k]:.3g} at batch index {_index(k, batch)}"
    if not err[k] <= PROJECTION_LIMIT:
        _refuse_beyond_limit("not a unit dual quaternion", where, tol, int(bad.sum()))
    if on_drift == "raise":
        raise ValueError(
            f"not a unit dual quaternion: {where} exceeds tol = {tol:g}; pass on_drift='project' to normalize "
            "(dual norm)"
        )
    flat = flat.copy()
    flat[bad] = dual_quaternion_normalize(flat[bad])
    return flat
