"""Generate derivations/numeric/_dq_elements.py: per-element kernels of the dual-quaternion batch algebra, from the
exact class, with their input and result checks fused in.

Each kernel is a plain Python function ``name(x, ..., o, st)`` over one element: it reads its inputs once, writes
its results into ``o`` and a status code into ``st[0]``.  The same function is

* compiled by numba's ``guvectorize`` into a NumPy generalized ufunc (float32 and float64 loops, broadcasting,
  ``out=``; :mod:`derivations.numeric.gufuncs`), and
* called as plain Python on lists for a single pose (no array machinery).

Every expression is read off :class:`derivations.core.dual_quaternion.DualQuaternion` evaluated on symbols (the
product, the sandwiches r (1 + eps p) (q* - eps q_eps*) and r (l + eps m) r*, q + eps (0, t) q / 2,
t = 2 q_eps q*, exp and log of (55) with the scalar functions C, S, G, H of
:func:`derivations.core.dual_quaternion.exp_series_functions` and
:func:`~derivations.core.dual_quaternion.log_series_functions`, the dual normalization, F^{-1} of (33) through the
isoclinic matrices (2), (3)); the 8x8 product matrices and the adjoint are the Jacobians of the product and of
the line sandwich.  Closed forms and Taylor polynomials come from the same functions and thresholds as
tools/gen_numeric_dq.py.

Status codes: 0 ok, 1 zero real part, 2 not unit within tol, 3 NaN or infinite input, 4 NaN or infinite result
(overflow).  Run ``python tools/gen_numeric_gufuncs.py`` after changing the exact module; a test regenerates the
source and fails if the checked-in file differs.
"""

from __future__ import annotations

import sys
from pathlib import Path

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from gen_numeric_dq import EXP_TERMS, EXP_X_MAX, LOG_PHI_MAX, LOG_TERMS, _taylor  # noqa: E402

from derivations.core.algebra import left_isoclinic, right_isoclinic  # noqa: E402
from derivations.core.cayley import cayley_w  # noqa: E402
from derivations.core.cayley_steps import factor_steps  # noqa: E402
from derivations.core.dual import Dual, DualMatrix, dsqrt  # noqa: E402
from derivations.core.dual_quaternion import (  # noqa: E402
    DualQuaternion,
    exp_given,
    exp_series_functions,
    log_series_functions,
)
from derivations.numeric.codegen import M_SYMS, _rotation4d_check_exprs  # noqa: E402

TARGET = ROOT / "derivations" / "numeric" / "_dq_elements.py"

OK, ZERO, NOT_UNIT, BAD_INPUT, OVERFLOW = 0, 1, 2, 3, 4


class _Printer(PythonCodePrinter):
    def _print_Float(self, e: sp.Float) -> str:
        return repr(float(e))

    def _print_Rational(self, e: sp.Rational) -> str:
        return repr(float(e))

    def _print_Pow(self, e: sp.Pow, rational: bool = False) -> str:
        if e.exp.is_Integer and 0 < e.exp <= 4:
            base = self.parenthesize(e.base, 100)
            return "(" + "*".join([base] * int(e.exp)) + ")"
        if e.exp == sp.Rational(1, 2):
            return f"math.sqrt({self._print(e.base)})"
        if e.exp.is_Integer and -4 <= e.exp < 0:
            base = self.parenthesize(e.base, 100)
            return "1.0/(" + "*".join([base] * int(-e.exp)) + ")"
        return super()._print_Pow(e, rational)


_PRINTER = _Printer({"fully_qualified_modules": True, "inline": True})


def _p(e: sp.Expr) -> str:
    return _PRINTER.doprint(e)


def _syms(prefix: str, n: int) -> tuple[sp.Symbol, ...]:
    return tuple(sp.Symbol(f"{prefix}{k}", real=True) for k in range(n))


class _Block:
    """Straight-line code: assignments of expressions to named locals (common subexpressions by cse)."""

    def __init__(self, tag: str) -> None:
        self.tag = tag
        self.lines: list[str] = []
        self.count = 0

    def emit(self, exprs: list[sp.Expr], names: list[str], *, expand: bool = True, indent: int = 1) -> None:
        pad = "    " * indent
        temps, reduced = sp.cse(
            [sp.expand(e) if expand else e for e in exprs],
            symbols=sp.numbered_symbols(f"_{self.tag}{self.count}_"),
            order="canonical",
        )
        self.count += 1
        self.lines += [f"{pad}{t} = {_p(v)}" for t, v in temps]
        self.lines += [f"{pad}{n} = {_p(e)}" for n, e in zip(names, reduced)]

    def raw(self, line: str, indent: int = 1) -> None:
        self.lines.append("    " * indent + line)


def _horner(coeffs: list[sp.Rational], x: str) -> str:
    out = repr(float(coeffs[-1]))
    for c in coeffs[-2::-1]:
        out = f"({out}*{x} + {float(c)!r})"
    return out


def _read(b: _Block, arr: str, names: list[str]) -> None:
    b.raw(", ".join(names) + " = " + ", ".join(f"{arr}[{k}]" for k in range(len(names))))


def _check_finite(b: _Block, names: list[str], code: int, indent: int = 1) -> None:
    b.raw(f"if not ({' + '.join(names)}) * 0.0 == 0.0:", indent)
    b.raw(f"st[0] = {code}", indent + 1)
    b.raw("return", indent + 1)


def _check_unit(b: _Block, r: list[str]) -> None:
    """|q|^2 - 1 and q . (q_eps / s), s = max(1, max_k |q_eps,k|): the unit conditions without overflow."""
    q, e = r[:4], r[4:]
    b.raw("_qq = " + " + ".join(f"{x}*{x}" for x in q))
    b.raw("_sc = max(1.0, " + ", ".join(f"abs({x})" for x in e) + ")")
    b.raw("_qe = abs(" + " + ".join(f"{x}*({y}/_sc)" for x, y in zip(q, e)) + ")")
    b.raw("if not _qq > 0.0:")
    b.raw(f"st[0] = {ZERO}", 2)
    b.raw("return", 2)
    b.raw("if not (abs(_qq - 1.0) <= tol and _qe <= tol):")
    b.raw(f"st[0] = {NOT_UNIT}", 2)
    b.raw("return", 2)


def _write(b: _Block, names: list[str]) -> None:
    _check_finite(b, names, OVERFLOW)
    for k, n in enumerate(names):
        b.raw(f"o[{k}] = {n} + 0.0")  # -0.0 -> 0.0: one output for one value
    b.raw(f"st[0] = {OK}")


def _function(name: str, args: list[str], doc: str, b: _Block) -> str:
    head = [f"def {name}({', '.join([*args, 'o', 'st'])}):", f'    """{doc}"""']
    return "\n".join(head + b.lines) + "\n"


# --------------------------------------------------------------------------- building blocks


def _exp_block(b: _Block, w: list[str], out: list[str]) -> None:
    """exp(xi), xi = (0, w[:3]) + eps (0, w[3:]): C(x^) + S(x^) xi (55); C, S closed or Taylor below EXP_X_MAX."""
    ws = _syms("w", 6)
    x = sp.Symbol("x", positive=True)
    cf, sf = exp_series_functions()
    scal = {"c0": cf(x), "c1": sp.diff(cf(x), x), "s0": sf(x), "s1": sp.diff(sf(x), x)}
    t = b.tag + str(b.count)
    b.count += 1
    xx = f"_x{t}"
    b.raw(f"{xx} = {w[0]}*{w[0]} + {w[1]}*{w[1]} + {w[2]}*{w[2]}")
    b.raw(f"if {xx} < {EXP_X_MAX!r}:")
    for nm, f in scal.items():
        b.raw(f"_{nm}{t} = {_horner(_taylor(f, x, EXP_TERMS), xx)}", 2)
    b.raw("else:")
    for nm, f in scal.items():
        b.emit([f.subs(x, sp.Symbol(xx))], [f"_{nm}{t}"], expand=False, indent=2)
    xi = DualQuaternion((0, *ws[:3]), (0, *ws[3:]))
    x1 = 2 * sum(ws[k] * ws[k + 3] for k in range(3))
    c0, c1, s0, s1 = (sp.Symbol(f"_{nm}{t}", real=True) for nm in scal)
    e = exp_given(xi, Dual(c0, x1 * c1), Dual(s0, x1 * s1))
    exprs = [v.subs(dict(zip(ws, (sp.Symbol(n, real=True) for n in w)))) for v in (*e.real, *e.dual)]
    b.emit(exprs, out)


def _log_block(b: _Block, r: list[str], out: list[str]) -> None:
    """2 log(r) = theta^ n^ (vector parts, 6) of a unit r, sign chosen so that w >= 0: G(phi^) u^ (55)."""
    a = _syms("a", 8)
    t = b.tag + str(b.count)
    b.count += 1
    sg = f"_sg{t}"
    b.raw(f"{sg} = -1.0 if {r[0]} < 0.0 else 1.0")
    loc = [f"_r{t}_{k}" for k in range(8)]
    b.raw(", ".join(loc) + " = " + ", ".join(f"{sg}*{x}" for x in r))
    phi, y = sp.Symbol("phi", positive=True), sp.Symbol("y", positive=True)
    gf, hf = log_series_functions()
    b.raw(f"_phi{t} = math.atan2(math.sqrt({loc[1]}*{loc[1]} + {loc[2]}*{loc[2]} + {loc[3]}*{loc[3]}), {loc[0]})")
    b.raw(f"_y{t} = _phi{t}*_phi{t}")
    b.raw(f"if _phi{t} < {LOG_PHI_MAX!r}:")
    for nm, f in {"g0": gf(phi), "h0": hf(phi)}.items():
        even = sp.series(f, phi, 0, 2 * LOG_TERMS).removeO().subs(phi, sp.sqrt(y))
        coeffs = [sp.Rational(sp.expand(even).coeff(y, k)) for k in range(LOG_TERMS)]
        b.raw(f"_{nm}{t} = {_horner(coeffs, f'_y{t}')}", 2)
    b.raw("else:")
    for nm, f in {"g0": gf(phi), "h0": hf(phi)}.items():
        b.emit([f.subs(phi, sp.Symbol(f"_phi{t}"))], [f"_{nm}{t}"], expand=False, indent=2)
    g0, h0 = sp.Symbol(f"_g0{t}", real=True), sp.Symbol(f"_h0{t}", real=True)
    u, ue = a[1:4], a[5:8]
    uu = sum(x * x for x in u)
    k = sp.Symbol("k", real=True)
    lg = DualQuaternion((0, *u), (0, *ue)) * Dual(g0, h0 * k)
    sigma_phi1 = (a[0] * sum(x * y for x, y in zip(u, ue)) - uu * a[4]) / (a[0] ** 2 + uu)
    sub = dict(zip(a, (sp.Symbol(n, real=True) for n in loc)))
    exprs = [(2 * x.subs(k, sigma_phi1)).subs(sub) for x in (*lg.real[1:], *lg.dual[1:])]
    b.emit(exprs, out, expand=False)


def _product_block(b: _Block, x: list[str], y: list[str], out: list[str]) -> None:
    a, c = _syms("a", 8), _syms("b", 8)
    p = DualQuaternion(a[:4], a[4:]) * DualQuaternion(c[:4], c[4:])
    sub = {**dict(zip(a, (sp.Symbol(n, real=True) for n in x))), **dict(zip(c, (sp.Symbol(n, real=True) for n in y)))}
    b.emit([e.subs(sub) for e in (*p.real, *p.dual)], out)


class _Generic(DualQuaternion):
    """The exact class on symbols: its formulas, with the unit conditions (checked by the kernels) assumed."""

    def _require_unit(self, constraints: tuple[sp.Expr, ...] = ()) -> None:
        return None


class _PivotCode:
    """The arithmetic of (62)-(65) as kernel code: the values are sympy expressions in the kernel's locals.

    The pivots are the float arithmetic's "largest" (the row of largest norm, then the largest |r_{j-1}|, the first
    on ties), chosen per element without a jump: the pivot row is the one-hot weights ``_w0``..``_w3`` and the
    selected row ``_pr0``..``_pr3``, its square ``_sqi``; the pivot column the weights ``_v0``..``_v3``, the column
    ``_pc0``..``_pc3`` and ``_rj`` = r_{j-1}.  (A data-dependent branch per element costs a mispredicted jump.)
    """

    ROW, COLUMN = "i", "j"  # the pivots, symbolic: selected by the weights

    def __init__(self) -> None:
        self.squares: list[sp.Expr] = []
        self.root: sp.Expr | None = None

    def tidy(self, x: sp.Expr) -> sp.Expr:
        return x

    def sqrt(self, x: sp.Expr) -> sp.Symbol:
        self.root = x
        return sp.Symbol("_li", positive=True)

    def row(self, p: list[list[sp.Expr]], i: object) -> list[sp.Expr]:
        if i == self.ROW:
            return [sp.Symbol(f"_pr{k}", real=True) for k in range(4)]
        return list(p[i])  # type: ignore[call-overload]

    def column(self, p: object, j: object) -> list[sp.Symbol]:
        return [sp.Symbol(f"_pc{k}", real=True) for k in range(4)]

    def pick(self, xs: object, j: object) -> sp.Symbol:
        return sp.Symbol("_rj", real=True)

    def quotients(self, xs: list[sp.Expr], d: sp.Expr, skip: object = None, keep: object = None) -> list:
        if skip is None:
            return [x / d for x in xs]
        w = [sp.Symbol(f"_w{k}", real=True) for k in range(4)]  # keep at the pivot row, x / d elsewhere
        return [w[k] * keep + (1 - w[k]) * (x / d) for k, x in enumerate(xs)]

    def pivot_row(self, square, how: object) -> tuple[str, sp.Symbol]:  # noqa: ANN001
        self.squares = [square(k) for k in range(4)]
        return self.ROW, sp.Symbol("_sqi", positive=True)

    def pivot_column(self, r: object, p_i: object, square: object, how: object) -> str:
        return self.COLUMN


def _one_hot(b: _Block, x: list[str], c: str, w: str, best: str) -> None:
    """Weights ``w0``..``w3``: 1.0 at the largest of the four locals ``x`` (the first on ties, as numpy.argmax and
    largest_of_four), 0.0 elsewhere, and ``best`` the largest; comparisons and max only, no jump."""
    b.raw(f"{c}1 = 1.0*({x[1]} > {x[0]})")
    b.raw(f"{best} = max({x[0]}, {x[1]})")
    b.raw(f"{c}2 = 1.0*({x[2]} > {best})")
    b.raw(f"{best} = max({best}, {x[2]})")
    b.raw(f"{c}3 = 1.0*({x[3]} > {best})")
    b.raw(f"{best} = max({best}, {x[3]})")
    b.raw(f"{w}3 = {c}3")
    b.raw(f"{w}2 = {c}2*(1.0 - {c}3)")
    b.raw(f"{w}1 = {c}1*(1.0 - {c}2)*(1.0 - {c}3)")
    b.raw(f"{w}0 = (1.0 - {c}1)*(1.0 - {c}2)*(1.0 - {c}3)")


def _names(prefix: str, n: int) -> list[str]:
    return [f"{prefix}{k}" for k in range(n)]


# --------------------------------------------------------------------------- the kernels


def generate() -> str:
    a8, b8 = _names("a", 8), _names("b", 8)
    A = DualQuaternion(_syms("a", 4), _syms("a", 8)[4:])
    kernels: list[str] = []
    table: list[tuple[str, str, str, bool]] = []  # name, layout, doc, takes tol

    def add(name: str, args: list[str], layout: str, doc: str, b: _Block, tol: bool) -> None:
        kernels.append(_function(name, args + (["tol"] if tol else []), doc, b))
        table.append((name, layout, doc, tol))

    b = _Block("p")
    _read(b, "x", a8)
    _read(b, "y", b8)
    _check_finite(b, a8 + b8, BAD_INPUT)
    _product_block(b, a8, b8, _names("o_", 8))
    _write(b, _names("o_", 8))
    add("product", ["x", "y"], "(n),(n)->(n),()", "a b, the dual-quaternion product.", b, False)

    pv = _syms("p", 3)
    b = _Block("ap")
    _read(b, "x", a8)
    _read(b, "y", _names("p", 3))
    _check_finite(b, a8 + _names("p", 3), BAD_INPUT)
    _check_unit(b, a8)
    b.emit(list(A.apply_point(pv, check=False)), _names("o_", 3))
    _write(b, _names("o_", 3))
    add("apply_point", ["x", "y"], "(n),(m),()->(m),()", "r (1 + eps p) (q* - eps q_eps*): R p + t.", b, True)

    lv, mv = _syms("l", 3), _syms("m", 3)
    line = A.apply_line(lv, mv)
    b = _Block("al")
    _read(b, "x", a8)
    _read(b, "y", _names("l", 3) + _names("m", 3))
    _check_finite(b, a8 + _names("l", 3) + _names("m", 3), BAD_INPUT)
    _check_unit(b, a8)
    b.emit([*line[0], *line[1]], _names("o_", 6))
    _write(b, _names("o_", 6))
    add(
        "apply_line",
        ["x", "y"],
        "(n),(m),()->(m),()",
        "Pluecker line (l, m): r (l + eps m) r* = R l + eps (R m + t x R l).",
        b,
        True,
    )

    b = _Block("ex")
    _read(b, "x", _names("s", 6))
    _check_finite(b, _names("s", 6), BAD_INPUT)
    b.raw(", ".join(_names("w", 6)) + " = " + ", ".join(f"0.5*s{k}" for k in range(6)))
    _exp_block(b, _names("w", 6), _names("o_", 8))
    _write(b, _names("o_", 8))
    add("exp", ["x", "dummy"], "(k),(n)->(n),()", "exp(S theta / 2) of exponential coordinates, (55).", b, False)

    b = _Block("lg")
    _read(b, "x", a8)
    _check_finite(b, a8, BAD_INPUT)
    _check_unit(b, a8)
    _log_block(b, a8, _names("o_", 6))
    _write(b, _names("o_", 6))
    add("log", ["x", "dummy"], "(n),(k),()->(k),()", "2 log r = theta^ n^ (exponential coordinates), (55).", b, True)

    b = _Block("pw")
    _read(b, "x", a8)
    b.raw("t = y[0]")
    _check_finite(b, [*a8, "t"], BAD_INPUT)
    _check_unit(b, a8)
    _log_block(b, a8, _names("l", 6))
    b.raw(", ".join(_names("w", 6)) + " = " + ", ".join(f"0.5*t*l{k}" for k in range(6)))
    _exp_block(b, _names("w", 6), _names("o_", 8))
    _write(b, _names("o_", 8))
    add("power", ["x", "y"], "(n),(),()->(n),()", "r**t = exp(t log r).", b, True)

    b = _Block("sc")
    _read(b, "x", a8)
    _read(b, "y", b8)
    b.raw("t = z[0]")
    _check_finite(b, [*a8, *b8, "t"], BAD_INPUT)
    _check_unit(b, a8)
    _check_unit(b, b8)
    conj = [f"c{k}" for k in range(8)]
    ac = A.conjugate()
    names_a = dict(zip(_syms("a", 8), (sp.Symbol(n, real=True) for n in a8)))
    b.emit([e.subs(names_a) for e in (*ac.real, *ac.dual)], conj)
    _product_block(b, conj, b8, _names("rel", 8))
    _log_block(b, _names("rel", 8), _names("l", 6))
    b.raw(", ".join(_names("w", 6)) + " = " + ", ".join(f"0.5*t*l{k}" for k in range(6)))
    _exp_block(b, _names("w", 6), _names("e", 8))
    _product_block(b, a8, _names("e", 8), _names("o_", 8))
    _write(b, _names("o_", 8))
    add("sclerp", ["x", "y", "z"], "(n),(n),(),()->(n),()", "a (a* b)**t, the shorter way (a* b with w >= 0).", b, True)

    b = _Block("fp")
    _read(b, "x", _names("p", 3) + _names("q", 4))
    _check_finite(b, _names("p", 3) + _names("q", 4), BAD_INPUT)
    b.raw("_qq = q0*q0 + q1*q1 + q2*q2 + q3*q3")
    b.raw("if not abs(_qq - 1.0) <= tol:")
    b.raw(f"st[0] = {NOT_UNIT}", 2)
    b.raw("return", 2)
    r = DualQuaternion.from_pq(pv, _syms("q", 4))
    b.emit([*r.real, *r.dual], _names("o_", 8))
    _write(b, _names("o_", 8))
    add("from_pq", ["x", "dummy"], "(k),(n),()->(n),()", "q + eps (0, t) q / 2 from (t, q).", b, True)

    b = _Block("pq")
    _read(b, "x", a8)
    _check_finite(b, a8, BAD_INPUT)
    _check_unit(b, a8)
    b.emit([*A.translation(), *A.real], _names("o_", 7))
    _write(b, _names("o_", 7))
    add("pq", ["x", "dummy"], "(n),(k),()->(k),()", "(t, q) with t = 2 q_eps q*.", b, True)

    # F^{-1}(R^L(l) R^R(r)), l = (q, -q_eps), r = (q, q_eps) (Sections V-VI), read through (33)
    q4, e4 = _syms("a", 8)[:4], _syms("a", 8)[4:]
    left = DualMatrix(left_isoclinic(q4), -left_isoclinic(e4))
    right = DualMatrix(right_isoclinic(q4), right_isoclinic(e4))
    f = (left @ right).applyfunc(sp.expand)
    rot = [f.real[i, j] for i in range(3) for j in range(3)]
    tr = [f.dual[i, 3] for i in range(3)]
    m16 = [*rot[0:3], tr[0], *rot[3:6], tr[1], *rot[6:9], tr[2], 0, 0, 0, 1]
    b = _Block("ht")
    _read(b, "x", a8)
    _check_finite(b, a8, BAD_INPUT)
    _check_unit(b, a8)
    b.emit([sp.Integer(v) if isinstance(v, int) else v for v in m16], _names("o_", 16))
    _write(b, _names("o_", 16))
    add("homogeneous", ["x", "dummy"], "(n),(k),()->(k),()", "F^{-1}(R^L(l) R^R(r)) of (33), row-major.", b, True)

    # the dual normalization (p + eps p_eps) / |p + eps p_eps| (dual square root and division)
    b = _Block("nm")
    _read(b, "x", a8)
    _check_finite(b, a8, BAD_INPUT)
    b.raw("_qq = a0*a0 + a1*a1 + a2*a2 + a3*a3")
    b.raw("if not _qq > 0.0:")
    b.raw(f"st[0] = {ZERO}", 2)
    b.raw("return", 2)
    b.raw("if not _qq <= 1.7976931348623157e308:  # |q|^2 beyond float64: q / |q| would be 0, silently")
    b.raw(f"st[0] = {OVERFLOW}", 2)
    b.raw("return", 2)
    asy = _syms("a", 8)
    qqs = sp.Symbol("_qq", positive=True)
    norm = dsqrt(Dual(qqs, 2 * sum(x * y for x, y in zip(asy[:4], asy[4:]))))
    inv = Dual(1) / norm
    nr = [Dual(x, y) * inv for x, y in zip(asy[:4], asy[4:])]
    b.emit([x.real for x in nr] + [x.dual for x in nr], _names("o_", 8), expand=False)
    _write(b, _names("o_", 8))
    add("normalize", ["x"], "(n)->(n),()", "r / |r| with the dual norm |r| = |q| + eps q . q_eps / |q|.", b, False)

    # the 8x8 product matrices: a b = L(a) b = R(b) a (Jacobians of the exact product)
    Bq = DualQuaternion(_syms("b", 4), _syms("b", 8)[4:])
    prod = A * Bq
    pe = [*prod.real, *prod.dual]
    bs, as_ = _syms("b", 8), _syms("a", 8)
    lm = [sp.diff(e, v) for e in pe for v in bs]
    rm = [sp.diff(e, v) for e in pe for v in as_]
    for nm, mat, src, doc in (
        ("left_matrix", lm, a8, "L(a) with a b = L(a) b: the isoclinic matrix (2) over dual numbers, row-major."),
        ("right_matrix", rm, b8, "R(b) with a b = R(b) a: the isoclinic matrix (3) over dual numbers, row-major."),
    ):
        b = _Block(nm[0] + "m")
        _read(b, "x", src)
        _check_finite(b, src, BAD_INPUT)
        sub = {s: sp.Symbol(n, real=True) for s, n in zip(as_ if nm == "left_matrix" else bs, src)}
        b.emit([e.subs(sub) for e in mat], _names("o_", 64))
        _write(b, _names("o_", 64))
        add(nm, ["x", "dummy"], "(n),(k)->(k),()", doc, b, False)

    # the adjoint on twists (omega, v): the Jacobian of the line sandwich r (l + eps m) r*
    lm6 = [*lv, *mv]
    adj = [sp.diff(e, v) for e in (*line[0], *line[1]) for v in lm6]
    b = _Block("ad")
    _read(b, "x", a8)
    _check_finite(b, a8, BAD_INPUT)
    _check_unit(b, a8)
    b.emit(adj, _names("o_", 36))
    _write(b, _names("o_", 36))
    add("adjoint", ["x", "dummy"], "(n),(k),()->(k),()", "Ad(r) on twists (omega, v), row-major 6x6.", b, True)

    # the screw parameters (56)-(59): theta^ = theta + eps d, n^ = n + eps m read off (55) by the exact class
    # (DualQuaternion.screw: dual root, dual atan2, dual division), in pytransform3d's grammar (q, s_axis, h, theta)
    asy = _syms("a", 8)
    s_loc = sp.Symbol("_s", positive=True)  # |q_vec| > 0 off the pure translations
    u1 = sp.Symbol("a1", positive=True)  # so that the exact class decides the vector part nonzero
    th_e, d_e, n_e, m_e = _Generic((asy[0], u1, *asy[2:4]), asy[4:]).screw()
    uu = u1**2 + asy[2] ** 2 + asy[3] ** 2
    back = {u1: asy[1]}

    def _in_s(e: sp.Expr) -> sp.Expr:  # the powers of |q_vec|^2 in the local _s = |q_vec|
        e = sp.sympify(e).replace(lambda x: x.is_Pow and x.base == uu, lambda x: s_loc ** (2 * x.exp))
        return sp.factor_terms(sp.together(e)).xreplace(back)

    b = _Block("sw")
    _read(b, "x", a8)
    _check_finite(b, a8, BAD_INPUT)
    _check_unit(b, a8)
    b.raw("_sg = -1.0 if a0 < 0.0 else 1.0  # q0 >= 0: theta in [0, pi]")
    b.raw(", ".join(a8) + " = " + ", ".join(f"_sg*{x}" for x in a8))
    b.raw("_s = math.sqrt(a1*a1 + a2*a2 + a3*a3)")
    b.emit([_in_s(th_e)], ["_th"], expand=False)
    b.raw("if _th < 2.220446049250313e-16:  # a pure translation: pytransform3d's s_axis = t / |t|, h = inf")
    b.emit(list(A.translation()), ["_t0", "_t1", "_t2"], indent=2)
    b.raw("_dist = math.sqrt(_t0*_t0 + _t1*_t1 + _t2*_t2)", 2)
    b.raw("if _dist < 2.220446049250313e-16:", 2)
    b.raw("_n0, _n1, _n2 = 1.0, 0.0, 0.0", 3)
    b.raw("else:", 2)
    b.raw("_n0, _n1, _n2 = _t0/_dist, _t1/_dist, _t2/_dist", 3)
    b.raw("_p0, _p1, _p2 = 0.0, 0.0, 0.0", 2)
    b.raw("_h = math.inf", 2)
    b.raw("_th = _dist", 2)
    b.raw("else:")
    b.emit(
        [_in_s(e) for e in (d_e, *n_e, *m_e)], ["_d", "_n0", "_n1", "_n2", "_m0", "_m1", "_m2"], expand=False, indent=2
    )
    b.raw("_p0 = _n1*_m2 - _n2*_m1  # the point n x m of the axis nearest the origin", 2)
    b.raw("_p1 = _n2*_m0 - _n0*_m2", 2)
    b.raw("_p2 = _n0*_m1 - _n1*_m0", 2)
    b.raw("_h = _d/_th", 2)
    b.raw("if not (_p0 + _p1 + _p2 + _n0 + _n1 + _n2) * 0.0 == 0.0 or _h != _h:")
    b.raw(f"st[0] = {OVERFLOW}", 2)
    b.raw("return", 2)
    for k, nme in enumerate(["_p0", "_p1", "_p2", "_n0", "_n1", "_n2", "_h", "_th"]):
        b.raw(f"o[{k}] = {nme} + 0.0")
    b.raw(f"st[0] = {OK}")
    add(
        "screw",
        ["x"],
        "(n),()->(n),()",
        "(q, s_axis, h, theta) of (56)-(59): the point n x m, the direction n, the pitch d / theta and theta.",
        b,
        True,
    )

    # the screw motion (55) from pytransform3d's screw parameters: moment q x n, d = h theta (h = inf: d = theta)
    th_s, d_s = sp.Symbol("_ang", real=True), sp.Symbol("_d", real=True)
    qs, ns = _syms("q", 3), _syms("n", 3)
    mom = [qs[1] * ns[2] - qs[2] * ns[1], qs[2] * ns[0] - qs[0] * ns[2], qs[0] * ns[1] - qs[1] * ns[0]]
    fs = _Generic.from_screw(th_s, d_s, ns, mom)
    b = _Block("fs")
    _read(b, "x", _names("q", 3))
    _read(b, "y", _names("n", 3))
    b.raw("h = z[0]")
    b.raw("theta = w[0]")
    _check_finite(b, [*_names("q", 3), *_names("n", 3), "theta"], BAD_INPUT)
    b.raw("if h != h:")
    b.raw(f"st[0] = {BAD_INPUT}", 2)
    b.raw("return", 2)
    b.raw("if not abs(math.sqrt(n0*n0 + n1*n1 + n2*n2) - 1.0) <= tol:")
    b.raw(f"st[0] = {NOT_UNIT}", 2)
    b.raw("return", 2)
    b.raw("if h == math.inf or h == -math.inf:  # a pure translation by theta along n")
    b.raw("_d = theta", 2)
    b.raw("_ang = 0.0", 2)
    b.raw("else:")
    b.raw("_d = h*theta", 2)
    b.raw("_ang = theta", 2)
    b.emit([*fs.real, *fs.dual], _names("o_", 8), expand=False)
    _write(b, _names("o_", 8))
    add(
        "from_screw",
        ["x", "y", "z", "w", "dummy"],
        "(m),(m),(),(),(n),()->(n),()",
        "(55) from pytransform3d's screw parameters: point q, unit direction n, pitch h, angle theta.",
        b,
        True,
    )

    # Cayley's factorization S = R^L(l) R^R(r) of a 4D rotation, (60)-(65): the checks S^T S - I and det S,
    # p = W(S) / 4 of (61), then the steps of factor_steps with the pivot selected per element
    m16 = [s.name for s in M_SYMS]
    psy = [[sp.Symbol(f"_p{i}{j}", real=True) for j in range(4)] for i in range(4)]
    w = cayley_w(sp.Matrix(4, 4, M_SYMS))
    arith = _PivotCode()
    l_fs, r_fs = factor_steps(psy, arith, "largest")
    if arith.root != sp.Symbol("_sqi", positive=True):  # pragma: no cover
        raise ArithmeticError("(63) is not the root of the pivot row's square")
    wr = [sp.Symbol(f"_w{k}", real=True) for k in range(4)]
    wc = [sp.Symbol(f"_v{k}", real=True) for k in range(4)]
    rs = [sp.Symbol(f"_r{k}", real=True) for k in range(4)]
    b = _Block("cf")
    _read(b, "x", m16)
    _check_finite(b, m16, BAD_INPUT)
    checks = _rotation4d_check_exprs()
    b.emit(checks, [*_names("_g", 10), "_det"], expand=False)
    b.raw("_err = max(" + ", ".join(f"abs(_g{k})" for k in range(10)) + ")  # max |S^T S - I|")
    b.emit([w[i, j] / 4 for i in range(4) for j in range(4)], [x.name for row in psy for x in row])
    b.emit(arith.squares, _names("_sq", 4), expand=False)  # (62) with |r| = 1
    _one_hot(b, _names("_sq", 4), "_ci", "_w", "_sqi")  # the pivot row: the largest norm
    b.emit([sum(wr[i] * psy[i][k] for i in range(4)) for k in range(4)], _names("_pr", 4), expand=False)
    b.raw("_li = math.sqrt(_sqi)  # (63), the positive root")
    b.emit(list(r_fs), _names("_r", 4), expand=False)  # (64)
    b.raw("_a0, _a1, _a2, _a3 = abs(_r0), abs(_r1), abs(_r2), abs(_r3)")
    _one_hot(b, _names("_a", 4), "_cj", "_v", "_aj")  # the pivot column: the largest |r_{j-1}|
    b.emit([sum(wc[j] * rs[j] for j in range(4))], ["_rj"], expand=False)
    b.emit([sum(wc[j] * psy[k][j] for j in range(4)) for k in range(4)], _names("_pc", 4), expand=False)
    b.emit(list(l_fs), _names("_l", 4), expand=False)  # (65), l_{i-1} of (63) at the pivot row
    out8 = [*_names("_l", 4), *_names("_r", 4)]
    _check_finite(b, [*out8, "_err", "_det"], OVERFLOW)
    b.raw("if not (_det > 0.0 and _err <= tol):  # a reflection, or drift beyond tol")
    b.raw(f"st[0] = {NOT_UNIT}", 2)
    b.raw("return", 2)
    for k, nme in enumerate(out8):
        b.raw(f"o[{k}] = {nme} + 0.0")
    b.raw(f"st[0] = {OK}")
    add(
        "cayley",
        ["x", "dummy"],
        "(m),(n),()->(n),()",
        "(l, r) with S = R^L(l) R^R(r), (60)-(65): l_{i-1} > 0 at the pivot row of largest norm.",
        b,
        True,
    )

    # the unit check alone: st is the status, o[0] the larger of the two errors
    b = _Block("uc")
    _read(b, "x", a8)
    _check_finite(b, a8, BAD_INPUT)
    b.raw("o[0] = 0.0")
    _check_unit(b, a8)
    b.raw(f"st[0] = {OK}")
    add("unit_check", ["x", "dummy"], "(n),(k),()->(k),()", "the unit conditions, scaled (status only).", b, True)

    layouts = ",\n".join(f"    {n!r}: ({lay!r}, {tol!r})" for n, lay, _, tol in table)
    head = (
        '"""Per-element kernels of the dual-quaternion batch algebra, GENERATED by tools/gen_numeric_gufuncs.py from\n'
        "derivations.core.dual_quaternion (do not edit; tests/numeric/test_gufuncs.py checks it is current).\n\n"
        "Each ``name(inputs..., o, st)`` writes one element's results into ``o`` and a status into ``st[0]``:\n"
        f"{OK} ok, {ZERO} zero real part, {NOT_UNIT} not unit within tol, {BAD_INPUT} NaN/inf input, "
        f"{OVERFLOW} NaN/inf result.\n"
        '"""\n\n'
        "# ruff: noqa\n"
        "import math\n\n"
        f"OK, ZERO, NOT_UNIT, BAD_INPUT, OVERFLOW = {OK}, {ZERO}, {NOT_UNIT}, {BAD_INPUT}, {OVERFLOW}\n\n"
        "#: name -> (gufunc layout, whether the last input is tol)\n"
        f"LAYOUTS = {{\n{layouts},\n}}\n\n\n"
    )
    return head + "\n\n".join(kernels)


if __name__ == "__main__":
    TARGET.write_text(generate(), encoding="utf-8")
    print(f"wrote {TARGET.relative_to(ROOT)}")
