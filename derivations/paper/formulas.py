"""Reading the printed forms of a manuscript (:mod:`derivations.paper`) as sympy objects.

The paper's LaTeX is read by a small, strict reader for the subset it uses:
bold units (``\\mathbf{A}_1`` -> the noncommutative unit A1), pmatrix/bmatrix,
``\\frac``, ``\\sqrt``, ``\\cos``/``\\sin``, Greek letters, subscripts, decimals
(read exactly as the decimal rationals they denote) and ``\\varepsilon`` (the
dual unit).  The LaTeX is rewritten token by token into sympy syntax and parsed
with ``parse_expr`` (implicit multiplication, no symbol splitting).  Why not
``sympy.parsing.latex.parse_latex``: it makes every symbol commutative, so the
printed A_2 A_1 would be reordered into A_1 A_2 before any check could see it,
and it does not know bold units.  Anything the reader does not understand
raises ValueError: a printed form is never silently half-read.

Units stay symbolic (noncommutative symbols) until :func:`evaluate_units`
replaces them by the matrices of :mod:`derivations.core.algebra`, keeping the
printed order of every product.

>>> read(r"\\mathbf{A}_2 \\mathbf{A}_1")
A2*A1
>>> evaluate_units(read(r"\\mathbf{A}_1 \\mathbf{A}_2")) == evaluate_units(read(r"\\mathbf{A}_3"))
True
>>> read(r"0.5 + 2\\varepsilon")
2*varepsilon + 1/2
"""

from __future__ import annotations

import re
from typing import Any

import sympy as sp
from sympy.parsing.sympy_parser import (
    convert_xor,
    implicit_application,
    implicit_multiplication,
    parse_expr,
    rationalize,
    standard_transformations,
)

from derivations.core.algebra import L_SYMS, R_SYMS
from derivations.core.dual import dual_product, eps, truncate
from derivations.core.units import BOLD_UNIT, Unit, from_latex, units

__all__ = [
    "real_symbol",
    "PLACEHOLDERS",
    "statements",
    "pieces",
    "read",
    "evaluate_units",
    "split_top",
    "UNITS",
    "SYMBOLS",
    "read_table",
    "pmatrices",
]

#: The bold units of the paper with a constant matrix (I, 0, A_i, B_i, D_i, E_i), by symbol name.
UNITS: dict[str, Unit] = {u.name: u for u in units()}

#: The bold names of the matrix-valued quantities Q_0..Q_3 of (18) and K_1..K_4 of (23).
PLACEHOLDERS: dict[str, Unit] = {n: Unit(n) for n in ("Q0", "Q1", "Q2", "Q3", "K1", "K2", "K3", "K4")}

_REAL = ("t", "phi", "theta", "d", "delta", "q", "alpha_1", "alpha_2", "h")
#: Symbols shared with the derivations (same names and assumptions as the sections use).
SYMBOLS: dict[str, sp.Symbol] = {s.name: s for s in (*L_SYMS, *R_SYMS)}
SYMBOLS.update({n: sp.Symbol(n, real=True) for n in _REAL})

_TRANSFORMS = standard_transformations + (implicit_multiplication, implicit_application, convert_xor, rationalize)

_GREEK = ("alpha", "theta", "phi", "delta", "pi")


def _innermost(pattern: str, repl: str, s: str) -> str:
    """Apply a brace-free pattern until nothing changes (innermost \\frac, \\sqrt first)."""
    pat = re.compile(pattern)
    while True:
        new = pat.sub(repl, s)
        if new == s:
            return s
        s = new


def _replace_frac(s: str) -> str:
    return _innermost(r"\\frac\{([^{}]*)\}\{([^{}]*)\}", r"((\1)/(\2))", s)


def _replace_sqrt(s: str) -> str:
    return _innermost(r"\\sqrt\{([^{}]*)\}", r"sqrt(\1)", s)


def _matrix(body: str) -> str:
    rows = [r_.strip() for r_ in body.split(r"\\") if r_.strip()]
    return "Matrix([" + ", ".join("[" + ", ".join(c.strip() for c in row.split("&")) + "]" for row in rows) + "])"


def _to_python(latex: str) -> str:
    s = latex.strip().strip("$").strip().rstrip(".,").strip()
    s = s.replace(r"\left(", "(").replace(r"\right)", ")").replace(r"\left[", "(").replace(r"\right]", ")")
    s = s.replace(r"\Bigg", "").replace(r"\Big", "").replace(r"\,", " ").replace("[", "(").replace("]", ")")
    s = BOLD_UNIT.sub(lambda m: f" {from_latex(m).name} ", s)
    # inline fractions: the paper writes d/2\delta for d/(2 delta); read it so
    s = re.sub(r"/(\d+)\s*\\delta(?![a-zA-Z])", r"/(\1 delta)", s)
    s = s.replace(r"\varepsilon", " varepsilon ")
    s = re.sub(r"\\hat\{([a-z])\}_([xyz])", r" \1hat_\2 ", s)
    s = re.sub(r"\\hat\{\\theta\}", " thetahat ", s)
    for g in _GREEK:
        s = re.sub(rf"\\{g}(?![a-zA-Z])", f" {g}", s)
    s = re.sub(r"\\(cos|sin)\b", r" \1", s)
    # subscripts: x_0, x_{11}, alpha_1 -> identifiers, spaced for implicit multiplication; braced powers
    # x^{2} -> x**(2) (before fractions, so that \frac{2 t}{t^{2} + 1} is brace-free inside)
    s = re.sub(r"([a-zA-Z]+)_\{([0-9a-z]+)\}", r" \1__\2 ", s)
    s = re.sub(r"([a-zA-Z]+)_([0-9a-z])", r" \1_\2 ", s).replace("__", "_")
    s = re.sub(r"\^\{([^{}]*)\}", r"**(\1)", s)
    s = _replace_sqrt(s)
    s = _replace_frac(s)
    s = _replace_sqrt(s)
    s = re.sub(r"\^\{([^{}]*)\}", r"**(\1)", s)
    s = re.sub(r"\^(\w)", r"**\1", s)
    s = s.replace(r"\cdot", "*").replace(r"\quad", " ")

    def bracket(m: re.Match[str]) -> str:
        rows = [r_.strip() for r_ in m.group(1).split(r"\\") if r_.strip()]
        return "(" + ")*(".join(rows) + ")"

    s = re.sub(r"\\begin\{pmatrix\}(.*?)\\end\{pmatrix\}", lambda m: _matrix(m.group(1)), s, flags=re.S)
    # the twofold brackets of (30), (31), (34), (54): [left \\ right] is the product of the two factors
    s = re.sub(r"\\begin\{bmatrix\}(.*?)\\end\{bmatrix\}", bracket, s, flags=re.S)
    s = s.replace("{", "(").replace("}", ")")
    if "\\" in s:
        bad = re.search(r"\\[a-zA-Z]+", s)
        raise ValueError(f"cannot read printed LaTeX: unknown command {bad.group(0) if bad else s!r} in {latex!r}")
    # single letters adjacent to digits/identifiers, e.g. "2t" -> "2 t"
    s = re.sub(r"(\d)([a-zA-Z])", r"\1 \2", s)
    return s


def read(latex: str, _placeholders: dict[str, sp.Symbol] | None = None) -> Any:
    r"""Read one printed expression (no top-level '='): scalar, unit expression or Matrix.

    >>> read(r"\frac{1}{\sqrt{t^2 + 1}} \begin{pmatrix} 1 & -t \\ t & 1 \end{pmatrix}")[0, 1]
    -t/sqrt(t**2 + 1)
    >>> read(r"\unknown{x}")
    Traceback (most recent call last):
    ...
    ValueError: cannot read printed LaTeX: unknown command '\\unknown' in '\\unknown{x}'
    >>> read("1 +")
    Traceback (most recent call last):
    ...
    ValueError: cannot read printed LaTeX '1 +' (as '1 +'): invalid syntax (<string>, line 1)
    """
    py = _to_python(latex)
    local: dict[str, Any] = {"Matrix": sp.Matrix, "sqrt": sp.sqrt, "cos": sp.cos, "sin": sp.sin, "pi": sp.pi}
    local.update(UNITS)
    local.update(PLACEHOLDERS)
    local.update(SYMBOLS)
    local["varepsilon"] = eps
    local.update(_placeholders or {})
    try:
        value = parse_expr(py, local_dict=local, transformations=_TRANSFORMS)
    except (SyntaxError, TypeError, sp.SympifyError, TokenError) as exc:
        raise ValueError(f"cannot read printed LaTeX {latex!r} (as {py!r}): {exc}") from None
    return _realify(value)


def read_with(latex: str, names: dict[str, Any], *, dual: bool = False) -> Any:
    r"""Read a printed expression in which the LaTeX tokens ``names`` stand for given values (kept in order).

    Each token (matched literally, longest first) becomes a noncommutative placeholder, so the printed
    order of a product is kept; the placeholders and the units are then replaced by their values.  A
    token mapped to ``""`` is dropped (e.g. the ellipsis of a product once its last factor is named).
    With ``dual=True`` every product is reduced modulo eps**2 as it is formed (dual matrices).

    >>> import sympy as sp
    >>> X = sp.Matrix([[0, 1], [1, 0]])
    >>> read_with(r"\mathbf{R}^L \mathbf{R}^L", {r"\mathbf{R}^L": X})
    Matrix([
    [1, 0],
    [0, 1]])
    """
    text = latex
    values: dict[sp.Symbol, Any] = {}
    for k, token in enumerate(sorted(names, key=len, reverse=True)):
        if names[token] == "":
            text = text.replace(token, " ")
            continue
        ph = sp.Symbol(f"Placeholder{chr(65 + k // 26)}{chr(65 + k % 26)}", commutative=False)
        if token in text:
            text = text.replace(token, f" {ph.name} ")
            values[ph] = names[token]
    value = read(text, _placeholders={ph.name: ph for ph in values})
    return evaluate_units(value, symbols=values, dual=dual)


def _realify(value: Any) -> Any:
    """Every scalar symbol of the paper is real: give read symbols the assumptions the sections use."""
    if not isinstance(value, (sp.Basic, sp.MatrixBase)):
        return value
    free = value.free_symbols
    swap = {x: real_symbol(x.name) for x in free if x.is_commutative and x != eps and x.is_real is not True}
    return value.xreplace(swap) if swap else value


def real_symbol(name: str) -> sp.Symbol:
    """The real symbol named ``name``: the one convention shared by the reader and the derivations."""
    return SYMBOLS.get(name) or sp.Symbol(name, real=True)


try:  # tokenize errors surface as TokenError from parse_expr
    from tokenize import TokenError
except ImportError:  # pragma: no cover
    TokenError = SyntaxError  # type: ignore[misc,assignment]


def _outside_matrices(s: str, old: str, new: str) -> str:
    out, k, env = "", 0, 0
    while k < len(s):
        if s.startswith(r"\begin{pmatrix}", k) or s.startswith(r"\begin{bmatrix}", k):
            env += 1
        elif s.startswith(r"\end{pmatrix}", k) or s.startswith(r"\end{bmatrix}", k):
            env -= 1
        if env == 0 and s.startswith(old, k):
            out += new
            k += len(old)
            continue
        out += s[k]
        k += 1
    return out


def pieces(latex: str) -> list[str]:
    r"""The '='-separated members of a printed display, equation tag, aligned layout and line breaks removed.

    >>> pieces(r"\mathbf{R}^L = l_0 \mathbf{I} + l_1 \mathbf{A}_1 \quad (7)")
    ['\\mathbf{R}^L', 'l_0 \\mathbf{I} + l_1 \\mathbf{A}_1']
    """
    s = re.sub(r"\\quad \(\d+\)", "", latex.strip())
    s = s.replace(r"\begin{aligned}", "").replace(r"\end{aligned}", "")
    s = _outside_matrices(s, "&", " ")
    s = _outside_matrices(s, r"\\", " ")
    return [p for p in split_top(s.strip()) if p]


def statements(latex: str) -> list[list[str]]:
    r"""A display of several comma-separated statements (a = b, c = d, ...) as lists of '='-members.

    >>> statements(r"\mathbf{B}_1 = \mathbf{D}_1 \mathbf{A}_1, \quad \text{and} \quad \mathbf{B}_3 = x.")
    [['\\mathbf{B}_1', '\\mathbf{D}_1 \\mathbf{A}_1'], ['\\mathbf{B}_3', 'x']]
    """
    s = re.sub(r"\\quad \(\d+\)", "", latex.strip())
    s = s.replace(r"\begin{aligned}", "").replace(r"\end{aligned}", "").replace(r"\text{and}", " ")
    s = _outside_matrices(s, "&", " ")
    s = _outside_matrices(s, r"\\", " ")
    s = s.replace(r"\quad", " ").strip().rstrip(".").strip()
    out = []
    for st in split_top(s, ","):
        if st.strip():
            out.append([p for p in split_top(st.strip()) if p])
    return out


def split_top(latex: str, sep: str = "=") -> list[str]:
    """Split at a separator outside braces/parentheses/environments (for chains a = b = c).

    >>> split_top(r"\\mathbf{A}_1^2 = \\mathbf{A}_2^2 = -\\mathbf{I}")
    ['\\\\mathbf{A}_1^2', '\\\\mathbf{A}_2^2', '-\\\\mathbf{I}']
    """
    parts, depth, env, cur, k = [], 0, 0, "", 0
    while k < len(latex):
        if latex.startswith(r"\begin", k):
            env += 1
        elif latex.startswith(r"\end", k):
            env -= 1
        c = latex[k]
        if c in "{([":
            depth += 1
        elif c in "})]":
            depth -= 1
        if latex.startswith(sep, k) and depth == 0 and env == 0:
            parts.append(cur.strip())
            cur = ""
            k += len(sep)
            continue
        cur += c
        k += 1
    parts.append(cur.strip())
    return parts


def evaluate_units(
    expr: Any, extra: dict[str, Any] | None = None, symbols: dict[sp.Symbol, Any] | None = None, dual: bool = False
) -> Any:
    """Replace the noncommutative units by their matrices, keeping the printed order of products.

    >>> evaluate_units(read(r"\\mathbf{A}_1^2")) == -evaluate_units(read(r"\\mathbf{I}"))
    True
    >>> x = sp.Symbol("X", commutative=False)  # a name standing for a scalar, in a matrix's cell
    >>> evaluate_units(sp.Matrix([[x, 1]]), symbols={x: 2})
    Matrix([[2, 1]])
    """
    table: dict[sp.Symbol, Any] = {u: u.matrix for u in UNITS.values()}
    for name, value in (extra or {}).items():
        table[PLACEHOLDERS[name]] = value
    table.update(symbols or {})

    def ev(e: Any) -> Any:
        if isinstance(e, sp.MatrixBase):
            if not any(x.free_symbols & set(table) for x in e if isinstance(x, sp.Basic)):
                return sp.ImmutableMatrix(e)
            cells = [[ev(e[i, j]) for j in range(e.shape[1])] for i in range(e.shape[0])]
            if not any(isinstance(c, sp.MatrixBase) for row in cells for c in row):
                return sp.ImmutableMatrix(cells)
            # a block matrix such as (R t; 0^T 1): scalars are 1 x 1 blocks
            blocks = [[c if isinstance(c, sp.MatrixBase) else sp.Matrix([[c]]) for c in row] for row in cells]
            try:
                return sp.ImmutableMatrix(sp.BlockMatrix(blocks).as_explicit())
            except ValueError as exc:
                raise ValueError(f"the blocks of {e} do not fit together: {exc}") from None
        if e in table:
            return table[e]
        if not isinstance(e, sp.Basic) or not (e.free_symbols & set(table)):
            return e
        if isinstance(e, sp.Add):
            out = None
            for a in e.args:
                v = ev(a)
                out = v if out is None else out + v
            return out
        if isinstance(e, sp.Mul):
            out = sp.Integer(1)
            for a in e.args:  # nc args keep their printed order
                v = ev(a)
                if dual and isinstance(out, sp.MatrixBase) and isinstance(v, sp.MatrixBase):
                    out = dual_product(out, v)  # (real, dual) pairs: every intermediate stays linear in eps
                else:
                    out = truncate(out * v) if dual else out * v
            return out
        if isinstance(e, sp.Pow):
            base = ev(e.base)
            if isinstance(base, sp.MatrixBase):
                if not e.exp.is_Integer:
                    raise ValueError(f"cannot raise a matrix to the power {e.exp} in {e}")
                return base ** int(e.exp)
            return base**e.exp
        raise ValueError(f"cannot evaluate units in {e}")

    if isinstance(expr, sp.Symbol) and expr in table:  # a single named value is returned as given
        return table[expr]
    v = ev(expr)
    if isinstance(v, sp.MatrixBase):
        return sp.ImmutableMatrix(v.applyfunc(sp.expand))
    return v


def pmatrices(latex: str) -> list[str]:
    """The pmatrix environments of a printed string, in order (for table rows).

    >>> len(pmatrices(r"\\begin{pmatrix} 1 \\end{pmatrix} = \\begin{pmatrix} 2 \\end{pmatrix}"))
    2
    """
    return re.findall(r"\\begin\{pmatrix\}.*?\\end\{pmatrix\}", latex, flags=re.S)


def read_table(rows: tuple[tuple[str, ...], ...]) -> dict[tuple[str, str], Any]:
    """A product table as {(row unit, column unit): printed entry}, entries as unit expressions.

    >>> from derivations.paper import shipped
    >>> read_table(shipped().resolve("(12)").cells)[("A1", "A2")]
    A3
    """
    header = [str(read(c)) for c in rows[0][1:]]
    out: dict[tuple[str, str], Any] = {}
    for row in rows[1:]:
        left = str(read(row[0]))
        if len(row) != len(header) + 1:
            raise ValueError(f"table row {row!r} has {len(row) - 1} entries, header has {len(header)}")
        for col, cell in zip(header, row[1:]):
            out[(left, col)] = read(cell)
    return out
