"""A focused mutation harness: seed errors into the core and the transcribed paper, check the tests catch them.

Usage::

    python tools/mutate.py                 # every mutant, 2 workers; prints killed/total and the survivors
    python tools/mutate.py --list          # the mutants only (id, file, what is changed), nothing is run
    python tools/mutate.py --only cayley   # mutants whose id or description contains the substring
    python tools/mutate.py --jobs 1 --timeout 600 --paper --report mutation.json

Each mutant is a textual edit ``(file, exact original snippet, replacement, description)`` generated from the
current sources: sign flips and entry swaps in the isoclinic matrices (2)(3) and the derived units, E_SIGNS,
the D_i definitions, the Hamilton product, the dual arithmetic, Cayley's factorization (60)-(65), the map F of
(33) and the motions, and the printed tables and displays (``derivations/printed.py``).  The original snippet
is the smallest run of whole lines around the edit that occurs exactly once in its file; every mutated file is
compiled before it is used, so no mutant is "killed" by a syntax error of the harness.

Each mutant runs in its own temporary copy of the repository (``derivations/``, ``tests/``, ``pyproject.toml``,
``build_paper_tables.py``, taken once from the working tree when the run starts; the real files are never
written), with::

    python -m pytest -x -q -p no:cacheprovider -rfE tests/test_claims.py tests/test_core.py
        tests/test_printed.py tests/test_properties.py tests/test_bad_input.py [tests/test_mutation_killers.py]
        tests/test_build.py::test_every_fragment_matches_its_golden
        --deselect tests/test_properties.py::test_report_json_is_identical_across_hash_seeds_and_runs

(the deselected test checks determinism with two fresh processes; a mutant cannot make the build
non-deterministic, and it would add 30 s to each mutant).  A mutant is *killed* when that command fails (or
exceeds ``--timeout``, reported separately); the first failing test is shown.  The unmutated copy is run
first and must pass.

The paper text is *not* visible to the copies unless ``--paper`` is given: ``tests/test_printed.py``'s
verbatim check would otherwise kill every mutant of ``printed.py`` by a plain string comparison, and the point
is to see whether the claims' proofs (and the goldens) catch a wrong printed sign.

Survivors are listed with their description; a survivor in ``EQUIVALENT`` is printed with the reason it is
equivalent (a listed mutant that is killed is reported as a wrong explanation and fails the run).  Exit status
0 when killed / total >= 95 % and every survivor is explained, 1 otherwise, 2 for bad arguments.

Expected run time here (2 cores, 2 workers): 316 mutants in about 27 minutes (median 9 s per mutant, up to
~45 s for one that survives until the golden comparison; a mutant that stops the package from importing dies
in ~1 s); the unmutated baseline takes ~16 s.  ``--only`` runs a subset.  Figures: docs/mutation.md.
"""

from __future__ import annotations

import argparse
import ast
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT.parent / "shared" / "paper" / "000_a42d5af4fc59ebc4.txt"
COPIED = ("derivations", "tests", "pyproject.toml", "build_paper_tables.py")
IGNORED = shutil.ignore_patterns("__pycache__", "*.pyc", ".hypothesis", ".pytest_cache", ".ipynb_checkpoints")

TEST_FILES = (
    "tests/test_claims.py",
    "tests/test_core.py",
    "tests/test_printed.py",
    "tests/test_properties.py",
    "tests/test_bad_input.py",
)
KILLERS = "tests/test_mutation_killers.py"
GOLDEN = "tests/test_build.py::test_every_fragment_matches_its_golden"
DESELECTED = ("tests/test_properties.py::test_report_json_is_identical_across_hash_seeds_and_runs",)
TARGET = 0.95


@dataclass(frozen=True)
class Mutant:
    """One seeded error: replace ``original`` (occurring exactly once in ``file``) by ``replacement``."""

    id: str
    file: str
    original: str
    replacement: str
    description: str

    def apply(self, text: str) -> str:
        n = text.count(self.original)
        if n != 1:
            raise ValueError(f"{self.id}: the original snippet occurs {n} times in {self.file}, not once")
        return text.replace(self.original, self.replacement)

    def diff(self, width: int = 36) -> str:
        """The changed region with a little context: ``...ctx[old -> new]ctx...``."""
        a, b = self.original, self.replacement
        p = 0
        while p < min(len(a), len(b)) and a[p] == b[p]:
            p += 1
        s = 0
        while s < min(len(a), len(b)) - p and a[len(a) - 1 - s] == b[len(b) - 1 - s]:
            s += 1
        old, new = a[p : len(a) - s], b[p : len(b) - s]
        pre, post = a[max(0, p - width) : p], a[len(a) - s : len(a) - s + width]
        return " ".join(f"{pre}[{old} -> {new}]{post}".split())


#: Mutants that no test can kill because they do not change what the code computes, with the reason.
EQUIVALENT: dict[str, str] = {
    "algebra/D1/B1*A1^-1": (
        "B1 A1^-1 = (A1 B1^-1)^-1 = D1^-1 = D1: A_i and B_j commute (14), and D1^2 = I (16); concretely "
        "A1^-1 = -A1 and B1^-1 = -B1, so both products are -A1 B1 = -B1 A1, the same matrix entry for entry."
    ),
    "cayley/exact/(65)-at-pivot-row": (
        "At the pivot row k = i, (65) gives w_ij / (4 r_{j-1}) with r_{j-1} = w_ij / (4 l_{i-1}) from (64): "
        "l_{i-1} itself, for every input.  The exact path tidies both with cancel, which returns the same "
        "canonical expression (checked on rational and radical inputs, e.g. sqrt(sqrt(3) + 2)/2), so using "
        "(65) for every k instead of keeping the root of (63) at k = i changes no output."
    ),
    "cayley/float/(65)-at-pivot-row": (
        "As for the exact path: ll[i] = p[i, j] / (p[i, j] / l_i) = l_i up to one rounding (|error| <= 2 ulp), "
        "far below every float tolerance (1e-9 .. 1e-12) of the tests; the mutant only drops the overwrite."
    ),
}


# ----------------------------------------------------------------------------- building mutants from spans


class _Source:
    """A source file of the snapshot, with absolute offsets for ast nodes and unique-snippet mutants."""

    def __init__(self, base: Path, rel: str) -> None:
        self.rel = rel
        self.text = (base / rel).read_text(encoding="utf-8")
        self.tree = ast.parse(self.text) if rel.endswith(".py") else ast.Module(body=[], type_ignores=[])
        self._starts = [0]
        for line in self.text.splitlines(keepends=True):
            self._starts.append(self._starts[-1] + len(line))

    def offset(self, lineno: int, col_bytes: int) -> int:
        line = self.text[self._starts[lineno - 1] : self._starts[lineno]]
        return self._starts[lineno - 1] + len(line.encode("utf-8")[:col_bytes].decode("utf-8"))

    def span(self, node: ast.AST) -> tuple[int, int]:
        return self.offset(node.lineno, node.col_offset), self.offset(node.end_lineno, node.end_col_offset)

    def seg(self, node: ast.AST) -> str:
        a, b = self.span(node)
        return self.text[a:b]

    def find(self, fragment: str, occurrence: int = 0) -> tuple[int, int]:
        at = -1
        for _ in range(occurrence + 1):
            at = self.text.find(fragment, at + 1)
            if at < 0:
                raise LookupError(f"{self.rel}: fragment {fragment!r} (occurrence {occurrence}) not found")
        return at, at + len(fragment)

    def _line_of(self, offset: int) -> int:
        lo, hi = 0, len(self._starts) - 1
        while lo < hi - 1:
            mid = (lo + hi) // 2
            if self._starts[mid] <= offset:
                lo = mid
            else:
                hi = mid
        return lo

    def mutant(self, mid: str, edits: list[tuple[int, int, str]], description: str) -> Mutant:
        """Apply ``edits`` (absolute [start, end) -> new, non-overlapping) and cut a unique whole-line snippet."""
        edits = sorted(edits)
        first, last = self._line_of(edits[0][0]), self._line_of(max(max(e[1] - 1, e[0]) for e in edits))
        n_lines = len(self._starts) - 1
        grow_up = True
        while True:
            a, b = self._starts[first], self._starts[last + 1]
            original = self.text[a:b]
            if self.text.count(original) == 1 or (first == 0 and last == n_lines - 1):
                break
            if (grow_up and first > 0) or last == n_lines - 1:
                first -= 1
            else:
                last += 1
            grow_up = not grow_up
        pieces, at = [], a
        for s, e, new in edits:
            pieces += [self.text[at:s], new]
            at = e
        pieces.append(self.text[at:b])
        replacement = "".join(pieces)
        if replacement == original:
            raise ValueError(f"{mid}: the edit changes nothing")
        m = Mutant(mid, self.rel, original, replacement, description)
        if self.rel.endswith(".py"):
            compile(m.apply(self.text), self.rel, "exec")  # a harness bug must not pass for a killed mutant
        else:
            m.apply(self.text)
        return m

    def text_mutant(self, mid: str, fragment: str, new: str, description: str, occurrence: int = 0) -> Mutant:
        s, e = self.find(fragment, occurrence)
        return self.mutant(mid, [(s, e, new)], description)


def _function(tree: ast.AST, name: str) -> ast.FunctionDef:
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef) and node.name == name:
            return node
    raise LookupError(f"function {name} not found")


def _matrix_rows(node: ast.AST, n: int) -> list[list[ast.expr]]:
    """The first list literal of n lists of n entries under node (a matrix written out row by row)."""
    for sub in ast.walk(node):
        if (
            isinstance(sub, ast.List)
            and len(sub.elts) == n
            and all(isinstance(r, ast.List) and len(r.elts) == n for r in sub.elts)
        ):
            return [list(r.elts) for r in sub.elts]  # type: ignore[attr-defined]
    raise LookupError(f"no {n}x{n} list literal found")


def _negated(src: str) -> str:
    src = src.strip()
    if src.startswith("-"):
        return src[1:].lstrip()
    return "-" + src if re.fullmatch(r"[\w.]+", src) else f"-({src})"


def _assigned(tree: ast.AST, name: str) -> ast.expr:
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == name for t in node.targets):
            return node.value
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and node.target.id == name:
            return node.value  # type: ignore[return-value]
    raise LookupError(f"{name} is not assigned")


# ----------------------------------------------------------------------------- the mutants, file by file


def _algebra(src: _Source) -> Iterator[Mutant]:
    for fname, tag in (("left_isoclinic", "(2)"), ("right_isoclinic", "(3)")):
        rows = _matrix_rows(_function(src.tree, fname), 4)
        for i, row in enumerate(rows):
            for j, entry in enumerate(row):
                s, e = src.span(entry)
                yield src.mutant(
                    f"algebra/{fname}[{i + 1},{j + 1}]/flip",
                    [(s, e, _negated(src.seg(entry)))],
                    f"{fname} {tag}: flip the sign of entry ({i + 1}, {j + 1}) = {src.seg(entry)}",
                )
        for i, row in enumerate(rows):  # swap the two off-diagonal entries (i, i+1), (i, i+2) of each row
            j1, j2 = (i + 1) % 4, (i + 2) % 4
            (s1, e1), (s2, e2) = src.span(row[j1]), src.span(row[j2])
            yield src.mutant(
                f"algebra/{fname}[{i + 1}]/swap{j1 + 1}{j2 + 1}",
                [(s1, e1, src.seg(row[j2])), (s2, e2, src.seg(row[j1]))],
                f"{fname} {tag}: swap entries ({i + 1}, {j1 + 1}) and ({i + 1}, {j2 + 1}) of row {i + 1}",
            )
    # exchange A_i and B_i
    left_rows = _matrix_rows(_function(src.tree, "left_isoclinic"), 4)
    right_rows = _matrix_rows(_function(src.tree, "right_isoclinic"), 4)
    edits = []
    for lrow, rrow in zip(left_rows, right_rows):
        s = src.span(rrow[0])[0]
        e = src.span(rrow[-1])[1]
        edits.append((s, e, ", ".join(src.seg(x) for x in lrow)))
    yield src.mutant("algebra/right_isoclinic/=left", edits, "B = A: right_isoclinic (3) returns the matrix of (2)")
    a = src.find("_A_all = _read_off(left_isoclinic(L_SYMS), L_SYMS)")
    b = src.find("_B_all = _read_off(right_isoclinic(R_SYMS), R_SYMS)")
    yield src.mutant(
        "algebra/A<->B",
        [
            (a[0], a[1], "_A_all = _read_off(right_isoclinic(L_SYMS), L_SYMS)"),
            (b[0], b[1], "_B_all = _read_off(left_isoclinic(R_SYMS), R_SYMS)"),
        ],
        "exchange A_i and B_i: A_i read off (3), B_i read off (2)",
    )
    yield src.text_mutant(
        "algebra/B=A", 'PaperIndexed("B", _B_all[1:])', 'PaperIndexed("B", _A_all[1:])', "B = A: B_i are the A_i"
    )
    # E_SIGNS
    table = _assigned(src.tree, "E_SIGNS")
    for k, row in enumerate(table.elts):  # type: ignore[attr-defined]
        for m, entry in enumerate(row.elts):
            s, e = src.span(entry)
            yield src.mutant(
                f"algebra/E_SIGNS[{k + 1}][{m}]/flip",
                [(s, e, _negated(src.seg(entry)))],
                f"E_SIGNS: flip the sign of {['I', 'D1', 'D2', 'D3'][m]} in E_{k + 1} ({19 + k})",
            )
    # the D_i definitions
    yield src.text_mutant(
        "algebra/D2/sign",
        "ImmutableMatrix(-A_[2] * B_[2].inv())",
        "ImmutableMatrix(A_[2] * B_[2].inv())",
        "D2 = +A2 B2^-1 (drop the minus of the definition)",
    )
    yield src.text_mutant(
        "algebra/D1/sign",
        "ImmutableMatrix(A_[1] * B_[1].inv())",
        "ImmutableMatrix(-A_[1] * B_[1].inv())",
        "D1 = -A1 B1^-1",
    )
    yield src.text_mutant(
        "algebra/D3/sign",
        "ImmutableMatrix(A_[3] * B_[3].inv())",
        "ImmutableMatrix(-A_[3] * B_[3].inv())",
        "D3 = -A3 B3^-1",
    )
    yield src.text_mutant(
        "algebra/D1/B1*A1^-1",
        "ImmutableMatrix(A_[1] * B_[1].inv())",
        "ImmutableMatrix(B_[1] * A_[1].inv())",
        "D1 = B1 A1^-1 (roles of A1 and B1 exchanged)",
    )
    yield src.text_mutant(
        "algebra/E/quarter",
        "Rational(1, 4) * (s[0]",
        "Rational(1, 2) * (s[0]",
        "E_k = (1/2)(...) instead of (1/4)(...)",
    )
    q_signs = _assigned(_function(src.tree, "q_terms"), "signs")
    for k, entry in enumerate(q_signs.elts):  # type: ignore[attr-defined]
        s, e = src.span(entry)
        yield src.mutant(
            f"algebra/q_terms/sign{k + 1}",
            [(s, e, _negated(src.seg(entry)))],
            f"q_terms (18): flip the sign s_{k + 1} of Q_{k + 1}",
        )
    # the Hamilton product
    qp = _function(src.tree, "quaternion_product")
    comps = next(
        n
        for n in ast.walk(qp)
        if isinstance(n, ast.Tuple) and len(n.elts) == 4 and all(isinstance(x, ast.BinOp) for x in n.elts)
    )
    for c, comp in enumerate(comps.elts):
        terms: list[ast.expr] = []
        node = comp
        while isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Add, ast.Sub)):
            terms.insert(0, node.right)
            node = node.left
        terms.insert(0, node)
        for k in range(1, 4):
            gap = (src.span(terms[k - 1])[1], src.span(terms[k])[0])
            op = src.text[gap[0] : gap[1]]
            flipped = op.replace("-", "+") if "-" in op else op.replace("+", "-")
            if k in ((c % 3) + 1, ((c + 1) % 3) + 1):  # two sign flips per component
                yield src.mutant(
                    f"algebra/quaternion_product[{c}]/flip{k}",
                    [(gap[0], gap[1], flipped)],
                    f"Hamilton product: flip the sign of term {k + 1} of component {c}",
                )
        last = 3 - (c % 3)
        yield src.mutant(
            f"algebra/quaternion_product[{c}]/drop{last}",
            [(src.span(terms[last - 1])[1], src.span(terms[last])[1], "")],
            f"Hamilton product: drop term {last + 1} of component {c}",
        )


def _dual(src: _Source) -> Iterator[Mutant]:
    t = src.text_mutant
    yield t(
        "dual/mul/dual-sign",
        "self.real * o.dual + self.dual * o.real)",
        "self.real * o.dual - self.dual * o.real)",
        "Dual.__mul__: dual part a d - b c",
    )
    yield t(
        "dual/mul/drop-ad",
        "Dual(self.real * o.real, self.real * o.dual + self.dual * o.real)",
        "Dual(self.real * o.real, self.dual * o.real)",
        "Dual.__mul__: drop a d from the dual part",
    )
    yield t(
        "dual/mul/drop-bc",
        "Dual(self.real * o.real, self.real * o.dual + self.dual * o.real)",
        "Dual(self.real * o.real, self.real * o.dual)",
        "Dual.__mul__: drop b c from the dual part",
    )
    yield t(
        "dual/mul/eps2=1",
        "Dual(self.real * o.real, self.real",
        "Dual(self.real * o.real + self.dual * o.dual, self.real",
        "Dual.__mul__: eps**2 = 1 (real part a c + b d)",
    )
    yield t(
        "dual/inverse/sign",
        "Dual(1 / self.real, -self.dual / self.real**2)",
        "Dual(1 / self.real, self.dual / self.real**2)",
        "Dual.inverse: +b/a**2",
    )
    yield t(
        "dual/inverse/power",
        "Dual(1 / self.real, -self.dual / self.real**2)",
        "Dual(1 / self.real, -self.dual / self.real)",
        "Dual.inverse: -b/a instead of -b/a**2",
    )
    yield t(
        "dual/inverse/no-check",
        "if not _is_nonzero(self.real):\n            raise ZeroDivisionError",
        "if False:\n            raise ZeroDivisionError",
        "Dual.inverse: no zero check",
    )
    yield t(
        "dual/pow/drop-n",
        "n * self.real ** (n - 1) * self.dual",
        "self.real ** (n - 1) * self.dual",
        "Dual.__pow__: dual part a**(n-1) b (drop n)",
    )
    yield t(
        "dual/pow/exponent",
        "n * self.real ** (n - 1) * self.dual",
        "n * self.real**n * self.dual",
        "Dual.__pow__: dual part n a**n b",
    )
    yield t("dual/pow/negative", "return (self ** (-n)).inverse()", "return self ** (-n)", "Dual.__pow__: x**-n = x**n")
    yield t(
        "dual/dsqrt/half",
        "Dual(root, d.dual / (2 * root))",
        "Dual(root, d.dual / root)",
        "dsqrt: b / sqrt(a) (drop the 1/2)",
    )
    yield t(
        "dual/dsqrt/sign",
        "Dual(root, d.dual / (2 * root))",
        "Dual(root, -d.dual / (2 * root))",
        "dsqrt: dual part negated",
    )
    yield t(
        "dual/dsqrt/root",
        "Dual(root, d.dual / (2 * root))",
        "Dual(-root, d.dual / (2 * root))",
        "dsqrt: the negative root",
    )
    yield t(
        "dual/apply/sign",
        "self.dual * sp.diff(fx, x).subs(x, self.real)",
        "-self.dual * sp.diff(fx, x).subs(x, self.real)",
        "Dual.apply: f(a) - eps b f'(a)",
    )
    yield t(
        "dual/apply/no-derivative",
        "self.dual * sp.diff(fx, x).subs(x, self.real)",
        "self.dual * fx.subs(x, self.real)",
        "Dual.apply: f(a) + eps b f(a)",
    )
    yield t(
        "dual/dsin/cos", "return Dual.lift(x).apply(sp.sin)", "return Dual.lift(x).apply(sp.cos)", "dsin computes cos"
    )
    yield t(
        "dual/dcos/sin", "return Dual.lift(x).apply(sp.cos)", "return Dual.lift(x).apply(sp.sin)", "dcos computes sin"
    )
    yield t(
        "dual/datan2/sign",
        "(xx.real * yy.dual - yy.real * xx.dual) / den",
        "(xx.real * yy.dual + yy.real * xx.dual) / den",
        "datan2: dual part with + instead of -",
    )
    yield t(
        "dual/dacos/sign",
        "sp.radsimp(-d.dual / sp.sqrt(den))",
        "sp.radsimp(d.dual / sp.sqrt(den))",
        "dacos: +b/sqrt(1-a**2)",
    )
    yield t(
        "dual/truncate/sign",
        "poly.coeff_monomial(1) + eps * poly.coeff_monomial(eps))",
        "poly.coeff_monomial(1) - eps * poly.coeff_monomial(eps))",
        "truncate: a - eps b",
    )
    yield t(
        "dual/truncate/drop-eps",
        "sp.expand(poly.coeff_monomial(1) + eps * poly.coeff_monomial(eps))",
        "sp.expand(poly.coeff_monomial(1))",
        "truncate: drop the eps term",
    )
    yield t(
        "dual/truncate/swap",
        "poly.coeff_monomial(1) + eps * poly.coeff_monomial(eps))",
        "poly.coeff_monomial(eps) + eps * poly.coeff_monomial(1))",
        "truncate: real and dual parts exchanged",
    )
    yield t(
        "dual/split/degree",
        "if poly.degree() > 1:",
        "if poly.degree() > 2:",
        "split_dual: accepts eps**2 terms (and drops them)",
    )
    yield t(
        "dual/split/sign",
        "b = poly.coeff_monomial(eps)",
        "b = -poly.coeff_monomial(eps)",
        "split_dual: dual part negated",
    )
    yield t(
        "dual/expr/sign",
        "sp.expand(self.real) + eps * sp.expand(self.dual)",
        "sp.expand(self.real) - eps * sp.expand(self.dual)",
        "Dual.expr: a - eps b",
    )
    yield t("dual/sub", "return self + (-Dual.lift(other))", "return self + Dual.lift(other)", "Dual.__sub__ adds")
    yield t(
        "dual/neg", "Dual(-self.real, -self.dual)", "Dual(-self.real, self.dual)", "Dual.__neg__ keeps the dual part"
    )
    yield t(
        "dual/rsub",
        "return Dual.lift(other) - self",
        "return self - Dual.lift(other)",
        "Dual.__rsub__: x - y instead of y - x",
    )
    yield t(
        "dual/eq/ignores-dual",
        "sp.expand(self.real - o.real) == 0 and sp.expand(self.dual - o.dual) == 0",
        "sp.expand(self.real - o.real) == 0",
        "Dual.__eq__ ignores the dual part",
    )
    yield t(
        "dual/is_nonzero",
        "return z.is_zero is False",
        "return z.is_zero is not True",
        "_is_nonzero: undecidable counts as nonzero",
    )
    yield t(
        "dual/matmul/sign",
        "self.real * other.dual + self.dual * other.real)",
        "self.real * other.dual - self.dual * other.real)",
        "DualMatrix @: dual part A0 B1 - A1 B0",
    )
    yield t(
        "dual/matmul/drop-A0B1",
        "ImmutableMatrix(self.real * other.dual + self.dual * other.real)",
        "ImmutableMatrix(self.dual * other.real)",
        "DualMatrix @: drop A0 B1",
    )
    yield t(
        "dual/matmul/drop-A1B0",
        "ImmutableMatrix(self.real * other.dual + self.dual * other.real)",
        "ImmutableMatrix(self.real * other.dual)",
        "DualMatrix @: drop A1 B0",
    )
    yield t(
        "dual/matmul/order",
        "ImmutableMatrix(self.real * other.real),",
        "ImmutableMatrix(other.real * self.real),",
        "DualMatrix @: real part B0 A0",
    )
    yield t(
        "dual/matrix-add",
        "ImmutableMatrix(self.dual + other.dual))",
        "ImmutableMatrix(self.dual - other.dual))",
        "DualMatrix +: dual parts subtracted",
    )
    yield t(
        "dual/matrix-sub",
        "ImmutableMatrix(self.dual - other.dual))",
        "ImmutableMatrix(self.dual + other.dual))",
        "DualMatrix -: dual parts added",
    )
    yield t(
        "dual/matrix-T",
        "DualMatrix(self.real.T, self.dual.T)",
        "DualMatrix(self.real.T, self.dual)",
        "DualMatrix.T: dual part not transposed",
    )
    yield t(
        "dual/dual_product/order",
        "acc = acc @ DualMatrix.from_matrix(f)",
        "acc = DualMatrix.from_matrix(f) @ acc",
        "dual_product multiplies in reverse order",
    )


def _cayley(src: _Source) -> Iterator[Mutant]:
    t = src.text_mutant
    yield t(
        "cayley/exact/root-sign", "li = _tidy(sp.sqrt(sq))", "li = _tidy(-sp.sqrt(sq))", "(63) exact: the negative root"
    )
    yield t(
        "cayley/dual/root-sign",
        "li = _dual_tidy(dsqrt(sq))",
        "li = _dual_tidy(-dsqrt(sq))",
        "(63) dual: the negative root",
    )
    yield t("cayley/float/root-sign", "li = norms[i]", "li = -norms[i]", "(63) float: the negative root")
    yield t(
        "cayley/exact/(63)-square",
        "sum(p[i, j] ** 2 for j in range(4))",
        "sum(p[i, j] for j in range(4))",
        "(62)(63) exact: sum of w_ij instead of w_ij**2",
    )
    yield t(
        "cayley/exact/(64)-ratio",
        "rr = [_tidy(p[i, j] / li) for j",
        "rr = [_tidy(p[i, j] * li) for j",
        "(64) exact: w_ij l instead of w_ij / l",
    )
    yield t(
        "cayley/exact/(64)-index",
        "rr = [_tidy(p[i, j] / li) for j",
        "rr = [_tidy(p[j, i] / li) for j",
        "(64) exact: w_ji instead of w_ij",
    )
    yield t(
        "cayley/dual/(64)-ratio",
        "rr = [_dual_tidy(p[i][j] / li) for j",
        "rr = [_dual_tidy(p[i][j] * li) for j",
        "(64) dual: w_ij l instead of w_ij / l",
    )
    yield t("cayley/float/(64)-ratio", "rr = p[i] / li", "rr = p[i] * li", "(64) float: w_ij l instead of w_ij / l")
    yield t(
        "cayley/exact/(65)-index",
        "else _tidy(p[k, j] / rr[j])",
        "else _tidy(p[j, k] / rr[j])",
        "(65) exact: w_jk instead of w_kj",
    )
    yield t(
        "cayley/exact/(65)-ratio",
        "else _tidy(p[k, j] / rr[j])",
        "else _tidy(p[k, j] * rr[j])",
        "(65) exact: w_kj r instead of w_kj / r",
    )
    yield t(
        "cayley/dual/(65)-index",
        "else _dual_tidy(p[k][j] / rr[j])",
        "else _dual_tidy(p[j][k] / rr[j])",
        "(65) dual: w_jk instead of w_kj",
    )
    yield t(
        "cayley/float/(65)-index", "ll = p[:, j] / rr[j]", "ll = p[j, :] / rr[j]", "(65) float: w_jk instead of w_kj"
    )
    yield t(
        "cayley/exact/(65)-at-pivot-row",
        "ll = [li if k == i else _tidy(p[k, j] / rr[j])",
        "ll = [_tidy(p[k, j] / rr[j])",
        "(65) exact: also at the pivot row k = i (drop the root of (63) there)",
    )
    yield t(
        "cayley/float/(65)-at-pivot-row", "    ll[i] = li\n", "", "(65) float: also at the pivot row (drop ll[i] = l_i)"
    )
    row_line = "rows = range(4) if not isinstance(how, tuple) else [how[0] - 1]"
    col_line = "cols = range(4) if not isinstance(how, tuple) else [how[1] - 1]"
    for k, path in enumerate(("exact", "dual")):
        yield t(
            f"cayley/{path}/pivot-row",
            row_line,
            row_line.replace("how[0] - 1", "how[1] - 1"),
            f"pivot ({path}): row i taken from the column index",
            occurrence=k,
        )
        yield t(
            f"cayley/{path}/pivot-col",
            col_line,
            col_line.replace("how[1] - 1", "how[0] - 1"),
            f"pivot ({path}): column j taken from the row index",
            occurrence=k,
        )
    yield t(
        "cayley/float/pivot-row", "i = how[0] - 1", "i = how[1] - 1", "pivot (float): row i taken from the column index"
    )
    yield t(
        "cayley/float/pivot-col", "j = how[1] - 1", "j = how[0] - 1", "pivot (float): column j taken from the row index"
    )
    yield t(
        "cayley/float/appendix-row",
        "i = int(np.argmax(norms > 1e-12))",
        "i = int(np.argmax(norms))",
        "pivot 'appendix' (float): the largest row instead of the first nonzero",
    )
    yield t(
        "cayley/float/largest-col",
        "j = int(np.argmax(np.abs(rr)))",
        "j = int(np.argmin(np.abs(rr)))",
        "pivot 'largest' (float): the smallest |r_j|",
    )
    yield t(
        "cayley/exact/pivot-first-row",
        "        if nz is False:\n            break\n        if isinstance(how, tuple):\n"
        '            raise ValueError(f"pivot row i',
        "        if nz is not True:\n            break\n        if isinstance(how, tuple):\n"
        '            raise ValueError(f"pivot row i',
        "pivot (exact): stop at the first row not provably zero (undecidable accepted)",
    )
    yield t(
        "cayley/w/scale",
        "n = _bilinear_inverse() * 4",
        "n = _bilinear_inverse() * 2",
        "(61): the integer matrix scaled by 2 instead of 4",
    )
    yield t(
        "cayley/exact/scale", "p = cayley_w(s) / 4  #", "p = cayley_w(s) / 2  #", "(61) exact: w / 2 instead of w / 4"
    )
    yield t(
        "cayley/dual/scale",
        "* sp.Rational(1, 4) for j",
        "* sp.Rational(1, 2) for j",
        "(61) dual: w / 2 instead of w / 4",
    )
    yield t(
        "cayley/float/scale", "p = cayley_w(s) / 4.0", "p = cayley_w(s) / 2.0", "(61) float: w / 2 instead of w / 4"
    )
    yield t(
        "cayley/w/monomial-order",
        "monomials = [a * b for a in L_SYMS for b in R_SYMS]",
        "monomials = [a * b for b in R_SYMS for a in L_SYMS]",
        "(61): the products l_i r_j in column-major order (w transposed)",
    )
    yield t(
        "cayley/check/det-exact",
        "z = is_provably_zero(det0 + 1)",
        "z = is_provably_zero(det0 - 1)",
        "check_rotation4d (exact): refuses det +1 instead of det -1",
    )
    yield t(
        "cayley/check/det-float",
        "if np.linalg.det(arr) < 0:",
        "if np.linalg.det(arr) > 2:",
        "check_rotation4d (float): no determinant check",
    )
    yield t(
        "cayley/check/finite",
        "if not np.all(np.isfinite(arr)):",
        "if False:",
        "check_rotation4d (float): no NaN / inf check",
    )
    yield t(
        "cayley/check/eps-part",
        '("eps part", gram.dual)',
        '("eps part", gram.dual * 0)',
        "check_rotation4d (dual): the eps part of S^T S - I is not checked",
    )
    yield t(
        "cayley/check/undecidable",
        'if z is None:\n                    raise ValueError(\n                        f"cannot decide',
        'if z is None and False:\n                    raise ValueError(\n                        f"cannot decide',
        "check_rotation4d (exact): undecidable entries accepted",
    )
    yield t(
        "cayley/up-to-sign/or", "return same or opposite", "return same", "factors_equal_up_to_sign: only the same sign"
    )
    yield t(
        "cayley/up-to-sign/opposite",
        "opposite = all(sp.expand(x + y) == 0",
        "opposite = all(sp.expand(x - y) == 0",
        "factors_equal_up_to_sign: 'opposite' tests equality",
    )


def _motions(src: _Source) -> Iterator[Mutant]:
    t = src.text_mutant
    yield t(
        "motions/F/last-row-sign",
        "out[3, :3] = (-eps * t.T * rot)",
        "out[3, :3] = (eps * t.T * rot)",
        "F (33): last row +eps t^T R",
    )
    yield t(
        "motions/F/last-row-no-R",
        "out[3, :3] = (-eps * t.T * rot)",
        "out[3, :3] = (-eps * t.T)",
        "F (33): last row -eps t^T (drop R)",
    )
    yield t(
        "motions/F/last-row-Rt",
        "out[3, :3] = (-eps * t.T * rot)",
        "out[3, :3] = (-eps * (rot * t).T)",
        "F (33): last row -eps (R t)^T",
    )
    yield t(
        "motions/F/last-row-RT",
        "out[3, :3] = (-eps * t.T * rot)",
        "out[3, :3] = (-eps * t.T * rot.T)",
        "F (33): last row -eps t^T R^T",
    )
    yield t("motions/F/column-sign", "out[:3, 3] = eps * t", "out[:3, 3] = -eps * t", "F (33): column -eps t")
    yield t("motions/F/column-Rt", "out[:3, 3] = eps * t", "out[:3, 3] = eps * rot * t", "F (33): column eps R t")
    yield t("motions/F/corner", "out[3, 3] = 1\n", "out[3, 3] = 1 + eps\n", "F (33): entry (4, 4) = 1 + eps")
    yield t("motions/Finv/sign", "want = -t.T * rot", "want = t.T * rot", "F^-1: expects +eps t^T R in the last row")
    yield t(
        "motions/Finv/t-sign",
        "t = sp.Matrix(d.dual[:3, 3])",
        "t = -sp.Matrix(d.dual[:3, 3])",
        "F^-1: t = -(eps part of the column)",
    )
    yield t("motions/Finv/R^T", "m = homogeneous(rot, list(t))", "m = homogeneous(rot.T, list(t))", "F^-1: returns R^T")
    for fname, axis in (("rotation_x", "x"), ("rotation_y", "y"), ("rotation_z", "z")):
        rows = _matrix_rows(_function(src.tree, fname), 3)
        sin_entries = [(i, j, e) for i, r in enumerate(rows) for j, e in enumerate(r) if "s" == src.seg(e).lstrip("-")]
        for i, j, e in sin_entries:
            s_, e_ = src.span(e)
            yield src.mutant(
                f"motions/{fname}[{i + 1},{j + 1}]/flip",
                [(s_, e_, _negated(src.seg(e)))],
                f"R_{axis}: flip the sign of entry ({i + 1}, {j + 1}) = {src.seg(e)}",
            )
        (i1, j1, e1), (i2, j2, e2) = sin_entries
        (a1, b1), (a2, b2) = src.span(e1), src.span(e2)
        yield src.mutant(
            f"motions/{fname}/transpose",
            [(a1, b1, src.seg(e2)), (a2, b2, src.seg(e1))],
            f"R_{axis}(phi) replaced by R_{axis}(-phi) (swap the two sine entries)",
        )
    yield t(
        "motions/rodrigues/sin-sign",
        "c * sp.eye(3) + s * cross + (1 - c) * nn * nn.T",
        "c * sp.eye(3) - s * cross + (1 - c) * nn * nn.T",
        "Rodrigues: -sin(theta) [n]x",
    )
    yield t(
        "motions/rodrigues/1+c",
        "c * sp.eye(3) + s * cross + (1 - c) * nn * nn.T",
        "c * sp.eye(3) + s * cross + (1 + c) * nn * nn.T",
        "Rodrigues: (1 + cos) n n^T",
    )
    yield t(
        "motions/rodrigues/drop-nn",
        "c * sp.eye(3) + s * cross + (1 - c) * nn * nn.T",
        "c * sp.eye(3) + s * cross",
        "Rodrigues: drop (1 - cos) n n^T",
    )
    yield t(
        "motions/rodrigues/drop-c",
        "c * sp.eye(3) + s * cross + (1 - c) * nn * nn.T",
        "sp.eye(3) + s * cross + (1 - c) * nn * nn.T",
        "Rodrigues: I instead of cos(theta) I",
    )
    cross = _matrix_rows(_assigned(_function(src.tree, "rotation_about_axis"), "cross"), 3)
    for i, r in enumerate(cross):
        for j, e in enumerate(r):
            if src.seg(e) != "0":
                s_, e_ = src.span(e)
                yield src.mutant(
                    f"motions/rodrigues/cross[{i + 1},{j + 1}]/flip",
                    [(s_, e_, _negated(src.seg(e)))],
                    f"Rodrigues: flip the sign of [n]x entry ({i + 1}, {j + 1}) = {src.seg(e)}",
                )
    rq = _matrix_rows(_function(src.tree, "homogeneous_from_unit_quaternion"), 3)
    for i, r in enumerate(rq):
        for j, e in enumerate(r):
            inner = e.right if i != j else e  # 2 * (a -+ b) off the diagonal, 1 - 2 * (...) on it
            gap = (src.span(inner.left)[1], src.span(inner.right)[0])
            op = src.text[gap[0] : gap[1]]
            flipped = op.replace("-", "+") if "-" in op else op.replace("+", "-")
            what = "the sign inside" if i != j else "1 - 2(...) -> 1 + 2(...) in"
            yield src.mutant(
                f"motions/quat-matrix[{i + 1},{j + 1}]/flip",
                [(gap[0], gap[1], flipped)],
                f"homogeneous_from_unit_quaternion: {what} entry ({i + 1}, {j + 1})",
            )
    for i, j in ((0, 1), (0, 2), (1, 2)):
        (a1, b1), (a2, b2) = src.span(rq[i][j]), src.span(rq[j][i])
        yield src.mutant(
            f"motions/quat-matrix/swap{i + 1}{j + 1}",
            [(a1, b1, src.seg(rq[j][i])), (a2, b2, src.seg(rq[i][j]))],
            f"homogeneous_from_unit_quaternion: swap entries ({i + 1}, {j + 1}) and ({j + 1}, {i + 1})",
        )
    yield t(
        "motions/half-angle/cos",
        "sp.cos(phi): (1 - t**2) / (t**2 + 1)",
        "sp.cos(phi): (t**2 - 1) / (t**2 + 1)",
        "half_angle: cos = (t^2 - 1)/(t^2 + 1)",
    )
    yield t(
        "motions/half-angle/sin",
        "sp.sin(phi): 2 * t / (t**2 + 1)",
        "sp.sin(phi): -2 * t / (t**2 + 1)",
        "half_angle: sin = -2t/(t^2 + 1)",
    )
    yield t(
        "motions/homogeneous/swap-t",
        "m[:3, 3] = sp.Matrix([tx, ty, tz])",
        "m[:3, 3] = sp.Matrix([ty, tx, tz])",
        "homogeneous: t_x and t_y exchanged",
    )
    yield t(
        "motions/translation_along/sign",
        "return translation((d * nx, d * ny, d * nz))",
        "return translation((-d * nx, -d * ny, -d * nz))",
        "T_n(d) translates by -d n",
    )
    yield t(
        "motions/general_screw/q-sign",
        "translation_along(p, q) * screw_motion(n, theta, d) * translation_along(p, -q)",
        "translation_along(p, -q) * screw_motion(n, theta, d) * translation_along(p, q)",
        "(53): T_p(-q) S T_p(q)",
    )
    yield t(
        "motions/screw_motion/T*R",
        "ImmutableMatrix(rotation_about_axis(n, theta) * translation_along(n, d))",
        "ImmutableMatrix(translation_along(n, d) * rotation_about_axis(n, theta))",
        "(40): T_n(d) R_n(theta) instead of R_n(theta) T_n(d)",
    )
    yield t(
        "motions/check/det",
        "if is_provably_zero(rot.det() - 1, constraints) is not True:",
        "if False:",
        "check_homogeneous: no det R = 1 check (reflections accepted)",
    )
    yield t(
        "motions/check/last-row",
        '        if z is not True:\n            raise ValueError(\n                f"last row',
        '        if z is False and False:\n            raise ValueError(\n                f"last row',
        "check_homogeneous: last row not checked",
    )
    yield t(
        "motions/approximation/delta",
        "subs(eps, 1 / sp.sympify(delta))",
        "subs(eps, 2 / sp.sympify(delta))",
        "(50): eps -> 2/delta",
    )


# ----------------------------------------------------------------------------- the manuscript


def _manuscript(src: _Source) -> Iterator[Mutant]:
    """The first three one-character changes of every printed form a claim reads (see
    derivations.paper.one_character_changes): each must change that claim's status."""
    from derivations.claims import registry
    from derivations.paper import one_character_changes, read_manuscript

    m = read_manuscript(src.text, format="markdown")
    keys = dict.fromkeys(k for c in registry() for k in c.printed_keys)
    spans: set[tuple[int, int]] = set()
    for key in keys:
        item = m.resolve(key)
        if item.span in spans:
            continue
        spans.add(item.span)
        text = src.text[item.span[0] : item.span[1]]
        for n, (pos, new) in enumerate(one_character_changes(text)):
            if n == 3:
                break
            at = item.span[0] + pos
            yield src.mutant(
                f"manuscript/{key}/{pos}",
                [(at, at + 1, new)],
                f"{key}: {text[pos]!r} -> {new!r} at offset {pos}",
            )


GENERATORS: tuple[tuple[str, Callable[[_Source], Iterator[Mutant]]], ...] = (
    ("derivations/core/algebra.py", _algebra),
    ("derivations/core/dual.py", _dual),
    ("derivations/core/cayley.py", _cayley),
    ("derivations/core/motions.py", _motions),
    ("derivations/paper/transcription.md", _manuscript),
)


def generate(base: Path) -> tuple[list[Mutant], list[str]]:
    """Every mutant, in a deterministic order, and the problems met (a fragment that is gone, a duplicate id)."""
    mutants: list[Mutant] = []
    problems: list[str] = []
    for rel, gen in GENERATORS:
        src = _Source(base, rel)
        it = gen(src)
        while True:
            try:
                mutants.append(next(it))
            except StopIteration:
                break
            except (LookupError, ValueError, SyntaxError) as exc:
                problems.append(f"{rel}: {exc}")
                break
    seen: set[str] = set()
    for m in mutants:
        if m.id in seen:
            problems.append(f"duplicate mutant id {m.id}")
        seen.add(m.id)
    for mid in EQUIVALENT:
        if mid not in seen:
            problems.append(f"EQUIVALENT names {mid}, which is not generated")
    return mutants, problems


# ----------------------------------------------------------------------------- running


def snapshot(dest: Path) -> Path:
    """Copy what the tests need from the working tree (never written to) into dest/repo."""
    repo = dest / "repo"
    repo.mkdir(parents=True)
    for name in COPIED:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, repo / name, ignore=IGNORED)
        elif src.is_file():
            shutil.copy2(src, repo / name)
    return repo


def pytest_command(repo: Path) -> list[str]:
    files = list(TEST_FILES) + ([KILLERS] if (repo / KILLERS).is_file() else [])
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", "-rfE", *files, GOLDEN]
    for d in DESELECTED:
        cmd += ["--deselect", d]
    return cmd


@dataclass
class Result:
    mutant: Mutant | None
    outcome: str  # "killed", "timeout", "survived", "error"
    seconds: float
    by: str = ""


_FAILED = re.compile(r"^(FAILED|ERROR) (.+?)(?: - |$)", re.M)


def run_one(base: Path, mutant: Mutant | None, *, timeout: float, paper: bool) -> Result:
    """Copy base, apply the mutant, run the tests there; the temporary copy is removed afterwards."""
    start = time.perf_counter()
    tmp = Path(tempfile.mkdtemp(prefix="mutant-"))
    try:
        repo = tmp / "repo"
        shutil.copytree(base, repo, ignore=IGNORED)
        if mutant is not None:
            target = repo / mutant.file
            target.write_text(mutant.apply(target.read_text(encoding="utf-8")), encoding="utf-8")
        env = {k: v for k, v in os.environ.items() if k not in ("DERIVATIONS_PAPER", "PYTHONPATH")}
        env.update(PYTHONPATH=str(repo), PYTHONDONTWRITEBYTECODE="1", PYTHONHASHSEED="0")
        if paper and PAPER.is_file():
            env["DERIVATIONS_PAPER"] = str(PAPER)
        try:
            proc = subprocess.run(
                pytest_command(repo), cwd=repo, env=env, capture_output=True, text=True, timeout=timeout
            )
        except subprocess.TimeoutExpired:
            return Result(mutant, "timeout", time.perf_counter() - start, f"> {timeout:.0f} s")
        seconds = time.perf_counter() - start
        if proc.returncode == 0:
            return Result(mutant, "survived", seconds)
        m = _FAILED.search(proc.stdout)
        if m:
            by = m.group(2)
        else:  # nothing collected: the package or a conftest does not even import
            tail = [ln.strip() for ln in (proc.stderr + proc.stdout).splitlines() if ln.strip()]
            errs = [ln for ln in tail if re.match(r"^E?\s*\w*(Error|Exception)\b", ln)]
            by = f"exit {proc.returncode} (import): " + (errs[-1] if errs else tail[-1] if tail else "no output")
        if mutant is None:
            by += "\n" + proc.stdout[-4000:] + proc.stderr[-2000:]
        return Result(mutant, "killed" if proc.returncode in (1, 2, 3, 4) else "error", seconds, by)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="tools/mutate.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--list", action="store_true", help="print the mutants and exit")
    p.add_argument(
        "--only", nargs="+", metavar="SUBSTR", help="only mutants whose id or description contains one of SUBSTR"
    )
    p.add_argument("--jobs", type=int, default=2, metavar="N", help="parallel workers (default 2)")
    p.add_argument("--timeout", type=float, default=600.0, metavar="S", help="per-mutant timeout (default 600 s)")
    p.add_argument("--paper", action="store_true", help="let the copies see the paper text (verbatim checks run)")
    p.add_argument("--report", metavar="PATH", help="also write the results as JSON")
    args = p.parse_args(argv)
    if args.jobs < 1:
        p.error("--jobs must be at least 1")

    work = Path(tempfile.mkdtemp(prefix="mutation-"))
    try:
        base = snapshot(work)
        mutants, problems = generate(base)
        for prob in problems:
            print(f"warning: {prob}", file=sys.stderr)
        if args.only:
            mutants = [m for m in mutants if any(o in m.id or o in m.description for o in args.only)]
        if args.list:
            for k, m in enumerate(mutants, 1):
                print(f"{k:4d}  {m.id:<46} {m.file}\n      {m.description}\n      {m.diff()}")
            print(f"{len(mutants)} mutants")
            return 0
        if not mutants:
            print("no mutants selected", file=sys.stderr)
            return 2
        t0 = time.perf_counter()
        print(
            f"{len(mutants)} mutants, {args.jobs} worker(s), timeout {args.timeout:.0f} s, paper text "
            f"{'visible' if args.paper else 'hidden'}; command:\n  {' '.join(pytest_command(base)[1:])}",
            flush=True,
        )
        baseline = run_one(base, None, timeout=args.timeout, paper=args.paper)
        if baseline.outcome != "survived":
            print(f"the unmutated copy fails ({baseline.outcome}, {baseline.by}); fix the tests first", file=sys.stderr)
            return 1
        print(f"baseline (no mutant): all tests pass in {baseline.seconds:.1f} s", flush=True)

        lock, done, results = threading.Lock(), [0], []

        def work_on(m: Mutant) -> Result:
            r = run_one(base, m, timeout=args.timeout, paper=args.paper)
            with lock:
                done[0] += 1
                tag = {"killed": "KILLED", "timeout": "TIMEOUT", "survived": "SURVIVED", "error": "ERROR"}[r.outcome]
                by = f"  by {r.by.splitlines()[0]}" if r.by else ""
                print(f"[{done[0]:3d}/{len(mutants)}] {tag:<8} {r.seconds:6.1f} s  {m.id}{by}", flush=True)
            return r

        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            results = list(pool.map(work_on, mutants))
        return summarize(results, time.perf_counter() - t0, args.report)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def summarize(results: list[Result], seconds: float, report: str | None) -> int:
    total = len(results)
    killed = [r for r in results if r.outcome in ("killed", "timeout")]
    timeouts = [r for r in results if r.outcome == "timeout"]
    errors = [r for r in results if r.outcome == "error"]
    survivors = [r for r in results if r.outcome == "survived"]
    rate = len(killed) / total
    equivalent = [r for r in survivors if r.mutant.id in EQUIVALENT]  # type: ignore[union-attr]
    unexplained = [r for r in survivors if r.mutant.id not in EQUIVALENT]  # type: ignore[union-attr]
    wrongly_listed = [r for r in killed if r.mutant.id in EQUIVALENT]  # type: ignore[union-attr]
    print(
        f"\n{len(killed)}/{total} killed ({100 * rate:.1f} %), survival rate {100 * (1 - rate):.1f} %"
        f"{f', {len(timeouts)} of them by timeout' if timeouts else ''}; "
        f"{len(equivalent)} equivalent survivor(s), {len(unexplained)} unexplained; "
        f"mutation score over non-equivalent mutants {100 * len(killed) / max(1, total - len(equivalent)):.1f} %; "
        f"{seconds / 60:.1f} min"
    )
    by_file: dict[str, list[int]] = {}
    for r in results:
        k = by_file.setdefault(r.mutant.file, [0, 0])  # type: ignore[union-attr]
        k[0] += r.outcome in ("killed", "timeout")
        k[1] += 1
    for f, (k, n) in by_file.items():
        print(f"  {f:<26} {k:3d}/{n:<3d} killed")
    first: dict[str, int] = {}
    for r in killed:
        test = r.by.split("::")[0].split()[0] if r.by.startswith("tests/") else "(other)"
        first[test] = first.get(test, 0) + 1
    print("  first failing test file of the killed mutants: " + ", ".join(f"{k} {v}" for k, v in sorted(first.items())))
    for r in errors:
        print(f"ERROR (pytest could not run) {r.mutant.id}: {r.by}")  # type: ignore[union-attr]
    if survivors:
        print("\nsurvivors:")
    for r in survivors:
        m = r.mutant
        print(f"  {m.id}  ({m.file})\n      {m.description}\n      {m.diff()}")  # type: ignore[union-attr]
        if m.id in EQUIVALENT:  # type: ignore[union-attr]
            print(f"      EQUIVALENT: {EQUIVALENT[m.id]}")  # type: ignore[union-attr]
        else:
            print("      NOT EXPLAINED: add a killing test to tests/test_mutation_killers.py, or explain it")
    for r in wrongly_listed:
        print(f"  {r.mutant.id} is listed as equivalent but was killed by {r.by}: the explanation is wrong")  # type: ignore[union-attr]
    if report:
        Path(report).write_text(
            json.dumps(
                {
                    "total": total,
                    "killed": len(killed),
                    "timeouts": len(timeouts),
                    "survivors": [r.mutant.id for r in survivors],  # type: ignore[union-attr]
                    "minutes": round(seconds / 60, 1),
                    "results": [
                        {"id": r.mutant.id, "outcome": r.outcome, "seconds": round(r.seconds, 1), "by": r.by}  # type: ignore[union-attr]
                        for r in results
                    ],
                },
                indent=1,
            )
            + "\n"
        )
    ok = rate >= TARGET and not unexplained and not wrongly_listed and not errors
    print(
        f"\n{'PASS' if ok else 'FAIL'}: kill rate {100 * rate:.1f} % (target {100 * TARGET:.0f} %), "
        f"{len(unexplained)} unexplained survivor(s)"
    )
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
