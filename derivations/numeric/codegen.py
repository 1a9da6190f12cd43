"""The numeric kernels of :mod:`derivations.numeric`, generated from the symbolic core (the source of a module).

Nothing here re-types a formula of the paper; each kernel is read off a proved symbolic expression:

* ``W(F(M)) = P0 + eps P1``: the map F of (33) applied to a 4x4 matrix of symbols, split into real and eps
  parts by :meth:`derivations.core.dual.DualMatrix.from_matrix`, and the matrix of (61) applied to both parts by
  :func:`derivations.core.cayley.cayley_w`;
* ``W(S)`` for a general 4D rotation, the same (61);
* the dual normalization of a pivot row of (61), (63)-(64): ``(p + eps p_eps) / |p + eps p_eps|`` in dual
  arithmetic (:func:`derivations.core.dual.dsqrt`, dual division);
* the way back: the exact product ``left_isoclinic(l) * right_isoclinic(r)`` with l = (q, -q_eps),
  r = (q, q_eps) (Sections V-VI), truncated modulo eps**2 and read through F^{-1};
* the screw parameters: the identification of (55) with the dual quaternion, (56)-(59), in dual arithmetic;
* the input checks R^T R - I, det R and the last row, from sympy matrices of symbols.

:func:`module_source` returns the text of ``derivations/numeric/_generated.py``; ``tools/gen_numeric.py``
writes it and ``tests/numeric/test_codegen.py`` asserts that the checked-in file is current, so that a process
using :mod:`derivations.numeric` pays no sympy and tracebacks show source lines.

Two forms are generated from the same expressions: numpy block functions ``fn(a, o)`` (component-major rows,
results written into preallocated rows; ``sympy.cse`` for common subexpressions) and scalar per-element loops
(plain Python over ``math``; :mod:`derivations.numeric` compiles them with numba when it is installed).

>>> "def w_of_f(a, o):" in module_source()
True
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import cache
from typing import Any, NamedTuple

import numpy as np
import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from derivations.core.algebra import left_isoclinic, right_isoclinic
from derivations.core.cayley import cayley_w
from derivations.core.dual import Dual, DualMatrix, datan2, dsqrt, eps, truncate
from derivations.core.motions import rotation4d_from_homogeneous

__all__ = ["M_SYMS", "Q_SYMS", "QE_SYMS", "BlockProgram", "compile_block", "module_source", "programs"]

#: m_11 .. m_44, the entries of a symbolic 4x4 matrix, row-major.
M_SYMS: tuple[sp.Symbol, ...] = tuple(sp.Symbol(f"m_{i}{j}", real=True) for i in range(1, 5) for j in range(1, 5))
#: Real and dual coefficients of a dual quaternion, scalar first.
Q_SYMS: tuple[sp.Symbol, ...] = sp.symbols("q_0:4", real=True)
QE_SYMS: tuple[sp.Symbol, ...] = sp.symbols("e_0:4", real=True)

# --------------------------------------------------------------------------- numpy block code


def _py(e: sp.Expr) -> str:
    """numpy source of a polynomial expression (symbols, rationals, +, *, integer powers)."""
    if e.is_Symbol:
        return e.name
    if e.is_Rational:
        return repr(float(e))
    if e.is_Add:
        out = []
        for k, t in enumerate(e.as_ordered_terms()):
            c, rest = t.as_coeff_Mul()
            if c < 0:
                out.append(f"- {_py(-t)}")
            else:
                out.append(_py(t) if k == 0 else f"+ {_py(t)}")
        return "(" + " ".join(out).lstrip("+ ") + ")"
    if e.is_Mul:
        c, rest = e.as_coeff_Mul()
        if c == -1:
            return f"(-{_py(rest)})"
        return "(" + "*".join(_py(a) for a in e.args) + ")"
    if e.is_Pow and e.exp.is_Integer and e.exp > 0:
        return "(" + "*".join([_py(e.base)] * int(e.exp)) + ")"
    raise NotImplementedError(f"cannot generate numpy code for {e!r}")  # pragma: no cover


def _emit_product_into(t: sp.Expr, target: str) -> list[str]:
    """Statements writing a product of symbols and a number into ``target``."""
    c, rest = t.as_coeff_Mul()
    factors = [f for f in sp.Mul.make_args(rest) for _ in range(int(f.exp) if f.is_Pow else 1)]
    factors = [f.base if f.is_Pow else f for f in factors]
    if len(factors) == 1:
        if c == 1:
            return [f"np.copyto({target}, {_py(factors[0])})"]
        if c == -1:
            return [f"np.negative({_py(factors[0])}, out={target})"]
        return [f"np.multiply({_py(factors[0])}, {float(c)!r}, out={target})"]
    lines = [f"np.multiply({_py(factors[0])}, {_py(factors[1])}, out={target})"]
    lines += [f"np.multiply({target}, {_py(f)}, out={target})" for f in factors[2:]]
    if c != 1:
        lines.append(f"np.multiply({target}, {float(c)!r}, out={target})")
    return lines


def _is_product(t: sp.Expr) -> bool:
    _, rest = t.as_coeff_Mul()
    return all(
        f.is_Symbol or (f.is_Pow and f.base.is_Symbol and f.exp.is_Integer and f.exp > 0)
        for f in sp.Mul.make_args(rest)
    )


def _emit_value(t: sp.Expr, target: str) -> list[str]:
    if t.is_Number:
        return [f"{target}.fill({float(t)!r})"]
    if _is_product(t):
        return _emit_product_into(t, target)
    return [f"np.copyto({target}, {_py(t)})"]


def _emit_into(e: sp.Expr, target: str) -> list[str]:
    """Statements writing the value of e into the array ``target`` (ufuncs with out=; products via scratch ``w``)."""
    if not e.is_Add:
        return _emit_value(e, target)
    pos, neg = [], []
    for t in e.as_ordered_terms():
        if t.as_coeff_Mul()[0] < 0:
            neg.append(-t)
        else:
            pos.append(t)
    pos.sort(key=lambda t: t.is_Number)  # numbers last
    neg.sort(key=lambda t: t.is_Number)
    simple = lambda t: t.is_Symbol or t.is_Number  # noqa: E731
    lines: list[str] = []
    if pos:
        first = pos.pop(0)
        if simple(first) and pos and simple(pos[0]):
            lines.append(f"np.add({_py(first)}, {_py(pos.pop(0))}, out={target})")
        elif simple(first) and neg and simple(neg[0]):
            lines.append(f"np.subtract({_py(first)}, {_py(neg.pop(0))}, out={target})")
        else:
            lines += _emit_value(first, target)
    else:
        lines += _emit_value(neg.pop(0), target)
        lines.append(f"np.negative({target}, out={target})")
    for op, rest in (("add", pos), ("subtract", neg)):
        for t in rest:
            if simple(t):
                lines.append(f"np.{op}({target}, {_py(t)}, out={target})")
            elif _is_product(t):
                lines += _emit_product_into(t, "w")
                lines.append(f"np.{op}({target}, w, out={target})")
            else:
                lines.append(f"np.{op}({target}, {_py(t)}, out={target})")
    return lines


def _block_program(
    exprs: Sequence[sp.Expr], syms: Sequence[sp.Symbol], name: str, doc: str, *, expand: bool = True
) -> str:
    """numpy source of ``name(a, o)``: expression k of the rows of ``a`` written into row k of ``o``.

    A common subexpression that is itself a result is computed straight into its output row; rows equal to
    an earlier row are copied; constant rows are filled once per buffer (``<NAME>_CONSTANT_ROWS``).
    """
    inputs = [sp.Symbol(f"a{k}") for k in range(len(syms))]
    exprs = [sp.sympify(e, strict=True).xreplace(dict(zip(syms, inputs))) for e in exprs]
    if expand:
        exprs = [sp.expand(e) for e in exprs]
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("t"), order="none")
    home = {}  # temp -> the first output row that is exactly that temp
    for k, e in enumerate(reduced):
        if e.is_Symbol and e not in inputs and e not in home:
            home[e] = k
    lines = [
        f"def {name}(a, o):",
        f'    """{doc}"""',
        f"    {', '.join(x.name for x in inputs)}, = a",
        "    w = np.empty_like(a0)",
    ]
    for t, v in temps:
        if t in home:
            lines += [f"    {x}" for x in _emit_into(v, f"o[{home[t]}]")]
            lines.append(f"    {t.name} = o[{home[t]}]")
        else:
            lines.append(f"    {t.name} = np.empty_like(a0)")
            lines += [f"    {x}" for x in _emit_into(v, t.name)]
    constants: dict[int, float] = {}
    first_row: dict[sp.Expr, int] = {}
    for k, e in enumerate(reduced):
        if e.is_Number:
            constants[k] = float(e)
        elif e in home and home[e] == k:
            first_row.setdefault(e, k)
        elif e in first_row:
            lines.append(f"    np.copyto(o[{k}], o[{first_row[e]}])")
        else:
            first_row[e] = k
            lines += [f"    {x}" for x in _emit_into(e, f"o[{k}]")]
    lines.append("    return o")
    lines.append("")
    lines.append("")
    lines.append(f"{name.upper()}_N_OUT = {len(exprs)}")
    lines.append(f"{name.upper()}_CONSTANT_ROWS: dict[int, float] = {constants!r}")
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- scalar code


def _assignments(
    names: Sequence[str], exprs: Sequence[sp.Expr], prefix: str, printer: PythonCodePrinter, indent: str
) -> list[str]:
    """Lines ``name = expr`` (with ``sympy.cse`` temporaries ``<prefix>0, <prefix>1, ...``)."""
    temps, reduced = sp.cse(list(exprs), symbols=sp.numbered_symbols(prefix), order="none")
    lines = [f"{indent}{t.name} = {printer.doprint(v)}" for t, v in temps]
    lines += [f"{indent}{n} = {printer.doprint(e)}" for n, e in zip(names, reduced)]
    return lines


def _dq_exprs() -> tuple[list[sp.Expr], list[sp.Expr]]:
    """W(F(M)) of (33) and (61): the real part P0 and the eps part P1, row-major, in the symbols m_ij."""
    m = sp.Matrix(4, 4, M_SYMS)
    f = DualMatrix.from_matrix(rotation4d_from_homogeneous(m, check=False))  # (33), split a + eps b
    w = cayley_w(f)  # (61) on both parts: W(F) = W(F0) + eps W(F1)
    return [sp.expand(e) for e in w.real], [sp.expand(e) for e in w.dual]


def _homogeneous_check_exprs() -> list[sp.Expr]:
    """The upper triangle of R^T R - I (6), det R (1), last row - (0, 0, 0, 1) (4)."""
    m = sp.Matrix(4, 4, M_SYMS)
    r = m[:3, :3]
    g = r.T * r - sp.eye(3)
    upper = [sp.expand(g[i, j]) for i in range(3) for j in range(i, 3)]
    det = sum(r[0, j] * r.cofactor(0, j) for j in range(3))  # Laplace expansion along the first row, unexpanded
    if sp.expand(det - r.det()) != 0:  # pragma: no cover
        raise ArithmeticError("cofactor expansion is not det R")
    last = m[3, :] - sp.Matrix([[0, 0, 0, 1]])
    return [*upper, det, *last]


def _dual_normalization(p: Sequence[sp.Expr], pe: Sequence[sp.Expr]) -> list[sp.Expr]:
    """(p + eps p_eps) / |p + eps p_eps| in dual arithmetic: real parts then eps parts, (63)-(64)."""
    norm = dsqrt(Dual(sum(x * x for x in p), 2 * sum(x * y for x, y in zip(p, pe))))  # |P_i| = 4 l_{i-1}, (63)
    inv = Dual(1) / norm
    r = [Dual(x, y) * inv for x, y in zip(p, pe)]
    return [x.real for x in r] + [x.dual for x in r]


class _MathPrinter(PythonCodePrinter):
    """Python (and numba) source over ``math``; x**2 as x*x."""

    def _print_Pow(self, expr: sp.Pow, rational: bool = False) -> str:  # noqa: FBT001, FBT002
        if expr.exp.is_Integer and 1 < expr.exp <= 4:
            base = self.parenthesize(expr.base, 100)
            return "*".join([base] * int(expr.exp))
        return super()._print_Pow(expr, rational=rational)


def _dq_scalar_kernel() -> str:
    """One pass over (n, 16) homogeneous transforms: checks, pivot, dual normalization, into out (n, 8)."""
    p0, p1 = _dq_exprs()
    checks = _homogeneous_check_exprs()
    pr = _MathPrinter({"standard": "python3"})
    ps, pes = sp.symbols("p0:4", positive=True), sp.symbols("pe0:4", real=True)  # |p| > 0: dsqrt's domain
    ind = " " * 8
    lines = [
        "def dq_from_homogeneous_kernel(a, out, tol, status):",
        '    """Homogeneous transforms a (n, 16) -> dual quaternions out (n, 8), checks in the same pass.',
        "",
        "    Per element: the checks (R^T R - I, det R, the last row), the diagonal of P0 (the real part of",
        "    W(F(M)), (33) and (61)), the pivot row i of largest P0_ii, its dual normalization (63)-(64).",
        "    Stops at the first element with a non-finite entry (status[0] = 1), a non-finite result (2), a last",
        "    row other than (0, 0, 0, 1) beyond tol (3) or det R <= 0 (4), with status[1] its index and status[2]",
        "    det R; status[3:6] = (worst max |R^T R - I|, its index, the count beyond tol).",
        '    """',
        "    worst = -1.0",
        "    worst_k = 0",
        "    count = 0",
        "    for k in range(a.shape[0]):",
    ]
    lines += [f"{ind}{s.name} = a[k, {n}]" for n, s in enumerate(M_SYMS)]
    names = [f"g{k}" for k in range(6)] + ["det"] + [f"l{k}" for k in range(4)]
    lines += _assignments(names, checks, "c", pr, ind)
    lines.append(f"{ind}err = max(abs(g0), abs(g1), abs(g2), abs(g3), abs(g4), abs(g5))  # max |R^T R - I|")
    lines.append(f"{ind}lr = max(abs(l0), abs(l1), abs(l2), abs(l3))  # max |last row - (0, 0, 0, 1)|")
    lines += _assignments([f"d{i}" for i in range(4)], [p0[5 * i] for i in range(4)], "h", pr, ind)
    conds = ["d0 >= d1 and d0 >= d2 and d0 >= d3", "d1 >= d2 and d1 >= d3", "d2 >= d3", None]
    for i, cond in enumerate(conds):  # pivot row i: the largest P0_ii (the first on ties)
        lines.append(f"{ind}{'if' if i == 0 else 'elif'} {cond}:" if cond else f"{ind}else:")
        names = [s.name for s in ps] + [s.name for s in pes]
        lines += _assignments(names, [*p0[4 * i : 4 * i + 4], *p1[4 * i : 4 * i + 4]], f"b{i}_", pr, ind + "    ")
    u = sp.Symbol("u", positive=True)  # u = 1 / |p|: one square root and one division per element
    inv_norm = sum(x * x for x in ps) ** sp.Rational(-1, 2)
    lines.append(f"{ind}u = 1.0 / math.sqrt({pr.doprint(sum(x * x for x in ps))})")
    normalized = [e.subs(inv_norm, u) for e in _dual_normalization(ps, pes)]
    if any(
        e.has(sp.Pow) and any(p.exp.is_Rational and not p.exp.is_Integer for p in e.atoms(sp.Pow)) for e in normalized
    ):  # pragma: no cover
        raise ArithmeticError("the dual normalization has a root other than |p|")
    lines += _assignments([f"r{k}" for k in range(8)], normalized, "n", pr, ind)
    lines += [f"{ind}out[k, {k}] = r{k}" for k in range(8)]
    # one test for NaN/inf anywhere: an inf or NaN entry reaches every result through IEEE arithmetic
    lines.append(f"{ind}z = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7)) + ((err + lr) + det)")
    lines += [f"{ind}if z * 0.0 != 0.0:", f"{ind}    status[0] = 2", f"{ind}    status[1] = k", f"{ind}    return"]
    lines += [f"{ind}if lr > tol:", f"{ind}    status[0] = 3", f"{ind}    status[1] = k", f"{ind}    return"]
    lines += [f"{ind}if not det > 0.0:", f"{ind}    status[0] = 4", f"{ind}    status[1] = k"]
    lines += [f"{ind}    status[2] = det", f"{ind}    return"]
    lines += [f"{ind}if err > tol:", f"{ind}    count += 1", f"{ind}    if err > worst:"]
    lines += [f"{ind}        worst = err", f"{ind}        worst_k = k"]
    lines += ["    status[3] = worst", "    status[4] = worst_k", "    status[5] = count", ""]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- the programs


def _back_exprs() -> list[sp.Expr]:
    """vec(M), row-major, of M = F^{-1}(R^L(l) R^R(r)), l = (q, -q_eps), r = (q, q_eps)."""
    lq = [q - eps * e for q, e in zip(Q_SYMS, QE_SYMS)]
    rq = [q + eps * e for q, e in zip(Q_SYMS, QE_SYMS)]
    x = DualMatrix.from_matrix(truncate(left_isoclinic(lq) * right_isoclinic(rq)))  # an element of the image of F
    # the shape of F(M) in (33): no eps in the 3x3 block, a pure-eps last row and column
    if any(sp.expand(e) != 0 for e in (*x.dual[:3, :3], *x.real[:3, 3], *x.real[3, :3])):  # pragma: no cover
        raise ArithmeticError("R^L(l) R^R(r) is not of the form F(M)")
    m = sp.zeros(4, 4)
    m[:3, :3] = x.real[:3, :3]  # F^{-1}: R is the real 3x3 block ...
    m[:3, 3] = x.dual[:3, 3]  # ... and t the eps part of the last column
    m[3, 3] = 1
    return list(m)


def _rotation4d_check_exprs() -> list[sp.Expr]:
    """The upper triangle of S^T S - I (10) and det S (1)."""
    s = sp.Matrix(4, 4, M_SYMS)
    g = s.T * s - sp.eye(4)
    return [*(g[i, j] for i in range(4) for j in range(i, 4)), s.det(method="berkowitz")]


def _screw_function() -> str:
    """(q, q_eps, s = |q_vec|) -> (theta, d, n, m) by identifying (55) with the dual quaternion, (56)-(59).

    cos(theta^/2) = q0 + eps e0 and n^ sin(theta^/2) = q_vec + eps e_vec with theta^ = theta + eps d and
    n^ = n + eps m: |n^| = 1 gives sin(theta^/2) = |q_vec + eps e_vec| (dual root), theta^/2 = atan2(sin, cos)
    (dual) and n^ = (q_vec + eps e_vec) / sin(theta^/2) (dual division).
    """
    s = sp.Symbol("s", positive=True)
    q0, *qv = Q_SYMS
    e0, *ev = QE_SYMS
    sin_half = dsqrt(Dual(s**2, 2 * sum(a * b for a, b in zip(qv, ev))))  # |q_vec + eps e_vec|, real part s
    half = datan2(sin_half, Dual(q0, e0))  # theta^ / 2
    n_hat = [Dual(a, b) / sin_half for a, b in zip(qv, ev)]
    exprs = [2 * half.real, 2 * half.dual, *(x.real for x in n_hat), *(x.dual for x in n_hat)]
    names = ["theta", "d", "n1", "n2", "n3", "m1", "m2", "m3"]
    args = ", ".join(x.name for x in (*Q_SYMS, *QE_SYMS, s))
    lines = [
        f"def screw_map({args}):",
        '    """(theta, d, n1, n2, n3, m1, m2, m3) of theta^ = theta + eps d, n^ = n + eps m, (55)-(59)."""',
    ]
    lines += _assignments(names, exprs, "x", NumPyPrinter({"standard": "python3"}), "    ")
    lines.append(f"    return {', '.join(names)}")
    return "\n".join(lines) + "\n"


@cache
def programs() -> dict[str, str]:
    """Name -> generated source, in the order of the module."""
    p0, p1 = _dq_exprs()
    return {
        "w_of_f": _block_program(
            [*p0, *p1], M_SYMS, "w_of_f", "Rows 0-15: the real part of W(F(M)), rows 16-31 its eps part, (33), (61)."
        ),
        "check_homogeneous": _block_program(
            _homogeneous_check_exprs(),
            M_SYMS,
            "check_homogeneous",
            "Rows 0-5: the upper triangle of R^T R - I; row 6: det R; rows 7-10: last row - (0, 0, 0, 1).",
            expand=False,
        ),
        "w_of_s": _block_program(
            list(cayley_w(sp.Matrix(4, 4, M_SYMS))), M_SYMS, "w_of_s", "The 16 entries w_ij(S) of (61), row-major."
        ),
        "check_rotation4d": _block_program(
            _rotation4d_check_exprs(),
            M_SYMS,
            "check_rotation4d",
            "Rows 0-9: the upper triangle of S^T S - I; row 10: det S.",
        ),
        "homogeneous_of_dq": _block_program(
            _back_exprs(),
            [*Q_SYMS, *QE_SYMS],
            "homogeneous_of_dq",
            "vec(M), row-major, of M = F^{-1}(R^L(l) R^R(r)), l = (q, -q_eps), r = (q, q_eps).",
        ),
        "screw_map": _screw_function(),
        "dq_from_homogeneous_kernel": _dq_scalar_kernel(),
    }


HEADER = '''"""Generated by tools/gen_numeric.py from the symbolic core (derivations.numeric.codegen); do not edit.

Regenerate with ``python tools/gen_numeric.py``; tests/numeric/test_codegen.py checks that this file is current.
Block functions ``fn(a, o)`` take component-major rows ``a`` and write expression k into row k of ``o``;
``dq_from_homogeneous_kernel`` is a per-element loop (compiled with numba by derivations.numeric when installed).
"""

import math

import numpy
import numpy as np

'''


def module_source() -> str:
    """The text of ``derivations/numeric/_generated.py``."""
    return HEADER + "\n\n".join(programs().values())


class BlockProgram(NamedTuple):
    """A generated block function ``fn(a, o)`` with its output row count and constant rows."""

    fn: Callable[[Any, Any], Any]
    n_out: int
    constant_rows: dict[int, float]

    def buffer(self, n: int) -> np.ndarray:
        """An output array (n_out, n) with the constant rows filled."""
        o = np.empty((self.n_out, n))
        for k, v in self.constant_rows.items():
            o[k] = v
        return o


def compile_block(exprs: Sequence[sp.Expr], syms: Sequence[sp.Symbol], name: str) -> BlockProgram:
    """Generate and compile a block function for polynomial expressions (for one-off kernels, e.g. benchmarks).

    >>> x, y = sp.symbols("x y")
    >>> p = compile_block([x * y + 1], [x, y], "f")
    >>> p.fn(np.array([[2.0], [3.0]]), p.buffer(1)).tolist()
    [[7.0]]
    """
    namespace: dict[str, Any] = {"np": np}
    exec(compile(_block_program(exprs, syms, name, name), f"<generated {name}>", "exec"), namespace)  # noqa: S102
    return BlockProgram(namespace[name], namespace[f"{name.upper()}_N_OUT"], namespace[f"{name.upper()}_CONSTANT_ROWS"])
