"""The proof methods as a table (each method with the parameters it uses), and Dual's hash, LaTeX and subs."""

from __future__ import annotations

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.core.dual import Dual, eps
from derivations.proof import METHOD_TABLE, METHODS, prove_equal

x, y, t, phi, h = sp.symbols("x y t phi h")
UNIT = x**2 + y**2 - 1

# every parameter with a value that counts as passed
GIVEN = {"constraints": [UNIT], "angles": {phi: t}, "small": h, "decimals": 3}


def test_methods_tuple_is_the_table_in_order() -> None:
    assert METHODS == ("expand", "cancel", "reduce", "half-angle", "trig-expand", "dual", "series", "decimal")
    assert tuple(METHOD_TABLE) == METHODS


UNUSED = [
    (name, param) for name, m in METHOD_TABLE.items() for param in sorted(GIVEN) if param not in m.needs + m.accepts
]


@pytest.mark.parametrize(("method", "param"), UNUSED)
def test_a_parameter_the_method_does_not_use_is_refused(method: str, param: str) -> None:
    m = METHOD_TABLE[method]
    kwargs = {p: GIVEN[p] for p in m.needs}
    kwargs[param] = GIVEN[param]
    with pytest.raises(ValueError, match=rf"method '{method}' does not use {param}="):
        prove_equal(x, x, method, **kwargs)


def test_which_method_uses_which_parameter() -> None:
    uses = {name: (m.needs, m.accepts) for name, m in METHOD_TABLE.items()}
    given = ("constraints", "angles", "trig")  # the claim's hypotheses: every exact method decides under them
    assert uses == {
        "expand": ((), given),
        "cancel": ((), given),
        "reduce": (("constraints",), given),
        "half-angle": (("angles",), given),
        "trig-expand": ((), given),
        "dual": ((), given),
        "series": (("small",), given),
        "decimal": (("decimals",), ()),
    }


@pytest.mark.parametrize("method", [m for m in METHODS if METHOD_TABLE[m].needs])
def test_a_missing_parameter_is_refused(method: str) -> None:
    (need,) = METHOD_TABLE[method].needs
    with pytest.raises(ValueError, match=rf"method '{method}' needs {need}="):
        prove_equal(x, x, method)


def test_empty_values_count_as_not_passed() -> None:
    assert prove_equal(x, x, "cancel", constraints=[], angles={}, small=None, decimals=None).holds
    with pytest.raises(ValueError, match="needs constraints="):
        prove_equal(x, x, "reduce", constraints=())


def test_cancel_with_constraints_decides_modulo_them() -> None:
    # once silently dropped (and the verdict False); now the method reduces modulo the constraints
    assert prove_equal(x**2, 1 - y**2, "cancel", constraints=[UNIT]).holds
    assert prove_equal(x**2, 1 - y**2, "reduce", constraints=[UNIT]).holds
    assert prove_equal(x**2, 1 - y**2, "cancel").verdict == "refuted"  # without them it is false


def test_the_methods_still_decide() -> None:
    assert prove_equal((x + 1) ** 2, x**2 + 2 * x + 1, "expand").holds
    assert not prove_equal(x, x + 1, "expand").holds
    assert prove_equal(x / (x + 1) + 1 / (x + 1), 1, "cancel").holds
    assert not prove_equal(x**2, 1 - y**2, "reduce", constraints=[x**2 + y**2 - 2]).holds
    assert prove_equal(sp.sin(phi), 2 * t / (1 + t**2), "half-angle", angles={phi: t}).holds
    assert prove_equal(sp.sin(2 * phi), 2 * sp.sin(phi) * sp.cos(phi), "trig-expand").holds
    assert prove_equal(x + eps * x * (y + 1), x + eps * (x * y + x), "dual").holds
    assert prove_equal(sp.sqrt(1 + h), 1 + h / 2, "series", small=h).holds
    assert not prove_equal(sp.sqrt(1 + h), 1 + h / 3, "series", small=h).holds
    assert prove_equal(sp.Rational(1, 3), sp.Float("0.333"), "decimal", decimals=3).holds


# --- Dual: hash consistent with ==, LaTeX, subs ---------------------------------------------------------


def test_hash_contract_on_the_example() -> None:
    a, b = Dual(x * (x + 1), 0), Dual(x**2 + x, 0)
    assert a == b
    assert hash(a) == hash(b)
    assert len({a, b}) == 1
    c, d = Dual(1, (x + y) ** 2), Dual(1, x**2 + 2 * x * y + y**2)
    assert c == d and hash(c) == hash(d)


_small = st.integers(min_value=-3, max_value=3)


@st.composite
def _polynomials(draw: st.DrawFn) -> sp.Expr:
    """A product of two linear factors in x, y with small integer coefficients (so expand changes its shape)."""
    a, b, c, d, e, f = (draw(_small) for _ in range(6))
    return (a * x + b * y + c) * (d * x + e * y + f)


@settings(max_examples=60, deadline=None)
@given(_polynomials(), _polynomials(), _small)
def test_hash_contract_property(p: sp.Expr, q: sp.Expr, k: int) -> None:
    # the same dual number written factored and expanded, and a possibly different one
    same = Dual(sp.expand(p), sp.expand(q))
    assert Dual(p, q) == same
    assert hash(Dual(p, q)) == hash(same)
    other = Dual(p + k, q)
    if other == Dual(p, q):
        assert hash(other) == hash(Dual(p, q))
    else:
        assert k != 0


def test_a_real_dual_hashes_as_its_number() -> None:
    assert Dual(2, 0) == 2 and hash(Dual(2, 0)) == hash(2)


def test_latex_prints_a_plus_b_varepsilon() -> None:
    assert sp.latex(eps) == r"\varepsilon"
    assert sp.latex(Dual(1, 4)) == r"1 + 4 \varepsilon"
    assert sp.latex(Dual(x, -2)) == r"x - 2 \varepsilon"
    assert sp.latex(Dual(x, y + 1)) == r"x + \left(y + 1\right) \varepsilon"
    assert sp.latex(Dual(0, 1)) == r"\varepsilon"
    assert sp.latex(Dual(0, -x)) == r"-x \varepsilon"
    assert sp.latex(Dual(sp.Rational(1, 2), 0)) == r"\frac{1}{2}"


def test_subs_applies_to_both_parts() -> None:
    d = Dual(x + y, x * y)
    assert d.subs(x, 2) == Dual(2 + y, 2 * y)
    assert d.subs({x: 1, y: 3}) == Dual(4, 3)
    assert isinstance(d.subs(x, 0), Dual)


# --- the sparse zero tests behind the methods (exact, and they can fail) -----------------------------


def test_polynomial_zero_test_modulo_disjoint_monic_squares() -> None:
    from derivations.core.decide import zero_poly_or_none

    c, s = sp.symbols("c s")
    cons = [UNIT, c**2 + s**2 - 1]
    assert zero_poly_or_none(x**3 + x * y**2 - x, cons) is True
    assert zero_poly_or_none((c**2 + s**2) * (x**2 + y**2) - 1, cons) is True
    assert zero_poly_or_none(x**3, cons) is False
    assert zero_poly_or_none(x * y - y * x, ()) is True
    assert zero_poly_or_none(x - y, ()) is False
    # not that kind: constraints sharing their variable, a float, a root
    assert zero_poly_or_none(x**2 - 1, [x**2 - y, y**2 + x - 1]) is None
    assert zero_poly_or_none(sp.Float(0.5) * x + y) is None
    assert zero_poly_or_none(sp.sqrt(2) * x) is None


def test_rational_zero_test_with_square_roots() -> None:
    from derivations.core.decide import zero_rational

    b = x**2 + 1
    r = 1 / sp.sqrt(b)
    # written unexpanded, so that only s**2 = x**2 + 1 makes it vanish
    assert zero_rational((x * r + y * r) * (x * r) - (x + y) * x / b)
    assert zero_rational(sp.sqrt(b) ** 3 - b * sp.sqrt(b))
    assert zero_rational(x / (x + 1) + 1 / (x + 1) - 1)
    assert not zero_rational(sp.sqrt(b) - x - 1)
    assert not zero_rational(sp.sqrt(b) - y)  # the root of a polynomial in a symbol found nowhere else
    assert zero_rational(sp.sqrt(b) ** 2 * y - (x**2 + 1) * y)
    assert not zero_rational(sp.sqrt(x**2) - x)  # false for x < 0: not proved
    assert not zero_rational(x / (x + 1) - 1)
    assert not zero_rational(sp.sin(x) ** 2 + sp.cos(x) ** 2 - 1)  # not a rational function: cancel decides


def test_sparse_dual_product_is_the_expanded_sympy_product() -> None:
    from derivations.core.dual import DualMatrix, _dual_product_sparse

    a = sp.ImmutableMatrix([[1 + eps * x, y, 0], [eps, x**2, sp.Rational(1, 2)], [x * y, 1, eps * y]])
    b = sp.ImmutableMatrix([[x, eps * y, 1], [sp.Rational(1, 3), 1, x - y], [0, eps, y**2]])
    sparse = _dual_product_sparse((a, b, a))
    acc = DualMatrix.from_matrix(a) @ DualMatrix.from_matrix(b) @ DualMatrix.from_matrix(a)
    want = acc.applyfunc(sp.expand).to_matrix()
    assert sparse is not None
    assert [sp.srepr(e) for e in sparse] == [sp.srepr(e) for e in want]
    assert _dual_product_sparse((sp.ImmutableMatrix([[sp.cos(x)]]), a[:1, :1])) is None


def test_a_decimal_that_rounds_differently_is_refused_at_its_entry():
    """Kills proof/_prove_decimal/return#1: the failing decimal comparison names the entry and the roundings."""
    wrong = prove_equal((1.0, sp.pi), (1.0, 3.15), "decimal", decimals=2)
    assert not wrong.holds
    assert wrong.where == (1,)
    assert abs(float(wrong.residual) + 0.01) < 1e-12
    assert "rounds to 3.14, printed 3.15" in wrong.detail
    assert prove_equal((1.0, sp.pi), (1.0, 3.14), "decimal", decimals=2).holds


def test_expand_proves_identities_with_roots():
    """Kills proof/_decide_expand/cond#1: a residual with a root is no polynomial over QQ, so the fast ring test
    cannot decide it and expand must (sqrt(3) appears throughout (55)-(59))."""
    x = sp.Symbol("x")
    assert prove_equal(sp.sqrt(3) * (x + 1), sp.sqrt(3) * x + sp.sqrt(3), "expand").holds
    assert not prove_equal(sp.sqrt(3) * (x + 1), sp.sqrt(3) * x + sp.sqrt(2), "expand").holds


def test_reduce_modulo_constraints_that_share_a_variable():
    """The Groebner route of method 'reduce' through prove_equal (both constraints lead with x^2)."""
    x, y = sp.symbols("x y")
    cons = [x**2 + y**2 - 1, x**2 - y**2]
    assert prove_equal(2 * y**2, 1, "reduce", constraints=cons).holds
    assert not prove_equal(2 * y**2, 2, "reduce", constraints=cons).holds


def test_a_method_has_a_zero_test_or_a_proof_not_both():
    from derivations.proof import Method

    with pytest.raises(ValueError, match="exactly one of decide= and prove="):
        Method("nothing", None)
    with pytest.raises(ValueError, match="exactly one of decide= and prove="):
        Method("both", lambda e, p: True, prove=lambda a, b, p: None)  # type: ignore[arg-type,return-value]


def test_trig_expand_with_constraints_still_needs_the_reduction():
    """Kills proof/_decide_trig_expand/bool#2: with constraints, a residual cancel cannot clear is zero only if
    it reduces to 0 modulo them."""
    x, y = sp.symbols("x y")
    assert not prove_equal(sp.sin(x), sp.cos(x), "trig-expand", constraints=[y**2 - 1]).holds
    assert prove_equal(sp.sin(x) * y**2, sp.sin(x), "trig-expand", constraints=[y**2 - 1]).holds


def test_a_shape_mismatch_names_both_shapes():
    """Kills proof/_shape/return#2: the refusal names the lengths of two lists."""
    x, y = sp.symbols("x y")
    with pytest.raises(ValueError, match=r"different shapes: \(2,\) vs \(1,\)"):
        prove_equal([x, y], [x], "expand")


def test_proofs_compare_and_print_by_verdict_not_by_certificate_or_parts():
    """Kills proof/Proof/truth#2 and truth#5: a proof prints and compares by what it says (holds, method,
    residual, where, detail); its certificate and the parts it was made of are neither printed nor compared."""
    from derivations.claims import all_of
    from derivations.proof import Proof

    x = sp.Symbol("x")
    p = prove_equal(x, x, "expand")
    assert p.certificate is not None
    assert repr(p) == "Proof(holds=True, method='expand', residual=None, where=None, detail='')"
    both = all_of(p, p)
    assert both.parts and both == Proof(True, "expand", detail="all 2 parts hold (expand)")
