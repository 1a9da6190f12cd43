"""The layers of ARCHITECTURE.md, enforced: no module of derivations imports a layer above its own, nor a private
name of another layer, and no two files import each other (directly or around a circle).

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
        "line 4: derivations.claims.registry (claims)",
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


def private_imports(path: Path, source: str | None = None) -> list[str]:
    """Private names (``_x``) and private modules imported from another layer: a layer uses another's public
    names only."""
    name = module_name(path)
    here = layer(name)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8") if source is None else source)):
        if not isinstance(node, ast.ImportFrom):
            continue
        if node.level:
            base = package.split(".")[: len(package.split(".")) - node.level + 1]
            mod = ".".join(base + ([node.module] if node.module else []))
        else:
            mod = node.module or ""
        if mod.split(".")[0] != "derivations" or layer(mod) == here:
            continue
        private = [p for p in mod.split(".") if p.startswith("_") and not p.startswith("__")]
        private += [a.name for a in node.names if a.name.startswith("_") and not a.name.startswith("__")]
        if private:
            out.append(f"line {node.lineno}: {mod} ({', '.join(private)})")
    return out


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(PKG.parent)))
def test_no_private_name_is_imported_across_layers(path: Path) -> None:
    bad = private_imports(path)
    assert not bad, f"{module_name(path)} imports private names of another layer: {'; '.join(bad)}"


def test_the_private_import_rule_can_fail() -> None:
    source = "from derivations.core.decide import _kind\nfrom derivations.core._inputs import x\nfrom . import _y\n"
    assert private_imports(PKG / "proof" / "example.py", source) == [
        "line 1: derivations.core.decide (_kind)",
        "line 2: derivations.core._inputs (_inputs)",
    ]


def import_graph(sources: dict[Path, str] | None = None) -> dict[str, set[str]]:
    """Module -> the modules of the package it imports (anywhere in it); ``from package import submodule`` is an
    edge to the submodule only (the package's ``__init__`` runs first in any case)."""
    graph: dict[str, set[str]] = {}
    for path, source in (sources or {p: p.read_text(encoding="utf-8") for p in FILES}).items():
        name = module_name(path)
        package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
        edges = set()
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.Import):
                edges |= {a.name for a in node.names if a.name in MODULES}
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[: len(package.split(".")) - node.level + 1]
                    mod = ".".join(base + ([node.module] if node.module else []))
                else:
                    mod = node.module or ""
                subs = {f"{mod}.{a.name}" for a in node.names if f"{mod}.{a.name}" in MODULES}
                if len(subs) < len(node.names) and mod in MODULES:
                    edges.add(mod)
                edges |= subs
        graph[name] = edges - {name}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import cycles of ``graph``: its strongly connected components of more than one module."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    out: list[list[str]] = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph.get(root, ()))))]
        index[root] = low[root] = len(index)
        stack.append(root)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                elif w in stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    x = stack.pop()
                    comp.append(x)
                    if x == v:
                        break
                if len(comp) > 1:
                    out.append(sorted(comp))
    return out


def test_no_import_cycle_between_files() -> None:
    assert not cycles(import_graph())


def test_the_cycle_rule_can_fail() -> None:
    a, b = PKG / "core" / "a_.py", PKG / "core" / "b_.py"
    MODULES.update({"derivations.core.a_", "derivations.core.b_"})
    try:
        graph = import_graph({a: "from .b_ import x\n", b: "def f():\n    from .a_ import y\n"})
    finally:
        MODULES.difference_update({"derivations.core.a_", "derivations.core.b_"})
    assert cycles(graph) == [["derivations.core.a_", "derivations.core.b_"]]
