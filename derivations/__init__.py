"""Symbolic derivation and verification of F. Thomas, "Approaching Dual Quaternions From Matrix Algebra".

>>> import sympy as sp
>>> from derivations import cayley_factor, rotation4d_from_homogeneous, left_isoclinic, right_isoclinic
>>> M = sp.Matrix([[0, 0, 1, 4], [1, 0, 0, -3], [0, 1, 0, 7], [0, 0, 0, 1]])
>>> X = rotation4d_from_homogeneous(M)
>>> l, r = cayley_factor(X)
>>> from derivations.core.dual import truncate
>>> truncate(left_isoclinic(l) * right_isoclinic(r)) == X
True
"""

from __future__ import annotations

import importlib
from typing import Any

#: Public name -> the module that defines it.  Imported on first use (PEP 562), so that ``import
#: derivations.numeric`` pays no sympy: the numeric kernels are generated code over numpy.
_EXPORTS = {
    "A_": "core.algebra",
    "B_": "core.algebra",
    "D_": "core.algebra",
    "E_": "core.algebra",
    "K_": "core.algebra",
    "I4": "core.algebra",
    "left_isoclinic": "core.algebra",
    "right_isoclinic": "core.algebra",
    "CayleyFactors": "core.cayley",
    "cayley_factor": "core.cayley",
    "verify_all": "claims",
    "Dual": "core.dual",
    "DualMatrix": "core.dual",
    "eps": "core.dual",
    "truncate": "core.dual",
    "DualQuaternion": "core.dual_quaternion",
    "sclerp": "core.dual_quaternion",
    "homogeneous_from_rotation4d": "core.motions",
    "rotation4d_from_homogeneous": "core.motions",
}


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_EXPORTS})


__version__ = "0.1.0"

__all__ = [
    "A_",
    "B_",
    "D_",
    "E_",
    "K_",
    "I4",
    "CayleyFactors",
    "Dual",
    "DualMatrix",
    "DualQuaternion",
    "cayley_factor",
    "eps",
    "homogeneous_from_rotation4d",
    "left_isoclinic",
    "right_isoclinic",
    "rotation4d_from_homogeneous",
    "sclerp",
    "truncate",
    "verify_all",
]
