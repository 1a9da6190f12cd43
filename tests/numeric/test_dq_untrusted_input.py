"""Untrusted input to the dual-quaternion library: strings are never evaluated, bad numbers are refused.

Every reproduction of the untrusted-input report (its items 3, 7 and the library part of 8) is a test here:
a string handed to any place that takes a number or an expression must raise TypeError naming the function,
and a canary file that the string would write must never appear; float batches whose result would be NaN or
infinite raise ValueError naming the batch index.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derivations.core.algebra import left_isoclinic, quaternion_product, right_isoclinic
from derivations.core.dual import Dual, DualMatrix, split_dual, truncate
from derivations.core.dual_quaternion import DualQuaternion, sclerp
from derivations.numeric import homogeneous_from_dual_quaternion
from derivations.numeric.dual_quaternion import (
    dual_quaternion_apply,
    dual_quaternion_exp,
    dual_quaternion_from_pq,
    dual_quaternion_from_screw_parameters,
    dual_quaternion_log,
    dual_quaternion_power,
    dual_quaternion_product,
    dual_quaternion_sclerp,
    pq_from_dual_quaternion,
)

R = DualQuaternion.from_translation((2, 0, 0))


def _payload(canary: Path) -> str:
    """Python code that sympify would run: it writes the canary (and evaluates to 0)."""
    return f"__import__('pathlib').Path({str(canary)!r}).write_text('ran') and 0"


CALLS: dict[str, Callable[[object], object]] = {
    "DualQuaternion real": lambda s: DualQuaternion((s, 0, 0, 0)),
    "DualQuaternion dual": lambda s: DualQuaternion((1, 0, 0, 0), (0, s, 0, 0)),
    "power": lambda s: R.power(s),
    "**": lambda s: R**s,
    "apply_point": lambda s: R.apply_point((s, 0, 0)),
    "apply_line": lambda s: R.apply_line((1, 0, 0), (0, s, 0)),
    "from_screw theta": lambda s: DualQuaternion.from_screw(s, 0, (0, 0, 1)),
    "from_screw d": lambda s: DualQuaternion.from_screw(0, s, (0, 0, 1)),
    "from_screw n": lambda s: DualQuaternion.from_screw(0, 0, (0, 0, s)),
    "from_pq": lambda s: DualQuaternion.from_pq((s, 0, 0), (1, 0, 0, 0)),
    "from_translation": lambda s: DualQuaternion.from_translation((s, 0, 0)),
    "exp": lambda s: DualQuaternion.exp((s, 0, 0, 0, 0, 0)),
    "sclerp": lambda s: sclerp(DualQuaternion.identity(), R, s),
    "left_isoclinic": lambda s: left_isoclinic((s, 0, 0, 0)),
    "right_isoclinic": lambda s: right_isoclinic((0, 0, 0, s)),
    "quaternion_product p": lambda s: quaternion_product((s, 0, 0, 0), (1, 0, 0, 0)),
    "quaternion_product q": lambda s: quaternion_product((1, 0, 0, 0), (0, s, 0, 0)),
    "DualMatrix.from_matrix": lambda s: DualMatrix.from_matrix([[s]]),
    "Dual real": lambda s: Dual(s),
    "Dual dual": lambda s: Dual(0, s),
    "Dual * str": lambda s: Dual(1, 2) * s,
    "split_dual": lambda s: split_dual(s),
    "truncate": lambda s: truncate(s),
}


@pytest.mark.parametrize("name", sorted(CALLS))
@pytest.mark.parametrize("as_bytes", [False, True])
def test_strings_are_refused_and_never_run(name: str, as_bytes: bool, tmp_path: Path) -> None:
    canary = tmp_path / "canary.txt"
    s: object = _payload(canary).encode() if as_bytes else _payload(canary)
    with pytest.raises(TypeError, match="string"):
        CALLS[name](s)
    assert not canary.exists()


def test_the_refusal_names_function_and_argument() -> None:
    with pytest.raises(TypeError, match=r"DualQuaternion.from_screw: theta is the string"):
        DualQuaternion.from_screw("x", 0, (0, 0, 1))
    with pytest.raises(TypeError, match=r"DualQuaternion.power: t is the string"):
        R.power("2")
    with pytest.raises(TypeError, match=r"sclerp: t is the string"):
        sclerp(R, R, "1/2")
    with pytest.raises(TypeError, match=r"quaternion_product: q\[1\] is the string"):
        quaternion_product((1, 0, 0, 0), (0, "x", 0, 0))
    with pytest.raises(TypeError, match=r"DualQuaternion: dual part\[2\] is the string"):
        DualQuaternion((1, 0, 0, 0), (0, 0, "y", 0))
    with pytest.raises(TypeError, match=r"DualMatrix.from_matrix: m holds the string"):
        DualMatrix.from_matrix([[1, 2], [3, "4"]])


@pytest.mark.parametrize(
    ("value", "exc", "match"),
    [
        (None, TypeError, "got NoneType None"),
        ([1, 2], TypeError, "got list"),
        ((1, 2), TypeError, "got Tuple"),
        (float("nan"), ValueError, "nan"),
        (float("inf"), ValueError, "inf"),
        (sp.oo, ValueError, "oo"),
        (-sp.oo, ValueError, "-oo"),
        (sp.zoo, ValueError, "zoo"),
        (sp.nan, ValueError, "nan"),
        (True, TypeError, "bool"),
        (sp.Matrix([[1]]), TypeError, "scalar"),
    ],
)
def test_dual_refuses_non_numbers(value: object, exc: type[Exception], match: str) -> None:
    with pytest.raises(exc, match=match):
        Dual(value)
    with pytest.raises(exc, match=match):
        Dual(1, value)


def test_dual_still_takes_numbers_and_expressions() -> None:
    x = sp.Symbol("x")
    assert Dual(np.float64(0.5), np.int64(2)) == Dual(sp.Float(0.5), 2)
    assert Dual(x, sp.Rational(1, 3)).dual == sp.Rational(1, 3)


def test_apply_point_makes_the_unit_check_of_to_homogeneous() -> None:
    r = DualQuaternion((2, 0, 0, 0))
    with pytest.raises(ValueError, match="not a unit dual quaternion"):
        r.to_homogeneous()
    with pytest.raises(ValueError, match="not a unit dual quaternion"):
        r.apply_point((1, 0, 0))
    assert DualQuaternion.identity().apply_point((1, 0, 0)) == (1, 0, 0)


def test_power_and_exp_refuse_infinite_numbers() -> None:
    with pytest.raises(ValueError, match="oo"):
        R.power(sp.oo)
    with pytest.raises(ValueError, match="nan"):
        DualQuaternion.exp((float("nan"), 0, 0, 0, 0, 0))


# ---------------------------------------------------------------- float batches: right or refused

NOT_UNIT = [1.0, 0, 0, 0, 1e200, 0, 0, 0]  # |q . q_eps| = 1e200: its norm overflows, the scaled check does not


@pytest.mark.parametrize(
    "call",
    [
        lambda: dual_quaternion_log(NOT_UNIT),
        lambda: dual_quaternion_apply(NOT_UNIT, [1.0, 0, 0]),
        lambda: pq_from_dual_quaternion(NOT_UNIT),
        lambda: dual_quaternion_power(NOT_UNIT, 0.5),
        lambda: dual_quaternion_sclerp(NOT_UNIT, NOT_UNIT, 0.5),
        lambda: homogeneous_from_dual_quaternion(NOT_UNIT),
    ],
)
def test_unit_check_cannot_overflow(call: Callable[[], object]) -> None:
    with pytest.raises(ValueError, match="not a unit dual quaternion"):
        call()


def test_unit_check_names_the_batch_index() -> None:
    batch = np.zeros((2, 3, 8))
    batch[..., 0] = 1.0
    batch[1, 2] = NOT_UNIT
    with pytest.raises(ValueError, match=r"batch index \(1, 2\)"):
        dual_quaternion_log(batch)


def test_overflowing_results_are_refused_with_the_batch_index() -> None:
    with pytest.raises(ValueError, match=r"dual_quaternion_exp: overflow at batch index \(\)"):
        dual_quaternion_exp([1e160, 0, 0, 1e160, 0, 0])
    xi = np.zeros((3, 6))
    xi[2] = [1e160, 0, 0, 1e160, 0, 0]
    with pytest.raises(ValueError, match=r"overflow at batch index \(2,\)"):
        dual_quaternion_exp(xi)
    turn = [np.cos(0.1), np.sin(0.1), 0, 0, 0, 0, 0, 0]
    with pytest.raises(ValueError, match=r"dual_quaternion_power: overflow at batch index \(\)"):
        dual_quaternion_power(turn, 1e300)
    far = dual_quaternion_from_pq([1e308, 0, 0, 1, 0, 0, 0])
    with pytest.raises(ValueError, match=r"dual_quaternion_apply: overflow at batch index \(1,\)"):
        dual_quaternion_apply(far, [[0.0, 0, 0], [1e308, 0, 0]])
    with pytest.raises(ValueError, match=r"dual_quaternion_from_screw_parameters: overflow at batch index \(\)"):
        dual_quaternion_from_screw_parameters([0, 0, 0], [1, 0, 0], 1e300, 1e10)
    with pytest.raises(ValueError, match=r"dual_quaternion_product: overflow at batch index \(\)"):
        dual_quaternion_product([1e200, 0, 0, 0, 0, 0, 0, 0], [1e200, 0, 0, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError, match=r"dual_quaternion_sclerp: overflow at batch index \(\)"):
        dual_quaternion_sclerp([1.0, 0, 0, 0, 0, 0, 0, 0], turn, 1e300)


def test_results_next_to_the_refusals_are_still_computed() -> None:
    """The boundary: a translation by 1e300 is representable, and is returned exactly."""
    out = dual_quaternion_power([1.0, 0, 0, 0, 0, 1, 0, 0], 1e300)
    assert out.tolist() == [1.0, 0.0, 0.0, 0.0, 0.0, 1e300, 0.0, 0.0]
    moved = dual_quaternion_apply(dual_quaternion_from_pq([1e307, 0, 0, 1, 0, 0, 0]), [1e307, 0, 0])
    assert moved.tolist() == [2e307, 0.0, 0.0]


def test_screw_pitch_as_string_is_refused() -> None:
    with pytest.raises(TypeError, match="h: expected a numeric array"):
        dual_quaternion_from_screw_parameters([0, 0, 0], [1, 0, 0], "1e3", 1.0)
