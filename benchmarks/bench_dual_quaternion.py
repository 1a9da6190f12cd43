"""The batched dual-quaternion functions against pytransform3d's batch functions, timed side by side in one run.

Ours: :mod:`derivations.numeric.dual_quaternion` (kernels generated from the exact class, with the unit check of
the input).
Peer: pytransform3d's ``batch_concatenate_dual_quaternions``, ``batch_dq_prod_vector``,
``dual_quaternions_sclerp`` and ``dual_quaternions_power`` (no unit check; pytransform3d normalizes instead).
Best of 3 wall-clock times, the contenders taking turns; ratio = peer time / our time (> 1: we are faster).
The largest difference between the two results (up to the sign of the double cover) is printed beside.

Run:  python benchmarks/bench_dual_quaternion.py   [--sizes 100000] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import pytransform3d  # noqa: E402
import pytransform3d.trajectories as ptr  # noqa: E402
from _timing import best_of_interleaved  # noqa: E402

from derivations.core.cayley_steps import sign_distance  # noqa: E402
from derivations.numeric import dual_quaternion_from_homogeneous, random_transforms  # noqa: E402
from derivations.numeric.dual_quaternion import (  # noqa: E402
    dual_quaternion_apply,
    dual_quaternion_power,
    dual_quaternion_product,
    dual_quaternion_sclerp,
)


def up_to_sign(a: np.ndarray, b: np.ndarray) -> float:
    if a.shape[-1] != 8:
        return float(np.abs(a - b).max())
    return float(sign_distance(a, b).max())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10**5])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(
        f"numpy {np.__version__}, pytransform3d {pytransform3d.__version__}, "
        f"Python {platform.python_version()}, {os.cpu_count()} CPU(s), {platform.machine()}"
    )
    print(f"best of {args.repeat} (interleaved); ratio = pytransform3d time / our time\n")
    print(f"{'n':>8} | {'operation':<10} | {'ours':>8} | {'pytransform3d':>13} {'ratio':>6} | {'max diff':>8}")
    for n in args.sizes:
        run(n, args.repeat)


def run(n: int, repeat: int) -> None:
    a = dual_quaternion_from_homogeneous(random_transforms(n, seed=1))
    b = dual_quaternion_from_homogeneous(random_transforms(n, seed=2))
    p = np.random.default_rng(3).normal(size=(n, 3))
    t = np.full(n, 0.3)
    cases = {
        "product": (lambda: dual_quaternion_product(a, b), lambda: ptr.batch_concatenate_dual_quaternions(a, b)),
        "apply": (lambda: dual_quaternion_apply(a, p), lambda: ptr.batch_dq_prod_vector(a, p)),
        "power": (lambda: dual_quaternion_power(a, t), lambda: ptr.dual_quaternions_power(a, t)),
        "sclerp": (lambda: dual_quaternion_sclerp(a, b, t), lambda: ptr.dual_quaternions_sclerp(a, b, t)),
    }
    for name, (ours, peer) in cases.items():
        best = best_of_interleaved({"ours": ours, "peer": peer}, repeat)
        diff = up_to_sign(ours(), peer())
        print(
            f"{n:>8} | {name:<10} | {best['ours']:7.3f}s | {best['peer']:12.3f}s "
            f"{best['peer'] / best['ours']:5.1f}x | {diff:8.1e}"
        )


if __name__ == "__main__":
    main()
