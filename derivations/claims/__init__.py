"""The registry of the paper's claims, and the runner that proves them.

A claim is registered by a section module with :func:`claim`.  Its check
function derives the claim from the definitions (using the core), reads the
printed forms (resolved by the runner from the manuscript and passed in as a
:class:`~derivations.paper.forms.PrintedForms`), and returns an :class:`Outcome`:
the derived object, the ``checks`` that the derivation itself holds, and the
``against_print`` comparisons of derived against printed.

Status, decided here and nowhere else:

``failed``      a check of the derivation does not hold, the check raised, a comparison was made for a
                claim with no printed form, or printed and derived were neither proved equal nor
                shown different (undecided): the toolkit's problem, never the paper's;
``unread``      a printed form is missing from the manuscript or cannot be read (the reason is kept);
``definition``  a definition (its ``kind``): its checks hold and its printed form reads as derived;
``erratum``     the derivation holds and the printed form differs, shown by an exact counterexample
                (both forms kept, with the correction);
``verified``    the derivation holds and equals the printed form.

Each claim also declares the status it is expected to reach (``expect``); the
test suite pins the two together, so a sign flipped anywhere (core, printed
data, tables) changes a status and fails CI.

>>> from derivations.claims import verify
>>> [rec.status for rec in verify("(9)")]
['verified']
"""

from __future__ import annotations

import contextvars
import dataclasses
import importlib
import os
import pkgutil
import time
from collections.abc import Callable, Iterable
from dataclasses import replace
from typing import Any

from derivations.core.cayley_steps import equal_up_to_sign
from derivations.core.parallel import TimedOut, default_jobs, fork_map
from derivations.paper import Manuscript, UnreadError, read_manuscript, shipped
from derivations.paper.forms import PrintedForms
from derivations.proof import Proof, ShapeError, prove_equal
from derivations.proof.counterexample import Hypotheses, find_counterexample
from derivations.proof.lemmas import claim_certificate

from .cache import ProofCache
from .contract import Claim, Comparison, Fix, Outcome, Record

__all__ = [
    "CLAIM_SECONDS",
    "timed_out",
    "Claim",
    "Comparison",
    "Fix",
    "Outcome",
    "all_of",
    "compare",
    "compare_terms",
    "prove_terms",
    "prove",
    "up_to_sign",
    "Record",
    "STATUSES",
    "claim",
    "registry",
    "verify",
    "verify_all",
    "labels",
    "SECTION_ORDER",
    "section_modules",
]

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


#: The hypotheses of the claim being proved (set by :func:`run_claim`): every comparison decides under them.
_GIVEN: contextvars.ContextVar[Hypotheses | None] = contextvars.ContextVar("given", default=None)


def _with_given(method: str, options: dict[str, Any]) -> dict[str, Any]:
    """``options`` with the running claim's hypotheses added (constraints, half angles, trigonometric symbols)."""
    g = _GIVEN.get() or Hypotheses()
    if method == "decimal" or not (g.constraints or g.angles or g.trig):
        return options
    out = dict(options)
    cons = list(dict.fromkeys([*out.get("constraints", ()), *g.constraints]))
    if cons:
        out["constraints"] = cons
    if g.angles:
        out["angles"] = {**dict(g.angles), **(out.get("angles") or {})}
    if g.trig:
        out["trig"] = {**dict(g.trig), **(out.get("trig") or {})}
    return out


def compare(printed: Any, derived: Any, method: str, **options: Any) -> Comparison:
    """The printed form against the derived one, by ``method`` (see :func:`~derivations.proof.prove_equal`),
    under the hypotheses of the claim being proved.
    A printed form of another shape than the derived one is a manuscript problem: :class:`UnreadError`.

    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> compare(x**2 - 1, (x - 1) * (x + 1), "expand").holds
    True
    """
    options = _with_given(method, options)
    try:
        return Comparison(prove_equal(printed, derived, method, **options), printed, derived, options)
    except ShapeError as exc:
        raise UnreadError(f"the printed form does not have the shape of the derived one: {exc}") from None


def compare_terms(
    form: Any,
    printed: Any,
    derived: Any,
    method: str,
    env: Any = None,
    *,
    transform: Callable[[Any], Any] | None = None,
    **options: Any,
) -> Comparison:
    """``printed`` (a term of the printed ``form``, or a list of them) against ``derived`` (a term over the
    paper's named objects, or a list), both evaluated under ``env``: the values are compared as by
    :func:`compare` (after ``transform``, applied to both: a change of variable such as delta = 1/x), the terms
    kept for the certificate.

    >>> from derivations.core.evaluate import Env

    >>> from derivations.core.terms import Term
    >>> from derivations.paper import shipped
    >>> from derivations.paper.forms import PrintedForm
    >>> f = PrintedForm("(9)", shipped().resolve("(9)"))
    >>> product = Term.named("A", 1) * Term.named("A", 2) * Term.named("A", 3)
    >>> cmp = compare_terms(f, f.members(), [product] * 5, "expand")
    >>> cmp.holds, len(cmp.terms[0])
    (True, 5)
    """
    from derivations.core.evaluate import Env, evaluate
    from derivations.core.terms import Term, walk

    e = env if env is not None else Env()

    def printed_value(t: Any) -> Any:
        if isinstance(t, list):
            return [printed_value(x) for x in t]
        return form.value(t, e) if isinstance(t, Term) else t

    def derived_value(t: Any) -> Any:
        if isinstance(t, list):
            return [derived_value(x) for x in t]
        if isinstance(t, Term) and any(n.span is not None for n in walk(t)):  # a printed part: read
            return form.value(t, e)
        return evaluate(t, e.with_(covered=None)) if isinstance(t, Term) else t

    pv, dv = printed_value(printed), derived_value(derived)
    if transform is not None:
        pv, dv = transform(pv), transform(dv)
    cmp = compare(pv, dv, method, **options)
    cmp.terms = (printed, derived, e)
    return cmp


def prove(lhs: Any, rhs: Any, method: str, **options: Any) -> Proof:
    """A check of the derivation (:func:`~derivations.proof.prove_equal`) under the running claim's hypotheses.

    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> prove(x + x, 2 * x, "expand").holds
    True
    """
    return prove_equal(lhs, rhs, method, **_with_given(method, options))


def prove_terms(lhs: Any, rhs: Any, method: str, env: Any = None, **options: Any) -> Proof:
    """A check of the derivation stated as terms over the paper's named objects (a term, or a list of them, on
    each side), evaluated under ``env`` and decided as by :func:`prove`; the proof keeps the terms, so that its
    certificate states the check as the paper does (:mod:`derivations.proof.coq_terms`).

    >>> from derivations.core.terms import Term
    >>> a = [Term.named("A", i) for i in (1, 2, 3)]
    >>> p = prove_terms(a[0] * a[1], a[2], "expand")
    >>> p.holds, p.terms[0] == a[0] * a[1]
    (True, True)
    """
    from derivations.core.evaluate import Env, evaluate

    e = env if env is not None else Env()

    def value(t: Any) -> Any:
        return [value(x) for x in t] if isinstance(t, list) else evaluate(t, e.with_(covered=None))

    return dataclasses.replace(prove(value(lhs), value(rhs), method, **options), terms=(lhs, rhs, e))


def all_of(*proofs: Proof) -> Proof:
    """One proof that holds when every one of ``proofs`` holds, reporting the first that does not.

    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> p = all_of(prove_equal(x, x, "expand"), prove_equal(x, x + 1, "expand"), prove_equal(1, 1, "expand"))
    >>> p.holds, p.detail
    (False, 'part 2 of 3 does not hold')
    """
    if not proofs:
        raise ValueError("all_of needs at least one proof")
    for k, p in enumerate(proofs):
        if not p.holds:
            return Proof(
                False,
                p.method,
                residual=p.residual,
                where=p.where,
                detail=f"part {k + 1} of {len(proofs)} does not hold",
            )
    methods = ", ".join(dict.fromkeys(p.method for p in proofs))
    return Proof(
        True,
        proofs[0].method if len(set(p.method for p in proofs)) == 1 else proofs[0].method,
        detail=f"all {len(proofs)} parts hold ({methods})",
        parts=tuple(proofs),  # each part keeps its certificate (derivations.render.coq)
    )


def up_to_sign(lhs: Any, rhs: Any, method: str, **options: Any) -> tuple[Proof, int]:
    """lhs == rhs or lhs == -rhs (the double cover: Cayley's factors are unique up to (l, r) -> (-l, -r)).

    Returns the proof and the sign that holds (+1 or -1; +1 with the failing proof when neither does).

    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> up_to_sign([x, 1], [-x, -1], "expand")[1]
    -1
    """
    sign, proof = equal_up_to_sign(lhs, rhs, lambda a, b: prove_equal(a, b, method, **options), _negate)
    if sign == -1:
        return replace(proof, detail="equal with the opposite sign (the double cover)"), -1
    return proof, 1


def _negate(x: Any) -> Any:
    if isinstance(x, (list, tuple)):
        return type(x)(_negate(v) for v in x)
    return -x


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
