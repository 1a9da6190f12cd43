"""Issue 6, item 4: homogeneous transforms -> dual quaternions in batches, timed side by side in one run.

Ours: :func:`derivations.numeric.dual_quaternion_from_homogeneous` (generated from (33) and (61), with its
input checks: orthogonality, det, last row, NaN).  Peers: pytransform3d's ``dual_quaternions_from_transforms``
(no checks) and, for the rotation part only, scipy's ``Rotation.from_matrix`` (default: orthogonalizes its
input; ``assume_valid=True``: no check, no orthogonalization).  Best of 3 wall-clock times, the four
contenders taking turns; ratios are peer time / our time (> 1: we are faster).

Accuracy: every output is mapped back to matrices by an independent route (pytransform3d's
``transforms_from_dual_quaternions``, scipy's ``as_matrix``) and compared with the input; our dual
quaternions are compared with pytransform3d's up to the common sign.

Run:  python benchmarks/bench_numeric.py   [--sizes 100000 1000000] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import pytransform3d  # noqa: E402
import pytransform3d.trajectories as ptr  # noqa: E402
import scipy  # noqa: E402
from _timing import best_of_interleaved  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from derivations.numeric import dual_quaternion_from_homogeneous, random_transforms  # noqa: E402


def up_to_sign(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.minimum(np.abs(a - b).max(axis=-1), np.abs(a + b).max(axis=-1)).max())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10**5, 10**6])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    print(
        f"numpy {np.__version__}, scipy {scipy.__version__}, pytransform3d {pytransform3d.__version__}, "
        f"Python {platform.python_version()}, {os.cpu_count()} CPU(s), {platform.machine()}"
    )
    t0 = time.perf_counter()
    dual_quaternion_from_homogeneous(np.eye(4))  # generates the kernels from the symbolic core (once per process)
    print(f"kernel generation (sympy -> numpy, once per process): {time.perf_counter() - t0:.2f} s")
    print(f"best of {args.repeat} (interleaved); ratio = peer time / our time\n")

    head = (
        f"{'n':>9} | {'ours':>8} | {'pytransform3d':>13} {'ratio':>6} | {'scipy':>8} {'ratio':>6} | "
        f"{'scipy assume_valid':>18} {'ratio':>6}"
    )
    rows, accuracy = [], []
    for n in args.sizes:
        t = random_transforms(n)
        r = np.ascontiguousarray(t[:, :3, :3])
        ours = dual_quaternion_from_homogeneous(t)
        ref = ptr.dual_quaternions_from_transforms(t)
        sc = Rotation.from_matrix(r)
        times = best_of_interleaved(
            {
                "ours": lambda t=t: dual_quaternion_from_homogeneous(t),
                "pt": lambda t=t: ptr.dual_quaternions_from_transforms(t),
                "scipy": lambda r=r: Rotation.from_matrix(r),
                "scipy_av": lambda r=r: Rotation.from_matrix(r, assume_valid=True),
            },
            args.repeat,
        )
        rows.append(
            f"{n:>9} | {times['ours']:>7.3f}s | {times['pt']:>12.3f}s {times['pt'] / times['ours']:>5.1f}x | "
            f"{times['scipy']:>7.3f}s {times['scipy'] / times['ours']:>5.1f}x | "
            f"{times['scipy_av']:>17.3f}s {times['scipy_av'] / times['ours']:>5.1f}x"
        )
        q_sc = sc.as_quat()[:, [3, 0, 1, 2]]
        accuracy.append(
            (
                n,
                up_to_sign(ours, ref),
                up_to_sign(ours[:, :4], q_sc),
                float(np.abs(ptr.transforms_from_dual_quaternions(ours) - t).max()),
                float(np.abs(ptr.transforms_from_dual_quaternions(ref) - t).max()),
                float(np.abs(sc.as_matrix() - r).max()),
                float(np.abs(np.einsum("nk,nk->n", ours[:, :4], ours[:, :4]) - 1).max()),
                float(np.abs(np.einsum("nk,nk->n", ours[:, :4], ours[:, 4:])).max()),
            )
        )
    print(head)
    print("-" * len(head))
    print("\n".join(rows))
    print("\naccuracy (max abs over the batch):")
    print(
        f"{'n':>9} | {'ours vs pt (+-)':>15} | {'ours vs scipy q (+-)':>20} | {'round trip: ours':>16} | "
        f"{'pt':>8} | {'scipy R':>8} | {'| |q|^2-1 |':>11} | {'|q.q_eps|':>9}"
    )
    for n, *v in accuracy:
        print(
            f"{n:>9} | {v[0]:>15.2e} | {v[1]:>20.2e} | {v[2]:>16.2e} | {v[3]:>8.2e} | {v[4]:>8.2e} | "
            f"{v[5]:>11.2e} | {v[6]:>9.2e}"
        )


if __name__ == "__main__":
    main()
