"""Generate derivations/numeric/_dq_kernels.py, the float kernels of derivations.numeric.dual_quaternion, from the
exact algebra.

Every kernel is an expression of :class:`derivations.core.dual_quaternion.DualQuaternion` evaluated on symbols and
printed as numpy code (common subexpressions by ``sympy.cse``):

* ``CONJUGATE_SIGNS``: the quaternion, dual and combined conjugates as sign patterns;
* ``product``: the dual-quaternion product (Hamilton's product on both parts, eps**2 = 0);
* ``apply_point``: the sandwich r (1 + eps p) (q* - eps q_eps*), the eps vector part;
* ``from_pq`` / ``pq``: r = q + eps (0, t) q / 2 and t = 2 q_eps q*;
* ``from_screw``: (55) with cos(theta/2), sin(theta/2) as inputs;
* ``exp``: ``exp_given(xi, C(x^), S(x^))`` with the dual numbers C, S as inputs;
* ``log``: G(phi^) u^ with G(phi) and H(phi) = G'(phi)/sin(phi) as inputs;
* the scalar functions C, C', S, S' of x = |a|^2 and G, H of phi: closed forms (sympy's derivatives of
  :func:`derivations.core.dual_quaternion.exp_series_functions`,
  :func:`~derivations.core.dual_quaternion.log_series_functions`)
  and their Taylor polynomials (sympy's series), used below the thresholds so that nothing divides by a small
  sin(theta/2).

Run ``python tools/gen_numeric_dq.py`` after changing the exact module; tests/numeric/test_dq.py regenerates
the source and fails if the checked-in file differs.
"""

from __future__ import annotations

import sys
from pathlib import Path

import sympy as sp
from sympy.printing.numpy import NumPyPrinter

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from derivations.core.dual import Dual  # noqa: E402
from derivations.core.dual_quaternion import (  # noqa: E402
    DualQuaternion,
    exp_given,
    exp_series_functions,
    log_series_functions,
)

TARGET = ROOT / "derivations" / "numeric" / "_dq_kernels.py"

#: Taylor terms kept (in x = |a|^2 for exp, in phi^2 for log) and the thresholds below which they are used.
EXP_TERMS, EXP_X_MAX = 10, 0.25
LOG_TERMS, LOG_PHI_MAX = 14, 0.5


def _syms(prefix: str, n: int) -> tuple[sp.Symbol, ...]:
    return tuple(sp.Symbol(f"{prefix}{k}", real=True) for k in range(n))


def _function(name: str, args: list[sp.Symbol], exprs: list[sp.Expr], doc: str, *, expand: bool = True) -> str:
    printer = NumPyPrinter({"fully_qualified_modules": True, "inline": True})
    temps, reduced = sp.cse(
        [sp.expand(e) if expand else e for e in exprs], symbols=sp.numbered_symbols("_t"), order="canonical"
    )
    lines = [f"def {name}({', '.join(a.name for a in args)}):", f'    """{doc}"""']
    lines += [f"    {t} = {printer.doprint(v)}" for t, v in temps]
    outs = [printer.doprint(e) for e in reduced]
    lines.append("    return (" + ", ".join(outs) + ("," if len(outs) == 1 else "") + ")")
    return "\n".join(lines) + "\n"


def _taylor(f: sp.Expr, x: sp.Symbol, terms: int) -> list[sp.Rational]:
    s = sp.series(f, x, 0, terms).removeO()
    return [sp.Rational(s.coeff(x, k)) for k in range(terms)]


def _series_block(name: str, coeffs: list[sp.Rational]) -> str:
    body = ",\n".join(f"    {float(c)!r},  # {c}" for c in coeffs)
    return f"{name} = (\n{body}\n)\n"


def generate() -> str:
    a, b = _syms("a", 8), _syms("b", 8)
    p = _syms("p", 3)
    A = DualQuaternion(a[:4], a[4:])
    B = DualQuaternion(b[:4], b[4:])
    parts: list[str] = []

    signs = {}
    conjugates = {"quaternion": A.conjugate(), "dual": A.dual_conjugate(), "combined": A.combined_conjugate()}
    for kind, conj in conjugates.items():
        signs[kind] = tuple(int(c / x) for c, x in zip((*conj.real, *conj.dual), a))
    head_signs = "#: The signs of the three conjugates, read off the exact conjugates of a symbolic r."
    parts.append(f"{head_signs}\nCONJUGATE_SIGNS = {signs!r}\n")

    prod = A * B
    parts.append(_function("product", [*a, *b], [*prod.real, *prod.dual], "a b, the dual-quaternion product."))

    moved = A.apply_point(p, check=False)
    parts.append(_function("apply_point", [*a, *p], list(moved), "r (1 + eps p) (q* - eps q_eps*): R p + t."))

    q4 = _syms("q", 4)
    r = DualQuaternion.from_pq(p, q4)
    parts.append(_function("from_pq", [*p, *q4], [*r.real, *r.dual], "q + eps (0, p) q / 2."))
    parts.append(_function("pq", list(a), [*A.translation(), *A.real], "(t, q) with t = 2 q_eps q*."))

    th, d = sp.Symbol("theta", real=True), sp.Symbol("d", real=True)
    c, s = sp.Symbol("c", real=True), sp.Symbol("s", real=True)
    qa, sa = _syms("q", 3), _syms("n", 3)
    moment = [qa[1] * sa[2] - qa[2] * sa[1], qa[2] * sa[0] - qa[0] * sa[2], qa[0] * sa[1] - qa[1] * sa[0]]
    screw = DualQuaternion.from_screw(th, d, sa, moment)
    half = {sp.cos(th / 2): c, sp.sin(th / 2): s}
    parts.append(
        _function(
            "from_screw",
            [*qa, *sa, d, c, s],
            [e.subs(half) for e in (*screw.real, *screw.dual)],
            "(55) with moment q x n, c = cos(theta/2), s = sin(theta/2).",
        )
    )

    w = _syms("w", 6)
    xi = DualQuaternion((0, *w[:3]), (0, *w[3:]))
    x1 = 2 * sum(w[k] * w[k + 3] for k in range(3))
    c0, c1, s0, s1 = sp.symbols("c0 c1 s0 s1", real=True)
    e = exp_given(xi, Dual(c0, x1 * c1), Dual(s0, x1 * s1))
    parts.append(
        _function(
            "exp",
            [*w, c0, c1, s0, s1],
            [*e.real, *e.dual],
            "C(x^) + S(x^) xi for xi = (0, w[:3]) + eps (0, w[3:]); c0, c1 = C, C' and s0, s1 = S, S' at |w[:3]|^2.",
        )
    )

    g0, h0 = sp.symbols("g0 h0", real=True)
    u, ue = a[1:4], a[5:8]
    uu = sum(x * x for x in u)
    sigma_phi1 = (a[0] * sum(x * y for x, y in zip(u, ue)) - uu * a[4]) / (a[0] ** 2 + uu)
    k = sp.Symbol("k", real=True)  # sigma phi' of the docstring, kept as one factor
    lg = DualQuaternion((0, *u), (0, *ue)) * Dual(g0, h0 * k)
    exprs = [x.subs(k, sigma_phi1) for x in (*lg.real[1:], *lg.dual[1:])]
    parts.append(
        _function(
            "log",
            [*a, g0, h0],
            exprs,
            "G(phi^) u^ (vector parts): g0 = G(phi), h0 = H(phi) = G'(phi)/sin(phi), w >= 0.",
            expand=False,
        )
    )

    x = sp.Symbol("x", positive=True)
    cf, sf = exp_series_functions()
    gf, hf = log_series_functions()
    scal = {"C": cf(x), "Cp": sp.diff(cf(x), x), "S": sf(x), "Sp": sp.diff(sf(x), x)}
    for nm, f in scal.items():
        parts.append(_function(f"closed_{nm}", [x], [f], f"{nm}(x), closed form (x > 0)."))
        parts.append(_series_block(f"SERIES_{nm}", _taylor(f, x, EXP_TERMS)))
    phi, y = sp.Symbol("phi", positive=True), sp.Symbol("y", positive=True)
    for nm, f in {"G": gf(phi), "H": hf(phi)}.items():
        parts.append(_function(f"closed_{nm}", [phi], [f], f"{nm}(phi), closed form (phi > 0)."))
        even = sp.series(f, phi, 0, 2 * LOG_TERMS).removeO().subs(phi, sp.sqrt(y))
        parts.append(
            _series_block(f"SERIES_{nm}", [sp.Rational(sp.expand(even).coeff(y, k)) for k in range(LOG_TERMS)])
        )

    head = (
        '"""Float kernels of derivations.numeric.dual_quaternion, GENERATED by tools/gen_numeric_dq.py from\n'
        "derivations.core.dual_quaternion (do not edit; tests/numeric/test_dq.py checks it is current).\n\n"
        "SERIES_* are Taylor coefficients: C, Cp, S, Sp in x = |a|^2, G, H in phi^2.\n"
        '"""\n\n'
        "# ruff: noqa\n"
        "import numpy\n\n"
        f"EXP_X_MAX = {EXP_X_MAX!r}\nLOG_PHI_MAX = {LOG_PHI_MAX!r}\n\n"
    )
    return head + "\n\n".join(parts)


if __name__ == "__main__":
    TARGET.write_text(generate(), encoding="utf-8")
    print(f"wrote {TARGET.relative_to(ROOT)}")
