"""The dual-quaternion batch kernels as NumPy generalized ufuncs, and the one dispatcher every batch function uses.

The per-element kernels of :mod:`derivations.numeric._dq_elements` are generated from the exact class
(``tools/gen_numeric_gufuncs.py``) with their checks fused in: each reads its inputs once, writes its results
once and a status byte per element (input finite, unit within tol, result finite).  Three ways run them:

* **numba**: compiled by ``numba.guvectorize`` into a generalized ufunc with a float32 and a float64 loop
  (broadcasting, ``out=``; ``cache=True``, so a process loads the compiled code from disk);
* **python**: one pose, ``(8,)`` input: the same function called as plain Python on lists (no array machinery);
* **numpy**: the block code of :mod:`derivations.numeric.dual_quaternion` (kept, and tested against the others).

Which runs: one pose ((8,) arrays, no ``out=``) runs "python", and the same function compiled by numba once
:data:`SINGLE_BREAK_EVEN` calls have made loading it pay (or once the process has loaded the kernel's gufunc,
or ``DERIVATIONS_NUMERIC_BACKEND=numba``); for a batch ``DERIVATIONS_NUMERIC_BACKEND`` ("numba" or "numpy")
decides; else a batch runs "numba" once its gufunc is loaded in this process or once this batch, added to the
elements the numpy path has done here, reaches :data:`derivations.numeric.NUMBA_BREAK_EVEN` (the ski-rental rule
of :func:`derivations.numeric.backend`), else "numpy".

Dtypes: float32 in, float32 out (all floating inputs float32), else float64; integers count as float64;
float16 and longdouble are refused (TypeError) rather than cut.  The default tolerance of the unit check is
:func:`default_tol` of the dtype.  Arrays of other libraries (torch, array-api-strict, any array with the array
API and DLPack) are read through DLPack and the result is handed back in the same library, device and dtype;
dask arrays go through :func:`dask.array.apply_gufunc` blockwise and stay lazy.

>>> import numpy as np
>>> x = np.array([0.0, 1, 0, 0, 0, 0, 0, 0], dtype=np.float32)
>>> from derivations.numeric.dual_quaternion import dual_quaternion_product
>>> dual_quaternion_product(x, x)
array([-1.,  0.,  0.,  0.,  0.,  0.,  0.,  0.], dtype=float32)
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from functools import cache
from typing import Any

import numpy as np

from . import _dq_elements as E
from ._backend import NUMBA_BREAK_EVEN, _numba_available
from ._checks import DEFAULT_TOL, FloatArray, real_array

__all__ = ["default_tol", "gufunc", "loaded", "run", "choose"]

_F64 = np.dtype(np.float64)
_F32 = np.dtype(np.float32)
_FLOATS = (_F64, _F32)

#: The status codes of the generated kernels.
OK, ZERO, NOT_UNIT, BAD_INPUT, OVERFLOW = E.OK, E.ZERO, E.NOT_UNIT, E.BAD_INPUT, E.OVERFLOW

_numpy_elements = 0  # elements this process has sent down the numpy path of the gufunc operations


@cache
def _default_tol(dtype: np.dtype) -> float:
    return max(float(DEFAULT_TOL), 1000.0 * float(np.finfo(dtype).eps))


def default_tol(dtype: Any) -> float:
    """The default tolerance of the unit checks for a dtype: DEFAULT_TOL (1e-9) for float64, and 1000 eps of a
    narrower type (float32: 1.19e-4), whose rounding alone gives | |q|^2 - 1 | ~ 1e-7.

    >>> default_tol(np.float64), round(default_tol(np.float32), 7)
    (1e-09, 0.0001192)
    """
    return _default_tol(np.dtype(dtype))


def _signatures(name: str) -> list[str]:
    layout, has_tol = E.LAYOUTS[name]
    n_in = layout.split("->")[0].count("(")
    sigs = []
    for t in ("float32", "float64"):
        parts = ["float64" if has_tol and k == n_in - 1 else f"{t}[:]" for k in range(n_in)]
        sigs.append(f"void({', '.join([*parts, f'{t}[:]', 'int8[:]'])})")
    return sigs


@cache
def gufunc(name: str) -> Callable[..., Any]:
    """The generalized ufunc of kernel ``name`` (numba, float32 and float64 loops, cached on disk).

    >>> g = gufunc("product")
    >>> x = np.array([0.0, 0, 1, 0, 0, 0, 0, 0])
    >>> o, st = np.empty(8), np.empty((), np.int8)
    >>> _ = g(x, x, o, st); o.tolist(), int(st)
    ([-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0)
    """
    import numba

    layout, _ = E.LAYOUTS[name]
    return numba.guvectorize(_signatures(name), layout, nopython=True, cache=True)(getattr(E, name))  # type: ignore[no-any-return]


_LOADED: set[str] = set()  # the kernels whose gufunc the dispatcher has loaded in this process


def loaded(name: str) -> bool:
    """True once the dispatcher has loaded the gufunc of ``name`` in this process.

    >>> loaded("no such kernel")
    False
    """
    return name in _LOADED


_is_loaded = loaded


def choose(name: str, n: int) -> str:
    """ "numba", "numpy" or "python" for kernel ``name`` on ``n`` elements (the rule of the module docstring).

    >>> choose("product", 1) in ("python", "numba", "numpy")
    True
    """
    env = os.environ.get("DERIVATIONS_NUMERIC_BACKEND", "")
    if env not in ("", "numba", "numpy"):
        raise ValueError(f"DERIVATIONS_NUMERIC_BACKEND must be 'numba' or 'numpy'; got {env!r}")
    if env == "numba" and _numba_available():
        return "numba"
    if env == "numpy":
        return "numpy"
    if n == 1:
        return "python"
    if _numba_available() and (_is_loaded(name) or _numpy_elements + n >= NUMBA_BREAK_EVEN):
        return "numba"
    return "numpy"


def _load(name: str) -> Callable[..., Any]:
    """The numpy ufunc inside the gufunc of ``name`` (numba's Python-level ``__call__`` costs tens of us a call)."""
    g = gufunc(name)
    _LOADED.add(name)
    return getattr(g, "ufunc", g)


# --------------------------------------------------------------------------- inputs


def _dtype_of(arrays: Sequence[np.ndarray], what: str) -> type:
    if all(a.dtype == _F64 for a in arrays):
        return np.float64
    floats = [a.dtype for a in arrays if a.dtype.kind == "f"]
    for d in floats:
        if d not in _FLOATS:
            raise TypeError(
                f"{what}: dtype {d} is not supported (float32 or float64); convert explicitly, e.g. "
                "x.astype(np.float64), so that no precision is cut silently"
            )
    return np.float32 if floats and all(d == np.float32 for d in floats) else np.float64


def first_index(bad: np.ndarray) -> tuple[int, ...]:
    """The batch index of the first True of ``bad``."""
    if bad.ndim == 0:
        return ()
    return tuple(int(i) for i in np.unravel_index(int(np.argmax(bad)), bad.shape))


def _no_kernel(*args: object) -> None:  # pragma: no cover - a Spec for shapes only is never run
    raise TypeError("this operation has no generated per-element kernel")


class Spec:
    """What a public function passes to :func:`run`: its name, the kernel, the core shapes of its inputs
    (``()`` for a scalar such as t), the core shape of its output, and what an overflow means."""

    __slots__ = (
        "func",
        "kernel",
        "cores",
        "names",
        "out_core",
        "quantity",
        "unit_inputs",
        "dummy",
        "size",
        "fn",
        "has_tol",
        "dummies",
        "zero_dummies",
        "flat_out",
    )

    def __init__(
        self,
        func: str,
        kernel: str,
        cores: tuple[tuple[int, ...], ...],
        names: tuple[str, ...],
        out_core: tuple[int, ...],
        quantity: str,
        unit_inputs: tuple[int, ...] = (),
    ) -> None:
        self.func, self.kernel, self.cores, self.names = func, kernel, cores, names
        self.out_core, self.quantity, self.unit_inputs = out_core, quantity, unit_inputs
        self.size = math.prod(out_core)
        if kernel in E.LAYOUTS:
            layout = E.LAYOUTS[kernel][0].split("->")[0]
            self.dummy = layout.count("(") - len(cores) - (1 if E.LAYOUTS[kernel][1] else 0)
        else:  # a function with an implementation of its own (T -> dq): only its shapes are used
            self.dummy = 0
        self.fn: Callable[..., None] = getattr(E, kernel, _no_kernel)
        self.has_tol = bool(E.LAYOUTS[kernel][1]) if kernel in E.LAYOUTS else False
        self.dummies = [[0.0] * self.size] * self.dummy
        self.zero_dummies = [np.zeros(self.size)] * self.dummy  # read by no kernel: they only fix a core size
        self.flat_out = len(out_core) == 1


def _unit_errors(r: np.ndarray) -> tuple[float, float]:
    q, e = r[:4].astype(np.float64), r[4:].astype(np.float64)
    with np.errstate(over="ignore", invalid="ignore"):
        scale = max(1.0, float(np.abs(e).max()))
        return float(abs(q @ q - 1.0)), float(abs(q @ (e / scale)))


def _raise(spec: Spec, status: np.ndarray, arrays: list[np.ndarray], batch: tuple[int, ...], tol: float) -> None:
    bad = status != OK
    k = first_index(bad)
    code = int(status[k])
    where = f"at batch index {k}"
    if code == BAD_INPUT:
        raise ValueError(f"{spec.func}: NaN or infinite entries {where}")
    if code == OVERFLOW:
        raise ValueError(
            f"{spec.func}: overflow {where}: {spec.quantity} is beyond float64 (the result would be NaN or infinite)"
        )
    for i in spec.unit_inputs:
        a = np.broadcast_to(arrays[i], batch + spec.cores[i])[k]
        if spec.cores[i] == (7,):  # (t, q): the quaternion part must be unit
            n = float(np.linalg.norm(a[3:].astype(np.float64)))
            raise ValueError(
                f"{spec.func}: the quaternion part must be unit {where}: | |q|^2 - 1 | = {abs(n * n - 1):.3g} > {tol:g}"
            )
        err_real, err_dual = _unit_errors(a)
        what = spec.names[i] if len(spec.unit_inputs) > 1 else "dual quaternion"  # as the numpy path words it
        if not np.any(a[:4]):
            raise ValueError(f"{what}: zero real part {where} (not a rigid motion)")
        if not (err_real <= tol and err_dual <= tol):
            raise ValueError(
                f"{what}: not a unit dual quaternion {where}: | |q|^2 - 1 | = {err_real:.3g}, "
                f"|q . q_eps| / max(1, max_k |q_eps,k|) = {err_dual:.3g}, tol = {tol:g} "
                "(normalize with derivations.numeric.dual_quaternion_normalize)"
            )
    if code == ZERO:
        raise ValueError(f"{spec.func}: zero real part {where}")
    raise ValueError(f"{spec.func}: not unit within tol = {tol:g} {where}")  # pragma: no cover


def _tol(tol: object, dtype: Any, func: str) -> float:
    if tol is None:
        return default_tol(dtype)
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.integer, np.floating)) or not tol >= 0:
        raise ValueError(f"{func}: tol must be a number >= 0; got {tol!r}")
    return float(tol)


# --------------------------------------------------------------------------- other array libraries


def _foreign(args: Sequence[object]) -> Any:
    """The array namespace of the first non-numpy array among ``args`` (array API), or None."""
    for a in args:
        if isinstance(a, (np.ndarray, np.generic, list, tuple, int, float)) or a is None:
            continue
        mod = type(a).__module__.split(".")[0]
        if mod == "dask":
            return "dask"
        try:
            import array_api_compat
        except ImportError:  # pragma: no cover - a test dependency
            return None
        if array_api_compat.is_array_api_obj(a):
            return array_api_compat.array_namespace(a)
    return None


def _to_numpy(a: object) -> object:
    if isinstance(a, (np.ndarray, np.generic, list, tuple, int, float, str, bytes)) or a is None:
        return a
    if hasattr(a, "__dlpack__"):
        try:
            return np.from_dlpack(a)
        except (TypeError, RuntimeError, BufferError) as exc:
            raise TypeError(
                f"cannot read a {type(a).__name__} through DLPack ({exc}); on an accelerator, move it to the host, "
                "and detach tensors that require grad (no gradient flows through these kernels)"
            ) from None
    return a


def _from_numpy(xp: Any, out: np.ndarray, like: Sequence[object]) -> Any:
    import array_api_compat

    ref = next(a for a in like if array_api_compat.is_array_api_obj(a) and not isinstance(a, np.ndarray))
    return xp.asarray(out, device=array_api_compat.device(ref))


def _dask(public: Callable[..., Any], spec: Spec, args: Sequence[object], kwargs: dict[str, Any]) -> Any:
    """``public`` applied blockwise over the leading axes of dask arrays (lazy; core axes in one chunk)."""
    import dask.array as da

    arrs = []
    for a, core in zip(args, spec.cores):
        x = a if isinstance(a, da.Array) else da.asarray(np.asarray(a))
        if core:
            x = x.rechunk({x.ndim - 1 - k: -1 for k in range(len(core))})
        arrs.append(x)
    dtype: Any = np.float32 if np.result_type(*(x.dtype for x in arrs)) == np.float32 else np.float64
    ins = ",".join("(" + ",".join(f"c{i}_{k}" for k in range(len(core))) + ")" for i, core in enumerate(spec.cores))
    outs = "(" + ",".join(f"o_{k}" for k in range(len(spec.out_core))) + ")"
    sizes = {f"o_{k}": n for k, n in enumerate(spec.out_core)}

    def block(*xs: np.ndarray) -> np.ndarray:
        return public(*xs, **kwargs)  # type: ignore[no-any-return]

    return da.apply_gufunc(
        block, f"{ins}->{outs}", *arrs, output_dtypes=dtype, output_sizes=sizes, vectorize=False, allow_rechunk=False
    )


def elsewhere(public: Callable[..., Any], spec: Spec, args: Sequence[object], kwargs: dict[str, Any]) -> Any:
    """For a function with an implementation of its own: ``public`` on dask arrays (blockwise, lazy) or on arrays
    of another library (through DLPack, the result handed back in that library), or None for numpy input."""
    xp = _foreign(args)
    if xp is None:
        return None
    if xp == "dask":
        return _dask(public, spec, args, kwargs)
    return _from_numpy(xp, public(*(_to_numpy(a) for a in args), **kwargs), args)


def packed(
    spec: Spec,
    x: Any,
    numpy_impl: Callable[..., FloatArray],
    public: Callable[..., Any],
    *,
    tol: float,
    on_drift: str,
    out: np.ndarray | None,
) -> Any:
    """The packed result of a one-input kernel: the generated kernel for ``on_drift="raise"`` (its refusal worded
    by the numpy path), else the numpy path; ``public`` on dask or another library's arrays (:func:`elsewhere`)."""
    if on_drift == "raise":
        try:
            return run(spec, (x,), tol=tol, out=out, numpy_impl=numpy_impl, public=public)
        except ValueError:  # the numpy path words the refusal as ever
            numpy_impl(_to_numpy(x), tol)
            raise
    other = elsewhere(public, spec, (x,), {"tol": tol, "on_drift": on_drift})
    if other is not None:
        return other
    return _into(out, numpy_impl(x, tol, on_drift), x, spec.func)


def float_dtype(x: np.ndarray, func: str) -> type:
    """float32 for float32 input, float64 for other real input; TypeError for float16 and longdouble."""
    return _dtype_of([x], func)


def _into(out: np.ndarray | None, res: FloatArray, x: Any, func: str) -> FloatArray:
    """A numpy path's result in the input's dtype (float32 stays float32), written to ``out`` if given."""
    res = res.astype(float_dtype(real_array(x, "input", "(...)"), func), copy=False)
    if out is None:
        return res
    if not isinstance(out, np.ndarray) or out.shape != res.shape or out.dtype != res.dtype:
        got = (getattr(out, "shape", None), getattr(out, "dtype", type(out).__name__))
        raise ValueError(f"{func}: out must be a numpy array of shape {res.shape}, dtype {res.dtype}; got {got}")
    out[...] = res
    return out


# --------------------------------------------------------------------------- the dispatcher


#: One-pose calls of a kernel after which its per-pose numba function pays for loading (about 0.3 s from the cache
#: on disk, saved at about 3 us a call): the ski-rental rule of the batches, counted in calls.
SINGLE_BREAK_EVEN = 100_000
_single_calls: dict[str, int] = {}
_SINGLE: dict[str, Callable[..., Any]] = {}


def _single_jit(name: str) -> Callable[..., Any] | None:
    """The per-pose kernel compiled by numba once it pays (or numba is forced, or the process already loaded the
    kernel's gufunc); None while the plain-Python path is the better buy."""
    jit = _SINGLE.get(name)
    if jit is not None:
        return jit
    calls = _single_calls.get(name, 0) + 1
    _single_calls[name] = calls
    # the environment is read on the first call and every 1000th (reading it costs about a microsecond)
    env = os.environ.get("DERIVATIONS_NUMERIC_BACKEND", "") if calls % 1000 == 1 or calls >= SINGLE_BREAK_EVEN else ""
    if env == "numpy" or not (calls >= SINGLE_BREAK_EVEN or env == "numba" or name in _LOADED):
        return None
    if not _numba_available():
        return None
    import numba

    jit = numba.njit(cache=True, nogil=True)(getattr(E, name))
    _SINGLE[name] = jit
    return jit


def _one_pose(spec: Spec, args: Sequence[object], tol: object) -> Any:
    """One pose: every argument a float64 or float32 ndarray of exactly its core shape (or a Python float for a
    scalar) runs the generated kernel as plain Python on lists, or compiled by numba once that pays
    (:data:`SINGLE_BREAK_EVEN`; float64 C-contiguous input); None when the arguments are not of that form or the
    kernel refuses (the general path then names the problem)."""
    dtype: Any = None
    contiguous = True
    for a, core in zip(args, spec.cores):
        if type(a) is np.ndarray:
            d = a.dtype
            if a.shape != core or not (d is _F64 or d is _F32):
                return None
            if dtype is not _F64:
                dtype = d
            contiguous = contiguous and a.flags.c_contiguous
        elif type(a) is not float or core:
            return None
    if dtype is None:
        return None
    t = _tol(tol, dtype, spec.func) if spec.has_tol else None
    jit = _single_jit(spec.kernel) if dtype is _F64 and contiguous else None
    if jit is not None:
        o = np.empty(spec.size)
        st = np.zeros(1, dtype=np.int8)
        ins = [a.reshape(-1) if core else np.array([a], dtype=_F64) for a, core in zip(args, spec.cores)]  # type: ignore[attr-defined]
        if t is None:
            jit(*ins, *spec.zero_dummies, o, st)
        else:
            jit(*ins, *spec.zero_dummies, t, o, st)
        if st[0]:
            return None
        return o if spec.flat_out else o.reshape(spec.out_core)
    lists = [a.ravel().tolist() if core else [float(a)] for a, core in zip(args, spec.cores)]  # type: ignore[attr-defined, arg-type]
    out = [0.0] * spec.size
    stl = [OK]
    try:
        if t is None:
            spec.fn(*lists, *spec.dummies, out, stl)
        else:
            spec.fn(*lists, *spec.dummies, t, out, stl)
    except (
        ValueError,
        OverflowError,
        ZeroDivisionError,
    ):  # math.cos(inf), x / 0.0 and the like: the general path refuses it
        return None
    if stl[0]:
        return None
    res = np.array(out, dtype=dtype)
    return res if spec.flat_out else res.reshape(spec.out_core)


def run(
    spec: Spec,
    args: Sequence[object],
    *,
    tol: object = None,
    out: np.ndarray | None = None,
    numpy_impl: Callable[..., np.ndarray] | None = None,
    public: Callable[..., Any] | None = None,
) -> Any:
    """Run ``spec.kernel`` on ``args`` with the checks of :class:`Spec`; the result (..., *spec.out_core)."""
    if out is None:  # one pose: plain Python whatever the backend (the general path words any refusal)
        one = _one_pose(spec, args, tol)
        if one is not None:
            return one
    xp = _foreign(args)
    if xp is not None:
        if xp == "dask":
            if out is not None:
                raise ValueError(f"{spec.func}: out= is not supported for dask arrays")
            assert public is not None
            return _dask(public, spec, args, {} if tol is None else {"tol": tol})
        if out is not None:
            raise ValueError(f"{spec.func}: out= is supported for numpy arrays only")
        res = run(spec, [_to_numpy(a) for a in args], tol=tol, numpy_impl=numpy_impl)
        return _from_numpy(xp, res, args)
    arrays = []
    for a, core, nm in zip(args, spec.cores, spec.names):
        if type(a) is np.ndarray and a.dtype in _FLOATS:
            arr = a
        else:
            want = "(..., " + ", ".join(map(str, core)) + ")" if core else "(...)"
            arr = real_array(a, nm, want)  # type: ignore[arg-type]
        if core and (arr.ndim < len(core) or arr.shape[arr.ndim - len(core) :] != core):
            want = "(..., " + ", ".join(map(str, core)) + ")"
            raise ValueError(f"{nm}: expected shape {want}; got {arr.shape}")
        arrays.append(arr)
    # Python numbers are weak (as in NumPy 2): dual_quaternion_power(float32 dq, 0.5) stays float32
    strong = [arr for arr, a in zip(arrays, args) if type(a) not in (int, float)]
    dtype = _dtype_of(strong or arrays, spec.func)
    coarsest = _F32 if any(a.dtype == _F32 for a in strong) else dtype  # the default tol follows the least
    arrays = [a if a.dtype == dtype else a.astype(dtype) for a in arrays]  # precise input (float32 data in float64)
    t = _tol(tol, coarsest, spec.func)
    shapes = [a.shape[: a.ndim - len(c)] for a, c in zip(arrays, spec.cores)]
    try:
        batch = shapes[0] if all(b == shapes[0] for b in shapes) else np.broadcast_shapes(*shapes)
    except ValueError as exc:
        raise ValueError(f"{spec.func}: batch shapes do not broadcast: {exc}") from None
    shape = batch + spec.out_core
    if out is not None:
        if not isinstance(out, np.ndarray) or out.shape != shape or out.dtype != dtype or not out.flags.c_contiguous:
            got = (getattr(out, "shape", None), getattr(out, "dtype", type(out).__name__))
            raise ValueError(
                f"{spec.func}: out must be a C-contiguous numpy array of shape {shape}, dtype {dtype}; got {got}"
            )
    n = math.prod(batch)
    how = choose(spec.kernel, n) if n else "numpy"
    if how == "numpy" and numpy_impl is None:
        how = "python" if n == 1 else ("numba" if _numba_ok() else "loop")
    if how == "numpy":
        global _numpy_elements
        _numpy_elements += n
        res = numpy_impl(*(a.astype(np.float64) for a in arrays), t)  # type: ignore[misc]
        res = np.asarray(res).astype(dtype, copy=False)
        if out is not None:
            out[...] = res
            return out
        return res
    k_out = spec.size
    has_tol = E.LAYOUTS[spec.kernel][1]
    if how in ("python", "loop"):
        res = np.empty((n, k_out), dtype=dtype) if out is None else out.reshape(n, k_out)
        status = np.empty(n, dtype=np.int8)
        fn = getattr(E, spec.kernel)
        flat = [np.broadcast_to(a, batch + c).reshape(n, -1) for a, c in zip(arrays, spec.cores)]
        dummy = [[0.0] * k_out] * spec.dummy
        extra = [t] if has_tol else []
        for i in range(n):
            o, st = [0.0] * k_out, [OK]
            try:
                fn(*(f[i].tolist() for f in flat), *dummy, *extra, o, st)
            except (
                ValueError,
                OverflowError,
                ZeroDivisionError,
            ):  # math.cos(inf), x / 0.0 and the like: numba gives NaN, refused the same
                st[0] = OVERFLOW
            res[i] = o
            status[i] = st[0]
        if status.any():
            _raise(spec, status.reshape(batch), arrays, batch, t)
        return res.reshape(shape) if out is None else out
    g = _load(spec.kernel)
    res = out if out is not None else np.empty(shape, dtype=dtype)
    status = np.empty(batch, dtype=np.int8)
    view = res.reshape(batch + (k_out,)) if len(spec.out_core) != 1 else res
    dummies: list[np.ndarray] = [np.empty(k_out, dtype=dtype)] * spec.dummy
    # a matrix input (a 4x4 core) is read by the kernel as its 16 entries, row-major
    ins = [
        a.reshape(a.shape[: a.ndim - len(c)] + (math.prod(c),)) if len(c) > 1 else a for a, c in zip(arrays, spec.cores)
    ]
    with np.errstate(all="ignore"):  # overflow is reported by the status byte, naming the batch index
        g(*ins, *dummies, *([np.float64(t)] if has_tol else []), view, status)
    if status.any():
        _raise(spec, status, arrays, batch, t)
    if view is not res and view.base is None:  # a non-contiguous out= of a matrix result: reshape copied
        res[...] = view.reshape(shape)
    return res


def _numba_ok() -> bool:
    return _numba_available()
