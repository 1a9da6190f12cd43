"""Homogeneous transforms -> dual quaternions in batches of 10^3..10^6: ours and the peers side by side in one run.

Ours: :func:`derivations.numeric.dual_quaternion_from_homogeneous`, generated from (33) and (61)-(64), *with* its
input checks (orthogonality, det, last row, NaN/inf, overflow) in the same pass; the default backend (numba when
installed) and the numpy block code.  Peers, all from the same (n, 4, 4) input and all giving (n, 8) dual
quaternions (real part, then dual part t q / 2, scalar first):

* pytransform3d ``dual_quaternions_from_transforms`` (no checks);
* scipy ``Rotation.from_matrix`` (default: orthogonalizes) plus the dual part in numpy;
* scipy ``Rotation.from_matrix(assume_valid=True)`` (no check) plus the dual part in numpy;
* numpy-quaternion ``from_rotation_matrix`` plus the dual part, if installed;
* a plain copy of the input (``np.copy``): the memory-bandwidth floor.

Times: ns per transform, best of ``--repeat`` (each a loop of calls totalling >= 10^5 transforms: short, so that
the best of them is one a loaded machine did not interrupt), the contenders taking turns; ratio = peer time / our
time (> 1: we are faster).  Before the table: what a fresh process pays (``import derivations.numeric``, first
calls, whether sympy is imported), each measured in a new interpreter.  After it: Cayley's factorization of
general 4D rotations, :func:`derivations.numeric.cayley_factors_from_rotation4d` (the steps (62)-(65) of
``cayley_factor``, vectorized) beside ``cayley_factor`` called on each float matrix (the same code, a batch of
one) and the copy floor.

Run:  python benchmarks/bench_numeric.py   [--sizes 1000 10000 100000 1000000] [--repeat 9]
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import pytransform3d  # noqa: E402
import pytransform3d.trajectories as ptr  # noqa: E402
import scipy  # noqa: E402
from _timing import best_of_interleaved  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from derivations import numeric as nm  # noqa: E402
from derivations.core.algebra import left_isoclinic, right_isoclinic  # noqa: E402
from derivations.core.cayley import cayley_factor  # noqa: E402
from derivations.core.cayley_steps import sign_distance  # noqa: E402
from derivations.numeric import _backend  # noqa: E402

HAVE_QUATERNION = importlib.util.find_spec("quaternion") is not None
if HAVE_QUATERNION:
    import quaternion  # noqa: E402


def with_dual_part(q_wxyz: np.ndarray, t: np.ndarray) -> np.ndarray:
    """(n, 8): q and its dual part t q / 2 = (-t . v, w t + t x v) / 2, in numpy (the peers' dual part)."""
    out = np.empty((q_wxyz.shape[0], 8))
    out[:, :4] = q_wxyz
    v, w = q_wxyz[:, 1:], q_wxyz[:, :1]
    out[:, 4] = -0.5 * np.einsum("ij,ij->i", t, v)
    out[:, 5:] = 0.5 * (w * t + np.cross(t, v))
    return out


def scipy_dq(T: np.ndarray, assume_valid: bool) -> np.ndarray:
    q = Rotation.from_matrix(T[:, :3, :3], assume_valid=assume_valid).as_quat(scalar_first=True)
    return with_dual_part(q, T[:, :3, 3])


def npq_dq(T: np.ndarray) -> np.ndarray:
    q = quaternion.as_float_array(quaternion.from_rotation_matrix(T[:, :3, :3], nonorthogonal=False))
    return with_dual_part(q, T[:, :3, 3])


def ours_numpy(T: np.ndarray) -> np.ndarray:
    os.environ["DERIVATIONS_NUMERIC_BACKEND"] = "numpy"
    try:
        return nm.dual_quaternion_from_homogeneous(T)
    finally:
        del os.environ["DERIVATIONS_NUMERIC_BACKEND"]


def up_to_sign(a: np.ndarray, b: np.ndarray) -> float:
    return float(sign_distance(a, b).max())


FRESH = """
import json, sys, time
t0 = time.perf_counter()
import numpy as np
t1 = time.perf_counter()
import derivations.numeric as nm
t2 = time.perf_counter()
x = {arg}
t3 = time.perf_counter()
nm.dual_quaternion_from_homogeneous(x)
t4 = time.perf_counter()
print(json.dumps({{"numpy": t1 - t0, "import": t2 - t1, "first": t4 - t3, "sympy": "sympy" in sys.modules,
                  "numba": "numba" in sys.modules, "backend": nm.backend(len(x))}}))
"""


def fresh_process(arg: str, env: dict[str, str] | None = None) -> dict[str, object]:
    code = FRESH.format(arg=arg)
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env={**os.environ, **(env or {})}
    )
    if out.returncode:
        raise RuntimeError(out.stderr)
    return json.loads(out.stdout)


NUMBA = {"DERIVATIONS_NUMERIC_BACKEND": "numba"}


def startup_report() -> None:
    print("a fresh process (each line a new interpreter; best of 3):")
    cases = [
        ("one transform (numpy block path)", "np.eye(4)[None]", None),
        ("10^4 transforms", "nm.random_transforms(10**4)", None),
        ("10^5 transforms", "nm.random_transforms(10**5)", None),
        ("2^20 transforms (loads the numba kernel)", "nm.random_transforms(2**20)", None),
        (
            "10^5 transforms, numba forced (its start-up)",
            "nm.random_transforms(10**5)",
            {"DERIVATIONS_NUMERIC_BACKEND": "numba"},
        ),
    ]
    for label, arg, env in cases:
        runs = [fresh_process(arg, env) for _ in range(3)]
        best = min(runs, key=lambda r: r["first"])
        print(
            f"  {label:<46} import derivations.numeric {min(r['import'] for r in runs) * 1e3:6.1f} ms, "
            f"first call {best['first'] * 1e3:7.1f} ms  (backend {best['backend']}, sympy imported: {best['sympy']}, "
            f"numba imported: {best['numba']})"
        )
    if _backend._numba_available():
        with tempfile.TemporaryDirectory() as cache:
            r = fresh_process(
                "nm.random_transforms(10**4)", {"NUMBA_CACHE_DIR": cache, "DERIVATIONS_NUMERIC_BACKEND": "numba"}
            )
        print(f"  {'10^4 transforms, empty numba cache (compiles)':<46} first call {r['first'] * 1e3:7.1f} ms")
    print()


def rotations4d(n: int, seed: int) -> np.ndarray:
    """n random 4D rotations S = R^L(l) R^R(r) from two uniform unit quaternions each, (n, 4, 4)."""
    rng = np.random.default_rng(seed)
    lr = rng.normal(size=(2, n, 4))
    lr /= np.linalg.norm(lr, axis=-1, keepdims=True)
    lm = np.einsum("nk,kij->nij", lr[0], np.array([np.array(left_isoclinic(e), dtype=float) for e in np.eye(4)]))
    rm = np.einsum("nk,kij->nij", lr[1], np.array([np.array(right_isoclinic(e), dtype=float) for e in np.eye(4)]))
    return lm @ rm  # R^L and R^R are linear in l and r


def cayley_report(sizes: list[int], repeat: int) -> None:
    print(f"\nCayley's factorization of 4D rotations (60)-(65), ns per matrix, best of {repeat} (interleaved)")
    head = f"{'n':>9} | {'batch':>12} | {'per matrix':>12} | {'copy floor':>12}"
    print(head + "\n" + "-" * len(head))
    for n in sizes:
        S = rotations4d(n, seed=n)
        fns = {
            "batch": lambda S=S: nm.cayley_factors_from_rotation4d(S),
            "loop": (lambda S=S: [cayley_factor(x) for x in S[:100]]),  # the first 100
            "copy": lambda S=S: np.copy(S),
        }
        times = best_of_interleaved(fns, repeat, number=max(1, 10**5 // n))
        per = {"batch": n, "loop": min(n, 100), "copy": n}
        print(f"{n:>9} | " + " | ".join(f"{times[k] / per[k] * 1e9:>9.1f} ns" for k in fns))
    print("batch: checks included (S^T S - I, det S, NaN/inf); per matrix: cayley_factor(S_k), its checks too")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10**3, 10**4, 10**5, 10**6])
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--no-startup", action="store_true", help="skip the fresh-process figures")
    args = ap.parse_args()

    numba_version = "not installed"
    if _backend._numba_available():
        import numba

        numba_version = numba.__version__
    print(
        f"numpy {np.__version__}, scipy {scipy.__version__}, pytransform3d {pytransform3d.__version__}, "
        f"numba {numba_version}, numpy-quaternion {quaternion.__version__ if HAVE_QUATERNION else 'not installed'}, "
        f"Python {platform.python_version()}, {os.cpu_count()} CPU(s), {platform.machine()}"
    )
    if not args.no_startup:
        startup_report()
    nm.dual_quaternion_from_homogeneous(nm.random_transforms(nm.NUMBA_BREAK_EVEN))  # loads the numba kernel
    print(
        f"ours = backend {nm.backend()!r}; ns per transform, best of {args.repeat} (interleaved); ratio = peer / ours\n"
    )

    names = {
        "ours": "ours",
        "ours_np": "ours numpy",
        "pt": "pytransform3d",
        "scipy": "scipy+dual",
        "scipy_av": "scipy av+dual",
    }
    if HAVE_QUATERNION:
        names["npq"] = "npquat+dual"
    names["copy"] = "copy floor"
    head = f"{'n':>9} | " + " | ".join(f"{v:>13}" for v in names.values())
    rows, ratio_rows, accuracy = [], [], []
    for n in args.sizes:
        T = nm.random_transforms(n, seed=n)
        fns = {
            "ours": lambda T=T: nm.dual_quaternion_from_homogeneous(T),
            "ours_np": lambda T=T: ours_numpy(T),
            "pt": lambda T=T: ptr.dual_quaternions_from_transforms(T),
            "scipy": lambda T=T: scipy_dq(T, False),
            "scipy_av": lambda T=T: scipy_dq(T, True),
        }
        if HAVE_QUATERNION:
            fns["npq"] = lambda T=T: npq_dq(T)
        fns["copy"] = lambda T=T: np.copy(T)
        ours = fns["ours"]()
        accuracy.append((n, {k: up_to_sign(f(), ours) for k, f in fns.items() if k not in ("ours", "copy")}))
        times = best_of_interleaved(fns, args.repeat, number=max(1, 10**5 // n))
        rows.append(f"{n:>9} | " + " | ".join(f"{times[k] / n * 1e9:>10.1f} ns" for k in names))
        ratio_rows.append(f"{n:>9} | " + " | ".join(f"{times[k] / times['ours']:>12.2f}x" for k in names))
    print("ns per transform")
    print(head)
    print("-" * len(head))
    print("\n".join(rows))
    print(
        "\nratio: time / our time (> 1: we are faster; copy floor: < 1, our distance from memory bandwidth is 1/ratio)"
    )
    print(head)
    print("-" * len(head))
    print("\n".join(ratio_rows))
    print(
        "\nours: checks included (R^T R - I, det R, last row, NaN/inf, overflow); scipy av = "
        "from_matrix(assume_valid=True), no checks;\nnpquat = numpy-quaternion "
        "from_rotation_matrix(nonorthogonal=False); +dual: the dual part t q / 2 in numpy;\n"
        "copy floor = np.copy of the (n, 4, 4) input"
    )
    print("\nagreement with ours (max abs difference, up to the common sign of a dual quaternion):")
    for n, acc in accuracy:
        print(f"{n:>9} | " + " | ".join(f"{names[k]} {v:.1e}" for k, v in acc.items()))
    cayley_report(args.sizes, args.repeat)


if __name__ == "__main__":
    main()
