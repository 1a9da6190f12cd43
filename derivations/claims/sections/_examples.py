"""What the examples of Section VII share: their symbols, the unit conditions and the rotation about an axis."""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy import ImmutableMatrix

from derivations.core.cayley import cayley_factor
from derivations.core.dual import Dual, dcos, dsin, split_dual
from derivations.core.motions import rotation4d_from_homogeneous as F
from derivations.core.motions import (
    rotation_about_axis,
    rotation_y,
    rotation_z,
    translation,
)
from derivations.core.terms import key
from derivations.paper import UnreadError

from ._common import (
    Hypotheses,
    PrintedForms,
    sym,
    syms,
)

SEC = "VII"
theta, d, q, delta = sym("theta"), sym("d"), sym("q"), sym("delta")
theta_hat = sym("thetahat")  # the dual angle theta + eps d of (54), as the reader names it
cq = syms("c_0", "c_1", "c_2", "c_3")  # the quaternion of C
pv = syms("p_x", "p_y", "p_z")
nv = syms("n_x", "n_y", "n_z")
C_, S_ = syms("C", "S")  # cos(theta), sin(theta)
ch, sh = syms("c", "s")  # cos(theta/2), sin(theta/2)
UNIT_C = sum(v**2 for v in cq) - 1
UNIT_P = sum(v**2 for v in pv) - 1
UNIT_N = sum(v**2 for v in nv) - 1
#: the general screw of (53)-(55): |n| = 1, c = cos(theta/2), s = sin(theta/2)
GENERAL_SCREW = Hypotheses(
    constraints=(UNIT_N, ch**2 + sh**2 - 1), trig=((ch, sp.cos(theta / 2)), (sh, sp.sin(theta / 2)))
)


def _rodrigues(axis: tuple, cos_: sp.Expr, sin_: sp.Expr) -> ImmutableMatrix:
    return ImmutableMatrix(rotation_about_axis(axis, theta).subs({sp.cos(theta): cos_, sp.sin(theta): sin_}))


def _rodrigues_at(axis: tuple, angle: sp.Expr) -> ImmutableMatrix:
    """The rotation about ``axis`` by the printed angle, cos(theta) and sin(theta) written C and S."""
    return ImmutableMatrix(rotation_about_axis(axis, angle).subs({sp.cos(theta): C_, sp.sin(theta): S_}))


def example_m() -> ImmutableMatrix:
    """M of (46), derived: T_x(4) T_y(-3) T_z(7) R_y(pi/2) R_z(pi/2)."""
    return ImmutableMatrix(translation((4, -3, 7)) * rotation_y(sp.pi / 2) * rotation_z(sp.pi / 2))


@cache
def example_factors() -> tuple[tuple, tuple]:
    lq, rq = cayley_factor(F(example_m()))
    return tuple(lq), tuple(rq)


def _half(e: object) -> object:
    return sp.expand(sp.sympify(e, strict=True).subs({sp.cos(theta / 2): ch, sp.sin(theta / 2): sh}))


def dual_angle(p: PrintedForms, k: int) -> dict[sp.Expr, sp.Expr]:
    """cos and sin of theta_hat/2 as dual numbers, with theta_hat read from the printed definition
    theta_hat = theta + eps d (form ``k`` of the claim), by f(a + eps b) = f(a) + eps b f'(a)."""
    if p[k].member(0).op != "sym" or key(p[k].member(0)) != "thetahat":
        raise UnreadError(f"{p[k].key}: expected a definition of theta_hat")
    p[k].mark_read(p[k].member(0))
    value = sp.expand(p[k].read(1))
    half = Dual(*(sp.expand(v / 2) for v in split_dual(value)))
    return {sp.cos(theta_hat / 2): dcos(half).expr, sp.sin(theta_hat / 2): dsin(half).expr}


__all__ = ["example_m", "example_factors", "dual_angle"]
