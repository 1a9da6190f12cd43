"""Exact dual quaternions q + eps q_eps over sympy expressions, scalar first, the convention of (49).

A rigid motion M = (R t; 0 1) is the right factor r of Cayley's factorization of F(M) (33), (48)-(49):
r = q + eps t q / 2 with q the unit quaternion of R (the left factor is l = q - eps t q / 2, Sections V-VI).
Products are Hamilton's (:func:`derivations.core.algebra.quaternion_product`) on both parts, eps**2 = 0:

    (p + eps p') (q + eps q') = p q + eps (p q' + p' q),

and r(M1 M2) = r(M1) r(M2); the registry proves this against F (``derivations.claims.sections.beyond``).

Screws, (55)-(59): r = cos(theta^/2) + n^ sin(theta^/2) with the dual angle theta^ = theta + eps d of (42)
and the dual axis n^ = n + eps m (m the moment of the axis).  Hence ``log(r) = (theta^/2) n^``, a pure dual
quaternion, and ``exp`` its inverse, written without square roots of the angle:

    exp(xi) = C(x^) + S(x^) xi,   x^ = -xi**2 = |a|**2 + eps 2 a.b   (xi = a + eps b, a, b pure),

with C(x) = cos(sqrt x) and S(x) = sin(sqrt x)/sqrt x, entire in x and applied to the dual number x^ by
f(x + eps y) = f(x) + eps y f'(x) (the expansion after (41)).  The batched float kernels of
:mod:`derivations.numeric.dual_quaternion` are generated from these exact expressions.

>>> import sympy as sp
>>> M = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])   # (46)
>>> r = DualQuaternion.from_homogeneous(M)                                     # (49)
>>> r
DualQuaternion((1/2, 1/2, 1/2, 1/2), (-2, -3/2, 0, 7/2))
>>> r.to_homogeneous() == M
True
>>> r.apply_point((1, 0, 0))                                                   # M (1, 0, 0, 1)
(4, -2, 7)
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Sequence
from typing import Any

import sympy as sp
from sympy import ImmutableMatrix
from sympy.algebras.quaternion import Quaternion

from .algebra import left_isoclinic, quaternion_product, right_isoclinic
from .cayley import cayley_factor
from .cayley_steps import equal_up_to_sign
from .decide import is_provably_zero
from .dual import Dual, DualMatrix, datan2, dsqrt, eps, split_dual
from .inputs import as_expression
from .motions import check_homogeneous, homogeneous, homogeneous_from_rotation4d, rotation4d_from_homogeneous

__all__ = ["DualQuaternion", "sclerp", "exp_series_functions", "log_series_functions"]

Quad = tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]


def _quad(q: Any, name: str, func: str = "DualQuaternion") -> Quad:
    """Four coefficients by ``sympify(strict=True)``: a string is a TypeError naming ``func`` and ``name``."""
    if isinstance(q, Quaternion):
        return (q.a, q.b, q.c, q.d)
    if isinstance(q, (str, bytes)) or not hasattr(q, "__len__") or len(q) != 4:  # type: ignore[arg-type]
        raise ValueError(f"{name} must be 4 coefficients (w, x, y, z) or a sympy Quaternion, got {q!r}")
    out = tuple(as_expression(func, f"{name}[{k}]", x) for k, x in enumerate(q))  # type: ignore[arg-type]
    for x in out:
        if eps in x.free_symbols:
            raise ValueError(f"{name}: coefficients must be free of eps (pass real and dual parts separately)")
        if x.has(sp.nan, sp.oo, -sp.oo, sp.zoo):
            raise ValueError(f"{name}: NaN or infinite coefficient {x}")
    return out  # type: ignore[return-value]


def _vec3(v: Any, name: str, func: str = "DualQuaternion") -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Three coordinates by ``sympify(strict=True)``: a string is a TypeError naming ``func`` and ``name``."""
    if isinstance(v, (str, bytes)) or not hasattr(v, "__len__") or len(v) != 3:  # type: ignore[arg-type]
        raise ValueError(f"{name} must be a 3-vector, got {v!r}")
    return tuple(as_expression(func, f"{name}[{k}]", x, finite=True) for k, x in enumerate(v))  # type: ignore[return-value]


def _dot(a: Sequence[sp.Expr], b: Sequence[sp.Expr]) -> sp.Expr:
    return sum((x * y for x, y in zip(a, b)), sp.Integer(0))


def _cross(a: Sequence[sp.Expr], b: Sequence[sp.Expr]) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _is_zero_quad(q: Sequence[sp.Expr]) -> bool:
    return all(is_provably_zero(x) is True for x in q)


def exp_series_functions() -> tuple[Callable[[sp.Expr], sp.Expr], Callable[[sp.Expr], sp.Expr]]:
    """C(x) = cos(sqrt x) and S(x) = sin(sqrt x) / sqrt x of exp (see the module docstring), entire in x.

    >>> C, S = exp_series_functions()
    >>> x = sp.Symbol("x")
    >>> sp.series(S(x), x, 0, 3)
    1 - x/6 + x**2/120 + O(x**3)
    """
    return (lambda x: sp.cos(sp.sqrt(x))), (lambda x: sp.sin(sp.sqrt(x)) / sp.sqrt(x))


def log_series_functions() -> tuple[Callable[[sp.Expr], sp.Expr], Callable[[sp.Expr], sp.Expr]]:
    """G(phi) = phi / sin(phi) and H(phi) = G'(phi) / sin(phi) = (sin phi - phi cos phi) / sin(phi)**3 of log.

    log(r) = G(phi^) u^ for r = cos(phi^) + u^ (u^ = n^ sin(phi^)): real part G(phi) u, dual part
    G(phi) u' + G'(phi) phi' u, and G'(phi) phi' = H(phi) sin(phi) phi' has no division by sin(phi).

    >>> G, H = log_series_functions()
    >>> phi = sp.Symbol("phi")
    >>> sp.series(H(phi), phi, 0, 3)
    1/3 + 2*phi**2/15 + O(phi**3)
    """
    return (lambda p: p / sp.sin(p)), (lambda p: (sp.sin(p) - p * sp.cos(p)) / sp.sin(p) ** 3)


def _dual_apply_at(f: Callable[[sp.Expr], sp.Expr], x: Dual) -> Dual:
    """f(x + eps y) = f(x) + eps y f'(x), evaluated as a limit where f is a removable 0/0 at x (x = 0 in S)."""
    z = sp.Dummy("z")
    fz, dfz = f(z), sp.diff(f(z), z)
    vals = []
    for g in (fz, dfz):
        v = g.subs(z, x.real)
        if v.has(sp.nan, sp.zoo) or (x.real.is_number and v.is_finite is not True):
            v = sp.limit(g, z, x.real)
        vals.append(v)
    return Dual(vals[0], x.dual * vals[1])


class DualQuaternion:
    """q + eps q_eps with q, q_eps quaternions (w, x, y, z), sympy coefficients.

    ``real`` and ``dual`` are 4-tuples (or sympy Quaternions) free of eps.  ``==`` is exact equality of all
    eight coefficients (decided by :func:`derivations.proof.is_provably_zero`; undecided counts as unequal);
    ``r`` and ``-r`` are the same motion: :meth:`equals_up_to_sign`.

    >>> a = DualQuaternion((0, 1, 0, 0), (0, 0, 0, 1))
    >>> a * a
    DualQuaternion((-1, 0, 0, 0), (0, 0, 0, 0))
    >>> a.conjugate(), a.dual_conjugate(), a.combined_conjugate()
    (DualQuaternion((0, -1, 0, 0), (0, 0, 0, -1)), DualQuaternion((0, 1, 0, 0), (0, 0, 0, -1)), \
DualQuaternion((0, -1, 0, 0), (0, 0, 0, 1)))
    """

    __slots__ = ("real", "dual")
    __hash__ = None  # type: ignore[assignment]  # equality is decided exactly, not by the stored form

    real: Quad
    dual: Quad

    def __init__(self, real: Sequence[object] | Quaternion, dual: Sequence[object] | Quaternion = (0, 0, 0, 0)) -> None:
        object.__setattr__(self, "real", _quad(real, "real part"))
        object.__setattr__(self, "dual", _quad(dual, "dual part"))

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError("DualQuaternion is immutable")

    # ------------------------------------------------------------------ construction

    @classmethod
    def from_expr(cls, coefficients: Sequence[object]) -> DualQuaternion:
        """From four coefficients a + eps b each (as :func:`derivations.core.cayley.cayley_factor` returns them).

        >>> DualQuaternion.from_expr((1, eps, 0, 0))
        DualQuaternion((1, 0, 0, 0), (0, 1, 0, 0))
        """
        if isinstance(coefficients, (str, bytes)) or len(coefficients) != 4:
            raise ValueError(f"expected 4 coefficients a + eps b, got {coefficients!r}")
        parts = [split_dual(c) for c in coefficients]
        return cls([p[0] for p in parts], [p[1] for p in parts])

    @classmethod
    def identity(cls) -> DualQuaternion:
        return cls((1, 0, 0, 0))

    @classmethod
    def from_translation(cls, t: Sequence[object]) -> DualQuaternion:
        """T(t) of (34) as 1 + eps t / 2.

        >>> DualQuaternion.from_translation((2, 4, 6))
        DualQuaternion((1, 0, 0, 0), (0, 1, 2, 3))
        """
        return cls.from_pq(t, (1, 0, 0, 0))

    @classmethod
    def from_pq(cls, t: Sequence[object], q: Sequence[object] | Quaternion) -> DualQuaternion:
        """The motion "rotate by the unit quaternion q, then translate by t": q + eps (0, t) q / 2, as (49)."""
        tx, ty, tz = _vec3(t, "t", "DualQuaternion.from_pq")
        qq = _quad(q, "q", "DualQuaternion.from_pq")
        half = tuple(sp.expand(x / 2) for x in quaternion_product((0, tx, ty, tz), qq))
        return cls(qq, half)

    @classmethod
    def from_homogeneous(cls, m: sp.MatrixBase, *, constraints: Sequence[sp.Expr] = ()) -> DualQuaternion:
        """The right factor r of Cayley's factorization of F(M), (33) and (60)-(65): (46) -> (49).

        Sign as :func:`derivations.core.cayley.cayley_factor` (positive root of (63) at the pivot row).
        """
        check_homogeneous(m, constraints)
        return cls.from_rotation4d(rotation4d_from_homogeneous(m, check=False))

    @classmethod
    def from_rotation4d(cls, s: sp.MatrixBase) -> DualQuaternion:
        """r from a dual 4D rotation S = R^L(l) R^R(r) in the image of F (33), by Cayley's factorization.

        ValueError if S is not in the image of F (then l is not q - eps q_eps).
        """
        homogeneous_from_rotation4d(s)  # refuses what is not F(M), naming the reason
        l, r = cayley_factor(s)
        dq = cls.from_expr(r)
        if cls.from_expr(l) != dq.dual_conjugate():  # pragma: no cover - F(M) always factors so (Sections V-VI)
            raise ArithmeticError("Cayley factors of F(M) are not (q - eps q', q + eps q')")
        return dq

    @classmethod
    def from_screw(
        cls, theta: object, d: object, n: Sequence[object], moment: Sequence[object] = (0, 0, 0)
    ) -> DualQuaternion:
        """(55): cos(theta^/2) + n^ sin(theta^/2), theta^ = theta + eps d, n^ = n + eps m; n unit, m . n = 0.

        The screw about the axis with direction n and moment m = p x n (p any point of the axis), turning by
        theta and sliding by d along n: (53) with the dual functions of (42).

        >>> th = sp.Symbol("theta")
        >>> DualQuaternion.from_screw(th, 0, (0, 0, 1)).real
        (cos(theta/2), 0, 0, sin(theta/2))
        """
        func = "DualQuaternion.from_screw"
        n3, m3 = _vec3(n, "n", func), _vec3(moment, "moment", func)
        half = Dual(as_expression(func, "theta", theta, finite=True) / 2, as_expression(func, "d", d, finite=True) / 2)
        c, s = half.apply(sp.cos), half.apply(sp.sin)
        axis = [Dual(a, b) * s for a, b in zip(n3, m3)]
        return cls((c.real, *(x.real for x in axis)), (c.dual, *(sp.expand(x.dual) for x in axis)))

    @classmethod
    def from_quaternion(cls, q: Quaternion) -> DualQuaternion:
        """A rotation: the sympy Quaternion q as real part, zero dual part."""
        if not isinstance(q, Quaternion):
            raise TypeError(f"expected a sympy Quaternion, got {type(q).__name__}")
        return cls(q)

    # ------------------------------------------------------------------ conversions

    def to_quaternions(self) -> tuple[Quaternion, Quaternion]:
        """(real, dual) as sympy Quaternions; ``real`` is the rotation (sympy's own Quaternion algebra).

        >>> DualQuaternion((1, 2, 3, 4), (5, 6, 7, 8)).to_quaternions()[0]
        1 + 2*i + 3*j + 4*k
        """
        return Quaternion(*self.real), Quaternion(*self.dual)

    def to_expr(self) -> tuple[sp.Expr, ...]:
        """The four coefficients a + eps b, as :func:`derivations.core.cayley.cayley_factor` returns r."""
        return tuple(Dual(a, b).expr for a, b in zip(self.real, self.dual))

    def to_rotation4d(self) -> ImmutableMatrix:
        """R^L(l) R^R(r) with l = q - eps q_eps, r = q + eps q_eps (the isoclinic matrices (2), (3), dual entries).

        For a unit r this is F(M) of (33).
        """
        # both matrices are linear in their coefficients: R^L(q - eps q') = R^L(q) - eps R^L(q'), likewise R^R
        left = DualMatrix(left_isoclinic(self.real), -left_isoclinic(self.dual))
        right = DualMatrix(right_isoclinic(self.real), right_isoclinic(self.dual))
        return (left @ right).applyfunc(sp.expand).to_matrix()

    def to_homogeneous(self, *, check: bool = True) -> ImmutableMatrix:
        """F^{-1}(R^L(l) R^R(r)) (33): R from the real 3x3 block, t from the eps part of the last column.

        ``check=False`` reads the blocks without proving that r is unit (for symbolic r whose unit
        conditions are side constraints).
        """
        x = self.to_rotation4d()
        if check:
            if self.is_unit() is not True:
                raise ValueError(f"not a unit dual quaternion (|q| = 1 and q . q_eps = 0 not provable): {self}")
            return homogeneous_from_rotation4d(x)
        d = DualMatrix.from_matrix(x)
        return homogeneous(d.real[:3, :3], list(d.dual[:3, 3]))

    def translation(self) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """t = 2 q_eps q* (vector part), from r = q + eps t q / 2."""
        return tuple(sp.expand(2 * x) for x in quaternion_product(self.dual, _conj(self.real))[1:])  # type: ignore[return-value]

    # ------------------------------------------------------------------ algebra

    def __mul__(self, other: object) -> DualQuaternion:
        if isinstance(other, DualQuaternion):
            p, pe, q, qe = self.real, self.dual, other.real, other.dual
            real = quaternion_product(p, q)
            dual = tuple(sp.expand(a + b) for a, b in zip(quaternion_product(p, qe), quaternion_product(pe, q)))
            return DualQuaternion(real, dual)
        if isinstance(other, Dual):
            return self._scale(other)
        if isinstance(other, (int, sp.Rational)) or (isinstance(other, sp.Expr) and eps not in other.free_symbols):
            return self._scale(Dual(other))
        return NotImplemented

    def __rmul__(self, other: object) -> DualQuaternion:
        if isinstance(other, (Dual, int, sp.Expr)) and not isinstance(other, DualQuaternion):
            return self.__mul__(other)  # dual numbers commute with dual quaternions
        return NotImplemented

    def _scale(self, c: Dual) -> DualQuaternion:
        return DualQuaternion(
            [sp.expand(c.real * a) for a in self.real],
            [sp.expand(c.real * b + c.dual * a) for a, b in zip(self.real, self.dual)],
        )

    def __add__(self, other: DualQuaternion) -> DualQuaternion:
        if not isinstance(other, DualQuaternion):
            return NotImplemented
        return DualQuaternion(
            [a + b for a, b in zip(self.real, other.real)], [a + b for a, b in zip(self.dual, other.dual)]
        )

    def __neg__(self) -> DualQuaternion:
        return DualQuaternion([-a for a in self.real], [-a for a in self.dual])

    def __sub__(self, other: DualQuaternion) -> DualQuaternion:
        if not isinstance(other, DualQuaternion):
            return NotImplemented
        return self + (-other)

    def conjugate(self) -> DualQuaternion:
        """The quaternion conjugate q* + eps q_eps*: the inverse motion for a unit r (pytransform3d's dq_q_conj)."""
        return DualQuaternion(_conj(self.real), _conj(self.dual))

    def dual_conjugate(self) -> DualQuaternion:
        """The dual-number conjugate q - eps q_eps: the left factor l of (48) for r of (49)."""
        return DualQuaternion(self.real, [-a for a in self.dual])

    def combined_conjugate(self) -> DualQuaternion:
        """Both conjugates, q* - eps q_eps* (pytransform3d's dq_conj): the sandwich of :meth:`apply_point`."""
        return DualQuaternion(_conj(self.real), [-a for a in _conj(self.dual)])

    def norm_squared(self) -> Dual:
        """r r* = |q|^2 + eps 2 q . q_eps, a dual number (1 for a unit r).

        >>> DualQuaternion((1, 1, 0, 0), (0, 0, 1, 0)).norm_squared()
        Dual(2, 0)
        """
        return Dual(sp.expand(_dot(self.real, self.real)), sp.expand(2 * _dot(self.real, self.dual)))

    def norm(self) -> Dual:
        """|r| = sqrt(r r*) = |q| + eps q . q_eps / |q| (dual square root); ValueError when q = 0.

        >>> DualQuaternion((3, 4, 0, 0), (0, 0, 0, 5)).norm()
        Dual(5, 0)
        """
        n2 = self.norm_squared()
        if is_provably_zero(n2.real) is not False:
            raise ValueError(f"norm of a dual quaternion whose real part is not provably nonzero: {self}")
        return dsqrt(n2)

    def inverse(self) -> DualQuaternion:
        """r^{-1} = r* / (r r*) (dual division); ValueError for a real part that is not provably nonzero.

        >>> r = DualQuaternion((1, 1, 0, 0), (0, 0, 1, 0))
        >>> r * r.inverse() == DualQuaternion.identity()
        True
        """
        n2 = self.norm_squared()
        if is_provably_zero(n2.real) is not False:
            raise ValueError(f"a dual quaternion with zero (or undecidable) real part has no inverse: {self}")
        return self.conjugate() * n2.inverse()

    def normalized(self) -> DualQuaternion:
        """r / |r| (dual division): a unit dual quaternion."""
        return self * self.norm().inverse()

    def is_unit(self, constraints: Sequence[sp.Expr] = ()) -> bool | None:
        """|q|^2 = 1 and q . q_eps = 0 (True/False, None when undecided modulo ``constraints``).

        >>> DualQuaternion((0, 1, 0, 0), (0, 0, 5, 0)).is_unit(), DualQuaternion((1, 1, 0, 0)).is_unit()
        (True, False)
        """
        checks = [is_provably_zero(_dot(self.real, self.real) - 1, constraints)]
        checks.append(is_provably_zero(_dot(self.real, self.dual), constraints))
        if all(c is True for c in checks):
            return True
        if any(c is False for c in checks):
            return False
        return None

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, DualQuaternion):
            return NotImplemented
        return all(
            is_provably_zero(a - b) is True for a, b in zip((*self.real, *self.dual), (*other.real, *other.dual))
        )

    def equals_up_to_sign(self, other: DualQuaternion) -> bool:
        """r == other or r == -other: the same rigid motion (the double cover, (63))."""
        return equal_up_to_sign(self, other, operator.eq)[0] != 0

    def simplify(self) -> DualQuaternion:
        """Each coefficient by sympy's radsimp then cancel (for display; equality never needs it)."""
        f = lambda e: sp.cancel(sp.radsimp(e))  # noqa: E731
        return DualQuaternion([f(a) for a in self.real], [f(a) for a in self.dual])

    # ------------------------------------------------------------------ action

    def apply_point(
        self, p: Sequence[object], *, constraints: Sequence[sp.Expr] = (), check: bool = True
    ) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """M p for a unit r: r (1 + eps p) (q* - eps q_eps*) = 1 + eps (R p + t), the vector of the eps part.

        Agrees with the homogeneous matrix of :meth:`to_homogeneous` (tests prove it for a generic unit r), and
        makes its unit check: ValueError when |q| = 1, q . q_eps = 0 is not provable modulo ``constraints`` (the
        sandwich of a non-unit r is no rigid motion); ``check=False`` skips it (the generator of the float
        kernels, whose symbolic r is unit by the kernels' own input check).

        >>> DualQuaternion((2, 0, 0, 0)).apply_point((1, 0, 0))  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        ValueError: not a unit dual quaternion ...
        """
        px, py, pz = _vec3(p, "point", "DualQuaternion.apply_point")
        if check:
            self._require_unit(constraints)
        out = self * DualQuaternion((1, 0, 0, 0), (0, px, py, pz)) * self.combined_conjugate()
        return out.dual[1:]  # type: ignore[return-value]

    def apply_line(
        self, direction: Sequence[object], moment: Sequence[object]
    ) -> tuple[tuple[sp.Expr, ...], tuple[sp.Expr, ...]]:
        """Plücker line (l, m), m = p x l for a point p of the line: r (l + eps m) r* = l' + eps m'.

        For a unit r: l' = R l, m' = R m + t x R l, the line through M p with direction R l.
        """
        func = "DualQuaternion.apply_line"
        l3, m3 = _vec3(direction, "direction", func), _vec3(moment, "moment", func)
        out = self * DualQuaternion((0, *l3), (0, *m3)) * self.conjugate()
        return out.real[1:], out.dual[1:]

    # ------------------------------------------------------------------ screws, exp, log

    def screw(self) -> tuple[sp.Expr, sp.Expr, tuple[sp.Expr, ...], tuple[sp.Expr, ...]]:
        """(theta, d, n, m) with r = cos(theta^/2) + n^ sin(theta^/2), (55)-(59), theta in [0, 2 pi).

        theta^/2 = atan2(|u^|, w^) with w^ + u^ the scalar and vector parts (dual), n^ = u^ / sin(theta^/2).
        A pure translation (u = 0) has n = t / |t|, m = 0, d = |t| and theta = 0 (2 pi for -(1 + eps t/2));
        ValueError for the identity (no axis)
        or when u cannot be decided to be zero or nonzero.

        >>> M = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])
        >>> theta, d, n, m = DualQuaternion.from_homogeneous(M).screw()
        >>> theta, sp.radsimp(d), n                                           # (56)-(59)
        (2*pi/3, 8*sqrt(3)/3, (sqrt(3)/3, sqrt(3)/3, sqrt(3)/3))
        """
        self._require_unit()
        u, ue = self.real[1:], self.dual[1:]
        zero = is_provably_zero(_dot(u, u))
        if zero is None:
            raise ValueError("cannot decide whether the rotation part is the identity (vector part zero)")
        if zero:
            t = self.translation()
            dist2 = sp.expand(_dot(t, t))
            if is_provably_zero(dist2) is not False:
                raise ValueError("the identity has no screw axis")
            dist = sp.sqrt(dist2)
            n = tuple(sp.radsimp(x / dist) for x in t)
            if self.real[0].is_negative:  # -(1 + eps t/2) = cos(pi + eps d/2) + n sin(pi + eps d/2)
                return 2 * sp.pi, dist, n, (0, 0, 0)
            return sp.Integer(0), dist, n, (0, 0, 0)
        sin_half = dsqrt(Dual(_dot(u, u), 2 * _dot(u, ue)))
        half = datan2(sin_half, Dual(self.real[0], self.dual[0]))
        axis = [Dual(a, b) / sin_half for a, b in zip(u, ue)]
        return 2 * half.real, sp.expand(2 * half.dual), tuple(a.real for a in axis), tuple(a.dual for a in axis)

    def _require_unit(self, constraints: Sequence[sp.Expr] = ()) -> None:
        if self.is_unit(constraints) is not True:
            raise ValueError(f"not a unit dual quaternion (|q| = 1, q . q_eps = 0 not provable): {self}")

    def log(self) -> DualQuaternion:
        """(theta^/2) n^ of (55), a pure dual quaternion, for a unit r; the sign is chosen so that w >= 0.

        log(r) = G(phi^) u^ with phi^ = atan2(|u^|, w^) (dual), u^ the vector part and G(phi) = phi / sin(phi)
        (:func:`log_series_functions`); a pure translation gives eps (0, t/2).

        >>> DualQuaternion.from_translation((2, 0, 0)).log()
        DualQuaternion((0, 0, 0, 0), (0, 1, 0, 0))
        """
        self._require_unit()
        r = -self if self.real[0].is_negative else self
        u, ue = r.real[1:], r.dual[1:]
        zero = is_provably_zero(_dot(u, u))
        if zero is None:
            raise ValueError("cannot decide whether the rotation part is the identity (vector part zero)")
        if zero:
            return DualQuaternion((0, 0, 0, 0), (0, *ue))  # w = 1: log(1 + eps b) = eps b
        sin_half = dsqrt(Dual(sp.expand(_dot(u, u)), sp.expand(2 * _dot(u, ue))))
        phi = datan2(sin_half, Dual(r.real[0], r.dual[0]))
        g = _dual_apply_at(log_series_functions()[0], phi)
        return DualQuaternion((0, *u), (0, *ue)) * g

    @classmethod
    def exp(cls, xi: DualQuaternion | Sequence[object]) -> DualQuaternion:
        """exp of a pure dual quaternion xi = a + eps b (or the 6-vector (a, b)): C(x^) + S(x^) xi, x^ = -xi**2.

        For xi = (theta^/2) n^ this is (55).  Exact: the dual functions of :func:`exp_series_functions`.

        >>> th = sp.Symbol("theta", positive=True)
        >>> DualQuaternion.exp(DualQuaternion((0, 0, 0, th / 2))).real
        (cos(theta/2), 0, 0, sin(theta/2))
        """
        if not isinstance(xi, DualQuaternion):
            if isinstance(xi, (str, bytes)) or len(xi) != 6:
                raise ValueError(f"exp takes a pure dual quaternion or a 6-vector (a, b), got {xi!r}")
            vals = [as_expression("DualQuaternion.exp", f"xi[{k}]", x, finite=True) for k, x in enumerate(xi)]
            xi = cls((0, *vals[:3]), (0, *vals[3:]))
        if is_provably_zero(xi.real[0]) is not True or is_provably_zero(xi.dual[0]) is not True:
            raise ValueError(f"exp is defined here for pure dual quaternions (zero scalar parts), got {xi}")
        a, b = xi.real[1:], xi.dual[1:]
        x = Dual(sp.expand(_dot(a, a)), sp.expand(2 * _dot(a, b)))
        c_fn, s_fn = exp_series_functions()
        return exp_given(xi, _dual_apply_at(c_fn, x), _dual_apply_at(s_fn, x))

    def power(self, t: object) -> DualQuaternion:
        """r**t = exp(t log r): the screw of r with theta^ scaled by t (same axis), for a unit r.

        >>> M = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])
        >>> r = DualQuaternion.from_homogeneous(M)
        >>> r.power(3).equals_up_to_sign(r * r * r)
        True
        """
        tt = as_expression("DualQuaternion.power", "t", t, finite=True)
        return DualQuaternion.exp(self.log() * tt)

    def __pow__(self, t: object) -> DualQuaternion:
        return self.power(t)

    # ------------------------------------------------------------------ printing

    def __repr__(self) -> str:
        return f"DualQuaternion({self.real}, {self.dual})".replace(",)", ")")

    def _latex(self, printer: Any) -> str:
        r"""(q) + \varepsilon (q_eps), each as w + x i + y j + z k (zero terms omitted).

        >>> sp.latex(DualQuaternion((1, 0, 0, 0), (0, sp.Rational(1, 2), 0, -2)))
        '\\left(1\\right) + \\varepsilon \\left(\\frac{1}{2} i - 2 k\\right)'
        """

        def quat(q: Quad) -> str:
            terms = []
            for c, unit in zip(q, ("", "i", "j", "k")):
                if c == 0:
                    continue
                tex = printer._print(c)
                if isinstance(c, sp.Add):
                    tex = rf"\left({tex}\right)"
                elif unit and c in (1, -1):
                    tex = "" if c == 1 else "-"
                terms.append(f"{tex} {unit}".strip())
            out = ""
            for k, term in enumerate(terms):
                neg = term.startswith("-")
                body = term[1:].strip() if neg else term
                out += ("-" if neg else "") + body if k == 0 else (" - " if neg else " + ") + body
            return out or "0"

        return rf"\left({quat(self.real)}\right) + \varepsilon \left({quat(self.dual)}\right)"

    def _sympystr(self, printer: Any) -> str:
        return repr(self)


def _conj(q: Sequence[sp.Expr]) -> Quad:
    return (q[0], -q[1], -q[2], -q[3])


def exp_given(xi: DualQuaternion, c: Dual, s: Dual) -> DualQuaternion:
    """c + s xi: exp(xi) once the dual numbers c = C(x^), s = S(x^) are known (exact or float kernels).

    >>> exp_given(DualQuaternion((0, 1, 0, 0)), Dual(0), Dual(1))
    DualQuaternion((0, 1, 0, 0), (0, 0, 0, 0))
    """
    return DualQuaternion((1, 0, 0, 0)) * c + xi * s


def sclerp(a: DualQuaternion, b: DualQuaternion, t: object) -> DualQuaternion:
    """ScLERP: a (a* b)**t, the screw motion from a (t = 0) to b (t = 1) at constant speed.

    >>> a = DualQuaternion.identity()
    >>> b = DualQuaternion.from_translation((2, 0, 0))
    >>> sclerp(a, b, sp.Rational(1, 2))
    DualQuaternion((1, 0, 0, 0), (0, 1/2, 0, 0))
    """
    tt = as_expression("sclerp", "t", t, finite=True)
    if not (isinstance(a, DualQuaternion) and isinstance(b, DualQuaternion)):
        raise TypeError(f"sclerp: a and b must be DualQuaternions, got {type(a).__name__}, {type(b).__name__}")
    return a * (a.conjugate() * b).power(tt)


__all__ += ["exp_given"]
