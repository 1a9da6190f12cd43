"""A mutation harness: seed errors into the core, the proofs, the manuscript reader, the numeric kernels and the
transcribed paper, and check that the tests catch them.

Usage::

    python tools/mutate.py                    # the default selection, 2 workers; killed/total and the survivors
    python tools/mutate.py --list             # the mutants only (id, file, what is changed), nothing is run
    python tools/mutate.py --only cayley      # mutants whose id or description contains the substring
    python tools/mutate.py --cap 0 --sample 1 # every mutant (hours), instead of the default selection
    python tools/mutate.py --jobs 1 --timeout 600 --paper --report mutation.json

Two kinds of mutants:

* **Generic AST mutants** of the Python targets (``TARGETS``).  Each module is parsed; every function (and the
  module body) is walked, and each operator site gives a mutant of its class (``OPERATORS``): ``+``/``-`` and
  ``*``/``/`` exchanged, ``**`` made ``*``, ``&``/``|``; a comparison flipped (``<``/``<=``, ``==``/``!=``,
  ``is``/``is not``, ``in``/``not in``); ``and``/``or``; ``not`` dropped; a unary minus dropped; an integer or
  float constant changed by one; ``True``/``False``; ``return x`` made ``return None``; an ``if``/``while``/
  conditional expression's test negated (the branches exchanged); a ``raise`` (a refusal) made ``pass``; in
  the generated numeric code, the numpy ufunc exchanged (``np.add``/``np.subtract``,
  ``np.multiply``/``np.divide``, ``np.negative`` dropped).  The edit is made at the node's exact span
  (``lineno``/``col_offset``/``end_*``), found afresh in the current source, so a refactor that moves code
  does not break a mutant.  Not mutated: docstrings and every string (messages), f-strings, the arguments of
  ``raise`` and of ``warnings.warn``/``print``/logging calls, type annotations, ``assert`` statements, code
  under ``if TYPE_CHECKING:``.
* **Paper-data mutants** (kept from the first harness): the sign of each entry of the isoclinic matrices (2)
  and (3), a swap of two entries per row, B = A; each entry of ``E_SIGNS`` (19)-(22); the signs of
  ``q_terms`` (18); and in ``derivations/paper/transcription.md`` the first one-character changes
  (``derivations.paper.one_character_changes``) of every printed form a claim reads.

Ids are deterministic and independent of line numbers: ``module/qualname/operator#k`` with k the index of that
operator's sites in the function, in source order (``cayley/cayley_factor/cmp#2``); paper data
``algebra/left_isoclinic[1,2]/flip``, ``manuscript/(23)/14``.

Selection (so that a run stays runnable): at most ``--cap`` mutants per *group* (a function, a data table, a
printed form), chosen by the SHA-1 of their ids (so the choice of one mutant does not depend on the others),
then a fraction ``--sample`` of all, again by the SHA-1 of the id.  Both are deterministic: the same sources
give the same mutants.

Each mutant runs in its own temporary copy of the repository (``derivations/``, ``tests/``, ``pyproject.toml``,
``build_paper_tables.py``, ``tools/``, copied once from the working tree when the run starts; the real files
are never written).  The tests run are the doctests of the mutated module, then those of its kind (``TESTS``:
the numeric tests for the numeric kernels, the manuscript and claims tests for the reader, the core, claims,
refusal and killer tests for the core, ...) with ``-x -m "not slow"``; every mutated file is compiled before
it is used.  A mutant is *killed* when a test
fails, or when the package does not import with it (pytest reports the error while collecting); a timeout is
reported separately (counted killed); anything else (pytest itself crashing) is an *error*, never a kill, and
fails the run.  For each test command the unmutated copy runs first and must pass.

The paper text is *not* visible to the copies unless ``--paper`` is given: the verbatim check of the
transcription would otherwise kill every manuscript mutant by a string comparison.  For the same reason the
two checks that ``_generated.py`` equals what the generator writes are deselected for the numeric mutants.

Survivors are listed with their description and diff; a survivor in ``EQUIVALENT`` is printed with the reason
it is equivalent (a listed mutant that is killed is reported as a wrong explanation and fails the run).  Exit
status 0 when killed / total >= 95 % and every survivor is explained, 1 otherwise, 2 for bad arguments.
Figures and run time: docs/mutation.md.
"""

from __future__ import annotations

import argparse
import ast
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # the manuscript mutants are read with this checkout's package, installed or not
    sys.path.insert(0, str(ROOT))
PAPER = ROOT.parent / "shared" / "paper" / "000_a42d5af4fc59ebc4.txt"
COPIED = ("derivations", "tests", "tools", "pyproject.toml", "build_paper_tables.py")
IGNORED = shutil.ignore_patterns("__pycache__", "*.pyc", ".hypothesis", ".pytest_cache", ".ipynb_checkpoints")
TARGET = 0.95

#: The files that hold the tests written to kill the mutants the rest of the suite let survive, each beside the
#: tests of the module it kills mutants of (a test's docstring names the mutants).
KILLERS = (
    "tests/core/test_dual.py",
    "tests/core/test_cayley.py",
    "tests/core/test_decide.py",
    "tests/proof/test_methods.py",
    "tests/paper/test_formulas.py",
    "tests/claims/test_errata.py",
    "tests/numeric/test_checks.py",
    "tests/numeric/test_transforms.py",
    "tests/numeric/test_backend.py",
)
#: From test_bad_input.py (whose rest is mostly the CLI, slow): the table of refused inputs with their messages,
#: and the factorization with constraints.
REFUSALS = (
    "tests/test_bad_input.py::test_refused",
    "tests/test_bad_input.py::test_constraints_for_a_symbolic_unit_axis",
)
#: The tests run for a mutant, by the kind of its target (in this order; ``-x`` stops at the first failure).
TESTS: dict[str, tuple[str, ...]] = {
    "core": (
        "tests/core/test_core.py",
        "tests/core/test_units.py",
        *KILLERS,
        "tests/claims/test_claims.py",
        *REFUSALS,
        "tests/core/test_properties.py",
    ),
    "proof": (
        "tests/core/test_core.py",
        *KILLERS,
        "tests/claims/test_claims.py",
        *REFUSALS,
        "tests/proof/test_certificates.py",
    ),
    "paper": (*KILLERS, "tests/paper/test_manuscript.py", "tests/claims/test_claims.py"),
    "numeric": (
        "tests/numeric/test_hostile_floats.py",
        "tests/numeric/test_codegen.py",
        "tests/numeric/test_numeric.py",
        "tests/numeric/test_dq.py",
        *KILLERS,
    ),
    "manuscript": ("tests/claims/test_claims.py", "tests/paper/test_manuscript.py"),
}
#: Tests left out per kind: the generated module compared with what the generator writes (a string
#: comparison that kills every mutant of it, like the verbatim check of the transcription).
DESELECTED: dict[str, tuple[str, ...]] = {
    "numeric": (
        "tests/numeric/test_codegen.py::test_generated_module_is_current",
        "tests/numeric/test_codegen.py::test_gen_numeric_check_mode",
    ),
}
#: The Python targets of the generic AST mutator and the kind of tests each one runs.
TARGETS: dict[str, str] = {
    "derivations/core/algebra.py": "core",
    "derivations/core/dual.py": "core",
    "derivations/core/motions.py": "core",
    "derivations/core/cayley.py": "core",
    "derivations/core/decide.py": "core",
    "derivations/proof/__init__.py": "proof",
    "derivations/paper/scan.py": "paper",
    "derivations/paper/locators.py": "paper",
    "derivations/paper/manuscript.py": "paper",
    "derivations/paper/formulas.py": "paper",
    "derivations/numeric/_generated.py": "numeric",
    "derivations/numeric/_checks.py": "numeric",
    "derivations/numeric/_backend.py": "numeric",
    "derivations/numeric/_normalize.py": "numeric",
    "derivations/numeric/_rotation4d.py": "numeric",
    "derivations/numeric/_transforms.py": "numeric",
    "derivations/numeric/_screw.py": "numeric",
}
MANUSCRIPT = "derivations/paper/transcription.md"
DEFAULT_CAP = 2
DEFAULT_SAMPLE = 0.25
#: Mutants per printed form in the default selection (each one proves every claim: ~30 s).
MANUSCRIPT_CAP = 1


@dataclass(frozen=True)
class Mutant:
    """One seeded error: replace ``original`` (occurring exactly once in ``file``) by ``replacement``.

    ``group`` is what ``--cap`` counts in (a function, a data table, a printed form), ``kind`` selects the
    tests (``TESTS``).
    """

    id: str
    file: str
    original: str
    replacement: str
    description: str
    group: str = ""
    kind: str = "core"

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
    "cayley/_Exact.column_is_zero/binop#1": (
        "p_ij**2 / l**2 made p_ij * 2 / l**2 in the zero test of a pivot column modulo constraints: both vanish "
        "exactly when p_ij lies in the ideal of the constraints, as long as that ideal is radical (p**2 in I only "
        "if p in I).  Every caller's constraints are the unit norms (4), (5) or sums of squares minus one, "
        "which generate prime ideals, so no column choice changes."
    ),
    "transforms/_dq_blocks/ufunc#3": (
        "The finiteness test of the numpy path sums every output and multiplies by 0.  np.add(o2, o3) made "
        "np.subtract: o2, o3 are entries of the real part of a unit dual quaternion, so |o2|, |o3| <= 1 and "
        "neither their sum nor their difference can overflow; a sum and a difference of two floats are both "
        "finite exactly when both operands are, so the test flags the same elements."
    ),
    "transforms/_dq_blocks/const#31": (
        "o[:, 3] made o[:, 4] in the finiteness sum (o[:, 4] counted twice, o[:, 3] left out).  o[:, 3] is an "
        "entry of the real part r = P0_i / |P0_i|, computed from R alone; it can only be NaN or infinite when "
        "an entry of R is, or so large (about 1e154) that R^T R overflows; in both cases max |R^T R - I|, "
        "which the same sum includes, is not finite either, so the same elements are flagged."
    ),
    "paper/Manuscript._index_after/return#1": (
        "return 0 made return None for a locator with no 'after': its one caller slices self.items[start:], "
        "and items[None:] is items[0:]."
    ),
    "generated/dq_from_homogeneous_kernel/binop#203": (
        "err + lr made err - lr in the kernel's finiteness sum (err = max |R^T R - I|, lr = max |last row - "
        "(0, 0, 0, 1)|, both >= 0): a sum and a difference are not finite exactly when an operand is not, "
        "except that err + lr can overflow when both are near 1e308.  Such an element is refused either way "
        "(lr > tol: a wrong last row); only the fault it is refused for changes, overflow or last row."
    ),
    "transforms/_dq_pass/const#5": (
        "status[3] = -1 made status[4] = -1 for an empty batch: worst (status[3]) and its index (status[4]) "
        "are read only when some element is beyond tol (status[5] > 0), which an empty batch never has."
    ),
    "manuscript/(16)/11": (
        "D_1^2 = D_2^2 = D_3^2 = I made D_2^2 = D_2^2 = D_3^2 = I: the mutated display still states true "
        "equations, so the claim verifies it.  What is lost is that the print asserts D_1^2 = I; the claim "
        "proves every equation the display states, not that it names each of D_1, D_2, D_3."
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

# ----------------------------------------------------------------------------- the generic AST mutator

#: Binary operators (also in ``x op= y``): the operator's token and what it becomes.
_BINOPS: dict[type, tuple[str, str, str]] = {
    ast.Add: (r"\+", "-", "+ -> -"),
    ast.Sub: (r"-", "+", "- -> +"),
    ast.Mult: (r"(?<!\*)\*(?!\*)", "/", "* -> /"),
    ast.Div: (r"(?<!/)/(?!/)", "*", "/ -> *"),
    ast.FloorDiv: (r"//", "*", "// -> *"),
    ast.Pow: (r"\*\*", "*", "** -> *"),
    ast.BitAnd: (r"&", "|", "& -> |"),
    ast.BitOr: (r"\|", "&", "| -> &"),
}
_CMPOPS: dict[type, tuple[str, str, str]] = {
    ast.Lt: (r"<(?!=)", "<=", "< -> <="),
    ast.LtE: (r"<=", "<", "<= -> <"),
    ast.Gt: (r">(?!=)", ">=", "> -> >="),
    ast.GtE: (r">=", ">", ">= -> >"),
    ast.Eq: (r"==", "!=", "== -> !="),
    ast.NotEq: (r"!=", "==", "!= -> =="),
    ast.Is: (r"\bis\b", "is not", "is -> is not"),
    ast.IsNot: (r"\bis\s+not\b", "is", "is not -> is"),
    ast.In: (r"\bin\b", "not in", "in -> not in"),
    ast.NotIn: (r"\bnot\s+in\b", "in", "not in -> in"),
}
#: numpy / math functions exchanged (the generated kernels compute with ufuncs, not operators).
_UFUNCS = {
    "add": "subtract",
    "subtract": "add",
    "multiply": "divide",
    "divide": "multiply",
    "negative": "positive",
    "maximum": "minimum",
    "minimum": "maximum",
    "sin": "cos",
    "cos": "sin",
}
_UFUNC_MODULES = ("np", "numpy", "math")
#: Calls whose arguments are messages, not computation.
_MESSAGE_CALLS = ("print", "warn", "debug", "info", "warning", "error", "exception", "critical")
_SKIPPED_FUNCTIONS = ("__repr__", "__str__")

#: The operator classes, as they appear in the ids, with what each does.
OPERATORS = {
    "binop": "a binary operator exchanged: + and -, * and /, ** made *, // made *, & and |",
    "augop": "the operator of an augmented assignment exchanged (+= and -=, ...)",
    "cmp": "a comparison flipped: < and <=, > and >=, == and !=, is and is not, in and not in",
    "bool": "and and or exchanged",
    "not": "a not dropped",
    "neg": "a unary minus dropped",
    "const": "an integer constant plus one (-1 made 0), a float constant negated (0.0 made 1.0)",
    "truth": "True and False exchanged",
    "return": "return x made return None",
    "cond": "the test of an if, while or conditional expression negated (the branches exchanged)",
    "raise": "a raise (a refusal) made pass",
    "ufunc": "a numpy/math function exchanged: add and subtract, multiply and divide, negative made positive, ...",
}


@dataclass(frozen=True)
class _Site:
    group: str  # qualified name of the enclosing function (or class, or <module>)
    op: str
    start: int
    end: int
    new: str
    what: str
    line: int


def _blank_comments(gap: str) -> str:
    """The text between two nodes with its comments blanked out (same length, so offsets stay valid)."""
    return re.sub(r"#[^\n]*", lambda m: " " * len(m.group()), gap)


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _is_main_guard(test: ast.expr) -> bool:
    return isinstance(test, ast.Compare) and isinstance(test.left, ast.Name) and test.left.id == "__name__"


def _assigns_all(node: ast.stmt) -> bool:
    targets = node.targets if isinstance(node, ast.Assign) else [getattr(node, "target", None)]
    return any(isinstance(t, ast.Name) and t.id == "__all__" for t in targets)


def _none_or_text(v: ast.expr) -> bool:
    """None, a string or an f-string: returning None instead changes nothing, or only a message."""
    return isinstance(v, ast.JoinedStr) or (
        isinstance(v, ast.Constant) and (v.value is None or isinstance(v.value, str))
    )


def _call_name(node: ast.Call) -> str:
    f = node.func
    return f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else ""


class _Walker:
    """Collect the mutation sites of one module, each at its node's exact span, in the function it is in."""

    def __init__(self, src: _Source) -> None:
        self.src = src
        self.sites: list[_Site] = []

    def site(self, group: str, op: str, start: int, end: int, new: str, what: str) -> None:
        line = self.src._line_of(start) + 1
        self.sites.append(_Site(group, op, start, end, new, what, line))

    def token(self, group: str, op: str, a: int, b: int, pattern: str, new: str, what: str) -> None:
        """The operator token between offsets a and b (outside comments) replaced by new."""
        m = re.search(pattern, _blank_comments(self.src.text[a:b]))
        if m:
            self.site(group, op, a + m.start(), a + m.end(), new, what)

    def body(self, stmts: list[ast.stmt], group: str) -> None:
        for s in stmts:
            self.stmt(s, group)

    def stmt(self, node: ast.stmt, group: str) -> None:
        src = self.src
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            if node.name in _SKIPPED_FUNCTIONS:
                return
            inner = node.name if group == "<module>" else f"{group}.{node.name}"
            for d in node.args.defaults + [d for d in node.args.kw_defaults if d is not None]:
                self.expr(d, inner)
            self.body(node.body, inner)
            return
        if isinstance(node, ast.ClassDef):
            self.body(node.body, node.name if group == "<module>" else f"{group}.{node.name}")
            return
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant):
            return  # a docstring
        if isinstance(node, (ast.Assert, ast.Import, ast.ImportFrom, ast.Global, ast.Nonlocal)):
            return
        if isinstance(node, ast.Raise):
            a, b = src.span(node)
            self.site(group, "raise", a, b, "pass", "raise made pass")
            return
        if _assigns_all(node):
            return  # the export list
        if isinstance(node, ast.Return):
            if node.value is not None and not _none_or_text(node.value):
                a, b = src.span(node.value)
                self.site(group, "return", a, b, "None", "return None")
                self.expr(node.value, group)
            return
        if isinstance(node, (ast.If, ast.While)):
            if _is_type_checking(node.test) or _is_main_guard(node.test):
                return
            self.cond(node.test, group)
            self.expr(node.test, group)
            self.body(node.body, group)
            self.body(node.orelse, group)
            return
        if isinstance(node, ast.AnnAssign):
            if node.value is not None:
                self.expr(node.value, group)
            return
        if isinstance(node, ast.AugAssign):
            if type(node.op) in _BINOPS:
                pattern, new, what = _BINOPS[type(node.op)]
                a, b = src.span(node.target)[1], src.span(node.value)[0]
                self.token(group, "augop", a, b, f"(?:{pattern})(?==)", new, f"augmented {what}")
            self.expr(node.value, group)
            return
        for _, value in ast.iter_fields(node):
            if isinstance(value, list):
                for v in value:
                    if isinstance(v, ast.stmt):
                        self.stmt(v, group)
                    elif isinstance(v, ast.expr):
                        self.expr(v, group)
                    elif isinstance(v, ast.AST):  # excepthandler, withitem, match_case, ...
                        self.other(v, group)
            elif isinstance(value, ast.expr):
                self.expr(value, group)

    def other(self, node: ast.AST, group: str) -> None:
        for _, value in ast.iter_fields(node):
            items = value if isinstance(value, list) else [value]
            for v in items:
                if isinstance(v, ast.stmt):
                    self.stmt(v, group)
                elif isinstance(v, ast.expr) and not isinstance(node, ast.arg):
                    self.expr(v, group)

    def cond(self, test: ast.expr, group: str) -> None:
        a, b = self.src.span(test)
        self.site(group, "cond", a, b, f"not ({self.src.text[a:b]})", "test negated")

    def expr(self, node: ast.expr, group: str) -> None:
        src = self.src
        if isinstance(node, ast.JoinedStr):
            return  # f-strings are messages
        if isinstance(node, ast.Call) and _call_name(node) in _MESSAGE_CALLS:
            return
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            pattern, new, what = _BINOPS[type(node.op)]
            self.token(group, "binop", src.span(node.left)[1], src.span(node.right)[0], pattern, new, what)
        elif isinstance(node, ast.Compare):
            left = node.left
            for op, right in zip(node.ops, node.comparators):
                pattern, new, what = _CMPOPS[type(op)]
                self.token(group, "cmp", src.span(left)[1], src.span(right)[0], pattern, new, what)
                left = right
        elif isinstance(node, ast.BoolOp):
            word, new = ("and", "or") if isinstance(node.op, ast.And) else ("or", "and")
            self.token(
                group,
                "bool",
                src.span(node.values[0])[1],
                src.span(node.values[1])[0],
                rf"\b{word}\b",
                new,
                f"{word} -> {new}",
            )
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            a = src.span(node)[0]
            self.site(group, "neg", a, a + 1, "", "unary minus dropped")
            v = node.operand.value if isinstance(node.operand, ast.Constant) else None
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                # a negative literal is one constant: -k plus one is 1 - k (-1 -> 0), not -(k + 1); for a
                # float, negating it is what dropping the minus already does
                if isinstance(v, int):
                    b = src.span(node)[1]
                    self.site(group, "const", a, b, str(1 - v), f"{-v} -> {1 - v}")
                return
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
            a = src.span(node)[0]
            self.site(group, "not", a, a + 3, "", "not dropped")
        elif isinstance(node, ast.IfExp):
            self.cond(node.test, group)
        elif isinstance(node, ast.Constant):
            v = node.value
            a, b = src.span(node)
            if isinstance(v, bool):
                self.site(group, "truth", a, b, str(not v), f"{v} -> {not v}")
            elif isinstance(v, int):
                self.site(group, "const", a, b, str(v + 1), f"{v} -> {v + 1}")
            elif isinstance(v, float):
                self.site(group, "const", a, b, repr(-v if v else 1.0), f"{v!r} -> {-v if v else 1.0!r}")
            return
        elif isinstance(node, ast.Call):
            f = node.func
            if (
                isinstance(f, ast.Attribute)
                and f.attr in _UFUNCS
                and isinstance(f.value, ast.Name)
                and f.value.id in _UFUNC_MODULES
            ):
                b = src.span(f)[1]
                new = _UFUNCS[f.attr]
                self.site(group, "ufunc", b - len(f.attr), b, new, f"{f.value.id}.{f.attr} -> {f.value.id}.{new}")
        for _, value in ast.iter_fields(node):
            items = value if isinstance(value, list) else [value]
            for v in items:
                if isinstance(v, ast.expr):
                    self.expr(v, group)
                elif isinstance(v, ast.AST) and not isinstance(v, (ast.expr_context, ast.operator, ast.cmpop)):
                    self.other(v, group)


def _module_tag(rel: str) -> str:
    p = Path(rel)
    return p.parent.name if p.stem == "__init__" else p.stem.lstrip("_")


def _rank(mid: str, salt: str = "cap") -> int:
    """A number in [0, 2**64) fixed by the id (independent for the cap and the sample)."""
    return int.from_bytes(hashlib.sha1(f"{salt}:{mid}".encode()).digest()[:8], "big")


def _capped(ids: list[str], cap: int) -> set[str]:
    """At most cap of the ids (all for cap 0), the smallest SHA-1s: the choice of one does not depend on the rest."""
    return set(ids) if cap <= 0 else set(sorted(ids, key=_rank)[:cap])


def ast_mutants(src: _Source, kind: str, cap: int) -> Iterator[Mutant]:
    """The generic mutants of one Python module: every site, at most cap per function (0: all)."""
    w = _Walker(src)
    w.body(src.tree.body, "<module>")
    tag = _module_tag(src.rel)
    by_group: dict[str, list[_Site]] = {}
    for s in sorted(w.sites, key=lambda s: (s.start, s.op)):
        by_group.setdefault(s.group, []).append(s)
    for group, sites in by_group.items():
        count: dict[str, int] = {}
        named = []
        for s in sites:
            k = count[s.op] = count.get(s.op, 0) + 1
            named.append((f"{tag}/{group}/{s.op}#{k}", s))
        keep = _capped([mid for mid, _ in named], cap)
        for mid, s in named:
            if mid in keep:
                yield replace(
                    src.mutant(mid, [(s.start, s.end, s.new)], f"{group}: {s.what} (line {s.line})"),
                    group=f"{tag}/{group}",
                    kind=kind,
                )


# ----------------------------------------------------------------------------- the paper's data


def data_mutants(src: _Source) -> Iterator[Mutant]:
    """The isoclinic matrices (2), (3): each entry's sign, a swap per row, B = A; E_SIGNS (19)-(22); q_terms (18)."""

    def mutant(mid: str, edits: list[tuple[int, int, str]], description: str, group: str) -> Mutant:
        return replace(src.mutant(mid, edits, description), group=group, kind="core")

    for fname, tag in (("left_isoclinic", "(2)"), ("right_isoclinic", "(3)")):
        rows = _matrix_rows(_function(src.tree, fname), 4)
        for i, row in enumerate(rows):
            for j, entry in enumerate(row):
                s, e = src.span(entry)
                yield mutant(
                    f"algebra/{fname}[{i + 1},{j + 1}]/flip",
                    [(s, e, _negated(src.seg(entry)))],
                    f"{fname} {tag}: flip the sign of entry ({i + 1}, {j + 1}) = {src.seg(entry)}",
                    f"algebra/{fname}[{i + 1}]",
                )
            j1, j2 = (i + 1) % 4, (i + 2) % 4  # swap the two off-diagonal entries (i, i+1), (i, i+2)
            (s1, e1), (s2, e2) = src.span(row[j1]), src.span(row[j2])
            yield mutant(
                f"algebra/{fname}[{i + 1}]/swap{j1 + 1}{j2 + 1}",
                [(s1, e1, src.seg(row[j2])), (s2, e2, src.seg(row[j1]))],
                f"{fname} {tag}: swap entries ({i + 1}, {j1 + 1}) and ({i + 1}, {j2 + 1}) of row {i + 1}",
                f"algebra/{fname}[{i + 1}]",
            )
    left_rows = _matrix_rows(_function(src.tree, "left_isoclinic"), 4)
    right_rows = _matrix_rows(_function(src.tree, "right_isoclinic"), 4)
    edits = [
        (src.span(r[0])[0], src.span(r[-1])[1], ", ".join(src.seg(x) for x in lrow))
        for lrow, r in zip(left_rows, right_rows)
    ]
    yield mutant(
        "algebra/right_isoclinic/=left", edits, "B = A: right_isoclinic (3) returns the matrix of (2)", "algebra/B=A"
    )
    table = _assigned(src.tree, "E_SIGNS")
    for k, row in enumerate(table.elts):  # type: ignore[attr-defined]
        for m, entry in enumerate(row.elts):
            s, e = src.span(entry)
            yield mutant(
                f"algebra/E_SIGNS[{k + 1}][{m}]/flip",
                [(s, e, _negated(src.seg(entry)))],
                f"E_SIGNS: flip the sign of {['I', 'D1', 'D2', 'D3'][m]} in E_{k + 1} ({19 + k})",
                f"algebra/E_SIGNS[{k + 1}]",
            )
    q_signs = _assigned(_function(src.tree, "q_terms"), "signs")
    for k, entry in enumerate(q_signs.elts):  # type: ignore[attr-defined]
        s, e = src.span(entry)
        yield mutant(
            f"algebra/q_terms/sign{k + 1}",
            [(s, e, _negated(src.seg(entry)))],
            f"q_terms (18): flip the sign s_{k + 1} of Q_{k + 1}",
            f"algebra/q_terms[{k // 4}]",
        )


def manuscript_mutants(src: _Source) -> Iterator[Mutant]:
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
            yield replace(
                src.mutant(
                    f"manuscript/{key}/{pos}", [(at, at + 1, new)], f"{key}: {text[pos]!r} -> {new!r} at offset {pos}"
                ),
                group=f"manuscript/{key}",
                kind="manuscript",
            )


def generate(
    base: Path, cap: int = DEFAULT_CAP, sample: float = DEFAULT_SAMPLE, manuscript_cap: int = MANUSCRIPT_CAP
) -> tuple[list[Mutant], list[str]]:
    """The selected mutants, in a deterministic order, and the problems met (a target that is gone, a duplicate id).

    At most ``cap`` per group (0: all), then the fraction ``sample`` of them, both chosen by the SHA-1 of the id.
    """
    mutants: list[Mutant] = []
    problems: list[str] = []

    def collect(rel: str, it: Iterator[Mutant]) -> None:
        try:
            mutants.extend(it)
        except (LookupError, ValueError, SyntaxError, OSError) as exc:
            problems.append(f"{rel}: {exc}")

    def capped(it: Iterator[Mutant], cap: int = cap) -> Iterator[Mutant]:
        groups: dict[str, list[Mutant]] = {}
        for m in it:
            groups.setdefault(m.group, []).append(m)
        for ms in groups.values():
            keep = _capped([m.id for m in ms], cap)
            yield from (m for m in ms if m.id in keep)

    collect("algebra data", capped(data_mutants(_Source(base, "derivations/core/algebra.py"))))
    for rel, kind in TARGETS.items():
        if not (base / rel).is_file():
            problems.append(f"{rel}: the target is gone")
            continue
        collect(rel, ast_mutants(_Source(base, rel), kind, cap))
    collect(MANUSCRIPT, capped(manuscript_mutants(_Source(base, MANUSCRIPT)), manuscript_cap))
    if sample < 1:
        mutants = [m for m in mutants if _rank(m.id, "sample") < sample * 2**64]
    seen: set[str] = set()
    for m in mutants:
        if m.id in seen:
            problems.append(f"duplicate mutant id {m.id}")
        seen.add(m.id)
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


def pytest_command(repo: Path, kind: str, modules: tuple[str, ...] = ()) -> list[str]:
    """The tests of a kind, after the doctests of ``modules`` (the mutated module: its examples are tests too)."""
    files = [*modules, *(f for f in TESTS[kind] if (repo / f.split("::")[0]).is_file())]
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", "-rfE", "-m", "not slow", *files]
    for d in DESELECTED.get(kind, ()):
        cmd += ["--deselect", d]
    return cmd


@dataclass
class Result:
    mutant: Mutant | None
    outcome: str  # "killed", "timeout", "survived", "error"
    seconds: float
    by: str = ""


_FAILED = re.compile(r"^(FAILED|ERROR) (.+?)(?: - |$)", re.M)
#: pytest's words when a test module (or conftest) does not import: the mutated package failed at import.
_IMPORT_FAILED = re.compile(r"ERROR collecting|ImportError while loading conftest|while loading conftest|Traceback")


def classify(returncode: int, stdout: str, stderr: str) -> tuple[str, str]:
    """(outcome, by): killed only when a test failed or the package did not import; else an error of pytest."""
    if returncode == 0:
        return "survived", ""
    m = _FAILED.search(stdout)
    if returncode == 1 and m:
        return "killed", m.group(2)
    out = stdout + stderr
    if returncode in (1, 2, 4) and _IMPORT_FAILED.search(out):
        tail = [ln.strip() for ln in out.splitlines() if ln.strip()]
        errs = [ln for ln in tail if re.match(r"^E?\s*\w*(Error|Exception)\b", ln)]
        where = m.group(2) if m else f"exit {returncode}"
        return "killed", f"{where} (import): " + (errs[-1] if errs else tail[-1])
    return "error", f"exit {returncode}: " + (out.strip().splitlines() or ["no output"])[-1]


def run_one(base: Path, mutant: Mutant | None, kind: str, *, timeout: float, paper: bool) -> Result:
    """Copy base, apply the mutant, run the tests of its kind there; the temporary copy is removed afterwards."""
    start = time.perf_counter()
    tmp = Path(tempfile.mkdtemp(prefix="mutant-"))
    try:
        repo = tmp / "repo"
        shutil.copytree(base, repo, ignore=IGNORED)
        if mutant is not None:
            target = repo / mutant.file
            target.write_text(mutant.apply(target.read_text(encoding="utf-8")), encoding="utf-8")
        env = {k: v for k, v in os.environ.items() if k not in ("DERIVATIONS_PAPER", "PYTHONPATH")}
        env.update(PYTHONPATH=str(repo), PYTHONDONTWRITEBYTECODE="1", PYTHONHASHSEED="0", DERIVATIONS_JOBS="1")
        if paper and PAPER.is_file():
            env["DERIVATIONS_PAPER"] = str(PAPER)
        try:
            if mutant is None:
                modules = tuple(f for f, k in TARGETS.items() if k == kind)
            else:
                modules = (mutant.file,) if mutant.file.endswith(".py") else ()
            proc = subprocess.run(
                pytest_command(repo, kind, modules), cwd=repo, env=env, capture_output=True, text=True, timeout=timeout
            )
        except subprocess.TimeoutExpired:
            return Result(mutant, "timeout", time.perf_counter() - start, f"> {timeout:.0f} s")
        outcome, by = classify(proc.returncode, proc.stdout, proc.stderr)
        if mutant is None and outcome != "survived":
            by += "\n" + proc.stdout[-4000:] + proc.stderr[-2000:]
        return Result(mutant, outcome, time.perf_counter() - start, by)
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
    p.add_argument(
        "--cap", type=int, default=DEFAULT_CAP, metavar="N", help=f"mutants per group, 0: all (default {DEFAULT_CAP})"
    )
    p.add_argument(
        "--sample",
        type=float,
        default=DEFAULT_SAMPLE,
        metavar="F",
        help=f"fraction of the capped mutants kept, by SHA-1 of the id (default {DEFAULT_SAMPLE})",
    )
    p.add_argument(
        "--manuscript-cap",
        type=int,
        default=MANUSCRIPT_CAP,
        metavar="N",
        help=f"mutants per printed form, 0: all three (default {MANUSCRIPT_CAP})",
    )
    args = p.parse_args(argv)
    if args.jobs < 1:
        p.error("--jobs must be at least 1")
    if not 0 < args.sample <= 1:
        p.error("--sample must be in (0, 1]")

    work = Path(tempfile.mkdtemp(prefix="mutation-"))
    try:
        base = snapshot(work)
        mutants, problems = generate(base, args.cap, args.sample, args.manuscript_cap)
        everything = {m.id for m in generate(base, 0, 1.0, 0)[0]} if EQUIVALENT else set()
        problems += [f"EQUIVALENT names {mid}, which is not generated" for mid in EQUIVALENT if mid not in everything]
        for prob in problems:
            print(f"warning: {prob}", file=sys.stderr)
        if args.only:
            mutants = [m for m in mutants if any(o in m.id or o in m.description for o in args.only)]
        if args.list:
            for k, m in enumerate(mutants, 1):
                print(f"{k:4d}  {m.id:<52} {m.file}\n      {m.description}\n      {m.diff()}")
            print(f"{len(mutants)} mutants; " + ", ".join(f"{f} {n}" for f, n in _per_file(mutants).items()))
            return 0
        if not mutants:
            print("no mutants selected", file=sys.stderr)
            return 2
        t0 = time.perf_counter()
        kinds = list(dict.fromkeys(m.kind for m in mutants))
        print(
            f"{len(mutants)} mutants (cap {args.cap} per group, {args.manuscript_cap} per printed form, "
            f"sample {args.sample:g}), {args.jobs} worker(s), "
            f"timeout {args.timeout:.0f} s, paper text {'visible' if args.paper else 'hidden'}; commands:",
            flush=True,
        )
        for kind in kinds:
            print(f"  {kind}: {' '.join(pytest_command(base, kind, ('<the mutated module>',))[1:])}", flush=True)
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            baselines = list(pool.map(lambda k: run_one(base, None, k, timeout=args.timeout, paper=args.paper), kinds))
        for kind, b in zip(kinds, baselines):
            if b.outcome != "survived":
                print(
                    f"the unmutated copy fails the {kind} tests ({b.outcome}, {b.by}); fix them first", file=sys.stderr
                )
                return 1
            print(f"baseline (no mutant), {kind} tests: pass in {b.seconds:.1f} s", flush=True)

        lock, done = threading.Lock(), [0]

        def work_on(m: Mutant) -> Result:
            r = run_one(base, m, m.kind, timeout=args.timeout, paper=args.paper)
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


def _per_file(mutants: list[Mutant]) -> dict[str, int]:
    out: dict[str, int] = {}
    for m in mutants:
        out[m.file] = out.get(m.file, 0) + 1
    return out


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
            print("      NOT EXPLAINED: add a killing test beside the tests of its module, or explain it")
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
