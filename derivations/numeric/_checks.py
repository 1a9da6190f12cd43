"""Input checks and refusals of the batch functions: real arrays, batches, NaN/inf, drift, reflections, overflow.

Every batch function of :mod:`derivations.numeric` reads its input through :func:`real_array` and
:func:`_as_batch`; a refusal names the quantity and the first offending element by its batch index.  The float
tolerance is :data:`DEFAULT_TOL`, defined once in :mod:`derivations.core.cayley_steps`.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from derivations.core.cayley_steps import DEFAULT_TOL

__all__ = ["DEFAULT_TOL", "PROJECTION_LIMIT", "DriftPolicy", "FloatArray", "real_array"]

#: Largest drift that ``on_drift="project"`` repairs: max |R^T R - I| (or | |q|^2 - 1 | and the relative
#: |q . q_eps| of a dual quaternion).  Beyond it the input is no drifted rotation (e.g. 1.5 I, or a
#: homogeneous matrix passed as a 4D rotation) and is refused with either policy.
PROJECTION_LIMIT = 0.1

DriftPolicy = Literal["raise", "project"]

FloatArray = NDArray[np.float64]


def _check_policy(tol: float, on_drift: str) -> None:
    if on_drift not in ("raise", "project"):
        raise ValueError(f"on_drift must be 'raise' or 'project'; got {on_drift!r}")
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.integer, np.floating)) or not (tol >= 0):
        raise ValueError(f"tol must be a number >= 0; got {tol!r}")


def real_array(x: ArrayLike, what: str, shape: str) -> np.ndarray:
    """``x`` as a real numeric array (any shape yet), or the TypeError / ValueError that names what is wrong:
    the first input check of every batch function of :mod:`derivations.numeric` and its ``dual_quaternion``.

    >>> real_array([[1, 2]], "points", "(..., 2)").dtype.kind
    'i'
    >>> real_array(np.ones(2, np.float16), "points", "(..., 2)")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    TypeError: points: dtype float16 is not supported (float32 or float64); ...
    """
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{what}: expected a numeric array, got {type(x).__name__}")
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError) as exc:  # ragged nested sequences
        raise ValueError(f"{what}: cannot read as an array of shape {shape}: {exc}") from None
    if arr.dtype == object:
        try:
            arr = arr.astype(np.float64)
        except (TypeError, ValueError) as exc:
            raise TypeError(f"{what}: entries must be real numbers; {exc}") from None
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{what}: expected a real numeric array, got dtype {arr.dtype}")
    if arr.dtype.kind == "f" and arr.dtype.itemsize not in (4, 8):
        raise TypeError(
            f"{what}: dtype {arr.dtype} is not supported (float32 or float64); convert explicitly, e.g. "
            "x.astype(np.float64), so that no precision is cut silently"
        )
    return arr


def _as_batch(x: ArrayLike, trailing: tuple[int, ...], what: str) -> tuple[FloatArray, tuple[int, ...]]:
    """(float64 C-contiguous array of shape (N, prod(trailing)), batch shape), or TypeError / ValueError."""
    want = ", ".join(map(str, trailing))
    arr = real_array(x, what, f"(..., {want})")
    n = len(trailing)
    if arr.ndim < n or arr.shape[arr.ndim - n :] != trailing:
        raise ValueError(f"{what}: expected shape (..., {want}); got {arr.shape}")
    batch = arr.shape[: arr.ndim - n]
    flat = np.ascontiguousarray(arr, dtype=np.float64).reshape(-1, int(np.prod(trailing)))
    return flat, batch


def _index(k: int, batch: tuple[int, ...]) -> tuple[int, ...]:
    return tuple(int(i) for i in np.unravel_index(k, batch)) if batch else ()


def _check_finite(flat: FloatArray, batch: tuple[int, ...], what: str, offset: int = 0) -> None:
    """ValueError naming the first element with a NaN or infinite entry, if any."""
    bad = ~np.isfinite(flat).all(axis=1)
    if bad.any():
        k = offset + int(np.argmax(bad))
        raise ValueError(f"{what}: NaN or infinite entries at batch index {_index(k, batch)}")


def _refuse_nonfinite(flat: FloatArray, batch: tuple[int, ...], what: str, offset: int = 0) -> None:
    """Called when a computed quantity is not finite: NaN/inf input, or else overflow."""
    _check_finite(flat, batch, what, offset)
    raise ValueError(f"{what}: overflow (entries too large for float64 arithmetic)")


def _raise_drift(err: FloatArray, batch: tuple[int, ...], tol: float, name: str) -> None:
    k = int(np.argmax(err))
    _raise_drift_at(float(err[k]), k, int((err > tol).sum()), batch, tol, name)


def _raise_drift_at(worst: float, k: int, count: int, batch: tuple[int, ...], tol: float, name: str) -> None:
    where = f"{name} = {worst:.3g} at batch index {_index(k, batch)}"
    if not worst <= PROJECTION_LIMIT:
        _refuse_beyond_limit("not a rotation", where, tol, count)
    raise ValueError(
        f"drift from a rotation: {where} exceeds tol = {tol:g} "
        f"({count} element(s) beyond tol); pass on_drift='project' for the nearest rotation U V^T (SVD, Section V)"
    )


def _refuse_beyond_limit(what: str, where: str, tol: float, count: int) -> None:
    raise ValueError(
        f"{what}: {where} exceeds tol = {tol:g} and the projection limit {PROJECTION_LIMIT:g} ({count} element(s) "
        "beyond tol): too far for drift, refused with either on_drift policy"
    )


def _refuse_reflection(value: float, index: tuple[int, ...], name: str, what: str) -> None:
    raise ValueError(
        f"{what}: {name} = {value:.6g} at batch index {index}: a reflection (or singular), "
        "not a rotation; refused with either on_drift policy"
    )


def _nearest_rotation(m: FloatArray) -> FloatArray:
    """R = U V^T, the nearest rotation in the Frobenius norm (Section V); m has det > 0."""
    u, _, vt = np.linalg.svd(m)
    return u @ vt


def _refuse_overflow(bad: Any, batch: tuple[int, ...], what: str, quantity: str) -> None:
    if bad.any():
        raise ValueError(
            f"{what}: overflow at batch index {_index(int(np.argmax(bad)), batch)}: {quantity} is beyond float64"
        )
