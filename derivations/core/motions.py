"""Homogeneous transforms of Sections IV-VII and the map F of (33).

Coordinates are (x, y, z, w), w last.  Rotations follow the right-hand rule
(R_x of (24); R_y and R_z likewise, with the standard signs of [36]).

>>> import sympy as sp
>>> phi = sp.Symbol("phi")
>>> rotation_x(phi)[1:3, 1:3]
Matrix([
[cos(phi), -sin(phi)],
[sin(phi),  cos(phi)]])
>>> rotation4d_from_homogeneous(translation((1, 2, 3)))[3, :]
Matrix([[-varepsilon, -2*varepsilon, -3*varepsilon, 1]])
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import sympy as sp
from sympy import ImmutableMatrix

from .decide import is_provably_zero
from .dual import DualMatrix, eps, has_eps
from .inputs import refuse_strings, warn_if_costly

__all__ = [
    "rotation_x",
    "rotation_y",
    "rotation_z",
    "rotation_about_axis",
    "half_angle",
    "translation",
    "translation_along",
    "ELEMENTARY_MOTIONS",
    "screw_motion",
    "general_screw",
    "homogeneous",
    "rotation4d_from_homogeneous",
    "homogeneous_from_rotation4d",
    "rotation4d_approximation",
    "check_homogeneous",
    "homogeneous_from_unit_quaternion",
    "refuse_complex",
]


def _vec3(v: Sequence[object], name: str, func: str) -> tuple[sp.Expr, ...]:
    refuse_strings(func, v)
    if not hasattr(v, "__len__") or len(v) != 3:
        raise ValueError(f"{name} must be a 3-vector, got {v!r}")
    refuse_strings(func, *v)
    return tuple(sp.sympify(x, strict=True) for x in v)


def homogeneous(rot: sp.MatrixBase, t: Sequence[object] = (0, 0, 0)) -> ImmutableMatrix:
    """The 4x4 matrix (R t; 0 1).

    >>> homogeneous(sp.eye(3), (1, 2, 3))[:, 3].T
    Matrix([[1, 2, 3, 1]])
    """
    tx, ty, tz = _vec3(t, "t", "homogeneous")
    m = sp.eye(4)
    m[:3, :3] = rot
    m[:3, 3] = sp.Matrix([tx, ty, tz])
    return ImmutableMatrix(m)


def rotation_x(phi: object) -> ImmutableMatrix:
    """R_x(phi) of (24)."""
    refuse_strings("rotation_x", phi)
    c, s = sp.cos(phi), sp.sin(phi)
    return homogeneous(sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]]))


def rotation_y(phi: object) -> ImmutableMatrix:
    """R_y(phi), the rotation about y (right-hand rule: z -> x).

    >>> rotation_y(sp.pi / 2)[:3, :3]
    Matrix([
    [ 0, 0, 1],
    [ 0, 1, 0],
    [-1, 0, 0]])
    """
    refuse_strings("rotation_y", phi)
    c, s = sp.cos(phi), sp.sin(phi)
    return homogeneous(sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]]))


def rotation_z(phi: object) -> ImmutableMatrix:
    """R_z(phi), the rotation about z."""
    refuse_strings("rotation_z", phi)
    c, s = sp.cos(phi), sp.sin(phi)
    return homogeneous(sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]]))


def half_angle(m: sp.MatrixBase, phi: sp.Symbol, t: sp.Symbol) -> ImmutableMatrix:
    """Substitute cos(phi) = (1-t^2)/(1+t^2), sin(phi) = 2t/(1+t^2), t = tan(phi/2) (Table I).

    >>> t, phi = sp.symbols("t phi")
    >>> half_angle(rotation_x(phi), phi, t)[2, 1]
    2*t/(t**2 + 1)
    """
    refuse_strings("half_angle", phi, t)
    return ImmutableMatrix(m.subs({sp.cos(phi): (1 - t**2) / (t**2 + 1), sp.sin(phi): 2 * t / (t**2 + 1)}))


def rotation_about_axis(n: Sequence[object], theta: object) -> ImmutableMatrix:
    """Rotation by theta about the unit axis n through the origin (Rodrigues' formula, [36, p. 47]).

    R = cos(theta) I + sin(theta) [n]_x + (1 - cos(theta)) n n^T: the independent
    reference for (30).

    >>> rotation_about_axis((0, 0, 1), sp.Symbol("a")) == rotation_z(sp.Symbol("a"))
    True
    """
    nx, ny, nz = _vec3(n, "n", "rotation_about_axis")
    refuse_strings("rotation_about_axis", theta)
    c, s = sp.cos(theta), sp.sin(theta)
    nn = sp.Matrix([nx, ny, nz])
    cross = sp.Matrix([[0, -nz, ny], [nz, 0, -nx], [-ny, nx, 0]])
    return homogeneous((c * sp.eye(3) + s * cross + (1 - c) * nn * nn.T).applyfunc(sp.expand))


def homogeneous_from_unit_quaternion(p: Sequence[object]) -> ImmutableMatrix:
    """The 4x4 homogeneous matrix of the rotation of a unit quaternion p: the textbook formula ([7, p. 85]).

    Independent of the isoclinic matrices: the reference for (29).

    >>> homogeneous_from_unit_quaternion((1, 0, 0, 0)) == sp.eye(4)
    True
    """
    refuse_strings("homogeneous_from_unit_quaternion", p, *p)
    p0, p1, p2, p3 = (sp.sympify(x, strict=True) for x in p)
    return homogeneous(
        sp.Matrix(
            [
                [1 - 2 * (p2**2 + p3**2), 2 * (p1 * p2 - p0 * p3), 2 * (p1 * p3 + p0 * p2)],
                [2 * (p1 * p2 + p0 * p3), 1 - 2 * (p1**2 + p3**2), 2 * (p2 * p3 - p0 * p1)],
                [2 * (p1 * p3 - p0 * p2), 2 * (p2 * p3 + p0 * p1), 1 - 2 * (p1**2 + p2**2)],
            ]
        )
    )


def translation(t: Sequence[object]) -> ImmutableMatrix:
    """T(t) = (I t; 0 1).

    >>> translation((4, -3, 7))[:3, 3].T
    Matrix([[4, -3, 7]])
    """
    refuse_strings("translation", t)
    return homogeneous(sp.eye(3), _vec3(t, "t", "translation"))


#: The elementary motions of Table I by name, each of one parameter: R_x, R_y, R_z (an angle) and T_x, T_y,
#: T_z (a length), as a product such as (46)'s T_x(4) T_y(-3) T_z(7) R_y(pi/2) R_z(pi/2) names them.
ELEMENTARY_MOTIONS: dict[str, Callable[[object], ImmutableMatrix]] = {
    "R_x": rotation_x,
    "R_y": rotation_y,
    "R_z": rotation_z,
    "T_x": lambda d: translation((d, 0, 0)),
    "T_y": lambda d: translation((0, d, 0)),
    "T_z": lambda d: translation((0, 0, d)),
}


def translation_along(n: Sequence[object], d: object) -> ImmutableMatrix:
    """T_n(d): translation by d along the unit vector n (Section V, (34))."""
    nx, ny, nz = _vec3(n, "n", "translation_along")
    refuse_strings("translation_along", d)
    d = sp.sympify(d, strict=True)
    return translation((d * nx, d * ny, d * nz))


def screw_motion(n: Sequence[object], theta: object, d: object) -> ImmutableMatrix:
    """S = R_n(theta) T_n(d), eq. (40): a screw about an axis through the origin."""
    return ImmutableMatrix(rotation_about_axis(n, theta) * translation_along(n, d))


def general_screw(n: Sequence[object], p: Sequence[object], q: object, theta: object, d: object) -> ImmutableMatrix:
    """S = T_p(q) R_n(theta) T_n(d) T_p(-q), eq. (53): the screw about the axis through q p."""
    refuse_strings("general_screw", q)
    qq = sp.sympify(q, strict=True)
    return ImmutableMatrix(translation_along(p, qq) * screw_motion(n, theta, d) * translation_along(p, -qq))


def check_homogeneous(m: sp.MatrixBase, constraints: Sequence[sp.Expr] = ()) -> None:
    """Refuse a matrix that is not a rigid motion (R t; 0 1), R a rotation, naming the reason.

    >>> check_homogeneous(sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]))
    Traceback (most recent call last):
    ...
    ValueError: last row of a homogeneous transform must be (0, 0, 0, 1); entry (4, 3) is 1
    """
    if not isinstance(m, sp.MatrixBase):
        hint = (
            "; for float arrays use derivations.numeric (dual_quaternion_from_homogeneous, ...)"
            if type(m).__module__ == "numpy"
            else ""
        )
        raise TypeError(f"expected a sympy Matrix, got {type(m).__name__}{hint}")
    if m.shape != (4, 4):
        raise ValueError(f"a homogeneous transform is 4x4; got shape {m.shape}")
    refuse_complex(m, "a homogeneous transform")
    if has_eps(m):
        raise ValueError("a homogeneous transform has no eps entries (did you pass F(M) instead of M?)")
    for j, want in enumerate((0, 0, 0, 1)):
        z = is_provably_zero(m[3, j] - want, constraints)
        if z is not True:
            raise ValueError(
                f"last row of a homogeneous transform must be (0, 0, 0, 1); entry (4, {j + 1}) is {m[3, j]}"
            )
    for k, e in enumerate(m):
        if sp.sympify(e, strict=True).has(sp.nan, sp.oo, -sp.oo, sp.zoo):
            i, j = divmod(k, 4)
            raise ValueError(f"homogeneous transform has a NaN or infinite entry at ({i + 1}, {j + 1}): {e}")
    rot = ImmutableMatrix(m[:3, :3])
    gram = rot.T * rot - sp.eye(3)
    for k, e in enumerate(gram):
        z = is_provably_zero(e, constraints)
        if z is not True:
            i, j = divmod(k, 3)
            reason = "is" if z is False else "cannot be shown to be 0:"
            raise ValueError(
                f"3x3 block is not a rotation: entry ({i + 1}, {j + 1}) of R^T R - I {reason} {sp.cancel(e)}"
            )
    if is_provably_zero(rot.det() - 1, constraints) is not True:
        raise ValueError("3x3 block is not a rotation: det R is not 1 (a reflection?)")


def rotation4d_from_homogeneous(
    m: sp.MatrixBase, *, check: bool = True, constraints: Sequence[sp.Expr] = ()
) -> ImmutableMatrix:
    """The map F of (33): (R t; 0 1) -> (R eps t; -eps t^T R 1).

    >>> M = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])
    >>> rotation4d_from_homogeneous(M)[3, :]    # the last row of (47)
    Matrix([[3*varepsilon, -7*varepsilon, -4*varepsilon, 1]])
    """
    warn_if_costly("rotation4d_from_homogeneous", m)
    if check:
        check_homogeneous(m, constraints)
    rot = sp.Matrix(m[:3, :3])
    t = sp.Matrix(m[:3, 3])
    out = sp.zeros(4, 4)
    out[:3, :3] = rot
    out[:3, 3] = eps * t
    out[3, :3] = (-eps * t.T * rot).applyfunc(sp.expand)
    out[3, 3] = 1
    return ImmutableMatrix(out)


def refuse_complex(m: sp.MatrixBase, what: str) -> None:
    """TypeError for an exact matrix with a non-real entry, as the float paths refuse complex arrays.

    >>> refuse_complex(sp.Matrix([[1, sp.I]]), "a 4D rotation")
    Traceback (most recent call last):
    ...
    TypeError: complex entries: a 4D rotation is a real matrix; entry (1, 2) is I
    """
    cols = m.shape[1]
    for k, e in enumerate(m):
        e = sp.sympify(e, strict=True)
        if e.has(sp.I) or e.is_extended_real is False:
            raise TypeError(f"complex entries: {what} is a real matrix; entry ({k // cols + 1}, {k % cols + 1}) is {e}")


def homogeneous_from_rotation4d(x: sp.MatrixBase, *, constraints: Sequence[sp.Expr] = ()) -> ImmutableMatrix:
    """F^{-1} of (33): (R eps t; -eps t^T R 1) -> (R t; 0 1).

    ValueError if x is not in the image of F (eps in the 3x3 block, a last row
    that is not -eps t^T R, a (4,4) entry other than 1).

    >>> M = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])
    >>> homogeneous_from_rotation4d(rotation4d_from_homogeneous(M)) == M
    True
    """
    if not isinstance(x, sp.MatrixBase):
        raise TypeError(f"expected a sympy Matrix, got {type(x).__name__}")
    if x.shape != (4, 4):
        raise ValueError(f"F(M) is 4x4; got shape {x.shape}")
    refuse_complex(x, "F(M)")
    warn_if_costly("homogeneous_from_rotation4d", x)
    d = DualMatrix.from_matrix(x)
    if any(e != 0 for e in d.dual[:3, :3]):
        raise ValueError("not in the image of F: the 3x3 block has eps terms")
    if any(sp.expand(e) != 0 for e in d.real[:3, 3]) or any(sp.expand(e) != 0 for e in d.real[3, :3]):
        raise ValueError("not in the image of F: the last row and column must be pure eps multiples")
    if sp.expand(d.real[3, 3] - 1) != 0 or d.dual[3, 3] != 0:
        raise ValueError("not in the image of F: entry (4, 4) must be 1")
    rot = sp.Matrix(d.real[:3, :3])
    t = sp.Matrix(d.dual[:3, 3])
    want = -t.T * rot
    for j in range(3):
        if is_provably_zero(d.dual[3, j] - want[0, j], constraints) is not True:
            raise ValueError(f"not in the image of F: entry (4, {j + 1}) is not -eps t^T R")
    m = homogeneous(rot, list(t))
    check_homogeneous(m, constraints)
    return m


def rotation4d_approximation(m: sp.MatrixBase, delta: object) -> ImmutableMatrix:
    """The approximation of (50): (R t/delta; -t^T R/delta 1), a 4D rotation only as delta -> oo.

    >>> M = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])
    >>> rotation4d_approximation(M, 100)[0, 3]
    1/25
    """
    check_homogeneous(m)
    return ImmutableMatrix(rotation4d_from_homogeneous(m, check=False).subs(eps, 1 / sp.sympify(delta, strict=True)))
