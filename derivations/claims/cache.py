"""The proof cache: a claim proved once against the same printed forms, by the same code, is not proved again.

Each record :func:`~derivations.claims.run_claim` makes is stored under a key, the SHA-256 of everything its
verdict depends on (:func:`claim_key`):

- the source of the claim's module and of every module of ``derivations`` it imports, transitively (read off
  the ``import`` statements, including those inside functions; a change anywhere else, e.g. in the renderers or
  in another section, leaves the key as it was);
- the claim's printed forms as the runner resolves them from the manuscript: each one's kind, number, text,
  the text its parser reads and a table's cells (or the reason it could not be resolved), and where a
  revision moved it (``relocated``); not its line, column or file name, so that a display that only moved
  (a line added above it, the manuscript copied under another name) is not proved again: the record's
  ``located`` is made afresh, and a record that names its place anywhere else (an unread claim's message)
  is proved again instead;
- the versions of the toolkit, Python, sympy, mpmath and numpy, and the cache's format.

A record stopped at its time limit, or ended by RecursionError or MemoryError (which depend on the machine),
is never stored.  So the cache cannot change a verdict: a record is reused only where proving it again would
run the same code on the same input (``tests/claims/test_cache.py`` builds with and without it and compares the
outputs byte for byte).

The entries live in one folder (default ``~/.cache/derivations/proofs``, or ``$XDG_CACHE_HOME/derivations/
proofs``, or ``$DERIVATIONS_CACHE_DIR``), one file per key, so that concurrent runs never write the same file
half: each entry is written to a temporary file and renamed into place.  An entry is a header (a magic line and
the format version), the key, an HMAC-SHA256 of the rest under a secret key of the user's (``secret`` in the
folder, made on first use, mode 0600), then the pickled record.  Unpickling runs code, so nothing is unpickled
before its HMAC is checked: a file planted by someone who cannot read the secret is refused, as is a truncated,
corrupted or foreign file, with one warning line on stderr; the claim is then proved as if the cache were empty.
A folder or secret that others may write (or read, for the secret) is refused as a whole.

>>> import tempfile
>>> from derivations.claims import verify_all
>>> with tempfile.TemporaryDirectory() as d:
...     cold = verify_all("(9)", cache=ProofCache(d))
...     warm = ProofCache(d)
...     again = verify_all("(9)", cache=warm)
>>> [r.status for r in again], sorted(warm.hits), cold[0].status == again[0].status
(['verified'], ['(9)'], True)
"""

from __future__ import annotations

import hashlib
import hmac
import json
import os
import pickle
import re
import secrets
import sys
import tempfile
from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from derivations.paper import Manuscript, UnreadError

from .contract import Record

if TYPE_CHECKING:
    from .contract import Claim

__all__ = ["ProofCache", "claim_key", "code_hash", "forget_code", "default_dir", "FORMAT", "MAGIC"]

#: The first line of every entry, then the format version: a file without them is not an entry.
MAGIC = b"derivations proof cache\n"
FORMAT = 1
#: The folder holds at most this many entries; the least recently used go first.
MAX_ENTRIES = 4000

_PACKAGE = Path(__file__).resolve().parents[1]  # the derivations package
_IMPORT = re.compile(r"^[ \t]*(?:from[ \t]+([.\w]+)[ \t]+import[ \t]+(\([^)]*\)|[^\n]*)|import[ \t]+([^\n]+))", re.M)


def default_dir() -> Path:
    """The cache folder: ``$DERIVATIONS_CACHE_DIR``, else ``$XDG_CACHE_HOME/derivations/proofs``, else
    ``~/.cache/derivations/proofs``."""
    env = os.environ.get("DERIVATIONS_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "derivations" / "proofs"


@cache
def _module_file(name: str) -> Path | None:
    """The source file of a module of the package (None outside it, or for a name that is not a module)."""
    if name != "derivations" and not name.startswith("derivations."):
        return None
    rel = Path(*name.split(".")[1:])
    for path in (_PACKAGE / rel / "__init__.py", (_PACKAGE / rel).with_suffix(".py")):
        if path.is_file():
            return path
    return None


def _imports(name: str, source: str) -> set[str]:
    """The modules of the package that ``source`` (module ``name``) imports, anywhere in its text."""
    is_package = _module_file(name) == _PACKAGE.joinpath(*name.split(".")[1:], "__init__.py")
    package = name if is_package else name.rpartition(".")[0]
    found: set[str] = set()
    for m in _IMPORT.finditer(source):
        if m.group(3):  # import a.b, c as d
            found.update(part.split(" as ")[0].strip() for part in m.group(3).split(","))
            continue
        base = m.group(1)
        if base.startswith("."):  # relative: one dot is this package, each more its parent
            dots = len(base) - len(base.lstrip("."))
            parts = package.split(".")
            parts = parts[: len(parts) - (dots - 1)]
            base = ".".join([*parts, base.lstrip(".")] if base.lstrip(".") else parts)
        found.add(base)
        for item in m.group(2).strip("()").replace("\n", " ").split(","):  # from package import module
            word = item.split(" as ")[0].strip()
            if word.isidentifier():
                found.add(f"{base}.{word}")
    out = set()
    for mod in found:
        parts = mod.split(".")
        for k in range(1, len(parts) + 1):  # a module's packages run their __init__ first
            if _module_file(".".join(parts[:k])) is not None:
                out.add(".".join(parts[:k]))
    return out


@cache
def _source(name: str, path: Path) -> tuple[bytes, frozenset[str]]:
    data = path.read_bytes()
    return data, frozenset(_imports(name, data.decode("utf-8", errors="replace")))


@cache
def code_hash(module: str) -> str:
    """SHA-256 of the source of ``module`` and of every module of the package it imports, transitively.

    The registry's discovery of the section modules (``importlib``, by name) is not followed: a claim's verdict
    depends on its own module and what that imports, not on the other sections."""
    seen: dict[str, bytes] = {}
    todo = [module]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        path = _module_file(name)
        if path is None:
            continue
        data, imported = _source(name, path)
        seen[name] = data
        todo.extend(imported - set(seen))
    h = hashlib.sha256()
    for name in sorted(seen):
        h.update(f"{name}\0{len(seen[name])}\0".encode())
        h.update(seen[name])
    return h.hexdigest()


def forget_code() -> None:
    """Read the package's sources again (after they changed in this process: the tests' copies)."""
    for f in (code_hash, _source, _module_file, _environment):
        f.cache_clear()


@cache
def _environment() -> str:
    import importlib

    import numpy
    import sympy

    from derivations import __version__

    return json.dumps(
        {
            "format": FORMAT,
            "derivations": __version__,
            "python": sys.version,
            "implementation": sys.implementation.name,
            "sympy": sympy.__version__,
            "mpmath": importlib.import_module("mpmath").__version__,
            "numpy": numpy.__version__,
        },
        sort_keys=True,
    )


def _resolved(c: Claim, manuscript: Manuscript) -> list[tuple[str, Any]] | None:
    """The claim's printed forms as the runner resolves them: (key, Item or the reason it is unread); None when
    resolving raised anything else (the runner reports it; not cached)."""
    out: list[tuple[str, Any]] = []
    try:
        for k in c.printed_keys:
            try:
                out.append((k, manuscript.resolve(k)))
            except UnreadError as exc:
                out.append((k, str(exc)))
    except Exception:
        return None
    return out


def claim_key(c: Claim, manuscript: Manuscript, resolved: list[tuple[str, Any]] | None = None) -> str | None:
    """The key of claim ``c`` checked against ``manuscript`` (see the module's docstring); None when the claim
    cannot be keyed (resolving a printed key raised: the runner reports it)."""
    resolved = resolved if resolved is not None else _resolved(c, manuscript)
    if resolved is None:
        return None
    forms = [
        {"key": k, "unread": it}
        if isinstance(it, str)
        else {"key": k, "kind": it.kind, "number": it.number, "text": it.text, "formula": it.formula, "cells": it.cells}
        for k, it in resolved
    ]
    relocated = [(k, *manuscript.relocated[k]) for k in c.printed_keys if k in manuscript.relocated]
    module = getattr(c.check, "__module__", None) or ""
    what = {
        "env": _environment(),
        "claim": c.id,
        "module": module,
        "code": code_hash(module),
        "forms": forms,
        "relocated": relocated,
    }
    return hashlib.sha256(json.dumps(what, sort_keys=True, default=repr).encode("utf-8")).hexdigest()


def _current(memo_key: str) -> bool:
    """Whether a memo entry (``module.function:code:fingerprint``) was made by the code of its module as it is now."""
    parts = memo_key.split(":")
    return len(parts) == 3 and parts[1] == code_hash(parts[0].rpartition(".")[0])


def cacheable(rec: Record) -> bool:
    """Whether a record may be stored: not one stopped by its time limit or by the machine's limits."""
    return not rec.residual.startswith("too large to read")


def _private(path: Path, *, readable: bool) -> str | None:
    """Why ``path`` (the folder, or the secret when ``readable``) is not the user's own, or None."""
    st = path.stat()
    if hasattr(os, "geteuid") and st.st_uid != os.geteuid():
        return f"{path} belongs to another user"
    mask = 0o077 if readable else 0o022
    if st.st_mode & mask:
        return f"{path} may be {'read or written' if readable else 'written'} by others (mode {st.st_mode & 0o777:o})"
    return None


class ProofCache:
    """The proof cache in ``folder`` (default :func:`default_dir`): ``get`` and ``put`` records by key.

    ``warn`` receives the one line said about a refused cache or refused entries (default: stderr, after
    ``derivations:``).  After a
    run, ``hits`` holds the ids of the claims taken from the cache, ``stored`` those written to it.
    """

    def __init__(self, folder: str | os.PathLike[str] | None = None, warn: Callable[[str], None] | None = None):
        self.folder = Path(folder) if folder is not None else default_dir()
        self._warn = warn or (lambda msg: print(f"derivations: {msg}", file=sys.stderr, flush=True))
        self._secret: bytes | None = None
        self._disabled = ""
        self._refused: list[str] = []
        self._unwritten: list[str] = []
        self.hits: set[str] = set()
        self.stored: set[str] = set()
        self._entries: dict[str, tuple[str, int]] = {}  # claim id -> (key, entries of its memo when read or stored)

    def _open(self) -> bytes | None:
        """The secret (made on first use), or None when the folder cannot be used (said once)."""
        if self._secret is not None or self._disabled:
            return self._secret
        try:
            self.folder.mkdir(parents=True, exist_ok=True, mode=0o700)
            why = _private(self.folder, readable=False)
            if why is None:
                secret_file = self.folder / "secret"
                if not secret_file.exists():
                    fd, tmp = tempfile.mkstemp(dir=self.folder, prefix=".secret-")
                    try:
                        os.write(fd, secrets.token_bytes(32))
                        os.close(fd)
                        os.link(tmp, secret_file)  # fails if another run made it first: that one is used
                    except FileExistsError:
                        pass
                    finally:
                        os.unlink(tmp)
                why = _private(secret_file, readable=True)
                if why is None:
                    secret = secret_file.read_bytes()
                    if len(secret) != 32:
                        why = f"{secret_file} is not a secret made by derivations ({len(secret)} bytes)"
                    else:
                        self._secret = secret
        except OSError as exc:
            why = f"{exc.strerror or exc} ({self.folder})"
        if self._secret is None:
            self._disabled = why or "unusable"
            self._warn(f"the proof cache in {self.folder} is not used: {why}; every claim is proved")
        return self._secret

    def _path(self, key: str, suffix: str = ".proof") -> Path:
        return self.folder / f"{key}{suffix}"

    def _mac(self, secret: bytes, key: str, payload: bytes) -> bytes:
        return hmac.new(secret, MAGIC + f"{FORMAT}\n{key}\n".encode() + payload, "sha256").digest()

    def _read(self, key: str, suffix: str) -> bytes | None:
        """The payload of the entry ``key`` once its header and signature are checked (None: absent or refused)."""
        path = self._path(key, suffix)
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            return None
        except OSError as exc:
            self._refused.append(f"{path.name}: {exc.strerror or exc}")
            return None
        secret = self._open()
        if secret is None:
            return None
        head = MAGIC + f"{FORMAT}\n{key}\n".encode()
        if not data.startswith(MAGIC):
            self._refused.append(f"{path.name}: not a proof cache entry")
            return None
        if not data.startswith(head):
            self._refused.append(f"{path.name}: another format or another key")
            return None
        mac, payload = data[len(head) : len(head) + 32], data[len(head) + 32 :]
        if len(mac) != 32 or not hmac.compare_digest(mac, self._mac(secret, key, payload)):
            self._refused.append(f"{path.name}: its signature does not match (corrupted, or not written by this user)")
            return None
        try:
            os.utime(path)  # recently used: pruned last
        except OSError:
            pass
        return payload

    def _write(self, key: str, suffix: str, payload: bytes) -> bool:
        """Write the entry ``key`` to a temporary file, then rename it into place (never half written)."""
        secret = self._open()
        if secret is None:
            return False
        data = MAGIC + f"{FORMAT}\n{key}\n".encode() + self._mac(secret, key, payload) + payload
        try:
            fd, tmp = tempfile.mkstemp(dir=self.folder, prefix=".entry-", suffix=".tmp")
            try:
                with os.fdopen(fd, "wb") as f:
                    f.write(data)
                os.replace(tmp, self._path(key, suffix))
            except BaseException:
                os.unlink(tmp)
                raise
        except OSError as exc:
            self._unwritten.append(exc.strerror or str(exc))
            return False
        return True

    def get(self, key: str, located: Sequence[str] = ()) -> Record | None:
        """The record stored under ``key`` (None when there is none or it is refused), with ``located`` as the
        claim's printed forms are placed now; None too when the record names its old place elsewhere."""
        payload = self._read(key, ".proof")
        if payload is None:
            return None
        name = self._path(key).name
        try:
            rec = pickle.loads(payload)  # signed with the user's secret: written by this cache
        except Exception as exc:  # signed by us but unreadable here (a class changed shape)
            self._refused.append(f"{name}: cannot be read ({type(exc).__name__})")
            return None
        if not isinstance(rec, Record):
            self._refused.append(f"{name}: not a record")
            return None
        located = tuple(located)
        if rec.located != located:
            old = {w.rsplit(":", 2)[0] for w in rec.located}
            rest = pickle.dumps(replace(rec, located=()), protocol=pickle.HIGHEST_PROTOCOL)
            if any(where.encode("utf-8") in rest for where in old):
                return None  # the record says where its form was (an unread claim's message): proved again
            rec = replace(rec, located=located)
        self.hits.add(rec.id)
        self._entries[rec.id] = (key, len(rec.memo))
        return rec

    def put(self, key: str, rec: Record) -> None:
        """Store ``rec`` under ``key`` (not a record :func:`cacheable` refuses)."""
        if not cacheable(rec):
            return
        memo = {k: v for k, v in rec.memo.items() if _current(k)}  # typeset by the renderers as they are now
        stored = replace(rec, _derived_latex=None, memo=memo)  # the LaTeX is kept in the memo, with its code
        if self._write(key, ".proof", pickle.dumps(stored, protocol=pickle.HIGHEST_PROTOCOL)):
            self.stored.add(rec.id)
            self._entries[rec.id] = (key, len(rec.memo))

    def key_of(self, claim_id: str) -> str | None:
        """The key under which this cache read or stored the record of a claim (None: neither)."""
        entry = self._entries.get(claim_id)
        return entry[0] if entry else None

    def get_bytes(self, key: str) -> bytes | None:
        """An output file stored under ``key`` (see :meth:`put_bytes`), or None."""
        return self._read(key, ".out")

    def put_bytes(self, key: str, data: bytes) -> None:
        """Store an output file made from records of this cache, under a key made from theirs."""
        self._write(key, ".out", data)

    def refresh(self, records: Iterable[Record]) -> None:
        """Store again the records read or stored by this cache whose memo the renderers have added to since."""
        for rec in records:
            entry = self._entries.get(rec.id)
            if entry is not None and len(rec.memo) != entry[1]:
                self.put(entry[0], rec)

    def prune(self, keep: int = MAX_ENTRIES) -> None:
        """Remove the least recently used entries beyond ``keep`` (and temporary files of runs that died)."""
        if self._secret is None:
            return
        try:
            entries = sorted(
                [*self.folder.glob("*.proof"), *self.folder.glob("*.out")],
                key=lambda p: p.stat().st_mtime,
                reverse=True,
            )
            for p in entries[keep:]:
                p.unlink(missing_ok=True)
        except OSError:
            pass

    def report(self) -> None:
        """Say, in one line each, which entries were refused (ignored: the claims were proved) and which could not
        be written."""
        if self._refused:
            n = len(self._refused)
            more = f" (and {n - 1} more)" if n > 1 else ""
            self._warn(
                f"ignored {n} proof cache entr{'y' if n == 1 else 'ies'} in {self.folder}: "
                f"{self._refused[0]}{more}; proved again"
            )
            self._refused.clear()
        if self._unwritten:
            n = len(self._unwritten)
            self._warn(
                f"could not write {n} proof cache entr{'y' if n == 1 else 'ies'} to {self.folder}: "
                f"{self._unwritten[0]}; the records were not stored"
            )
            self._unwritten.clear()


def lookup(
    cache: ProofCache, claims: Iterable[Claim], manuscript: Manuscript, timeout: float | None = None
) -> tuple[dict[str, Record], dict[str, str]]:
    """The records of ``claims`` found in ``cache`` (by id), and the keys of all that could be keyed.  A record
    whose proof took ``timeout`` seconds or more is not taken: proved again, it would be stopped."""
    found: dict[str, Record] = {}
    keys: dict[str, str] = {}
    for c in claims:
        resolved = _resolved(c, manuscript)
        key = claim_key(c, manuscript, resolved) if resolved is not None else None
        if key is None or resolved is None:
            continue
        keys[c.id] = key
        # where the forms are now, as run_claim gives them (none when one is unread)
        unread = any(isinstance(it, str) for _, it in resolved)
        located = () if unread else tuple(it.where() for _, it in resolved)
        rec = cache.get(key, located)
        if rec is not None and (timeout is None or rec.seconds < timeout):
            found[c.id] = rec
        elif rec is not None:
            cache.hits.discard(rec.id)
    return found, keys
