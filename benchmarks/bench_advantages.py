"""The three advantages Section IV claims for the quaternion form, measured.

(1) "more compact expressions ... increase speed and reduce storage for ... long sequences of rotations":
    sympy ``count_ops`` and term counts of an expanded chain of n = 1..8 rotations as 3x3 matrices versus
    quaternion products (:func:`derivations.core.algebra.quaternion_product`), the chain (35)-(39) restricted to
    rotations; the cost of one composition (generic entries) for rotations and rigid motions; stored scalars;
    the measured time of 10^6 compositions.
(2) "avoid distortions arising from numerical inaccuracies": 10^6 composed small rotations in float64, as 3x3
    matrix products and as quaternion products, each with and without renormalization.
(3) "the interpolation of two quaternions still represents a valid rotation": entry-wise linear interpolation
    of homogeneous matrices versus normalized linear interpolation and ScLERP of dual quaternions.

The products used in the loops are generated from the symbolic core (sympy lambdify), the same expressions
whose operations are counted in (1).  Figures go to benchmarks/figures/*.png.

Run:  python benchmarks/bench_advantages.py   [--steps 1000000]   (about 1 minute here)
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import matplotlib
import numpy as np
import sympy as sp

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _timing import best_of_interleaved  # noqa: E402

from derivations.core.algebra import quaternion_product  # noqa: E402
from derivations.core.dual import eps, split_dual, truncate  # noqa: E402
from derivations.core.motions import rotation_about_axis  # noqa: E402
from derivations.numeric import (  # noqa: E402
    _backend,  # noqa: E402
    dual_quaternion_from_homogeneous,
    dual_quaternion_normalize,
    homogeneous_from_dual_quaternion,
)
from derivations.numeric.codegen import compile_block  # noqa: E402

FIGURES = Path(__file__).resolve().parent / "figures"


def ops(exprs: object) -> int:
    return int(sum(sp.count_ops(e) for e in exprs))


def terms(exprs: object) -> int:
    return int(sum(len(sp.Add.make_args(e)) for e in exprs))


# --------------------------------------------------------------------------- (1) compactness


def axis_rotation(axis: int, c: sp.Symbol, s: sp.Symbol) -> sp.Matrix:
    """R_x, R_y, R_z of Section IV with cos, sin as symbols c, s (the 3x3 blocks of (24) and its y, z analogues)."""
    n = [0, 0, 0]
    n[axis] = 1
    phi = sp.Symbol("phi")
    return rotation_about_axis(n, phi)[:3, :3].subs({sp.cos(phi): c, sp.sin(phi): s})


def symbolic_chains(n_max: int, generic_matrix_max: int, generic_quat_max: int) -> dict[str, list]:
    """count_ops / terms of expanded chains: coordinate axes x, y, z, x, ... and generic axes (x_k, y_k, z_k)."""
    out: dict[str, list] = {"n": list(range(1, n_max + 1))}
    m, q = sp.eye(3), (1, 0, 0, 0)
    gm, gq = sp.eye(3), (1, 0, 0, 0)
    for key in ("axis_m_ops", "axis_q_ops", "axis_m_terms", "axis_q_terms", "gen_m_ops", "gen_q_ops"):
        out[key] = []
    out["gen_m_terms"], out["gen_q_terms"] = [], []
    for k in range(1, n_max + 1):
        c, s, cc, ss = sp.symbols(f"c_{k} s_{k} C_{k} S_{k}", real=True)  # cos, sin of phi_k; of phi_k / 2
        m = (m * axis_rotation((k - 1) % 3, c, s)).applyfunc(sp.expand)
        unit = [cc, 0, 0, 0]
        unit[(k - 1) % 3 + 1] = ss  # (30): cos(phi/2) + sin(phi/2) n
        q = quaternion_product(q, unit)
        out["axis_m_ops"].append(ops(m))
        out["axis_q_ops"].append(ops(q))
        out["axis_m_terms"].append(terms(m))
        out["axis_q_terms"].append(terms(q))
        x, y, z = sp.symbols(f"x_{k} y_{k} z_{k}", real=True)
        if k <= generic_matrix_max:
            phi = sp.Symbol("phi")
            r = rotation_about_axis((x, y, z), phi)[:3, :3].subs({sp.cos(phi): c, sp.sin(phi): s})  # Rodrigues
            gm = (gm * r).applyfunc(sp.expand)
            out["gen_m_ops"].append(ops(gm))
            out["gen_m_terms"].append(terms(gm))
        else:
            out["gen_m_ops"].append(None)
            out["gen_m_terms"].append(None)
        if k <= generic_quat_max:
            gq = quaternion_product(gq, (cc, ss * x, ss * y, ss * z))
            out["gen_q_ops"].append(ops(gq))
            out["gen_q_terms"].append(terms(gq))
        else:
            out["gen_q_ops"].append(None)
            out["gen_q_terms"].append(None)
    return out


def composition_costs() -> list[tuple[str, str, int, int]]:
    """(what, representation, count_ops of one composition with generic entries, stored scalars)."""
    a = sp.Matrix(3, 3, sp.symbols("a0:9"))
    b = sp.Matrix(3, 3, sp.symbols("b0:9"))
    p, q = sp.symbols("p0:4"), sp.symbols("q0:4")
    ta, tb = sp.Matrix(sp.symbols("u0:3")), sp.Matrix(sp.symbols("v0:3"))
    rigid = list(a * b) + list(a * tb + ta)  # (R_a t_a; 0 1)(R_b t_b; 0 1): the last row stays (0, 0, 0, 1)
    pe, qe = sp.symbols("pe0:4"), sp.symbols("qe0:4")
    dq = quaternion_product([x + eps * y for x, y in zip(p, pe)], [x + eps * y for x, y in zip(q, qe)])
    dq_parts = [part for e in dq for part in split_dual(truncate(e))]
    return [
        ("rotation", "3x3 matrix product", ops(a * b), 9),
        ("rotation", "quaternion product", ops(quaternion_product(p, q)), 4),
        ("rigid motion", "homogeneous 4x4 product (last row fixed)", ops(rigid), 12),
        ("rigid motion", "dual quaternion product", ops(dq_parts), 8),
    ]


# --------------------------------------------------------------------------- generated float kernels


def float_kernels() -> dict[str, object]:
    """Pure-Python float functions generated from the symbolic products (modules='math')."""
    a = sp.Matrix(3, 3, sp.symbols("a0:9"))
    b = sp.Matrix(3, 3, sp.symbols("b0:9"))
    p, q = sp.symbols("p0:4"), sp.symbols("q0:4")
    bjorck = a * (3 * sp.eye(3) - a.T * a) / 2  # one Newton-Schulz step towards the polar factor U V^T
    return {
        "mat_mul": sp.lambdify([*a, *b], list(a * b), "math"),
        "quat_mul": sp.lambdify([*p, *q], list(quaternion_product(p, q)), "math"),
        "bjorck": sp.lambdify(list(a), [sp.expand(e) for e in bjorck], "math", cse=True),
        "quat_mul_np": sp.lambdify([*p, *q], list(quaternion_product(p, q)), "numpy"),
    }


def orth_err(r: list[float]) -> float:
    m = np.array(r).reshape(3, 3)
    return float(np.abs(m.T @ m - np.eye(3)).max())


def quat_matrix(q: list[float]) -> np.ndarray:
    dq = np.array([*q, 0.0, 0.0, 0.0, 0.0])
    return homogeneous_from_dual_quaternion(dq, tol=np.inf)[:3, :3]


def drift(steps: int, seed: int = 1) -> dict[str, object]:
    k = float_kernels()
    mat_mul, quat_mul, bjorck = k["mat_mul"], k["quat_mul"], k["bjorck"]
    rng = np.random.default_rng(seed)
    pool = 4096
    axis = rng.normal(size=(pool, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    angle = rng.uniform(-1e-2, 1e-2, size=pool)
    qs = np.concatenate([np.cos(angle / 2)[:, None], np.sin(angle / 2)[:, None] * axis], axis=1)
    rs = homogeneous_from_dual_quaternion(np.concatenate([qs, np.zeros((pool, 4))], axis=1))[:, :3, :3]
    pool_q = [tuple(v) for v in qs.tolist()]
    pool_r = [tuple(v) for v in rs.reshape(pool, 9).tolist()]
    record = max(1, steps // 100)
    result: dict[str, object] = {"record_every": record}

    def run(name: str, body) -> None:  # noqa: ANN001
        t0 = time.perf_counter()
        trace, final = body()
        result[name] = {"trace": trace, "final": final, "seconds": time.perf_counter() - t0}

    def mat(renorm: bool):  # noqa: ANN202
        r, trace = [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0], []
        for i in range(steps):
            r = mat_mul(*r, *pool_r[i & (pool - 1)])
            if renorm:
                r = bjorck(*r)
            if (i + 1) % record == 0:
                trace.append(orth_err(r))
        return trace, r

    def quat(renorm: bool):  # noqa: ANN202
        q, trace = [1.0, 0.0, 0.0, 0.0], []
        for i in range(steps):
            q = quat_mul(*q, *pool_q[i & (pool - 1)])
            if renorm:
                inv = 1.0 / math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
                q = [q[0] * inv, q[1] * inv, q[2] * inv, q[3] * inv]
            if (i + 1) % record == 0:
                trace.append(abs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0))
        return trace, q

    run("matrix", lambda: mat(False))
    run("matrix_renorm", lambda: mat(True))
    run("quaternion", lambda: quat(False))
    run("quaternion_renorm", lambda: quat(True))
    # the same chain, compared across representations: rotation matrices of the (normalized) quaternions
    for name in ("quaternion", "quaternion_renorm"):
        q = np.array(result[name]["final"])
        result[name]["rigidity_of_R(q/|q|)"] = orth_err(list(quat_matrix(list(q / np.linalg.norm(q))).ravel()))
    rq = quat_matrix(list(np.array(result["quaternion_renorm"]["final"])))
    for name in ("matrix", "matrix_renorm"):
        r = np.array(result[name]["final"]).reshape(3, 3)
        result[name]["vs_quaternion_chain"] = float(np.abs(r - rq).max())
        u, _, vt = np.linalg.svd(r)
        result[name]["vs_svd_projection"] = float(np.abs(r - u @ vt).max())
    return result


def batch_composition_times(n: int = 10**6, repeat: int = 3) -> dict[str, float]:
    """10^6 independent compositions in numpy: matmul of (n, 3, 3) versus quaternion products.

    The quaternion product is timed twice: lambdified (28 whole-array operations) and compiled the way
    derivations.numeric compiles its kernels (generated in-place code run on cache-sized blocks).
    """
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(n, 3, 3)), rng.normal(size=(n, 3, 3))
    pq = rng.normal(size=(8, n))
    qmul = float_kernels()["quat_mul_np"]
    syms = sp.symbols("p0:4 q0:4")
    prog = compile_block(quaternion_product(syms[:4], syms[4:]), syms, "quat_mul")
    block = _backend._BLOCK

    def blocked() -> np.ndarray:
        out = np.empty((4, n))
        buf = prog.buffer(block)
        for s in range(0, n, block):
            k = min(block, n - s)
            out[:, s : s + k] = prog.fn(pq[:, s : s + k], buf[:, :k])
        return out

    np.testing.assert_allclose(blocked(), np.array(qmul(*pq)), atol=1e-12)
    fns = {"matmul": lambda: np.matmul(a, b), "quaternion": lambda: qmul(*pq), "quaternion_blocked": blocked}
    return best_of_interleaved(fns, repeat)


# --------------------------------------------------------------------------- (3) interpolation


def pose(axis: np.ndarray, angle: float, t: np.ndarray) -> np.ndarray:
    axis = axis / np.linalg.norm(axis)
    q = np.array([np.cos(angle / 2), *(np.sin(angle / 2) * axis)])
    m = homogeneous_from_dual_quaternion(np.array([*q, 0, 0, 0, 0]))
    m[:3, 3] = t
    return m


def rigidity(ms: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r = ms[..., :3, :3]
    err = np.abs(np.swapaxes(r, -1, -2) @ r - np.eye(3)).max(axis=(-1, -2))
    return err, np.linalg.det(r)


def interpolate(angle: float, samples: int = 101) -> dict[str, np.ndarray]:
    import pytransform3d.trajectories as ptr

    t0 = np.eye(4)
    t1 = pose(np.array([1.0, 2.0, 2.0]), angle, np.array([1.0, -2.0, 3.0]))
    s = np.linspace(0, 1, samples)
    lerp = (1 - s)[:, None, None] * t0 + s[:, None, None] * t1  # entry-wise, homogeneous matrices
    dq0, dq1 = dual_quaternion_from_homogeneous(np.stack([t0, t1]))
    if np.dot(dq0[:4], dq1[:4]) < 0:  # the shorter way (dq and -dq are the same motion)
        dq1 = -dq1
    # nlerp: the blend is no unit dual quaternion (half way it is far from one), so it is normalized as (63)-(64)
    # normalize a pivot row, then converted
    blend = (1 - s)[:, None] * dq0 + s[:, None] * dq1
    nlerp = homogeneous_from_dual_quaternion(dual_quaternion_normalize(blend))
    sclerp_dq = ptr.dual_quaternions_sclerp(np.repeat(dq0[None], samples, 0), np.repeat(dq1[None], samples, 0), s)
    sclerp = homogeneous_from_dual_quaternion(sclerp_dq, tol=1e-12)
    out = {"s": s}
    for name, ms in (("matrix_lerp", lerp), ("dq_nlerp", nlerp), ("dq_sclerp", sclerp)):
        out[name + "_err"], out[name + "_det"] = rigidity(ms)
    return out


# --------------------------------------------------------------------------- report


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=10**6)
    ap.add_argument(
        "--generic-matrix-max", type=int, default=4, help="largest n for the expanded generic-axis matrix chain"
    )
    ap.add_argument(
        "--generic-quat-max", type=int, default=8, help="largest n for the expanded generic-axis quaternion chain"
    )
    args = ap.parse_args()
    FIGURES.mkdir(exist_ok=True)
    t_start = time.perf_counter()

    print("(1) compact expressions, storage and time\n")
    print("one composition, generic entries (sympy count_ops; stored scalars per element):")
    for what, rep, n_ops, stored in composition_costs():
        print(f"  {what:<12} {rep:<42} {n_ops:>4} ops   {stored:>2} scalars")
    chains = symbolic_chains(8, args.generic_matrix_max, args.generic_quat_max)
    print("\nexpanded chain of n rotations: count_ops (terms)")
    print(
        f"  {'n':>2} | {'axes x,y,z,x,..: matrix':>24} | {'quaternion':>14} | "
        f"{'generic axes: matrix':>22} | {'quaternion':>14}"
    )

    def cell(key: str, i: int) -> str:
        v, t = chains[key + "_ops"][i], chains[key + "_terms"][i]
        return "not expanded" if v is None else f"{v} ({t})"

    for i, n in enumerate(chains["n"]):
        print(
            f"  {n:>2} | {cell('axis_m', i):>24} | {cell('axis_q', i):>14} | "
            f"{cell('gen_m', i):>22} | {cell('gen_q', i):>14}"
        )
    bt = batch_composition_times()
    print(
        f"\n10^6 independent compositions in numpy (best of 3): 3x3 matmul {bt['matmul']:.3f} s; quaternion product "
        f"{bt['quaternion']:.3f} s as 28 whole-array operations, {bt['quaternion_blocked']:.3f} s generated and blocked"
    )

    print(f"\n(2) drift after {args.steps:,} composed small rotations (float64, |angle| <= 0.01 rad)\n")
    d = drift(args.steps)
    for name, label in (
        ("matrix", "3x3 matrix products"),
        ("matrix_renorm", "3x3 matrix products + Newton-Schulz step"),
        ("quaternion", "quaternion products"),
        ("quaternion_renorm", "quaternion products + q / |q|"),
    ):
        r = d[name]
        measure = "max|R^T R - I|" if name.startswith("matrix") else "| |q|^2 - 1 |"
        extra = ""
        if "rigidity_of_R(q/|q|)" in r:
            extra = f"; R(q/|q|): max|R^T R - I| = {r['rigidity_of_R(q/|q|)']:.1e}"
        if "vs_quaternion_chain" in r:
            extra = (
                f"; vs the quaternion chain {r['vs_quaternion_chain']:.1e}; "
                f"distance to its SVD projection U V^T {r['vs_svd_projection']:.1e}"
            )
        print(
            f"  {label:<42} {measure} = {r['trace'][-1]:.1e} (max along the chain {max(r['trace']):.1e}); "
            f"{r['seconds'] / args.steps * 1e6:.2f} us/step{extra}"
        )

    print("\n(3) interpolation between two poses: identity and a rotation by alpha about (1, 2, 2)/3, t = (1, -2, 3)\n")
    print(f"  {'alpha':>6} | {'matrix lerp: max|R^T R - I|':>28} {'min det':>8} | {'DQ nlerp':>9} | {'DQ ScLERP':>9}")
    angles = np.radians(np.arange(0, 181, 5))
    worst = {"matrix_lerp": [], "dq_nlerp": [], "dq_sclerp": []}
    for a in angles:
        res = interpolate(float(a))
        for key in worst:
            worst[key].append(res[key + "_err"].max())
        if round(np.degrees(a)) in (30, 90, 150, 180):
            print(
                f"  {np.degrees(a):>5.0f}° | {res['matrix_lerp_err'].max():>28.3f} "
                f"{res['matrix_lerp_det'].min():>8.3f} | {res['dq_nlerp_err'].max():>9.1e} | "
                f"{res['dq_sclerp_err'].max():>9.1e}"
            )
    path = interpolate(np.radians(150))

    # ---------------------------------------------------------------- figures
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    panels = (
        (ax[0], ("axis_m_ops", "axis_q_ops"), "chain of rotations about x, y, z, x, ..."),
        (ax[1], ("gen_m_ops", "gen_q_ops"), "chain of rotations about generic axes"),
    )
    for a_, keys, title in panels:
        for key, mark, label in zip(keys, ("o-", "s-"), ("3x3 matrices", "quaternions")):
            pts = [(k, v) for k, v in zip(chains["n"], chains[key]) if v]  # count_ops 0 (n = 1) has no log
            a_.semilogy([p[0] for p in pts], [p[1] for p in pts], mark, label=label)
        a_.set(title=title, xlabel="n rotations", ylabel="count_ops of the expanded product", xticks=chains["n"])
        a_.legend()
        a_.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(FIGURES / "advantage_1_expressions.png", dpi=120)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    steps = np.arange(1, len(d["matrix"]["trace"]) + 1) * d["record_every"]
    for name, label in (
        ("matrix", "matrices: max|R^T R - I|"),
        ("matrix_renorm", "matrices + Newton-Schulz"),
        ("quaternion", "quaternions: | |q|^2 - 1 |"),
        ("quaternion_renorm", "quaternions + q/|q|"),
    ):
        ax.loglog(steps, np.maximum(d[name]["trace"], 1e-17), label=label)
    ax.set(
        xlabel="composed rotations",
        ylabel="rigidity / norm error (0 drawn at 1e-17)",
        title="float64 drift of long products",
    )
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(FIGURES / "advantage_2_drift.png", dpi=120)

    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for key, label in (("matrix_lerp", "matrix lerp"), ("dq_nlerp", "dual quaternion nlerp"), ("dq_sclerp", "ScLERP")):
        ax[0].semilogy(path["s"], np.maximum(path[key + "_err"], 1e-17), label=label)
        ax[1].semilogy(np.degrees(angles), np.maximum(worst[key], 1e-17), label=label)
    ax[0].set(title="along the path, alpha = 150°", xlabel="s", ylabel="max|R^T R - I| (0 drawn at 1e-17)")
    ax[1].set(title="worst along the path", xlabel="alpha (degrees)", ylabel="max|R^T R - I|")
    for a_ in ax:
        a_.legend()
        a_.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(FIGURES / "advantage_3_interpolation.png", dpi=120)
    plt.close("all")
    print(f"\nfigures: {', '.join(sorted(p.name for p in FIGURES.glob('advantage_*.png')))} in {FIGURES}")
    print(f"total {time.perf_counter() - t_start:.0f} s")


if __name__ == "__main__":
    main()
