"""Certificates of the exact proofs: checked by expansion alone, and able to fail."""

from __future__ import annotations

import dataclasses

import pytest
import sympy as sp

from derivations.core.dual import eps
from derivations.proof import METHOD_TABLE, prove_equal
from derivations.proof.certificate import UncertifiableError, certify, check

x, y, t, phi, h = sp.symbols("x y t phi h", real=True)
l = sp.symbols("l_0:4", real=True)
UNIT_L = sum(v**2 for v in l) - 1  # (4)


def test_reduce_certificate_has_the_unit_norm_cofactor():
    cert = prove_equal(
        l[0] ** 4, (1 - l[1] ** 2 - l[2] ** 2 - l[3] ** 2) ** 2, "reduce", constraints=[UNIT_L]
    ).certificate
    assert cert is not None and [f.kind for f in cert.facts] == ["hypothesis"]
    assert cert.facts[0].lhs == UNIT_L + 1 and cert.facts[0].rhs == 1
    # l0^4 - (1 - l1^2 - l2^2 - l3^2)^2 = (l0^2 + 1 - l1^2 - l2^2 - l3^2) * (|l|^2 - 1)
    assert sp.expand(cert.entries[0].cofactors[0] - (l[0] ** 2 + 1 - l[1] ** 2 - l[2] ** 2 - l[3] ** 2)) == 0
    assert check(cert)


def test_check_rejects_a_tampered_cofactor():
    cert = certify("reduce", [(x**2, 1 - y**2)], constraints=[x**2 + y**2 - 1])
    entry = cert.entries[0]
    bad = dataclasses.replace(cert, entries=(dataclasses.replace(entry, cofactors=(2 * entry.cofactors[0],)),))
    assert check(cert) and not check(bad)


def test_half_angle_certificate_states_the_substitution_as_hypotheses():
    lhs, rhs = sp.cos(phi) + sp.sin(phi), (1 - t**2 + 2 * t) / (1 + t**2)
    cert = prove_equal(lhs, rhs, "half-angle", angles={phi: t}).certificate
    assert cert is not None and {f.kind for f in cert.facts} == {"hypothesis"}
    assert {c.expr for c in cert.conditions} == {t**2 + 1} and all(c.proved for c in cert.conditions)
    assert check(cert)


def test_square_root_atoms_carry_their_square_and_positivity():
    s = sp.sqrt(t**2 + 1)
    cancel = METHOD_TABLE["cancel"].certificate  # the rule the method carries
    cert = certify("cancel", [((1 + s) * (1 - s), -(t**2)), (t / (1 + s), t * (s - 1) / t**2)], rule=cancel)
    assert check(cert)
    assert [f.kind for f in cert.facts] == ["sqrt"]  # sqrt(t**2 + 1)**2 = t**2 + 1, with t**2 + 1 > 0 proved
    assert {(c.expr, c.relation, c.proved) for c in cert.conditions} == {
        (t**2 + 1, "positive", True),
        (t, "nonzero", False),  # a hypothesis: t / t**2 is undefined at t = 0
        (cert.atoms[0][0] + 1, "nonzero", False),
    }
    cert2 = certify("cancel", [((1 + sp.sqrt(x)) * (1 - sp.sqrt(x)), 1 - x)], rule=cancel)
    assert {(c.expr, c.proved) for c in cert2.conditions} == {(x, False)}  # x > 0 is a hypothesis


def test_trig_expand_uses_the_addition_theorems_and_sin2_cos2():
    u, v = sp.symbols("u v", real=True)
    cert = prove_equal(sp.sin(u + v) ** 2 + sp.cos(u + v) ** 2, 1, "trig-expand").certificate
    assert cert is not None and check(cert)
    assert {f.kind for f in cert.facts} == {"trig"}


def test_dual_entries_are_linear_in_eps_and_series_have_a_witness_of_order_two():
    cert = prove_equal(x * (y + eps) + eps * x * y, x * y + eps * x * (1 + y), "dual").certificate
    assert cert is not None and cert.small == eps and cert.entries[0].witness == 0 and check(cert)
    series = prove_equal(1 / (1 - h), 1 + h, "series", small=h).certificate
    assert series is not None and series.entries[0].witness != 0 and check(series)
    wrong = dataclasses.replace(series, entries=(dataclasses.replace(series.entries[0], witness=sp.Integer(0)),))
    assert not check(wrong)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("series", [(sp.sqrt(1 + h), 1 + h / 2)]), "depends on the small symbol h"),
        (("cancel", [(sp.exp(x), sp.exp(x) + 0 * x + 1)]), "function exp has no certificate"),
        (("reduce", [(x**2, 1)]), "residual"),
    ],
)
def test_what_has_no_certificate_says_why(args, message):
    method, pairs = args
    with pytest.raises(UncertifiableError, match=message):
        certify(method, pairs, rule=METHOD_TABLE[method].certificate, small=h if method == "series" else None)


def test_decimal_proofs_have_no_certificate(records):
    for label in ("(51)", "(52)"):
        rec = records[label]
        assert rec.certificate["kind"] == "none" and "floats" in rec.certificate["reason"]


def test_every_exported_certificate_checks_again_after_the_worker(records):
    """The certificates the records carry (pickled back from the workers) check by expansion; a refutation
    (an erratum's counterexample) has none, and says where it is."""
    n = 0
    for rec in records.values():
        for name, cert, _role, statement in rec.lemmas:
            if cert is None:
                assert name.endswith("_refuted") and statement.statement, (rec.id, name)
                continue
            assert check(cert), (rec.id, name)
            n += 1
    assert n > 100


#: Claims whose every proof is certified (kind "coq"), at least (a regression floor:
#: the count measured last; docs/certificates.md lists the claims without one, and why).
CERTIFIED_FLOOR = 70


def test_verified_and_erratum_claims_carry_certificates_or_say_why(records):
    exact = [r for r in records.values() if r.status in ("verified", "erratum", "definition")]
    covered = [r for r in exact if r.certificate["kind"] == "coq"]
    assert len(covered) >= CERTIFIED_FLOOR, [r.id for r in exact if r not in covered]
    for r in exact:
        if r.certificate["kind"] != "coq":
            assert r.certificate["reason"], r.id
    refuted = {
        r.id
        for r in records.values()
        if r.status == "erratum" and any(n.endswith("_refuted") for n in r.certificate.get("lemmas", []))
    }
    assert {"D_i", "(19)", "(20)", "(21)", "(22)", "(29)", "det (50)", "(61)", "(64)", "(65)"} <= refuted
    for r in records.values():  # a certificate that covers a verdict of erratum refutes it
        if r.status == "erratum" and r.certificate["kind"] == "coq":
            assert r.id in refuted, r.id
