"""How long the proofs take: verify_all(), the whole build, the slowest ten claims, and the prover against simplify.

Usage: python benchmarks/bench_proofs.py

Prints (figures, not assertions; no timed tests anywhere):
- the wall time of verify_all() in a fresh process (imports included), best of 3, in one process
  (``verify_all(jobs=1)``) and with the default worker pool (2 on Linux), each beside the fresh-process time of
  ``python -c "import sympy"`` measured in the same run (the ratio says how many sympy start-ups a run costs),
  with the load average (figures on a loaded machine are not comparable);
- the wall time of the full build (LaTeX + PDF);
- the ten slowest claims;
- for a few identities of the paper, the time of derivations.proof.prove_equal (the method each claim
  records) side by side with the peer approach sympy.simplify(lhs - rhs) == 0, and their ratio.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def fresh(code: str, repeat: int = 1) -> float:
    """The best wall time of ``python -c code`` in a fresh process, over ``repeat`` runs."""
    best = float("inf")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True, capture_output=True, env=env)
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    import sympy as sp

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    t_sympy = fresh("import sympy", 3)
    t_jobs1 = fresh("from derivations import verify_all; verify_all(jobs=1)", 3)
    t_verify = fresh("from derivations import verify_all; verify_all()", 3)
    from derivations.claims import default_jobs, registry

    workers = f"verify_all() ({default_jobs(len(registry()))} workers)"
    print(f"load average (1 min) before the runs: {load:.2f} on {os.cpu_count()} cores; best of 3, fresh processes")
    print(f"python -c 'import sympy'        : {t_sympy:6.2f} s")
    print(f"verify_all(jobs=1)              : {t_jobs1:6.2f} s  ({t_jobs1 / t_sympy:5.1f}x import sympy)")
    print(f"{workers:<32}: {t_verify:6.2f} s  ({t_verify / t_sympy:5.1f}x import sympy)")
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        subprocess.run([sys.executable, "build_paper_tables.py", "--quiet", "--out", tmp], cwd=ROOT, check=True)
        t_build = time.perf_counter() - start
        pdf = (Path(tmp) / "paper_tables.pdf").is_file()
    print(f"build_paper_tables.py (all)     : {t_build:6.2f} s  (PDF compiled: {pdf})")

    from derivations.claims import summary, verify_all

    recs = verify_all()
    s = summary(recs)
    print(f"claims: {s['claims']}, sum of per-claim times {s['seconds']:.2f} s, counts {s['counts']}")
    print("\nslowest ten claims:")
    for r in sorted(recs, key=lambda r: -r.seconds)[:10]:
        print(f"  {r.seconds * 1000:8.1f} ms  {r.label:>14}  {r.id}  [{r.method}]")

    from derivations.core.algebra import left_isoclinic, right_isoclinic
    from derivations.core.motions import homogeneous_from_unit_quaternion
    from derivations.proof import prove_equal

    l = sp.symbols("a0:4", real=True)
    r = sp.symbols("b0:4", real=True)
    p = sp.symbols("p0:4", real=True)
    t = sp.Symbol("t", real=True)
    unit = sum(x**2 for x in p) - 1
    cases = [
        (
            "(6) R^L R^R = R^R R^L",
            left_isoclinic(l) * right_isoclinic(r),
            right_isoclinic(r) * left_isoclinic(l),
            dict(method="expand"),
        ),
        (
            "(29) quaternion -> matrix, |p| = 1",
            left_isoclinic(p) * right_isoclinic(p),
            homogeneous_from_unit_quaternion(p),
            dict(method="reduce", constraints=[unit]),
        ),
        (
            "(27) R_x(phi) half-angle",
            (sp.eye(4) + t * sp.Matrix(left_isoclinic((0, 1, 0, 0))))
            / sp.sqrt(t**2 + 1)
            * (sp.eye(4) + t * sp.Matrix(right_isoclinic((0, 1, 0, 0))))
            / sp.sqrt(t**2 + 1),
            sp.Matrix(
                [
                    [1, 0, 0, 0],
                    [0, (1 - t**2) / (1 + t**2), -2 * t / (1 + t**2), 0],
                    [0, 2 * t / (1 + t**2), (1 - t**2) / (1 + t**2), 0],
                    [0, 0, 0, 1],
                ]
            ),
            dict(method="cancel"),
        ),
    ]
    print("\nprover versus simplify (same identity, same machine):")
    print(f"  {'identity':<36} {'prove_equal':>12} {'simplify':>10} {'ratio':>7}")
    for name, lhs, rhs, kw in cases:
        start = time.perf_counter()
        ok = prove_equal(lhs, rhs, kw.pop("method"), **kw).holds
        t_ours = time.perf_counter() - start
        start = time.perf_counter()
        if name.startswith("(29)"):  # simplify needs the constraint substituted to have a chance
            diff = (sp.Matrix(lhs) - sp.Matrix(rhs)).subs(p[0] ** 2, 1 - p[1] ** 2 - p[2] ** 2 - p[3] ** 2)
        else:
            diff = sp.Matrix(lhs) - sp.Matrix(rhs)
        ok_peer = all(sp.simplify(e) == 0 for e in diff)
        t_peer = time.perf_counter() - start
        print(
            f"  {name:<36} {t_ours * 1000:9.1f} ms {t_peer * 1000:7.1f} ms {t_peer / t_ours:6.1f}x  "
            f"(both prove it: {ok and ok_peer})"
        )


if __name__ == "__main__":
    main()
