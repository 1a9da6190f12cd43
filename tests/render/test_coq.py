"""The Coq export: every exported file compiles with coqc, each lemma states its claim over the paper's
definitions (never a syntactic identity), and Coq rejects what is changed: a lemma's statement, a definition, or a
build whose algebra was made wrong."""

from __future__ import annotations

import re
import shutil
import subprocess
import time
from pathlib import Path

import pytest

from derivations.render.coq import (
    PRELUDE,
    PROOFS_DIR,
    STANDARD_AXIOMS,
    audit,
    export,
    lemma_base,
    section_file,
)
from derivations.render.outputs import render

COQC = shutil.which("coqc")
needs_coq = pytest.mark.skipif(COQC is None, reason="coqc not on PATH (.ci/run installs Debian's coq)")
TIMEOUT = 900


@pytest.fixture(scope="module")
def proofs(records):
    return export(list(records.values()))


def _coqc(folder: Path, name: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [COQC, "-q", "-R", ".", "Paper", name], cwd=folder, capture_output=True, text=True, timeout=TIMEOUT
    )


def _write(folder: Path, proofs: dict[str, bytes]) -> None:
    for name, data in proofs.items():
        (folder / Path(name).name).write_bytes(data)


@pytest.fixture(scope="module")
def compiled(tmp_path_factory, proofs):
    """The exported folder, checked as its Makefile says (``make -j2``): the folder, the result, the seconds."""
    folder = tmp_path_factory.mktemp("proofs")
    _write(folder, proofs)
    start = time.perf_counter()
    result = subprocess.run(["make", "-j2", "-k"], cwd=folder, capture_output=True, text=True, timeout=TIMEOUT)
    return folder, result, time.perf_counter() - start


def _lemmas(text: str) -> dict[str, str]:
    """name -> the lemma's text, statement to Qed."""
    out = {}
    for m in re.finditer(r"^Lemma (\w+)\b", text, re.M):
        out[m.group(1)] = text[m.start() : text.index("Qed.", m.start()) + len("Qed.")]
    return out


def _conclusion(lemma: str) -> list[str]:
    """The statement's conclusion (after the hypotheses), split at its conjunctions."""
    statement = lemma[: lemma.index("\nProof.")]
    statement = statement.split(":", 1)[1]
    body = statement.split(",", 1)[1] if statement.lstrip().startswith("forall") else statement
    lines = [ln.strip() for ln in body.strip().rstrip(".").split("\n")]
    conclusion = [ln for ln in lines if not ln.endswith("->")]
    return [part.strip() for part in " ".join(conclusion).split(" /\\ ")]


def test_the_build_writes_proofs_beside_the_tables(records):
    files = render(list(records.values()), total_seconds=0.0)
    names = [n for n in files if n.startswith(PROOFS_DIR + "/")]
    assert f"{PROOFS_DIR}/_CoqProject" in names and f"{PROOFS_DIR}/Makefile" in names
    assert f"{PROOFS_DIR}/Matrices.v" in names and f"{PROOFS_DIR}/Defs.v" in names
    sections = list(dict.fromkeys(r.section for r in records.values() if r.lemmas))
    assert sorted(n for n in names if Path(n).name.startswith("section_")) == sorted(section_file(s) for s in sections)


def test_every_lemma_named_in_the_report_is_in_its_section_file(records, proofs):
    seen: set[str] = set()
    for rec in records.values():
        text = proofs.get(section_file(rec.section), b"").decode()
        for name in rec.certificate.get("lemmas", []):
            assert f"\nLemma {name} :" in text, (rec.id, name)
            assert name not in seen, f"lemma {name} exported twice"
            seen.add(name)
    assert {"eq23_K2", "eq9", "eq19_print2_refuted", "eq42_check1"} <= seen


def test_no_lemma_states_a_syntactic_identity(proofs):
    """A lemma whose every equation has the same text on both sides certifies nothing."""
    identities = []
    for name, data in proofs.items():
        for lemma_name, lemma in _lemmas(data.decode()).items():
            parts = _conclusion(lemma)
            sides = [p.split(" = ", 1) for p in parts]
            if all(len(s) == 2 and s[0].strip() == s[1].strip() for s in sides):
                identities.append(f"{name}: {lemma_name}")
    assert not identities, identities


def test_the_claims_of_sections_II_and_III_are_stated_over_the_definitions(proofs):
    """(9) is A_1 A_2 A_3 = -I over the definitions of A_i, K_2 of (23) is the printed combination of R^L and the
    A_i R^L, and the errata (19)-(22) are refuted at a point where Coq computes E_k from its definition."""
    two = _lemmas(proofs[section_file("II")].decode())
    assert "(mneg I4) = ((A_1 *m A_2) *m A_3)" in _conclusion(two["eq9"])
    three = _lemmas(proofs[section_file("III")].decode())
    k2 = " ".join(_conclusion(three["eq23_K2"]))
    assert "(RL l_0 l_1 l_2 l_3)" in k2 and "(A_1 *m (RL l_0 l_1 l_2 l_3))" in k2
    for n in (19, 20, 21, 22):
        assert re.search(rf"<> E_{n - 18}\.?$", _conclusion(three[f"eq{n}_print2_refuted"])[-1]), n
    defs = proofs[f"{PROOFS_DIR}/Defs.v"].decode()
    assert "Definition A_1 : M4 := RL 0 1 0 0." in defs
    assert "Definition D_1 : M4 := A_1 *m Binv_1." in defs
    assert "Lemma Binv_1_inverse : B_1 *m Binv_1 = I4." in defs
    assert "(D_1 *m D_1) = I4" in _conclusion(three["Di_inverse_print1"])  # D_1^{-1} = D_1 by its witness


def test_the_appendix_is_stated_over_w_of_61(proofs):
    """(61) is W(R^L R^R) = 4 l r^T over the definition of W, its erratum a multiset refutation (the printed entry
    differs from every l_i r_j at a rational point); (64) is refuted with w_{i,j} an entry of W(S)."""
    defs = proofs[f"{PROOFS_DIR}/Defs.v"].decode()
    assert "Definition W (M1 : M4) : M4 := mkM4" in defs
    app = _lemmas(proofs[section_file("Appendix")].decode())
    assert "(W ((RL l_0 l_1 l_2 l_3) *m (RR r_0 r_1 r_2 r_3)))" in " ".join(_conclusion(app["eq61_check1"]))
    refuted = _conclusion(app["eq61_print2_refuted"])
    assert len(refuted) == 16 and all(" <> " in part for part in refuted)
    assert re.search(r"\(m1\d \(W \(\(RL 1 1 1 1\) \*m \(RR", _conclusion(app["eq64_refuted"])[0])


def test_search_tactics_only_in_closed_statements(proofs):
    """``lra`` closes rational arithmetic only: an erratum's counterexample, or a statement without variables or
    hypotheses (the examples of Section VII)."""
    for name, data in proofs.items():
        if not name.endswith(".v") or name.endswith("Matrices.v"):
            continue
        for lemma_name, lemma in _lemmas(data.decode()).items():
            assert not re.search(r"\b(nsatz|psatz|nra|lia|nia)\b", lemma), lemma_name
            if re.search(r"\blra\b", lemma):
                stated = lemma.split("Proof.")[0]
                assert "forall" not in stated and "->" not in stated, lemma_name


def test_the_exported_library_is_the_checked_in_one(proofs):
    library = Path(__file__).resolve().parents[2] / "derivations" / "render" / "coq_lib" / "Matrices.v"
    assert proofs[f"{PROOFS_DIR}/Matrices.v"] == library.read_bytes()


@pytest.mark.slow
@needs_coq
def test_every_exported_file_compiles(compiled, proofs):
    folder, result, seconds = compiled
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    files = sorted(Path(n).name for n in proofs if n.endswith(".v"))
    assert all((folder / (f[:-2] + ".vo")).is_file() for f in files)
    print(f"coqc, make -j2: {seconds:.1f} s for {len(files)} files")  # the figure docs/certificates.md reports
    # every lemma rests on the Reals' standard axioms only
    sections = [f for f in files if f.startswith("section_")]
    names = [n for f in sections for n in re.findall(r"^Lemma (\w+) :", proofs[f"{PROOFS_DIR}/{f}"].decode(), re.M)]
    script = "".join(f"Require Import {f[:-2]}.\n" for f in sections)
    script += "".join(f"Print Assumptions {n}.\n" for n in names)
    (folder / "Assumptions.v").write_text(script)
    proc = _coqc(folder, "Assumptions.v")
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
    name = next(n for n in rec.certificate["lemmas"] if n == base or re.fullmatch(rf"{base}_print\d+", n))
    text = proofs[section_file(rec.section)].decode()
    start = text.index(f"Lemma {name} :")
    return name, text[start : text.index("Qed.", start) + len("Qed.")] + "\n"


@pytest.mark.slow
@needs_coq
@pytest.mark.parametrize("claim_id", ["K2", "(30)"])  # over the definitions of E_j; with the cofactors of (4)
def test_a_flipped_sign_in_one_lemma_is_rejected(compiled, proofs, records, claim_id):
    tmp_path, result, _ = compiled
    assert result.returncode == 0, result.stdout[-2000:]
    _name, lemma = _one_lemma(proofs, records, claim_id)
    (tmp_path / "Intact.v").write_text(PRELUDE + lemma)
    assert _coqc(tmp_path, "Intact.v").returncode == 0
    # the first entry whose right-hand side is not 0: negate it
    head, _, body = lemma.partition("\n")
    goals = body[: body.index("Proof.")].split("\n")
    k = next(i for i, g in enumerate(goals) if " = " in g and g.split(" = ", 1)[1].rstrip(" /\\.") != "0")
    lhs, rhs = goals[k].split(" = ", 1)
    tail = " /\\" if rhs.endswith(" /\\") else "."
    matrix = re.search(r"\*m|mkM4|\bI4\b|\b[A-Z]_\d\b", rhs)
    goals[k] = f"{lhs} = {'mneg' if matrix else '-'} ({rhs[: -len(tail)]}){tail}"
    tampered = head + "\n" + "\n".join(goals) + body[body.index("Proof.") :]
    assert tampered != lemma
    (tmp_path / "Tampered.v").write_text(PRELUDE + tampered)
    proc = _coqc(tmp_path, "Tampered.v")
    assert proc.returncode != 0
    assert "Error" in proc.stdout + proc.stderr


def _tampered_defs(defs: str, with_entries: bool = False) -> str:
    """Defs.v with one entry of (2) changed: entry (1, 2) of R^L, hence of A_3, from - x4 to x4; with
    ``with_entries``, A_3's entries lemma is changed to match (and those of D_i, E_k, which follow from A_3, are
    left out), so that Defs.v compiles."""
    new, count = re.subn(r"(Definition RL \(x1 x2 x3 x4 : R\) : M4 := mkM4\n  x1 )\(- x4\)", r"\g<1>x4", defs)
    assert count == 1, "R^L's first row not found as expected"
    if with_entries:
        new, count = re.subn(r"(Lemma A_3_entries : A_3 = mkM4 0 )\(- 1\)", r"\g<1>1", new)
        assert count == 1, "A_3's entries not found as expected"
        # D_3 = A_3 B_3^T and the E_k change with A_3: their entries lemmas are left out (Section II uses neither)
        rows = new.splitlines()
        dropped = {k for k, row in enumerate(rows) if re.match(r"Lemma [DE]_\d_entries :", row)}
        new = "\n".join(row for k, row in enumerate(rows) if k not in dropped and k - 1 not in dropped) + "\n"
    return new


@pytest.mark.slow
@needs_coq
def test_a_changed_definition_is_rejected(tmp_path, proofs):
    """One entry of R^L changed in Defs.v: Coq rejects the lemma of what is checked about the definitions (the
    entries of A_3); with that lemma changed to match, Defs.v compiles and the claims' lemmas over A_3 fail."""
    _write(tmp_path, proofs)
    defs = proofs[f"{PROOFS_DIR}/Defs.v"].decode()
    (tmp_path / "Defs.v").write_text(_tampered_defs(defs))
    assert _coqc(tmp_path, "Matrices.v").returncode == 0
    proc = _coqc(tmp_path, "Defs.v")
    assert proc.returncode != 0, "coqc accepted Defs.v with an entry of R^L changed"
    line = int(re.search(r"line (\d+)", proc.stdout + proc.stderr).group(1))
    first_use = next(i for i, row in enumerate(defs.splitlines(), 1) if row.startswith("Lemma A_"))
    assert line >= first_use, proc.stdout + proc.stderr
    (tmp_path / "Defs.v").write_text(_tampered_defs(defs, with_entries=True))
    assert _coqc(tmp_path, "Defs.v").returncode == 0, "the consistently changed definitions should compile"
    proc = _coqc(tmp_path, "section_II.v")
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, "coqc accepted Section II's lemmas over a changed A_3"
    assert "was not found" not in out and "Error" in out, out


#: A build with one of sympy's operations made wrong: every exact 4 x 4 product gets 1 added to its entry (1, 2),
#: after the bases are computed.  It prints {claim: [status, lemmas, section]} and writes the export.
FAULTY_BUILD = """
import json, pathlib, sys
from sympy.matrices.repmatrix import RepMatrix
import derivations.core.algebra
from derivations.claims import verify_all
from derivations.render.coq import export
right = RepMatrix._eval_matrix_mul
def wrong(self, other):
    out = right(self, other)
    if out.shape != (4, 4):
        return out
    m = out.as_mutable()
    m[0, 1] = m[0, 1] + 1
    return type(out)(m)
RepMatrix._eval_matrix_mul = wrong
records = verify_all(sys.argv[2:], jobs=1)
for name, data in export(records).items():
    (pathlib.Path(sys.argv[1]) / pathlib.Path(name).name).write_bytes(data)
print(json.dumps({r.id: [r.status, [n for n, *_ in r.lemmas], r.section] for r in records}))
"""
FAULT_CLAIMS = ("(9)", "(10)", "(11)", "(12)", "(13)", "(14)", "B from D", "K2", "E-basis table", "(19)")


@pytest.mark.slow
@needs_coq
def test_the_kernel_rejects_every_verdict_a_wrong_product_changed(tmp_path, records):
    """Whatever the faulty build reports, coqc rejects the certificate of every claim whose verdict the fault
    changed: Coq computes the products from the definitions, not from sympy."""
    import json
    import sys

    proc = subprocess.run(
        [sys.executable, "-c", FAULTY_BUILD, str(tmp_path), *FAULT_CLAIMS],
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
        cwd=Path(__file__).resolve().parents[2],
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    faulty = json.loads(proc.stdout.strip().splitlines()[-1])
    changed = {cid: v for cid, v in faulty.items() if v[0] != records[cid].status}
    assert len(changed) >= 5, faulty  # the fault is seen: (9)-(13) at least become errata
    for name in ("Matrices.v", "Defs.v"):
        assert _coqc(tmp_path, name).returncode == 0, name
    accepted = []
    for cid, (_status, lemmas, section) in changed.items():
        text = _lemmas((tmp_path / Path(section_file(section)).name).read_text())
        rejected = False
        for k, name in enumerate(lemmas):
            (tmp_path / f"One{k}.v").write_text(PRELUDE + text[name] + "\n")
            rejected = rejected or _coqc(tmp_path, f"One{k}.v").returncode != 0
        if not rejected:
            accepted.append(cid)
    assert not accepted, f"coqc accepted the certificates of changed verdicts: {accepted}"
