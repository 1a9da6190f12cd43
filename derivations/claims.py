"""The registry of the paper's claims, and the runner that proves them.

A claim is registered by a section module with :func:`claim`.  Its check
function derives the claim from the definitions (using the core), reads the
printed form (from :mod:`derivations.printed`), and returns an
:class:`Outcome`: the derived object, the *support* proofs that the derivation
itself holds, and the *comparison* of derived against printed.

Status, decided here and nowhere else:

``failed``      a support proof does not hold, or the check raised: the toolkit's bug;
``definition``  a definition (its ``kind``), whose stated checks all hold;
``erratum``     the derivation holds and the printed form differs (both kept, with the correction);
``verified``    the derivation holds and equals the printed form.

Each claim also declares the status it is expected to reach (``expect``); the
test suite pins the two together, so a sign flipped anywhere (core, printed
data, tables) changes a status and fails CI.

>>> from derivations.claims import verify
>>> [rec.status for rec in verify("(9)")]
['verified']
"""

from __future__ import annotations

import importlib
import multiprocessing
import os
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from .proof import Proof

__all__ = [
    "Claim",
    "Outcome",
    "Record",
    "STATUSES",
    "REPORT_FIELDS",
    "claim",
    "registry",
    "verify",
    "verify_all",
    "labels",
    "SECTION_MODULES",
]

STATUSES = ("verified", "erratum", "definition", "failed")

#: The fields of each claim in report.json, as issue 3 specifies them.
REPORT_FIELDS = ("label", "section", "title", "status", "method", "seconds", "printed_latex", "derived_latex", "note")

#: The section modules, in the paper's order; importing one registers its claims.
SECTION_MODULES = (
    "derivations.sections.isoclinic",
    "derivations.sections.digression",
    "derivations.sections.rotations",
    "derivations.sections.translations",
    "derivations.sections.kinematics",
    "derivations.sections.examples",
    "derivations.sections.appendix",
)


@dataclass
class Outcome:
    """What a check returns.

    ``support``: proofs that the derivation holds (each must hold).
    ``comparison``: derived versus printed (None when nothing is printed to compare).
    ``printed``: the printed form as read, for display.
    ``correction``: for an erratum, what the printed form should read.
    """

    derived: Any
    support: list[Proof] = field(default_factory=list)
    comparison: Proof | None = None
    printed: Any = None
    note: str = ""
    correction: str = ""


@dataclass(frozen=True)
class Claim:
    """A registered claim of the paper."""

    id: str
    label: str
    section: str
    title: str
    printed_key: str | None
    check: Callable[[], Outcome]
    kind: str  # "identity" or "definition"
    expect: str


@dataclass
class Record:
    """The result of proving one claim: what report.json, LaTeX, tests and notebooks read."""

    id: str
    label: str
    section: str
    title: str
    status: str
    method: str
    seconds: float
    printed_latex: str | None
    note: str
    correction: str
    expect: str
    derived: Any = field(default=None, repr=False)
    printed: Any = field(default=None, repr=False)
    residual: str = ""
    _derived_latex: str | None = field(default=None, repr=False)

    @property
    def derived_latex(self) -> str:
        """LaTeX of the derived object, typeset on first use (verify_all alone does not pay for it)."""
        if self._derived_latex is None:
            try:
                self._derived_latex = _latex(self.derived) if self.derived is not None else ""
            except Exception as exc:  # pragma: no cover - printing must not hide a result
                self._derived_latex = f"\\text{{unprintable: {type(exc).__name__}}}"
        return self._derived_latex

    def as_json(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "label": self.label,
            "section": self.section,
            "title": self.title,
            "status": self.status,
            "method": self.method,
            "seconds": round(self.seconds, 6),
            "printed_latex": self.printed_latex,
            "derived_latex": self.derived_latex,
            "note": self.note,
            "correction": self.correction,
        }


_REGISTRY: dict[str, Claim] = {}


def claim(
    id: str,
    *,
    label: str,
    section: str,
    title: str,
    printed: str | None = None,
    kind: str = "identity",
    expect: str | None = None,
) -> Callable[[Callable[[], Outcome]], Callable[[], Outcome]]:
    """Register a check function as a claim of the paper.

    ``printed`` names the key of the printed form: ``"DISPLAYS:(23)"``,
    ``"TABLES:(12)"``, ``"TABLE_ROWS:Table I R_x"`` or ``"INLINE:det (50)"``.
    """
    if kind not in ("identity", "definition"):
        raise ValueError(f"kind must be 'identity' or 'definition', got {kind!r}")
    if expect is None:
        expect = "definition" if kind == "definition" else "verified"
    if expect not in STATUSES:
        raise ValueError(f"expect must be one of {STATUSES}, got {expect!r}")

    def deco(fn: Callable[[], Outcome]) -> Callable[[], Outcome]:
        if id in _REGISTRY:
            raise ValueError(f"claim id {id!r} registered twice")
        _REGISTRY[id] = Claim(id, label, section, title, printed, fn, kind, str(expect))
        return fn

    return deco


def _load() -> None:
    for mod in SECTION_MODULES:
        importlib.import_module(mod)


def registry() -> list[Claim]:
    """Every claim, in the order of the paper (sections in order, claims as registered)."""
    _load()
    return list(_REGISTRY.values())


def labels() -> list[str]:
    """The distinct printed labels of the registry, in order."""
    seen: dict[str, None] = {}
    for c in registry():
        seen.setdefault(c.label, None)
    return list(seen)


def printed_latex(key: str | None) -> str | None:
    """The verbatim printed string for a claim's printed key."""
    if key is None:
        return None
    from . import printed

    where, _, name = key.partition(":")
    data = getattr(printed, where)
    value = data[name]
    if isinstance(value, tuple):  # a table: rows of cells
        return "\n".join("\t".join(row) for row in value)
    return value


def _latex(obj: Any) -> str:
    from .latex import derived_latex

    return derived_latex(obj)


def run_claim(c: Claim) -> Record:
    """Prove one claim and make its record (never raises for a failing claim)."""
    start = time.perf_counter()
    note = correction = residual = ""
    derived = printed_obj = None
    try:
        out = c.check()
        derived, printed_obj = out.derived, out.printed
        note, correction = out.note, out.correction
        methods = [p.method for p in out.support] + ([out.comparison.method] if out.comparison is not None else [])
        method = ", ".join(dict.fromkeys(methods)) or "none"
        bad = [p for p in out.support if not p.holds]
        if bad:
            status = "failed"
            residual = f"support proof ({bad[0].method}) fails at {bad[0].where}: {bad[0].residual}"
        elif c.kind == "definition":
            status = "definition"
            if out.comparison is not None and not out.comparison.holds:
                status = "failed"
                residual = f"definition differs from the printed form at {out.comparison.where}"
        elif out.comparison is None:
            status = "verified"
        elif out.comparison.holds:
            status = "verified"
        else:
            status = "erratum"
            residual = f"differs at {out.comparison.where}: {out.comparison.residual}"
            if not correction:
                correction = "the printed form should read as derived"
    except Exception as exc:  # a check that raises is a failed claim, reported, not a crash
        status, method = "failed", "error"
        residual = f"{type(exc).__name__}: {exc}"
    seconds = time.perf_counter() - start
    if residual and status in ("erratum", "failed"):
        note = (note + " " if note else "") + f"[{residual}]"
    return Record(
        id=c.id,
        label=c.label,
        section=c.section,
        title=c.title,
        status=status,
        method=method,
        seconds=seconds,
        printed_latex=printed_latex(c.printed_key),
        note=note,
        correction=correction,
        expect=c.expect,
        derived=derived,
        printed=printed_obj,
        residual=residual,
    )


def select(wanted: Iterable[str] | None) -> list[Claim]:
    """Claims whose label or id is in ``wanted`` (all if None); ValueError naming unknown labels."""
    claims = registry()
    if wanted is None:
        return claims
    wanted = list(wanted)
    known = {c.label for c in claims} | {c.id for c in claims}
    unknown = [w for w in wanted if w not in known]
    if unknown:
        raise ValueError(
            f"unknown label(s): {', '.join(unknown)}; labels look like '(23)', 'Table I', '(12)' "
            "(see derivations.claims.labels())"
        )
    return [c for c in claims if c.label in wanted or c.id in wanted]


def verify(label: str) -> list[Record]:
    """Prove the claims with this label (or id).

    >>> verify("(14)")[0].status
    'verified'
    """
    return [run_claim(c) for c in select([label])]


def _run_by_id(claim_id: str) -> Record:
    return run_claim(_REGISTRY[claim_id])


def default_jobs(n_claims: int) -> int:
    """Worker processes for verify_all: $DERIVATIONS_JOBS, else up to 2 on Linux (fork), 1 for few claims."""
    env = os.environ.get("DERIVATIONS_JOBS")
    if env:
        try:
            jobs = int(env)
        except ValueError:
            raise ValueError(f"DERIVATIONS_JOBS must be an integer, got {env!r}") from None
        return max(1, jobs)
    if sys.platform != "linux" or n_claims < 20:
        return 1
    return max(1, min(2, os.cpu_count() or 1))


def verify_all(
    labels: Iterable[str] | None = None,
    progress: Callable[[Record], None] | None = None,
    jobs: int | None = None,
) -> list[Record]:
    """Prove every claim (or those labelled), in the paper's order, calling ``progress(record)`` after each.

    ``jobs`` worker processes share the claims (default :func:`default_jobs`); the records, their
    order and everything derived are the same for any ``jobs``.
    """
    claims = select(labels)
    jobs = default_jobs(len(claims)) if jobs is None else max(1, int(jobs))
    out: list[Record] = []
    if jobs == 1:
        results: Iterable[Record] = (run_claim(c) for c in claims)
    else:
        pool = multiprocessing.get_context("fork").Pool(jobs)
        results = pool.imap(_run_by_id, [c.id for c in claims], chunksize=1)
    try:
        for rec in results:
            if progress is not None:
                progress(rec)
            out.append(rec)
    finally:
        if jobs != 1:
            pool.close()
            pool.join()
    return out


def summary(records: Iterable[Record]) -> dict[str, Any]:
    """Counts by status and total seconds."""
    records = list(records)
    counts = {s: sum(1 for r in records if r.status == s) for s in STATUSES}
    return {"counts": counts, "claims": len(records), "seconds": round(sum(r.seconds for r in records), 3)}
