"""Earlier public names kept importable: a module's ``__getattr__`` (PEP 562) that serves each one with a
DeprecationWarning naming its replacement.

>>> import warnings
>>> getattr_ = deprecated_names("derivations.example", {"old": ("new", lambda: 42)})
>>> with warnings.catch_warnings(record=True) as caught:
...     warnings.simplefilter("always")
...     value = getattr_("old")
>>> value, str(caught[0].message)
(42, 'derivations.example.old is deprecated; use new')
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["deprecated_names"]


def deprecated_names(module: str, names: Mapping[str, tuple[str, Callable[[], Any]]]) -> Callable[[str], Any]:
    """``__getattr__`` for ``module``: ``names`` maps an earlier name to (what to use instead, its value)."""

    def module_getattr(name: str) -> Any:
        if name in names:
            new, value = names[name]
            warnings.warn(f"{module}.{name} is deprecated; use {new}", DeprecationWarning, stacklevel=2)
            return value()
        raise AttributeError(f"module {module!r} has no attribute {name!r}")

    return module_getattr
