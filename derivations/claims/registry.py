"""The registry of the paper's claims: :func:`claim` registers a check, :func:`registry` lists the claims in
the paper's order of sections, :func:`select` picks them by label or id.
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable, Iterable

from derivations.paper.forms import PrintedForms
from derivations.proof.counterexample import Hypotheses

from .contract import Claim, Outcome

STATUSES = ("verified", "erratum", "definition", "unread", "failed")

#: The paper's sections in the order it prints them; each claim names one (``section=``), and the
#: registry lists claims in this order (within a section, as registered).
SECTION_ORDER = ("II", "III", "IV", "V", "VI", "VII", "Appendix", "Beyond")


def section_modules() -> list[str]:
    """The modules of :mod:`derivations.claims.sections`, discovered (a new file there is a new section)."""
    from . import sections

    return sorted(
        f"{sections.__name__}.{m.name}" for m in pkgutil.iter_modules(sections.__path__) if not m.name.startswith("_")
    )


_REGISTRY: dict[str, Claim] = {}


#: ``printed`` of :func:`claim` when it is not given: the claim's label
_THE_LABEL = "the label"


def claim(
    id: str,
    *,
    label: str | None = None,
    section: str,
    title: str,
    printed: str | tuple[str, ...] | None = _THE_LABEL,
    kind: str = "identity",
    expect: str | None = None,
    no_print: str = "",
    given: Hypotheses | None = None,
    auxiliary: tuple[str, ...] = (),
    cell: tuple[str, str, str] | None = None,
) -> Callable[[Callable[[PrintedForms], Outcome]], Callable[[PrintedForms], Outcome]]:
    """Register a check function as a claim of the paper.

    ``label`` is how the paper refers to it (default: the id).  ``printed`` names the printed form(s) the
    check receives: ``"(23)"`` (a numbered display or table) or the name of an unnumbered form in
    :data:`derivations.paper.LOCATORS` (``"K1"``, ``"Table I R_x"``, ``"det (50)"``), or a tuple of them
    (default: the label).  A claim with no printed form has ``printed=None`` and says why in ``no_print``.  ``given``
    are the claim's hypotheses (unit norms, c^2 + s^2 = 1, t = tan(phi/2)): every comparison of the claim
    decides under them, and a counterexample is a point where they hold.  ``auxiliary`` names printed keys the
    claim reads in part (the expansions of K_1..K_4 in (23)): their displays are read whole by their own claims.
    ``cell`` is the claim's cell of a table of the paper, (table, row, column): what the table is typeset from.
    """
    if kind not in ("identity", "definition"):
        raise ValueError(f"kind must be 'identity' or 'definition', got {kind!r}")
    if section not in SECTION_ORDER:
        raise ValueError(f"section must be one of {SECTION_ORDER}, got {section!r}")
    if expect is None:
        expect = "definition" if kind == "definition" else "verified"
    if expect not in STATUSES:
        raise ValueError(f"expect must be one of {STATUSES}, got {expect!r}")
    label = id if label is None else label
    if printed is _THE_LABEL:
        printed = label
    keys = (printed,) if isinstance(printed, str) else tuple(printed or ())
    if not keys and not no_print:
        raise ValueError(f"claim {id!r} has no printed form: say why with no_print=")

    def deco(fn: Callable[[PrintedForms], Outcome]) -> Callable[[PrintedForms], Outcome]:
        if id in _REGISTRY:
            raise ValueError(f"claim id {id!r} registered twice")
        if set(auxiliary) - set(keys):
            raise ValueError(f"claim {id!r}: auxiliary keys {sorted(set(auxiliary) - set(keys))} are not printed keys")
        _REGISTRY[id] = Claim(
            id,
            label,
            section,
            title,
            keys,
            fn,
            kind,
            str(expect),
            no_print,
            given or Hypotheses(),
            tuple(auxiliary),
            cell,
        )
        return fn

    return deco


def _load() -> None:
    for mod in section_modules():
        importlib.import_module(mod)


def registry() -> list[Claim]:
    """Every claim, in the order of the paper (sections in order, claims as registered)."""
    _load()
    return sorted(_REGISTRY.values(), key=lambda c: SECTION_ORDER.index(c.section))


def labels() -> list[str]:
    """The distinct printed labels of the registry, in order."""
    seen: dict[str, None] = {}
    for c in registry():
        seen.setdefault(c.label, None)
    return list(seen)


def select(wanted: str | Iterable[str] | None) -> list[Claim]:
    """Claims whose label or id is in ``wanted`` (one label, several, or all if None); ValueError naming
    unknown labels."""
    claims = registry()
    if wanted is None:
        return claims
    wanted = [wanted] if isinstance(wanted, str) else list(wanted)
    known = {c.label for c in claims} | {c.id for c in claims}
    unknown = [w for w in wanted if w not in known]
    if unknown:
        raise ValueError(
            f"unknown label(s): {', '.join(unknown)}; labels look like '(23)', 'Table I', '(12)' "
            "(see derivations.claims.labels())"
        )
    return [c for c in claims if c.label in wanted or c.id in wanted]
