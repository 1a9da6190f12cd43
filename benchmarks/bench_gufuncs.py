"""The dual-quaternion batch algebra at n poses: ours (the generated gufuncs), our numpy path, pytransform3d's
batch function, a plain 20-line numba kernel and a copy of the input and output, timed side by side in one run;
one pose against dqrobotics; a dask pipeline out of core.

Best of ``--repeat`` wall-clock times, the contenders taking turns.  Columns: times in ms (us for one pose);
``ours/copy`` is our time over the time of copying the input and writing the output once (the memory floor);
``numba ref`` is a plain numba loop: the bare product or R p + t, and for the screw operations only their
transcendental functions (sqrt, atan2, sin, cos per pose: the compute floor that a copy does not show; the
screw parameters (56)-(59) and the screw motion (55) from them: one round);
``pt3d/ours`` > 1 means we are faster.  The load average is printed beside the figures (the machine is shared).

Run:  python benchmarks/bench_gufuncs.py  [--n 1000000] [--repeat 5] [--dask 1000000,10000000] [--ops screw,Cayley]
(``--ops``: only the rows whose name contains one of the words; ``--dask ""`` and ``--no-one-pose`` skip those parts)
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
os.environ.setdefault("DERIVATIONS_NUMERIC_BACKEND", "")

import numba  # noqa: E402
import pytransform3d.trajectories as ptr  # noqa: E402
from _timing import best_of_interleaved  # noqa: E402

import derivations.numeric as nm  # noqa: E402
from derivations.numeric import dual_quaternion as D  # noqa: E402
from derivations.numeric import gufuncs as G  # noqa: E402


@numba.njit(cache=True)
def plain_product(a, b, o):  # the 20-line reference: Hamilton's product on both parts, no checks
    for i in range(a.shape[0]):
        a0, a1, a2, a3, a4, a5, a6, a7 = a[i, 0], a[i, 1], a[i, 2], a[i, 3], a[i, 4], a[i, 5], a[i, 6], a[i, 7]
        b0, b1, b2, b3, b4, b5, b6, b7 = b[i, 0], b[i, 1], b[i, 2], b[i, 3], b[i, 4], b[i, 5], b[i, 6], b[i, 7]
        o[i, 0] = a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3
        o[i, 1] = a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2
        o[i, 2] = a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1
        o[i, 3] = a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0
        o[i, 4] = a0 * b4 - a1 * b5 - a2 * b6 - a3 * b7 + a4 * b0 - a5 * b1 - a6 * b2 - a7 * b3
        o[i, 5] = a0 * b5 + a1 * b4 + a2 * b7 - a3 * b6 + a4 * b1 + a5 * b0 + a6 * b3 - a7 * b2
        o[i, 6] = a0 * b6 - a1 * b7 + a2 * b4 + a3 * b5 + a4 * b2 - a5 * b3 + a6 * b0 + a7 * b1
        o[i, 7] = a0 * b7 + a1 * b6 - a2 * b5 + a3 * b4 + a4 * b3 + a5 * b2 - a6 * b1 + a7 * b0


@numba.njit(cache=True)
def plain_apply(r, p, o):  # R p + t from the rotation matrix and t = 2 q_eps q*, no checks
    for i in range(r.shape[0]):
        w, x, y, z, ew, ex, ey, ez = r[i, 0], r[i, 1], r[i, 2], r[i, 3], r[i, 4], r[i, 5], r[i, 6], r[i, 7]
        tx = 2 * (-ew * x + ex * w - ey * z + ez * y)
        ty = 2 * (-ew * y + ex * z + ey * w - ez * x)
        tz = 2 * (-ew * z - ex * y + ey * x + ez * w)
        px, py, pz = p[i, 0], p[i, 1], p[i, 2]
        o[i, 0] = (1 - 2 * (y * y + z * z)) * px + 2 * (x * y - z * w) * py + 2 * (x * z + y * w) * pz + tx
        o[i, 1] = 2 * (x * y + z * w) * px + (1 - 2 * (x * x + z * z)) * py + 2 * (y * z - x * w) * pz + ty
        o[i, 2] = 2 * (x * z - y * w) * px + 2 * (y * z + x * w) * py + (1 - 2 * (x * x + y * y)) * pz + tz


@numba.njit(cache=True)
def plain_math(x, o, k):  # the floor of a screw operation: k rounds of sqrt, atan2, sin, cos per pose, no algebra
    for i in range(x.shape[0]):
        a = x[i, 0]
        for _ in range(k):
            s = math.sqrt(a * a + x[i, 1] * x[i, 1])
            a = math.atan2(s, x[i, 2]) + math.sin(a) * math.cos(s)
        for j in range(o.shape[1]):
            o[i, j] = a


def _copy(ins: list[np.ndarray], out_shape: tuple[int, ...]) -> object:
    bufs = [np.empty_like(a) for a in ins]
    out = np.empty(out_shape)

    def run() -> None:
        for b, a in zip(bufs, ins):
            np.copyto(b, a)
        out.fill(0.0)

    return run


def _rotations4d(n: int) -> np.ndarray:
    """n random 4D rotations R^L(l) R^R(r) (the 4x4 blocks of the product matrices of unit quaternions)."""
    q = np.random.default_rng(4).normal(size=(2, n, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    z = np.zeros((n, 4))
    left = D.dual_quaternion_left_matrix(np.concatenate([q[0], z], axis=1))[:, :4, :4]
    right = D.dual_quaternion_right_matrix(np.concatenate([q[1], z], axis=1))[:, :4, :4]
    return np.ascontiguousarray(left @ right)


def table(n: int, repeat: int, only: list[str] | None = None) -> None:
    T = nm.random_transforms(n, seed=1)
    r = nm.dual_quaternion_from_homogeneous(T)
    s = nm.dual_quaternion_from_homogeneous(nm.random_transforms(n, seed=2))
    p = np.random.default_rng(3).normal(size=(n, 3))
    t = np.full(n, 0.3)
    xi = D.dual_quaternion_log(r)
    ops = {
        "product": (D.dual_quaternion_product, (r, s), ptr.batch_concatenate_dual_quaternions, (r, s), (n, 8)),
        "apply (points)": (D.dual_quaternion_apply, (r, p), None, None, (n, 3)),
        "ScLERP": (D.dual_quaternion_sclerp, (r, s, t), ptr.dual_quaternions_sclerp, (r, s, t), (n, 8)),
        "power": (D.dual_quaternion_power, (r, t), ptr.dual_quaternions_power, (r, t), (n, 8)),
        "exp": (D.dual_quaternion_exp, (xi,), None, None, (n, 8)),
        "log": (D.dual_quaternion_log, (r,), None, None, (n, 6)),
        "dq -> T": (nm.homogeneous_from_dual_quaternion, (r,), ptr.transforms_from_dual_quaternions, (r,), (n, 4, 4)),
        "T -> dq": (nm.dual_quaternion_from_homogeneous, (T,), ptr.dual_quaternions_from_transforms, (T,), (n, 8)),
        "dq -> pq": (D.pq_from_dual_quaternion, (r,), ptr.pqs_from_dual_quaternions, (r,), (n, 7)),
        "adjoint": (D.dual_quaternion_adjoint, (r,), None, None, (n, 6, 6)),
    }
    sp_ = nm.screw_parameters_from_dual_quaternion(r)
    sargs = (np.ascontiguousarray(sp_.q), np.ascontiguousarray(sp_.s_axis), sp_.h.copy(), sp_.theta.copy())
    S = _rotations4d(n)
    ops["screw params"] = (
        nm.screw_parameters_from_dual_quaternion,
        (r,),
        ptr.screw_parameters_from_dual_quaternions,
        (r,),
        (n, 8),
    )
    ops["dq from screw"] = (
        D.dual_quaternion_from_screw_parameters,
        sargs,
        ptr.dual_quaternions_from_screw_parameters,
        sargs,
        (n, 8),
    )
    ops["Cayley 4D"] = (nm.cayley_factors_from_rotation4d, (S,), None, None, (n, 8))
    if only:
        ops = {k: v for k, v in ops.items() if any(w.lower() in k.lower() for w in only)}
    plain = {
        "product": (plain_product, (r, s)),
        "apply (points)": (plain_apply, (r, p)),
        # screw operations: the transcendental functions alone (exp: 1 round, log: 1, power and ScLERP: 2)
        "exp": (lambda x, o: plain_math(x, o, 1), (xi,)),
        "log": (lambda x, o: plain_math(x, o, 1), (r,)),
        "power": (lambda x, o: plain_math(x, o, 2), (r,)),
        "ScLERP": (lambda x, o: plain_math(x, o, 2), (r,)),
        "screw params": (lambda x, o: plain_math(x, o, 1), (r,)),
        "dq from screw": (lambda x, o: plain_math(x, o, 1), (r,)),
    }
    print(f"\nn = {n:,} poses, best of {repeat} (ms); load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f}")
    head = f"{'operation':16} {'ours':>8} {'numpy path':>10} {'pt3d':>8} {'numba ref':>9} {'copy':>7}"
    print(head + f" {'ours/copy':>9} {'pt3d/ours':>9}")
    for name, (fn, args, peer, pargs, oshape) in ops.items():

        def path(backend: str, fn=fn, args=args):  # noqa: ANN001, ANN202
            def run() -> None:
                os.environ["DERIVATIONS_NUMERIC_BACKEND"] = backend
                try:
                    fn(*args)
                finally:
                    os.environ["DERIVATIONS_NUMERIC_BACKEND"] = ""

            return run

        fns = {"ours": path("numba"), "numpy": path("numpy"), "copy": _copy(list(args), oshape)}
        fns["ours"]()  # load the gufunc (from numba's cache on disk)
        if peer is not None:
            fns["pt3d"] = lambda peer=peer, pargs=pargs: peer(*pargs)
        if name in plain:
            k, kargs = plain[name]
            o = np.empty(oshape)
            k(*kargs, o)
            fns["numba"] = lambda k=k, kargs=kargs, o=o: k(*kargs, o)
        times = best_of_interleaved(fns, repeat)
        ms = {k: v * 1e3 for k, v in times.items()}

        def cell(k: str, w: int, ms: dict[str, float] = ms) -> str:
            return f"{ms[k]:{w}.2f}" if k in ms else f"{'-':>{w}}"

        ratio = f"{times['pt3d'] / times['ours']:9.1f}" if "pt3d" in times else f"{'-':>9}"
        row = f"{name:16} {cell('ours', 8)} {cell('numpy', 10)} {cell('pt3d', 8)} {cell('numba', 9)} {cell('copy', 7)}"
        print(row + f" {times['ours'] / times['copy']:9.2f} {ratio}")


def one_pose(repeat: int) -> None:
    a, b = nm.dual_quaternion_from_homogeneous(nm.random_transforms(2, seed=4))
    p = np.array([1.0, 2.0, 3.0])
    fns = {
        "product": lambda: D.dual_quaternion_product(a, b),
        "apply": lambda: D.dual_quaternion_apply(a, p),
        "sclerp": lambda: D.dual_quaternion_sclerp(a, b, 0.3),
        "log": lambda: D.dual_quaternion_log(a),
        "dq -> T": lambda: nm.homogeneous_from_dual_quaternion(a),
    }
    try:
        from dqrobotics import DQ

        da, db = DQ(a.tolist()), DQ(b.tolist())
        peer = {"product": lambda: (da * db).vec8(), "log": lambda: DQ.log(da).vec8()}
    except ImportError:  # pragma: no cover
        peer = {}
    print(f"\none pose, best of {repeat} x 2000 calls (us); load average {os.getloadavg()[0]:.2f}")
    print(f"{'operation':10} {'python path':>11} {'numba per pose':>14} {'dqrobotics':>10}")
    loaded, G._LOADED = G._LOADED, set()  # the first SINGLE_BREAK_EVEN calls of a fresh process: plain Python
    single, G._SINGLE = G._SINGLE, {}
    python = {}
    for name, f in fns.items():
        f()
        python[name] = best_of_interleaved({"ours": f}, repeat, number=2000)["ours"]
    G._LOADED, G._SINGLE = loaded | set(G._LOADED), single
    os.environ["DERIVATIONS_NUMERIC_BACKEND"] = "numba"  # after them: the per-pose numba function
    G._single_calls.clear()
    for name, f in fns.items():
        f()
        t = best_of_interleaved({"ours": f, **({"peer": peer[name]} if name in peer else {})}, repeat, number=2000)
        dq = f"{t['peer'] * 1e6:10.2f}" if "peer" in t else f"{'-':>10}"
        print(f"{name:10} {python[name] * 1e6:11.2f} {t['ours'] * 1e6:14.2f} {dq}")
    os.environ["DERIVATIONS_NUMERIC_BACKEND"] = ""


def dask_throughput(sizes: list[int], chunk: int) -> None:
    import dask.array as da

    fixed = np.array([np.cos(0.2), 0, np.sin(0.2), 0, 0, 0.3, 0, -0.1])

    def make(block_id=None):  # noqa: ANN001, ANN202
        return nm.random_transforms(chunk, seed=block_id[0])

    print(f"\ndask, out of core (T made per chunk of {chunk:,}, T -> dq, product, ScLERP, back to T, summed):")
    print(f"{'poses':>12} {'seconds':>8} {'poses/s':>12}  load average")
    for n in sizes:
        blocks = n // chunk
        T = da.map_blocks(make, chunks=((chunk,) * blocks, (4,), (4,)), dtype=np.float64, meta=np.empty((0, 4, 4)))
        r = nm.dual_quaternion_from_homogeneous(T)
        back = nm.homogeneous_from_dual_quaternion(
            D.dual_quaternion_sclerp(r, D.dual_quaternion_product(r, fixed), 0.5)
        )
        t0 = time.perf_counter()
        back.sum().compute()
        dt = time.perf_counter() - t0
        print(f"{n:12,} {dt:8.2f} {n / dt:12,.0f}  {os.getloadavg()[0]:.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", default="1000,1000000")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--dask", default="1000000,10000000")
    ap.add_argument("--chunk", type=int, default=1_000_000)
    ap.add_argument("--ops", default="", help="comma-separated words: only the rows whose name contains one")
    ap.add_argument("--no-one-pose", action="store_true")
    args = ap.parse_args()
    print(f"numba {numba.__version__}, numpy {np.__version__}, {os.cpu_count()} cores")
    only = [w for w in args.ops.split(",") if w]
    for n in (int(x) for x in args.n.split(",")):
        table(n, args.repeat, only)
    if not args.no_one_pose:
        one_pose(args.repeat)
    if args.dask:
        dask_throughput([int(x) for x in args.dask.split(",")], args.chunk)


if __name__ == "__main__":
    main()
