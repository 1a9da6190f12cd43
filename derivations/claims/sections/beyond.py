"""Beyond the paper: claims the paper does not make, proved with the same machinery and labelled as such.

F of (33) turns the product of rigid motions into the product of dual 4D rotations ((36)); the dual quaternion
of a motion is the right Cayley factor r of F(M) ((48)-(49)).  Here: F(M1 M2) = R^L(l) R^R(r) with
r = r(M1) r(M2), the dual-quaternion product of :mod:`derivations.core.dual_quaternion`, for two generic motions.
"""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy import ImmutableMatrix

from derivations.claims import claim
from derivations.core.algebra import quaternion_product
from derivations.core.dual_quaternion import DualQuaternion
from derivations.core.motions import homogeneous, homogeneous_from_unit_quaternion
from derivations.core.motions import rotation4d_from_homogeneous as F

from ._common import Outcome, PrintedForms, prove_equal, syms

SEC = "Beyond"
Q1, Q2 = syms("a_0", "a_1", "a_2", "a_3"), syms("b_0", "b_1", "b_2", "b_3")
T1, T2 = syms("u_x", "u_y", "u_z"), syms("v_x", "v_y", "v_z")
#: |q_i| = 1, (4)-(5) for the rotations' quaternions
UNIT = [sum(x**2 for x in Q1) - 1, sum(x**2 for x in Q2) - 1]


@cache
def generic_motions() -> tuple[ImmutableMatrix, ImmutableMatrix]:
    """M_i = (R(q_i) t_i; 0 1), R the textbook matrix of a unit quaternion ([7]), independent of (2), (3)."""
    return tuple(  # type: ignore[return-value]
        homogeneous(homogeneous_from_unit_quaternion(q)[:3, :3], t) for q, t in ((Q1, T1), (Q2, T2))
    )


@claim(
    "beyond F(M1 M2) dual quaternion product",
    label="beyond the paper: F(M1 M2)",
    section=SEC,
    title="F(M1 M2) = R^L(l) R^R(r) with r = r(M1) r(M2), the dual-quaternion product (not in the paper)",
    expect="verified",
    no_print="beyond the paper: the paper states (36) for F, not the dual-quaternion product",
    printed=None,
)
def _f_product(p: PrintedForms) -> Outcome:
    """Three proofs chain to the claim, with q = q1 q2 and t = t1 + R1 t2:

    (a) R^L(l) R^R(r) = F(M) for r = q + eps (0, t) q / 2 and M = (R(q) t; 0 1), generic unit q;
    (b) M1 M2 = (R(q1 q2) t1 + R1 t2; 0 1), so M1 M2 is such an M, and by (a) F(M1 M2) = R^L(l) R^R(r(q, t));
    (c) r(q, t) = r(q1, t1) r(q2, t2), the dual-quaternion product.
    """
    m1, m2 = generic_motions()
    r1, r2 = DualQuaternion.from_pq(T1, Q1), DualQuaternion.from_pq(T2, Q2)
    q12 = quaternion_product(Q1, Q2)
    t12 = list(m1 * sp.Matrix([*T2, 1]))[:3]
    m12 = homogeneous(homogeneous_from_unit_quaternion(q12)[:3, :3], t12)
    r12, rp = DualQuaternion.from_pq(t12, q12), r1 * r2
    return Outcome(
        rp.to_expr(),
        checks=[
            prove_equal(r1.to_rotation4d(), F(m1, check=False), "dual", constraints=UNIT[:1]),  # (a)
            prove_equal(ImmutableMatrix(m1 * m2), m12, "reduce", constraints=UNIT),  # (b)
            prove_equal([*r12.real, *r12.dual], [*rp.real, *rp.dual], "reduce", constraints=UNIT),  # (c)
        ],
        note="beyond the paper: generic motions (unit quaternions a, b, translations u, v); (a) r gives F(M), "
        "(b) M1 M2 has quaternion a b and translation u + R(a) v, (c) r(M1 M2) = r(M1) r(M2)",
    )


__all__ = ["generic_motions"]
