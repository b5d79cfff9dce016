"""Mode shapes, roots and modal integrals against published constants and mpmath.

References: /work/shared/theory.md §5 (roots, α_j, Southwell coefficients, computed and
agreeing with the published tables of cantilever constants); high-precision evaluation of
the textbook shape formula with mpmath at 50 digits.
"""

import mpmath
import numpy as np
import pytest

from hingeless.errors import ParameterError
from hingeless.model.modes import (
    bending_shapes,
    cantilever_alpha,
    cantilever_roots,
    composite_quadrature,
    elastic_basis,
    panel_nodes,
    quadrature,
    torsion_shapes,
)

BETA = [1.875104, 4.694091, 7.854757, 10.995541, 14.137168, 17.278760]
ALPHA = [0.73409551, 1.01846732, 0.99922450, 1.00003355, 0.99999855, 1.00000006]
SOUTHWELL = [1.19334, 6.47822, 17.85952, 36.05539]


def test_roots_match_published_constants():
    roots = cantilever_roots(6)
    # The published values carry 7 significant digits: half a unit in the last place.
    np.testing.assert_allclose(roots, BETA, atol=5e-7)


def test_alpha_matches_published_constants():
    alphas = [cantilever_alpha(b)[0] for b in cantilever_roots(6)]
    np.testing.assert_allclose(alphas, ALPHA, atol=5e-9)


def test_roots_match_mpmath_to_forty():
    mpmath.mp.dps = 40
    roots = np.array(cantilever_roots(40))
    exact = [mpmath.findroot(lambda t: mpmath.cos(t) + mpmath.sech(t), mpmath.mpf(b))
             for b in roots]
    # Double precision cannot do better than a few units in the last place of beta.
    err = np.array([abs(float(e) - b) / np.spacing(b) for e, b in zip(exact, roots)])
    assert err.max() <= 4
    asymptotic = np.pi * (np.arange(1, 41) - 0.5)
    np.testing.assert_allclose(roots[5:], asymptotic[5:], atol=1e-6)


def _mp_shape(beta, x):
    mpmath.mp.dps = 120  # cosh(124) ~ 1e53: the textbook form needs the digits
    b = mpmath.findroot(lambda t: mpmath.cos(t) + mpmath.sech(t), mpmath.mpf(beta))
    a = (mpmath.sinh(b) - mpmath.sin(b)) / (mpmath.cosh(b) + mpmath.cos(b))
    X = b * mpmath.mpf(x)
    shape = mpmath.cosh(X) - mpmath.cos(X) - a * (mpmath.sinh(X) - mpmath.sin(X))
    slope = b * (mpmath.sinh(X) + mpmath.sin(X) - a * (mpmath.cosh(X) - mpmath.cos(X)))
    curv = b**2 * (mpmath.cosh(X) + mpmath.cos(X) - a * (mpmath.sinh(X) + mpmath.sin(X)))
    return float(shape), float(slope), float(curv)


@pytest.mark.parametrize("j", [0, 5, 11, 19, 29, 39])
def test_stable_evaluation_matches_mpmath(j):
    # Up to N = 40 (beta = 124): the textbook cosh - alpha sinh form would lose
    # e^124 / 1e16 of everything; the exp(-beta x) form keeps 1e-12 of the scale beta^k.
    x = np.array([0.0, 0.13, 0.5, 0.87, 0.999, 1.0])
    roots = cantilever_roots(40)
    shape, slope, curv = bending_shapes(x, 40)
    for k, xk in enumerate(x):
        ref = _mp_shape(roots[j], xk)
        scale = roots[j] ** np.arange(3)
        got = (shape[j, k], slope[j, k], curv[j, k])
        for g, r, sc in zip(got, ref, scale):
            assert abs(g - r) <= 1e-12 * 2 * sc, (j, xk, g, r)


@pytest.mark.parametrize("count", [1, 6, 20, 40])
def test_modal_integrals(count):
    basis = elastic_basis(count)
    w = basis.weights
    eye = np.eye(count)
    np.testing.assert_allclose((basis.shape * w) @ basis.shape.T, eye, atol=1e-12)
    beta4 = np.array(cantilever_roots(count)) ** 4
    # Rounding of the curvatures grows as beta_N^2 eps (5e-11 at N = 40, the same with 176
    # or 240 nodes: not the quadrature).
    np.testing.assert_allclose((basis.curvature * w) @ basis.curvature.T / beta4[None, :],
                               eye, atol=1e-11 if count <= 20 else 1e-10)
    np.testing.assert_allclose((basis.twist * w) @ basis.twist.T, eye, atol=1e-12)
    # Tip values: bending 2(-1)^(j+1), torsion sqrt(2)(-1)^(j+1) (seed Eq. 14).
    signs = (-1.0) ** np.arange(count)
    np.testing.assert_allclose(basis.tip_bending, 2 * signs, atol=1e-12)
    np.testing.assert_allclose(basis.tip_twist, np.sqrt(2) * signs, atol=1e-12)


def test_southwell_coefficients():
    basis = elastic_basis(6)
    tension = 0.5 * (1 - basis.x**2)
    diag = np.diag((basis.slope * basis.weights * tension) @ basis.slope.T)
    np.testing.assert_allclose(diag[:4], SOUTHWELL, atol=5e-6)


def test_torsion_tension_integral():
    basis = elastic_basis(6)
    tension = 0.5 * (1 - basis.x**2)
    matrix = (basis.twist_slope * basis.weights * tension) @ basis.twist_slope.T
    assert matrix[0, 0] == pytest.approx(np.pi**2 / 4 * (1 / 3 + 1 / np.pi**2), abs=1e-12)
    assert matrix[0, 0] == pytest.approx(1.07247, abs=5e-6)
    assert abs(matrix[0, 1]) > 1e-3  # the tension-torsion matrix is not diagonal


def test_integration_matrix_is_spectrally_accurate():
    x, w, from_root = quadrature(40)
    f = np.exp(2 * x) * np.cos(7 * x)
    exact = lambda t: (np.exp(2 * t) * (2 * np.cos(7 * t) + 7 * np.sin(7 * t)) - 2) / 53
    np.testing.assert_allclose(from_root @ f, exact(x), atol=1e-14)
    assert w.sum() == pytest.approx(1.0, abs=1e-15)


@pytest.mark.parametrize("bad", [0, 41, -1, 2.5, True, "6"])
def test_mode_count_out_of_range(bad):
    with pytest.raises(ParameterError, match="modes"):
        elastic_basis(bad)


def test_torsion_shapes_boundary_conditions():
    shape, slope = torsion_shapes(np.array([0.0, 1.0]), 8)
    np.testing.assert_allclose(shape[:, 0], 0, atol=1e-15)
    np.testing.assert_allclose(slope[:, 1], 0, atol=1e-13)


def test_composite_rule_integrates_a_kinked_function_exactly():
    # f = |x - b|³ is a cubic on each side of the break b: the composite rule with 4 nodes per
    # panel integrates it exactly; from the root to x_k and to the tip, in closed form.
    b = 0.3
    x, weights, from_root = composite_quadrature((0.0, b, 1.0), (4, 4))
    f = np.abs(x - b) ** 3

    def primitive(t):  # ∫_0^t |ξ - b|³ dξ
        return np.where(t < b, (b**4 - (b - t) ** 4) / 4, b**4 / 4 + (t - b) ** 4 / 4)

    np.testing.assert_allclose(weights @ f, primitive(1.0), rtol=1e-14)
    np.testing.assert_allclose(from_root @ f, primitive(x), rtol=1e-13, atol=1e-16)
    # One Gauss rule of as many nodes does not (the kink): the reason for the split.
    x1, w1, _ = quadrature(8)
    assert abs(w1 @ np.abs(x1 - b) ** 3 - primitive(1.0)) > 1e-6


def test_panel_nodes_share_the_budget():
    assert panel_nodes((0.0, 0.5, 1.0), 32) == (16, 16)
    assert panel_nodes((0.0, 0.1, 1.0), 56) == (12, 44)  # 8 + 4, 8 + 36
    assert sum(panel_nodes((0.0, 0.07, 0.19, 0.39, 0.6, 0.8, 1.0), 56)) == 56
    assert panel_nodes((0.0, 0.25, 0.5, 0.75, 1.0), 20) == (8, 8, 8, 8)  # the minimum


def test_sectioned_basis_is_shared_and_orthonormal():
    # Equal interior stations give one cached object (stacked blades share it); stations at
    # the clamp or the tip split nothing; the shapes stay orthonormal on [e, 1].
    a = elastic_basis(6, root=0.1, stations=(0.0, 0.1, 0.4, 1.0))
    assert a is elastic_basis(6, root=0.1, stations=[0.05, 0.1, 0.4, 1.0])
    assert elastic_basis(6, root=0.1, stations=(0.1, 1.0)) is elastic_basis(6, root=0.1)
    assert a.x.size == 40 and np.all(np.diff(a.x) > 0) and a.x[0] > 0.1
    gram = (a.shape * a.weights) @ a.shape.T
    np.testing.assert_allclose(gram, np.eye(6), atol=1e-12)
    np.testing.assert_allclose(a.to_tip, a.weights[None, :] - a.from_root, rtol=0, atol=0)
    np.testing.assert_allclose(a.from_root @ np.ones_like(a.x), a.x - 0.1, atol=1e-14)
