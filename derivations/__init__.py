"""Symbolic derivation and verification of F. Thomas, "Approaching Dual Quaternions From Matrix Algebra".

>>> import sympy as sp
>>> from derivations import cayley_factor, rotation4d_from_homogeneous, left_isoclinic, right_isoclinic
>>> M = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])
>>> X = rotation4d_from_homogeneous(M)
>>> l, r = cayley_factor(X)
>>> from derivations.dual import truncate
>>> truncate(left_isoclinic(l) * right_isoclinic(r)) == X
True
"""

from .algebra import I4, A, B, D, E, left_isoclinic, right_isoclinic
from .cayley import CayleyFactors, cayley_factor
from .claims import verify_all
from .dual import Dual, DualMatrix, eps, truncate
from .motions import homogeneous_from_rotation4d, rotation4d_from_homogeneous

__version__ = "0.1.0"

__all__ = [
    "A",
    "B",
    "D",
    "E",
    "I4",
    "CayleyFactors",
    "Dual",
    "DualMatrix",
    "cayley_factor",
    "eps",
    "homogeneous_from_rotation4d",
    "left_isoclinic",
    "right_isoclinic",
    "rotation4d_from_homogeneous",
    "truncate",
    "verify_all",
]
