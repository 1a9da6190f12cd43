"""What the certificates cost: verify_all with and without them (in turns), and coqc on every exported file.

Run from the repository root: ``python benchmarks/bench_certificates.py [--repeat 2] [--jobs 1] [--no-coq]``.
Prints, for each turn, the seconds of ``verify_all`` with certificates and with ``certify`` switched off
(every proof then carries no certificate), then the size of ``proofs/`` and the seconds ``coqc`` takes on
each exported file (one after the other), and the count of claims with a Coq certificate.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import derivations.proof as proof  # noqa: E402
from derivations.claims import verify_all  # noqa: E402
from derivations.render.coq import export  # noqa: E402


def _off(*args: object, **kwargs: object) -> None:
    raise proof.UncertifiableError("switched off by the benchmark")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--jobs", type=int, default=1, help="worker processes of verify_all (default 1)")
    ap.add_argument("--no-coq", action="store_true", help="skip the coqc timing")
    args = ap.parse_args()
    print(f"Python {sys.version.split()[0]}, {os.cpu_count()} CPU(s), load average {os.getloadavg()[0]:.1f}")
    real = proof.certify
    best = {"with certificates": float("inf"), "without": float("inf")}
    records = None
    for turn in range(args.repeat):
        for label, fn in (("with certificates", real), ("without", _off)):
            proof.certify = fn
            t = time.perf_counter()
            recs = verify_all(jobs=args.jobs)
            dt = time.perf_counter() - t
            best[label] = min(best[label], dt)
            print(f"turn {turn + 1}: verify_all {label:<18} {dt:7.2f} s")
            if fn is real:
                records = recs
    proof.certify = real
    print(
        f"best: with {best['with certificates']:.2f} s, without {best['without']:.2f} s, "
        f"ratio {best['with certificates'] / best['without']:.2f}"
    )
    assert records is not None
    exact = [r for r in records if r.status == "verified" and "decimal" not in r.method]
    covered = [r for r in exact if r.certificate["kind"] == "coq"]
    kinds = {k: sum(r.certificate["kind"] == k for r in records) for k in ("coq", "partial", "none")}
    print(
        f"claims certified whole: {kinds['coq']}, in part: {kinds['partial']}, not: {kinds['none']} "
        f"(of {len(records)}); verified exact claims certified whole: {len(covered)} of {len(exact)}"
    )
    for r in records:
        if r.certificate["kind"] != "coq":
            print(f"  {r.certificate['kind']}: {r.id} ({r.status}): {r.certificate['reason'][:160]}")
    files = export(records)
    lemmas = sum(data.count(b"\nLemma ") - 1 for name, data in files.items() if Path(name).name.startswith("section_"))
    size = sum(len(d) for d in files.values())
    print(f"proofs/: {sum(n.endswith('.v') for n in files)} files, {lemmas} lemmas, {size / 1e6:.2f} MB")
    coqc = shutil.which("coqc")
    if args.no_coq or coqc is None:
        print("coqc: skipped" + ("" if coqc else " (not on PATH)"))
        return
    with tempfile.TemporaryDirectory() as tmp:
        for name, data in files.items():
            (Path(tmp) / Path(name).name).write_bytes(data)
        total = 0.0
        sections = sorted(n for n in os.listdir(tmp) if n.startswith("section_") and n.endswith(".v"))
        for v in ["Matrices.v", "Defs.v", *sections]:  # the library, the definitions, then what uses them
            t = time.perf_counter()
            proc = subprocess.run([coqc, "-q", "-R", ".", "Paper", v], cwd=tmp, capture_output=True, text=True)
            dt = time.perf_counter() - t
            total += dt
            print(f"coqc {v:<22} {dt:6.2f} s  {'ok' if proc.returncode == 0 else 'FAILED'}")
        print(f"coqc total (one after the other): {total:.2f} s")
        if shutil.which("make"):
            subprocess.run(["make", "clean"], cwd=tmp, capture_output=True)
            t = time.perf_counter()
            proc = subprocess.run(["make", "-j2"], cwd=tmp, capture_output=True, text=True)
            print(f"make -j2: {time.perf_counter() - t:.2f} s  {'ok' if proc.returncode == 0 else 'FAILED'}")


if __name__ == "__main__":
    main()
