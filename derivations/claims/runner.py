"""The runner: :func:`run_claim` proves one claim against a manuscript and decides its status (the one status
policy, see :mod:`derivations.claims`), :func:`verify` and :func:`verify_all` prove them in parallel, with the
proof cache.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterable
from typing import Any

from derivations.core.parallel import TimedOut, default_jobs, fork_map
from derivations.paper import Manuscript, UnreadError, read_manuscript, shipped
from derivations.paper.forms import PrintedForms
from derivations.proof.counterexample import find_counterexample
from derivations.proof.lemmas import claim_certificate

from .cache import ProofCache
from .compare import _GIVEN
from .contract import Claim, Fix, Outcome, Record
from .registry import _REGISTRY, STATUSES, select


def _printed_latex(forms: PrintedForms | None) -> str | None:
    """The printed form of a claim's first key, printed back from its terms (a table as rows of cells): what
    the report and the LaTeX show, never the manuscript's own text."""
    if not forms:
        return None
    try:
        return forms[0].latex or None
    except UnreadError:
        return None


def _status(c: Claim, out: Outcome) -> tuple[str, str, dict[str, Any] | None]:
    """(status, residual, counterexample) from a check's outcome: the one status policy."""
    bad = [p for p in out.checks if not p.holds]
    if bad:
        p = bad[0]
        return "failed", f"a check of the derivation ({p.method}) fails at {p.where}: {p.residual}", None
    if out.against_print and not c.printed_keys:
        return "failed", "compared with the printed form, but the claim declares none (comparison refused)", None
    in_words = all(k.startswith("sentence: ") for k in c.printed_keys)  # checked by the derivation, not compared
    if c.printed_keys and not in_words and not out.against_print and c.kind != "definition":
        return "failed", "reads a printed form but compares nothing with it", None
    wrong = [cmp for cmp in out.against_print if not cmp.holds]
    if not wrong:
        return ("definition" if c.kind == "definition" else "verified"), "", None
    cmp = wrong[0]
    residual = f"differs at {cmp.where}: {cmp.residual}"
    cex = cmp.counterexample or find_counterexample(cmp)
    if cex is None:
        return (
            "failed",
            f"printed and derived were not proved equal at {cmp.where}, and no point where they differ was "
            "found: undecided, so neither verified nor erratum",
            None,
        )
    return "erratum", residual, cex


#: The time a claim may take (seconds) before it is stopped as ``unread``: the slowest claim of the paper takes
#: under two seconds; a hostile display (a huge power, a matrix of thousands of terms) is stopped here.
CLAIM_SECONDS = 60.0


def run_claim(c: Claim, manuscript: Manuscript | None = None) -> Record:
    """Prove one claim against the printed forms of ``manuscript`` (default: the shipped transcription).

    Never raises for a failing claim: a missing or unreadable printed form gives ``unread``, a check
    that raises gives ``failed``.
    """
    m = manuscript if manuscript is not None else shipped()
    start = time.perf_counter()
    note = correction = residual = ""
    derived = printed_obj = cex = None
    method = "none"
    compared = 0
    fixes: list[Fix] = []
    forms: PrintedForms | None = None
    located: tuple[str, ...] = ()
    relocated: tuple[str, ...] = ()
    certificate: dict[str, Any] = {"kind": "none", "reason": "the check raised"}
    lemmas: tuple[Any, ...] = ()
    token = _GIVEN.set(c.given)
    try:
        forms = PrintedForms(c.printed_keys, [m.resolve(k) for k in c.printed_keys])
        located = tuple(f.where() for f in forms)
        relocated = tuple(f"{m.relocated[k][0]} is now {m.relocated[k][1]}" for k in c.printed_keys if k in m.relocated)
        out = c.check(forms)
        for f in forms:  # a claim reads its whole display: a part it did not compare is not verified
            left = [] if f.key in c.auxiliary else f.unread_tokens()
            if left:
                more = f" and {len(left) - 4} more" if len(left) > 4 else ""
                parts = ", ".join(left[:4]) + more
                raise UnreadError(f"{f.key}: the display has parts this claim does not read: {parts}")
        derived, printed_obj = out.derived, out.printed
        note, correction = out.note, out.correction
        methods = [p.method for p in out.checks] + [cmp.method for cmp in out.against_print]
        method = ", ".join(dict.fromkeys(methods)) or "none"
        compared = len(out.against_print)
        fixes = list(out.fixes)
        status, residual, cex = _status(c, out)
        if status == "erratum" and not correction:
            correction = "the printed form should read as derived"
        if status not in ("failed", "unread"):
            certificate, lemmas = claim_certificate(c.id, c.label, status, out.checks, out.against_print)
    except UnreadError as exc:
        status, residual = "unread", str(exc)
    except (RecursionError, MemoryError) as exc:  # a printed form too large for the algebra
        status, residual = "unread", f"too large to read: {type(exc).__name__} while comparing the printed form"
    except Exception as exc:  # a check that raises is a failed claim, reported, not a crash
        status, method = "failed", "error"
        residual = f"{type(exc).__name__}: {exc}"
    finally:
        _GIVEN.reset(token)
    seconds = time.perf_counter() - start
    return Record(
        id=c.id,
        label=c.label,
        section=c.section,
        title=c.title,
        status=status,
        method=method,
        seconds=seconds,
        printed_latex=_printed_latex(forms),
        note=note,
        correction=correction,
        expect=c.expect,
        derived=derived,
        printed=printed_obj,
        residual=residual,
        counterexample=cex,
        printed_keys=c.printed_keys,
        no_print=c.no_print,
        comparisons=compared,
        fixes=fixes if status == "erratum" else [],
        certificate=certificate,
        lemmas=lemmas,
        located=located,
        relocated=relocated,
        cell=c.cell,
    )


def timed_out(c: Claim, seconds: float) -> Record:
    """The record of a claim stopped after its time limit: ``unread``, the printed form too large to read."""
    return Record(
        id=c.id,
        label=c.label,
        section=c.section,
        title=c.title,
        status="unread",
        method="none",
        seconds=seconds,
        printed_latex=None,
        note="",
        correction="",
        expect=c.expect,
        residual=f"too large to read: stopped after its time limit of {seconds:g} s",
        printed_keys=c.printed_keys,
        no_print=c.no_print,
        cell=c.cell,
    )


def manuscript_of(paper: str | os.PathLike[str] | Manuscript | None) -> Manuscript:
    """The manuscript a run checks: the shipped transcription (None), a path, a text, or a Manuscript."""
    if paper is None:
        return shipped()
    if isinstance(paper, Manuscript):
        return paper
    if isinstance(paper, (str, os.PathLike)):  # a path or a text, told apart by read_manuscript's one rule
        return read_manuscript(paper)
    raise TypeError(f"paper must be a path, the manuscript's text or a Manuscript, got {type(paper).__name__}")


def verify(label: str, paper: str | os.PathLike[str] | Manuscript | None = None) -> list[Record]:
    """Prove the claims with this label (or id).

    >>> verify("(14)")[0].status
    'verified'
    """
    m = manuscript_of(paper)
    return [run_claim(c, m) for c in select([label])]


def verify_all(
    labels: str | Iterable[str] | None = None,
    progress: Callable[[Record], None] | None = None,
    jobs: int | None = None,
    paper: str | os.PathLike[str] | Manuscript | None = None,
    timeout: float | None = CLAIM_SECONDS,
    cache: ProofCache | bool = False,
) -> list[Record]:
    """Prove every claim (or those labelled), in the paper's order, calling ``progress(record)`` after each.

    ``paper`` is the manuscript checked: None for the shipped transcription, a path (Markdown as
    extracted, or LaTeX), the manuscript's text, or a :class:`~derivations.paper.Manuscript`.
    ``jobs`` worker processes share the claims (default :func:`default_jobs`); the records, their
    order and everything derived are the same for any ``jobs``.  Ctrl-C (or any exception) stops the
    workers at once.  A claim still running after ``timeout`` seconds (None: no limit) is stopped and
    ``unread`` (a printed form too large to read).

    ``cache`` reuses the records of claims proved before against the same printed forms by the same code
    (:mod:`derivations.claims.cache`): a :class:`~derivations.claims.cache.ProofCache`, True for the one in the
    user's cache folder, False (the default) to prove every claim.  The records are the same either way (a
    record from the cache keeps the time its proof took).

    >>> sorted({r.status for r in verify_all("(23)")})  # (23) and its K_1..K_4, E_i R
    ['verified']
    """
    claims = select(labels)
    m = manuscript_of(paper)
    store = ProofCache() if cache is True else cache or None
    found: dict[str, Record] = {}
    keys: dict[str, str] = {}
    if store is not None:
        from .cache import lookup

        found, keys = lookup(store, claims, m, timeout)
    ids = [c.id for c in claims if c.id not in found]
    jobs = default_jobs(len(ids), jobs)
    proved = fork_map(lambda cid: run_claim(_REGISTRY[cid], m), ids, jobs=jobs, timeout=timeout)
    out: list[Record] = []
    try:
        for c in claims:
            rec = found.get(c.id)
            if rec is None:
                result = next(proved)
                if isinstance(result, TimedOut):
                    result = timed_out(_REGISTRY[result.item], result.seconds)
                elif store is not None and c.id in keys:
                    store.put(keys[c.id], result)
                rec = result
            if progress is not None:
                progress(rec)
            out.append(rec)
    finally:
        close = getattr(proved, "close", None)
        if close is not None:
            close()
        if store is not None:
            store.report()
            if store.stored:
                store.prune()
    return out


def summary(records: Iterable[Record]) -> dict[str, Any]:
    """Counts by status and total seconds."""
    records = list(records)
    counts = {s: sum(1 for r in records if r.status == s) for s in STATUSES}
    return {"counts": counts, "claims": len(records), "seconds": round(sum(r.seconds for r in records), 3)}
