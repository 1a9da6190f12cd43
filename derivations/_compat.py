"""The flat module paths of earlier releases, kept importable: ``derivations.algebra`` is
``derivations.core.algebra`` (the same module object), with a DeprecationWarning naming the new path.

>>> import warnings
>>> with warnings.catch_warnings(record=True) as caught:
...     warnings.simplefilter("always")
...     import derivations.algebra as old
>>> import derivations.core.algebra as new
>>> old is new, str(caught[0].message)
(True, 'derivations.algebra moved to derivations.core.algebra; import it from there')
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
import warnings
from types import ModuleType

#: old module path -> where it lives now (the layers: core, proof, paper, claims, render, numeric, cli).
MOVED = {
    "derivations.algebra": "derivations.core.algebra",
    "derivations.dual": "derivations.core.dual",
    "derivations.motions": "derivations.core.motions",
    "derivations.cayley": "derivations.core.cayley",
    "derivations.dual_quaternion": "derivations.core.dual_quaternion",
    "derivations.certificate": "derivations.proof.certificate",
    "derivations.counterexample": "derivations.proof.counterexample",
    "derivations.transcription": "derivations.paper.formulas",
    "derivations.latex": "derivations.render.latex",
    "derivations.teaching": "derivations.render.teaching",
    "derivations.coq": "derivations.render.coq",
    "derivations.correct": "derivations.render.correct",
    "derivations.numeric_dq": "derivations.numeric.dual_quaternion",
    "derivations.codegen": "derivations.numeric.codegen",
    "derivations.build": "derivations.cli",
    "derivations.sections": "derivations.claims.sections",
    **{
        f"derivations.sections.{s}": f"derivations.claims.sections.{s}"
        for s in (
            "isoclinic",
            "digression",
            "rotations",
            "translations",
            "kinematics",
            "examples",
            "appendix",
            "beyond",
        )
    },
}


class _MovedFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Resolves an old path to the module at its new one (one module object under two names)."""

    def find_spec(
        self, fullname: str, path: object = None, target: object = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname not in MOVED:
            return None
        return importlib.util.spec_from_loader(fullname, self, is_package=fullname == "derivations.sections")

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType:
        new = MOVED[spec.name]
        warnings.warn(f"{spec.name} moved to {new}; import it from there", DeprecationWarning, stacklevel=2)
        module = importlib.import_module(new)
        self._spec = module.__spec__
        return module

    def get_code(self, fullname: str) -> object:
        """The new module's code, for ``python -m derivations.build`` (runpy runs it as ``__main__``)."""
        new = MOVED[fullname]
        print(f"note: python -m {fullname} is now python -m {new}", file=sys.stderr)
        spec = importlib.util.find_spec(new)
        assert spec is not None and spec.loader is not None
        return spec.loader.get_code(new)  # type: ignore[attr-defined]

    def exec_module(self, module: ModuleType) -> None:
        module.__spec__ = self._spec  # the import system set the old name's spec; the module keeps its own


def install() -> None:
    if not any(isinstance(f, _MovedFinder) for f in sys.meta_path):
        sys.meta_path.append(_MovedFinder())
