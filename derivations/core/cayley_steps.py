"""The steps (62)-(65) of Cayley's factorization, once, for every kind of number; no sympy.

(61) gives the matrix p = (p_ij) = (w_ij / 4) = (l_{i-1} r_{j-1}).  Then, with |r| = 1 (5):

* (62): l_{i-1}**2 = sum_j p_ij**2 at a pivot row i with l_{i-1} != 0;
* (63): l_{i-1} = +sqrt(l_{i-1}**2), the positive root (the other one gives (-l, -r), the double cover);
* (64): r_{j-1} = p_ij / l_{i-1};
* (65): l_{k-1} = p_kj / r_{j-1} at a pivot column j with r_{j-1} != 0.

:func:`factor_steps` is that algorithm; what it computes with is an :class:`Arithmetic`: how a value is
tidied, its square root, and how the pivots are chosen (the appendix's rule "the first nonzero", decided
exactly, or the largest magnitude for floats).  :mod:`derivations.core.cayley` supplies the exact and the
dual arithmetic (sympy); :class:`FloatArithmetic` here computes on float64 arrays with a trailing batch
axis, so one float matrix and a batch of a million run the same code (:mod:`derivations.numeric` imports
this module, which is why it imports numpy only).

>>> import numpy as np
>>> p = np.outer([1.0, 0, 0, 0], [0, 1.0, 0, 0])[..., None]      # l = (1, 0, 0, 0), r = (0, 1, 0, 0)
>>> l, r = factor_steps(p, FloatArithmetic(), "largest")
>>> l[:, 0].tolist(), r[:, 0].tolist()
([1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0])
"""

from __future__ import annotations

import functools
import operator
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, TypeVar, Union

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "ALL_ROWS",
    "DEFAULT_TOL",
    "FLOAT_PIVOT_FLOOR",
    "Arithmetic",
    "FloatArithmetic",
    "HowToPivot",
    "appendix_pivot",
    "equal_up_to_sign",
    "factor_steps",
    "largest_of_four",
    "sign_distance",
]

#: The default tolerance for float input, everywhere (cayley_factor, check_rotation4d and derivations.numeric):
#: the largest accepted max |S^T S - I| (or |R^T R - I|), and for dual quaternions | |q|^2 - 1 | and the relative
#: |q . q_eps|.  Rounding in float64 leaves ~1e-15 per product; 1e-9 accepts long chains of them.
DEFAULT_TOL = 1e-9

#: Float input: the least pivot coefficient |l_{i-1}| (row, (63)) or |r_{j-1}| (column, (64)) divided by.
#: The divisions of (64), (65) amplify rounding (and drift up to ``tol``) by 1 / pivot; below 1e-6 that
#: exceeds 1e6.  Some row and some column always reach 1/2 (|l| = |r| = 1), so 'largest' never falls short.
FLOAT_PIVOT_FLOOR = 1e-6

#: 'appendix' (the first row, then column, with a nonzero coefficient), 'largest' (magnitude; floats only)
#: or (i, j), numbered from 1 as in the paper.
HowToPivot = Union[str, tuple[int, int]]

#: The index of every row at once, for an arithmetic on arrays (``square(ALL_ROWS)`` in ``pivot_row``).
ALL_ROWS = slice(None)

T = TypeVar("T")
V = TypeVar("V")


class Arithmetic(Protocol):
    """What (62)-(65) need of the numbers they compute with.

    ``p`` is the matrix of (61) divided by 4, in the arithmetic's own layout; an index ``i`` is an int or,
    for a batch, an array of ints (one per element).
    """

    def tidy(self, x: Any) -> Any:
        """x in the arithmetic's normal form (lowest terms for exact input; floats as they are)."""

    def sqrt(self, x: Any) -> Any:
        """The positive square root, (63)."""

    def row(self, p: Any, i: Any) -> Any:
        """(p_i1, ..., p_i4)."""

    def column(self, p: Any, j: Any) -> Any:
        """(p_1j, ..., p_4j)."""

    def pick(self, xs: Any, j: Any) -> Any:
        """xs[j]."""

    def quotients(self, xs: Any, d: Any, skip: Any = None, keep: Any = None) -> Any:
        """tidy(x_k / d) for each k, except ``keep`` at k = ``skip`` (not divided)."""

    def pivot_row(self, square: Callable[[Any], Any], how: HowToPivot) -> tuple[Any, Any]:
        """(i, l_{i-1}**2): the pivot row and its square (62) (tidied), from ``square(k)`` = sum_j p_kj**2.

        k is a row (an int), or :data:`ALL_ROWS` for an arithmetic whose ``row`` reads every row at once.
        """

    def pivot_column(self, r: Any, p_i: Any, square: Any, how: HowToPivot) -> Any:
        """j with r_{j-1} != 0, given r of (64), the pivot row p_i and l_{i-1}**2."""


def factor_steps(p: Any, arith: Arithmetic, how: HowToPivot) -> tuple[Any, Any]:
    """(l, r) from p_ij = l_{i-1} r_{j-1} of (61), by (62)-(65); l_{i-1} > 0 at the pivot row i.

    >>> import numpy as np
    >>> p = np.full((4, 4, 1), 0.25)                                   # l = r = (1/2, 1/2, 1/2, 1/2)
    >>> l, r = factor_steps(p, FloatArithmetic(), "appendix")
    >>> l[:, 0].tolist() == r[:, 0].tolist() == [0.5] * 4
    True
    """
    i, square = arith.pivot_row(lambda k: _sum([x * x for x in arith.row(p, k)]), how)  # (62) with |r| = 1, (5)
    li = arith.tidy(arith.sqrt(square))  # (63), the positive root
    p_i = arith.row(p, i)
    r = arith.quotients(p_i, li)  # (64)
    j = arith.pivot_column(r, p_i, square, how)
    l = arith.quotients(arith.column(p, j), arith.pick(r, j), skip=i, keep=li)  # noqa: E741 - (65); l_{i-1} by (63)
    return l, r


def _sum(xs: list[Any]) -> Any:
    """x_1 + ... + x_n, without the 0 that ``sum`` starts from (a copy of a whole float array)."""
    return functools.reduce(operator.add, xs)


def appendix_pivot(
    candidates: Iterable[int],
    is_zero: Callable[[int], bool | None],
    refuse: Callable[[int, bool | None], None] | None = None,
) -> int | None:
    """The appendix's rule: the first candidate k whose coefficient is nonzero (``is_zero(k)`` is False).

    ``is_zero`` answers True (zero), False (nonzero) or None (undecided); ``refuse(k, answer)``, given for
    a pivot the caller chose, raises for a candidate that does not qualify.  None: no candidate qualifies.

    >>> appendix_pivot(range(4), lambda k: k < 2)
    2
    """
    for k in candidates:
        answer = is_zero(k)
        if answer is False:
            return k
        if refuse is not None:
            refuse(k, answer)
    return None


def largest_of_four(a: NDArray[Any], b: NDArray[Any], c: NDArray[Any], d: NDArray[Any]) -> NDArray[np.intp]:
    """Per element the index 0..3 of the largest of four arrays (the first one on ties, as numpy.argmax).

    >>> largest_of_four(np.array([1.0, 5]), np.array([3.0, 5]), np.array([2.0, 0]), np.array([0.0, 1])).tolist()
    [1, 0]
    """
    c1 = b > a
    best = np.maximum(a, b)
    c2 = c > best
    np.maximum(best, c, out=best)
    c3 = d > best
    return np.where(c3, 3, np.where(c2, 2, c1))


@dataclass(frozen=True)
class FloatArithmetic:
    """(62)-(65) on float64 arrays: p of shape (4, 4, n), a pivot per element (int arrays of shape (n,)).

    Pivots: 'largest' (row of largest norm, then the largest |r_{j-1}|), 'appendix' (the first at or above
    :data:`FLOAT_PIVOT_FLOOR`, "nonzero" up to rounding) or (i, j).  With ``refuse_small`` a pivot below the
    floor is refused, naming it (for one matrix, n = 1); a batch leaves such elements to its own checks.
    """

    refuse_small: bool = True

    def tidy(self, x: Any) -> Any:
        return x

    def sqrt(self, x: Any) -> Any:
        return np.sqrt(x)

    def row(self, p: NDArray[np.float64], i: Any) -> NDArray[np.float64]:
        if isinstance(i, int):
            return p[i]
        if isinstance(i, slice):  # every row at once: the columns, each (4, n), to sum over j in (62)
            return p[i].transpose(1, 0, 2)
        return p[i, :, np.arange(p.shape[2])].T

    def column(self, p: NDArray[np.float64], j: NDArray[np.intp]) -> NDArray[np.float64]:
        return p[:, j, np.arange(p.shape[2])]

    def pick(self, xs: NDArray[np.float64], j: NDArray[np.intp]) -> NDArray[np.float64]:
        return xs[j, np.arange(xs.shape[1])]

    def quotients(self, xs: Any, d: Any, skip: Any = None, keep: Any = None) -> NDArray[np.float64]:
        out = xs / d
        if skip is not None:
            out[skip, np.arange(out.shape[1])] = keep
        return out

    def _choose(self, magnitudes: NDArray[np.float64], how: HowToPivot, given: int) -> NDArray[np.intp]:
        if how == "largest":  # the same index either way (the first on ties): argmax is slow on long axes 0
            return largest_of_four(*magnitudes) if magnitudes.shape[1] > 64 else np.argmax(magnitudes, axis=0)
        if how == "appendix":
            return np.argmax(magnitudes >= FLOAT_PIVOT_FLOOR, axis=0)
        assert isinstance(how, tuple)
        return np.full(magnitudes.shape[1], how[given] - 1)

    def pivot_row(self, square: Callable[[Any], Any], how: HowToPivot) -> tuple[NDArray[np.intp], Any]:
        squares = square(ALL_ROWS)  # (4, n): the four sums of (62) in one
        i = self._choose(squares if how == "largest" else np.sqrt(squares), how, 0)  # the norm |l_{i-1}|
        sq = self.pick(squares, i)
        if self.refuse_small:
            _refuse_small(np.sqrt(sq), i, "row i", "l")
        return i, sq

    def pivot_column(self, r: NDArray[np.float64], p_i: Any, square: Any, how: HowToPivot) -> NDArray[np.intp]:
        j = self._choose(np.abs(r), how, 1)
        if self.refuse_small:
            _refuse_small(self.pick(r, j), j, "column j", "r")
        return j


def _refuse_small(x: NDArray[np.float64], index: NDArray[np.intp], what: str, name: str) -> None:
    small = np.abs(x) < FLOAT_PIVOT_FLOOR
    if not small.any():
        return
    e = int(np.argmax(small))
    k, v = int(index[e]), float(x[e])
    said = (
        "is zero"
        if v == 0
        else f"= {v:.3g} is zero up to rounding: below FLOAT_PIVOT_FLOOR = {FLOAT_PIVOT_FLOOR:g}, dividing by "
        "it in (64)-(65) would lose the accuracy; use pivot='largest' (the default for floats) or another (i, j)"
    )
    raise ValueError(f"pivot {what} = {k + 1}: {name}_{k} {said}")


# --------------------------------------------------------------------------- the double cover


def _negative(x: Any) -> Any:
    return -x


def equal_up_to_sign(a: T, b: T, equal: Callable[[T, T], V], negate: Callable[[T], T] = _negative) -> tuple[int, V]:
    """(sign, verdict): (+1, equal(a, b)) if it holds, else (-1, equal(a, -b)) if that holds, else (0, equal(a, b)).

    The factors of (60) are unique up to (l, r) -> (-l, -r), the two roots of (63) (the double cover); this
    is the one comparison "up to that sign", whatever ``equal`` decides (exact equality, a proof, ...).

    >>> equal_up_to_sign((1, 2), (-1, -2), operator.eq, lambda v: tuple(-x for x in v))
    (-1, True)
    """
    same = equal(a, b)
    if same:
        return 1, same
    opposite = equal(a, negate(b))
    if opposite:
        return -1, opposite
    return 0, same


def sign_distance(a: Sequence[float] | NDArray[np.float64], b: Sequence[float] | NDArray[np.float64]) -> Any:
    """Per element (last axis) the float distance up to that sign: min(max |a - b|, max |a + b|).

    >>> float(sign_distance([0.5, -0.5], [-0.5, 0.5]))
    0.0
    """
    a, b = np.asarray(a), np.asarray(b)
    return np.minimum(np.abs(a - b).max(axis=-1), np.abs(a + b).max(axis=-1))
