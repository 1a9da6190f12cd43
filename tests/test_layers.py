"""The layers of ARCHITECTURE.md, enforced: no module of derivations imports a layer above its own.

core -> proof -> claims -> render -> cli, with paper (the manuscript reader) beside proof on core, and
numeric beside them all (its runtime imports numpy only; its generator, codegen, reads the core).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "derivations"

#: layer -> the layers it may import (itself included).
ALLOWED = {
    "core": {"core"},
    "proof": {"core", "proof"},
    "paper": {"core", "paper"},
    "claims": {"core", "proof", "paper", "claims"},
    "render": {"core", "proof", "paper", "claims", "render"},
    "numeric": {"core", "numeric"},
    "cli": {"core", "proof", "paper", "claims", "render", "cli"},
    "top": {"core", "proof", "paper", "claims", "render", "numeric", "cli", "top"},
}
#: the numeric modules a process runs: numpy (and numba) only, never sympy or another layer ...
NUMERIC_RUNTIME = {
    "derivations.numeric",
    "derivations.numeric._backend",
    "derivations.numeric._checks",
    "derivations.numeric._dq_elements",
    "derivations.numeric._dq_kernels",
    "derivations.numeric._dq_numpy",
    "derivations.numeric._generated",
    "derivations.numeric._normalize",
    "derivations.numeric._rotation4d",
    "derivations.numeric._screw",
    "derivations.numeric._transforms",
    "derivations.numeric.dual_quaternion",
    "derivations.numeric.gufuncs",
}
#: ... but for the core's sympy-free modules: the steps (62)-(65) of Cayley's factorization, which the batch runs.
SYMPY_FREE_CORE = {"derivations.core.cayley_steps"}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PKG.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in ALLOWED else "top"


def imports(path: Path, source: str | None = None) -> list[tuple[int, str]]:
    """(line, absolute module) of every import in the file, function-level ones included."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8") if source is None else source)):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod == "derivations" and all(a.name == "__version__" for a in node.names):
                continue  # the version number, the one thing every layer may read from the top
            out.append((node.lineno, mod))
            out += [(node.lineno, f"{mod}.{a.name}") for a in node.names if f"{mod}.{a.name}" in MODULES]
    return out


MODULES = {module_name(p) for p in PKG.rglob("*.py")}
FILES = sorted(PKG.rglob("*.py"))


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(PKG.parent)))
def test_no_module_imports_a_layer_above_its_own(path: Path) -> None:
    bad = upward(path)
    assert not bad, f"{module_name(path)} ({layer(module_name(path))}) imports above its layer: {'; '.join(bad)}"


def module_level_imports(path: Path) -> list[tuple[int, str]]:
    """The imports a module runs when it is imported (not those inside its functions, run on demand)."""
    lines = set()
    stack = list(ast.parse(path.read_text(encoding="utf-8")).body)
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            continue
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            lines.add(node.lineno)
        stack.extend(ast.iter_child_nodes(node))
    return [(line, mod) for line, mod in imports(path) if line in lines]


@pytest.mark.parametrize("module", sorted(NUMERIC_RUNTIME))
def test_the_numeric_runtime_imports_no_sympy_and_no_other_layer(module: str) -> None:
    """Importing the batch kernels pays for numpy only (the exact core is imported on demand, by name)."""
    path = next(p for p in FILES if module_name(p) == module)
    bad = [
        f"line {line}: {mod}"
        for line, mod in module_level_imports(path)
        if mod.split(".")[0] == "sympy"
        or (mod.split(".")[0] == "derivations" and layer(mod) != "numeric" and mod not in SYMPY_FREE_CORE)
    ]
    assert not bad, f"{module} imports, when imported, {bad}"


@pytest.mark.parametrize("module", sorted(SYMPY_FREE_CORE))
def test_the_sympy_free_core_imports_no_sympy_and_nothing_of_the_package(module: str) -> None:
    """What the numeric runtime may import of the core imports, anywhere in it, neither sympy nor derivations."""
    path = next(p for p in FILES if module_name(p) == module)
    bad = [f"line {line}: {mod}" for line, mod in imports(path) if mod.split(".")[0] in ("sympy", "derivations")]
    assert not bad, f"{module} imports {bad}"


def upward(path: Path, source: str | None = None) -> list[str]:
    here = layer(module_name(path))
    return [
        f"line {line}: {mod} ({layer(mod)})"
        for line, mod in sorted(imports(path, source))
        if mod.split(".")[0] == "derivations" and layer(mod) not in ALLOWED[here]
    ]


def test_the_layer_test_sees_an_upward_import() -> None:
    """The rule can fail: a core module importing the claims, or (relatively) the renderers, is reported."""
    source = (
        "import sympy\nfrom .dual import eps\ndef f():\n    from derivations.claims import registry\n"
        "from ..render import latex\n"
    )
    assert upward(PKG / "core" / "example.py", source) == [
        "line 4: derivations.claims (claims)",
        "line 5: derivations.render (render)",
        "line 5: derivations.render.latex (render)",
    ]


def test_the_numeric_package_only_imports_and_lists() -> None:
    """derivations/numeric/__init__.py holds no code: its docstring, imports of the private modules and __all__,
    every name of which it imports (no module ``__getattr__`` serving names on demand)."""
    tree = ast.parse((PKG / "numeric" / "__init__.py").read_text(encoding="utf-8"))
    docstring, *body = tree.body
    assert isinstance(docstring, ast.Expr) and isinstance(docstring.value, ast.Constant)
    imported: set[str] = set()
    listed: list[str] = []
    for node in body:
        if isinstance(node, ast.ImportFrom):
            imported |= {a.asname or a.name for a in node.names}
        else:
            assert isinstance(node, ast.Assign) and [t.id for t in node.targets if isinstance(t, ast.Name)] == [
                "__all__"
            ], f"line {node.lineno}: not an import or __all__"
            listed = ast.literal_eval(node.value)
    assert set(listed) == imported - {"annotations"}


def test_no_hand_written_numeric_module_exceeds_600_lines() -> None:
    generated = {"_generated.py", "_dq_elements.py"}  # written by tools/gen_numeric.py, tools/gen_numeric_gufuncs.py
    long = {
        p.name: n
        for p in (PKG / "numeric").glob("*.py")
        if p.name not in generated and (n := len(p.read_text(encoding="utf-8").splitlines())) > 600
    }
    assert not long, long
