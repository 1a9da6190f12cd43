"""The generated numeric module is current, pays no sympy, and its two compiled forms agree.

(a) derivations/numeric/_generated.py is exactly what derivations.numeric.codegen generates from the symbolic core
    today (as ``build_paper_tables.py --check`` does for the goldens);
(b) ``import derivations.numeric`` and a first call import neither sympy nor the symbolic core;
(c) the per-element kernel (numba-compiled, and as plain Python) and the numpy block path give the same dual
    quaternions and stop at the same faulty element with the same fault.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from derivations import numeric as nm
from derivations.numeric import _backend, _transforms
from derivations.numeric import _generated as gen
from derivations.numeric.codegen import module_source

ROOT = Path(__file__).resolve().parents[2]


def test_generated_module_is_current() -> None:
    text = (ROOT / "derivations" / "numeric" / "_generated.py").read_text(encoding="utf-8")
    assert text == module_source(), "derivations/numeric/_generated.py is stale: run python tools/gen_numeric.py"


def test_gen_numeric_check_mode() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "gen_numeric.py"), "--check"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert "is current" in done.stdout


def test_numeric_imports_no_sympy(modules_loaded_by) -> None:
    code = (
        "import numpy as np\n"
        "import derivations.numeric as nm\n"
        "nm.dual_quaternion_from_homogeneous(np.eye(4)); nm.homogeneous_from_dual_quaternion(np.eye(8)[0])\n"
        "nm.cayley_factors_from_rotation4d(np.eye(4)); nm.screw_parameters_from_dual_quaternion(np.eye(8)[0])\n"
    )
    assert modules_loaded_by(code) == [
        "derivations.core",
        "derivations.core.cayley_steps",
        "derivations.numeric",
        "derivations.numeric._backend",
        "derivations.numeric._checks",
        "derivations.numeric._dq_elements",
        "derivations.numeric._dq_kernels",
        "derivations.numeric._dq_numpy",
        "derivations.numeric._generated",
        "derivations.numeric._normalize",
        "derivations.numeric._rotation4d",
        "derivations.numeric._screw",
        "derivations.numeric._transforms",
        "derivations.numeric.dual_quaternion",
        "derivations.numeric.gufuncs",
    ]


def test_the_dual_quaternion_algebra_is_reachable_from_numeric() -> None:
    from derivations.numeric import dual_quaternion as numeric_dq

    for name in numeric_dq.__all__:
        assert getattr(nm, name) is getattr(numeric_dq, name)
    q = np.array([1.0, 0, 0, 0, 0, 0.5, 0, 0])
    assert np.allclose(nm.dual_quaternion_product(q, q), numeric_dq.dual_quaternion_product(q, q))


def _faulty_batches() -> list[tuple[str, np.ndarray]]:
    t = nm.random_transforms(3 * _backend._BLOCK + 5, seed=12)
    cases = [("valid", t.copy())]
    for name, index, value in [
        ("nan", (_backend._BLOCK + 7, 1, 2), np.nan),
        ("inf-t", (2 * _backend._BLOCK, 0, 3), np.inf),
        ("last-row", (5, 3, 1), 0.25),
        ("overflow", (9, 0, 0), 1e300),
    ]:
        bad = t.copy()
        bad[index] = value
        cases.append((name, bad))
    refl = t.copy()
    refl[17, :3, :3] *= -1
    refl[_backend._BLOCK + 1, 3, 0] = 1.0  # a later fault: the first one (17) is reported
    cases.append(("reflection", refl))
    drift = t.copy()
    drift[[3, 4000, _backend._BLOCK + 2], 0, 1] += [1e-6, 3e-4, 2e-4]
    cases.append(("drift", drift))
    return cases


@pytest.mark.parametrize(("name", "batch"), _faulty_batches(), ids=[c[0] for c in _faulty_batches()])
def test_kernel_and_numpy_path_agree(name: str, batch: np.ndarray) -> None:
    flat = np.ascontiguousarray(batch.reshape(-1, 16))
    results = {}
    runners = {"numpy": _transforms._dq_blocks}
    if _backend._numba_available():
        runners["numba"] = _backend._numba_dq_kernel()
    for label, run in runners.items():
        out, status = np.zeros((flat.shape[0], 8)), np.zeros(6)
        with np.errstate(all="ignore"):
            run(flat, out, 1e-9, status)
        results[label] = (out, status)
    # the generated loop as plain Python, on the elements up to the first fault (or a prefix)
    stop = int(results["numpy"][1][1]) + 1 if results["numpy"][1][0] else 300
    out, status = np.zeros((stop, 8)), np.zeros(6)
    with np.errstate(all="ignore"):
        gen.dq_from_homogeneous_kernel(flat[:stop], out, 1e-9, status)
    results["python"] = (out, status)
    ref_out, ref_status = results["numpy"]
    for label, (o, st) in results.items():
        assert st[:2].tolist() == ref_status[:2].tolist(), label  # the same fault at the same element
        if st[0] == 0 and label != "python":
            np.testing.assert_allclose(st[3:], ref_status[3:], rtol=1e-12)  # worst drift, its index, the count
        done = int(st[1]) if st[0] else o.shape[0]
        np.testing.assert_allclose(o[:done], ref_out[:done], rtol=0, atol=1e-14)
    expected = {"valid": 0, "nan": 2, "inf-t": 2, "last-row": 3, "overflow": 2, "reflection": 4, "drift": 0}
    assert int(ref_status[0]) == expected[name]
    if name == "drift":
        assert ref_status[3:].tolist() == pytest.approx([ref_status[3], 4000, 3])
