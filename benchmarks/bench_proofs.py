"""How long the proofs take, cold and from the proof cache, against the time of ``import sympy`` in the same run.

Usage: python benchmarks/bench_proofs.py [--repeat N] [--no-coq]

Prints (figures, not assertions; no timed tests anywhere), each beside its ratio to the fresh-process time of
``python -c "import sympy"`` measured in the same run, with the load average before and after (figures on a
loaded machine are not comparable):

- ``verify_all()`` in a fresh process (imports included), in one process (``jobs=1``) and with 2 workers;
- the build (``build_paper_tables.py --no-pdf``) of a copy of the shipped transcription (``--paper``): cold (an
  empty proof cache), warm with nothing changed, warm with one display changed (a different edit of (9) each
  time, so that each run proves one claim again), and ``derivations check`` of the copy warm with one display
  changed; the proof cache is a temporary folder of this run (``$DERIVATIONS_CACHE_DIR``);
- ``make -j2`` in the build's ``proofs/``: cold (every file), after the warm build with nothing changed (nothing
  to do: unchanged files keep their times), and after the build with one display changed (``--no-coq`` skips);
- the ten slowest claims (from the cold build's report.json);
- for a few identities of the paper, the time of derivations.proof.prove_equal (the method each claim records)
  side by side with the peer approach sympy.simplify(lhs - rhs) == 0, and their ratio.

The goal for the cache: a warm re-check with one display changed within 2x ``import sympy``.  The cold goals
are printed for reference.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "derivations" / "paper" / "transcription.md"
#: the display edited for "one display changed": (9) with another right-hand side each time
NINE = r"= -\mathbf{I}, \quad (9)"
EDITS = [
    r"= \mathbf{I}, \quad (9)",
    r"= 2\mathbf{I}, \quad (9)",
    r"= -2\mathbf{I}, \quad (9)",
    r"= 3\mathbf{I}, \quad (9)",
]


def _env(cache: Path) -> dict[str, str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "DERIVATIONS_CACHE_DIR": str(cache)}
    env.pop("DERIVATIONS_NO_CACHE", None)
    return env


def timed(argv: list[str], env: dict[str, str], cwd: Path = ROOT, ok: tuple[int, ...] = (0,)) -> float:
    """The wall time of one run of ``argv`` (its exit status must be in ``ok``)."""
    start = time.perf_counter()
    done = subprocess.run(argv, cwd=cwd, capture_output=True, env=env, text=True)
    took = time.perf_counter() - start
    if done.returncode not in ok:
        raise SystemExit(f"{' '.join(argv)} exited {done.returncode}:\n{done.stderr[-2000:]}")
    return took


def best(runs: int, fn: Callable[[int], float]) -> float:
    return min(fn(k) for k in range(runs))


def load() -> str:
    return f"{os.getloadavg()[0]:.2f}" if hasattr(os, "getloadavg") else "n/a"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="best of N for the short runs (default 3)")
    ap.add_argument("--no-coq", action="store_true", help="skip make -j2 in proofs/")
    args = ap.parse_args()
    n = max(1, args.repeat)
    py = sys.executable
    before = load()
    rows: list[tuple[str, float, str]] = []
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        cache, out, paper = tmp / "cache", tmp / "build", tmp / "paper.md"
        env = _env(cache)
        nocache = {**env, "DERIVATIONS_NO_CACHE": "1"}
        t_sympy = best(n, lambda _: timed([py, "-c", "import sympy"], env))
        rows.append(("python -c 'import sympy'", t_sympy, f"best of {n}"))
        code = "from derivations import verify_all; verify_all(jobs={})"
        rows.append(("verify_all(jobs=1)", best(n, lambda _: timed([py, "-c", code.format(1)], nocache)), ""))
        rows.append(("verify_all(jobs=2)", best(n, lambda _: timed([py, "-c", code.format(2)], nocache)), ""))

        shutil.copy(SHIPPED, paper)
        build = [py, "build_paper_tables.py", "--paper", str(paper), "--out", str(out), "--quiet", "--no-pdf"]
        rows.append(("build, cold (empty proof cache)", timed(build, env), "once"))
        report = json.loads((out / "report.json").read_text(encoding="utf-8"))
        make = ["make", "-j2"]
        coq = not args.no_coq and shutil.which("make") and shutil.which("coqc")
        if coq:
            rows.append(("make -j2 in proofs/, cold", timed(make, env, out / "proofs"), "once"))
        rows.append(("build, warm, nothing changed", best(n, lambda _: timed(build, env)), ""))
        if coq:
            rows.append(("make -j2 after it (nothing to do)", timed(make, env, out / "proofs"), "once"))
        text = SHIPPED.read_text(encoding="utf-8")
        assert NINE in text

        def edited(k: int) -> float:
            paper.write_text(text.replace(NINE, EDITS[k % len(EDITS)]), encoding="utf-8")
            return timed(build, env)

        rows.append(("build, warm, one display changed", best(min(n, len(EDITS) - 1), edited), "(9) edited"))
        if coq:
            rows.append(("make -j2 after it (warm)", timed(make, env, out / "proofs"), "once"))
        paper.write_text(text.replace(NINE, EDITS[-1]), encoding="utf-8")
        check = [py, "-m", "derivations", "check", str(paper)]
        rows.append(("derivations check, warm, one changed", timed(check, env, ok=(0, 1)), "(9) edited"))
        rows.append(("derivations check, warm, nothing changed", best(n, lambda _: timed(check, env, ok=(0, 1))), ""))
    after = load()

    print(f"load average (1 min): {before} before, {after} after, on {os.cpu_count()} cores; fresh processes")
    print(f"{'':44} {'seconds':>8} {'x import sympy':>15}")
    for name, t, how in rows:
        print(f"{name:<44} {t:8.2f} {t / t_sympy:14.1f}x  {how}")
    warm = next(t for name, t, _ in rows if name == "build, warm, one display changed")
    recheck = next(t for name, t, _ in rows if name == "derivations check, warm, one changed")
    print(
        f"goal, warm re-check with one display changed <= 2x import sympy: build {warm / t_sympy:.1f}x, "
        f"check {recheck / t_sympy:.1f}x"
    )

    print("\nslowest ten claims (cold build):")
    for c in sorted(report["claims"], key=lambda c: -c["seconds"])[:10]:
        print(f"  {c['seconds'] * 1000:8.1f} ms  {c['label']:>14}  {c['id']}  [{c['method']}]")
    prover_versus_simplify()


def prover_versus_simplify() -> None:
    import sympy as sp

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
