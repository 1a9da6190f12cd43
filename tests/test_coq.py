"""The Coq export: every exported file compiles with coqc, and a tampered lemma does not."""

from __future__ import annotations

import re
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from derivations.cli import render
from derivations.render.coq import PRELUDE, PROOFS_DIR, STANDARD_AXIOMS, audit, export, lemma_base, section_file

COQC = shutil.which("coqc")
needs_coq = pytest.mark.skipif(COQC is None, reason="coqc not on PATH (.ci/run installs Debian's coq)")


@pytest.fixture(scope="module")
def proofs(records):
    return export(list(records.values()))


def _coqc(folder: Path, name: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([COQC, "-q", name], cwd=folder, capture_output=True, text=True, timeout=600)


def test_the_build_writes_proofs_beside_the_tables(records):
    files = render(list(records.values()), total_seconds=0.0)
    names = [n for n in files if n.startswith(PROOFS_DIR + "/")]
    assert f"{PROOFS_DIR}/_CoqProject" in names and f"{PROOFS_DIR}/Makefile" in names
    sections = list(dict.fromkeys(r.section for r in records.values()))
    assert sorted(n for n in names if n.endswith(".v")) == sorted(section_file(s) for s in sections)


def test_every_lemma_named_in_the_report_is_in_its_section_file(records, proofs):
    seen: set[str] = set()
    for rec in records.values():
        text = proofs.get(section_file(rec.section), b"").decode()
        for name in rec.certificate.get("lemmas", []):
            assert f"\nLemma {name} :" in text, (rec.id, name)
            assert name not in seen, f"lemma {name} exported twice"
            seen.add(name)
    assert {"eq23_K2", "table_I_Rx_left", "eq48_eq49_redundancy_check1"} <= seen


def test_no_search_tactics(proofs):
    for name, data in proofs.items():
        assert not re.search(rb"\b(nsatz|psatz|lra|nra|lia|nia)\b", data), name


@needs_coq
def test_every_exported_file_compiles(tmp_path, proofs):
    for name, data in proofs.items():
        (tmp_path / Path(name).name).write_bytes(data)
    files = sorted(Path(n).name for n in proofs if n.endswith(".v"))
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda f: (f, _coqc(tmp_path, f)), files))
    failed = [(f, p.stdout[-2000:] + p.stderr[-2000:]) for f, p in results if p.returncode != 0]
    assert not failed, failed
    assert all((tmp_path / (f[:-2] + ".vo")).is_file() for f in files)
    # every lemma rests on the Reals' standard axioms only
    names = [n for f in files for n in re.findall(r"^Lemma (\w+) :", proofs[f"{PROOFS_DIR}/{f}"].decode(), re.M)]
    script = "".join(f"Require Import {f[:-2]}.\n" for f in files)
    script += "".join(f"Print Assumptions {n}.\n" for n in names)
    (tmp_path / "Assumptions.v").write_text(script)
    proc = _coqc(tmp_path, "Assumptions.v")
    assert proc.returncode == 0, proc.stderr[-2000:]
    listed = set(re.findall(r"^(\S+)\s*$", proc.stdout, re.M)) - {"Axioms:"}
    assert proc.stdout.count("Axioms:") + proc.stdout.count("Closed under the global context") == len(names)
    assert listed <= STANDARD_AXIOMS, sorted(listed - STANDARD_AXIOMS)


@pytest.mark.parametrize(
    ("text", "why"),
    [
        ("Lemma a : 1 = 2. Proof. Admitted.", "'Admitted'"),
        ("Axiom cheat : False.", "'Axiom'"),
        ("Parameter x : R.", "'Parameter'"),
        ("Lemma a : 1 = 2. Abort.", "'Abort'"),
        ("(* a comment *) *) Axiom cheat : False. (*", "outside any comment"),
        ("(* never closed", "not closed"),
        ('Load "evil".', "a string"),
    ],
)
def test_the_audit_refuses_what_proves_nothing(text, why):
    with pytest.raises(ValueError, match=re.escape(why)):
        audit("x.v", text)


def test_words_in_comments_are_not_refused():
    audit(
        "x.v", "(* the printed (4) is an Axiom of nothing; Admitted never *) Lemma a : 1 = 1. Proof. reflexivity. Qed."
    )


def _one_lemma(proofs: dict[str, bytes], records, claim_id: str) -> tuple[str, str]:
    rec = records[claim_id]
    base = lemma_base(rec.id, rec.label)
    name = next(n for n in rec.certificate["lemmas"] if n in (base, base + "_print1"))
    text = proofs[section_file(rec.section)].decode()
    start = text.index(f"Lemma {name} :")
    return name, text[start : text.index("Qed.", start) + len("Qed.")] + "\n"


@needs_coq
@pytest.mark.parametrize("claim_id", ["K2", "(30)"])  # by ring alone; with the cofactors of (4) and c^2 + s^2 = 1
def test_a_flipped_sign_in_one_lemma_is_rejected(tmp_path, proofs, records, claim_id):
    _name, lemma = _one_lemma(proofs, records, claim_id)
    (tmp_path / "Intact.v").write_text(PRELUDE + lemma)
    assert _coqc(tmp_path, "Intact.v").returncode == 0
    # the first entry whose right-hand side is not 0: negate it
    head, _, body = lemma.partition("\n")
    goals = body[: body.index("Proof.")].split("\n")
    k = next(i for i, g in enumerate(goals) if " = " in g and g.split(" = ", 1)[1].rstrip(" /\\.") != "0")
    lhs, rhs = goals[k].split(" = ", 1)
    tail = " /\\" if rhs.endswith(" /\\") else "."
    goals[k] = f"{lhs} = - ({rhs[: -len(tail)]}){tail}"
    tampered = head + "\n" + "\n".join(goals) + body[body.index("Proof.") :]
    assert tampered != lemma
    (tmp_path / "Tampered.v").write_text(PRELUDE + tampered)
    proc = _coqc(tmp_path, "Tampered.v")
    assert proc.returncode != 0
    assert "Error" in proc.stdout + proc.stderr
