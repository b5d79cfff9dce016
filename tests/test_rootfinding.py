"""Brent's method of hingeless.rootfinding is scipy.optimize.brentq step for step: the same
iterates and the same root, bit for bit, checked against scipy itself (the independent
oracle); the cantilever roots it gives are brentq's and the published ones."""

import numpy as np
import pytest
from scipy.optimize import brentq

from hingeless.errors import BracketError, ConvergenceError
from hingeless.model.modes import MAX_MODES, _sech, cantilever_roots
from hingeless.rootfinding import brent_root, brent_steps

EPS4 = 4 * np.finfo(float).eps
FUNCTIONS = [(lambda x: x ** 3 - 2 * x - 5, (2.0, 3.0)),
             (lambda x: np.tanh(20 * (x - 0.3)) + 0.1 * x, (0.0, 1.0)),
             (lambda x: (x - 0.123456789) * (1 + x * x), (0.0, 1.0)),
             (lambda x: np.sin(7 * x) - 0.2, (0.3, 0.6)),
             (lambda x: np.exp(x) - 1e-8, (-40.0, 5.0))]


@pytest.mark.parametrize("which", range(len(FUNCTIONS)))
def test_brent_root_takes_brentqs_iterates_and_root(which):
    f, (a, b) = FUNCTIONS[which]
    rng = np.random.default_rng(which)
    for _ in range(25):
        lo, hi = a + rng.uniform(0, 0.03), b - rng.uniform(0, 0.03)
        xtol = 10 ** rng.uniform(-15, -3)
        ours, theirs = [], []
        root = brent_root(lambda x: ours.append(x) or f(x), lo, hi, xtol=xtol, rtol=EPS4,
                          maxiter=200)
        expected = brentq(lambda x: theirs.append(x) or float(f(x)), lo, hi, xtol=xtol,
                          rtol=EPS4, maxiter=200)
        assert root == expected and ours == theirs
        assert ours[:2] == [lo, hi] and len(ours) > 3


def test_brent_root_defaults_are_brentqs():
    f, (a, b) = FUNCTIONS[1]
    assert brent_root(f, a, b) == brentq(f, a, b)


def test_an_end_that_is_a_root_is_returned_as_brentq_does():
    assert brent_root(lambda x: x, 0.0, 1.0) == brentq(lambda x: x, 0.0, 1.0) == 0.0
    assert brent_root(lambda x: x - 1.0, 0.0, 1.0) == 1.0


def test_no_sign_change_and_no_convergence_raise_the_packages_errors():
    with pytest.raises(BracketError, match="different signs"):
        brent_root(lambda x: 1.0 + x, 0.0, 1.0)
    with pytest.raises(ValueError):  # a BracketError is a ValueError, as brentq's
        brent_root(lambda x: -1.0 - x, 0.0, 1.0)
    with pytest.raises(ConvergenceError, match="Failed to converge after 3 iterations"):
        brent_root(FUNCTIONS[0][0], 2.0, 3.0, xtol=1e-15, maxiter=3)
    with pytest.raises(RuntimeError):
        brentq(FUNCTIONS[0][0], 2.0, 3.0, xtol=1e-15, maxiter=3)


def test_the_generator_yields_the_ends_first_and_returns_the_root():
    steps = brent_steps(0.0, 2.0, 1e-12, EPS4, 100)
    assert next(steps) == 0.0
    assert steps.send(-2.0) == 2.0  # f(0) = -2 for f = x^2 - 2
    x = steps.send(2.0)
    with pytest.raises(StopIteration) as done:
        while True:
            x = steps.send(x * x - 2.0)
    assert done.value.value == brentq(lambda x: x * x - 2.0, 0.0, 2.0, xtol=1e-12)


def test_cantilever_roots_are_brentqs_bit_for_bit_and_the_published_values():
    roots = cantilever_roots(MAX_MODES)
    for j, root in enumerate(roots, start=1):
        lo, hi = (j - 1) * np.pi + 1e-9, j * np.pi
        assert root == brentq(lambda b: np.cos(b) + _sech(b), lo, hi, xtol=1e-15, rtol=EPS4,
                              maxiter=200)
    # Blevins, Formulas for Natural Frequency and Mode Shape, table 8-1 (clamped-free)
    published = [1.87510407, 4.69409113, 7.85475744, 10.99554073, 14.13716839]
    assert np.allclose(roots[:5], published, rtol=0, atol=5e-9)
    # (2j - 1) pi / 2 asymptotically, the difference ~ 2 (-1)^(j+1) e^(-beta)
    j = np.arange(8, 21)
    assert np.allclose(np.array(roots[7:20]), (2 * j - 1) * np.pi / 2, rtol=0, atol=1e-6)


NO_SCIPY_OPTIMIZE = {
    "cantilever roots": "from hingeless.model.modes import cantilever_roots;"
                        " cantilever_roots.cache_clear(); cantilever_roots(12)",
    # a response stopped at its amplitude bound: the crossing is found by brent_root
    "time response to the bound": "from hingeless.analyses.response import simulate;"
                                  " r = simulate('seed-eq15', 0.4, {'tip_lag': 1e-3},"
                                  " duration=1.0, modes=2, amplitude_bound=1.05e-3);"
                                  " assert 'reached the amplitude bound' in r.message",
}


@pytest.mark.parametrize("what", NO_SCIPY_OPTIMIZE)
def test_brent_root_users_do_not_import_scipy_optimize(what):
    from test_startup import _loaded_after  # the fresh interpreter's check of test_startup

    assert "scipy.optimize" not in _loaded_after(NO_SCIPY_OPTIMIZE[what])


# ------------------------------------------------------------- safeguarded Newton


def _newton(f, df, low, high, xtol=1e-8, rtol=4 * np.finfo(float).eps):
    """Run newton_steps on f, f'; returns (root, abscissae of the values, of the slopes)."""
    from hingeless.rootfinding import newton_steps

    values, slopes = [], []
    steps = newton_steps(low, high, f(low), f(high), xtol, rtol)
    try:
        need, x = next(steps)
        while True:
            if need == "slopes":
                slopes += list(x)
                need, x = steps.send(tuple(float(df(v)) for v in x))
                continue
            (values if need == "value" else slopes).append(x)
            need, x = steps.send(float(f(x) if need == "value" else df(x)))
    except StopIteration as done:
        return done.value, values, slopes


def test_newton_finds_closed_form_roots_within_the_tolerance():
    """x³ − 2 on [1, 2] (root 2^(1/3)), cos x − x on [0, 1] (0.7390851332151607, the
    Dottie number), e^x − 3 on [0, 0.01] shifted (a narrow bracket, as the scan's)."""
    cases = [(lambda x: x ** 3 - 2.0, lambda x: 3.0 * x * x, 1.0, 2.0, 2.0 ** (1.0 / 3.0)),
             (lambda x: np.cos(x) - x, lambda x: -np.sin(x) - 1.0, 0.0, 1.0,
              0.7390851332151607),
             (lambda x: np.exp(x) - np.exp(0.2537), np.exp, 0.25, 0.26, 0.2537)]
    for f, df, low, high, root in cases:
        found, values, slopes = _newton(f, df, low, high)
        assert abs(found - root) <= 1e-8
        assert all(low < x < high for x in values)
        assert len(values) <= 5
    # The scan's bracket of one grid step: the interpolant's root (its error estimate
    # below a quarter of the tolerance), at most one chord step, the slopes at the ends only.
    found, values, slopes = _newton(*cases[2][:4])
    assert abs(found - 0.2537) < 0.25e-8 and len(values) <= 2 and slopes == [0.25, 0.26]


def test_the_hermite_root_of_a_cubic_is_its_first_root_exactly():
    """The cubic Hermite interpolant of a cubic through its values and slopes at two ends
    is the cubic itself: (x − 0.2)(x − 0.6)(x − 0.9) on [0, 1] has three roots inside, the
    first, 0.2, is returned with f'(0.2) = (0.2 − 0.6)(0.2 − 0.9) = 0.28 (to rounding);
    x² + 1 (no real root) gives None."""
    from hingeless.rootfinding import hermite_root

    def f(x):
        return (x - 0.2) * (x - 0.6) * (x - 0.9)

    def df(x):
        return (x - 0.6) * (x - 0.9) + (x - 0.2) * (x - 0.9) + (x - 0.2) * (x - 0.6)

    root, slope = hermite_root(0.0, f(0.0), df(0.0), 1.0, f(1.0), df(1.0))
    assert abs(root - 0.2) <= 1e-14 and abs(slope - 0.28) <= 1e-14
    # On a bracket of another width and offset: the same root, the slope in x's units.
    root, slope = hermite_root(0.1, f(0.1), df(0.1), 0.5, f(0.5), df(0.5))
    assert abs(root - 0.2) <= 1e-14 and abs(slope - 0.28) <= 1e-14
    assert hermite_root(-1.0, 2.0, -2.0, 1.0, 2.0, 2.0) is None


def test_newton_keeps_inside_the_bracket_on_a_kinked_function():
    """The band filter's margin min(a, b): a kink between the ends; the iterates stay in
    the shrinking bracket, bisection takes over where Newton leaves it, and the root is
    found to the tolerance."""
    def f(x):
        return min(x - 0.3, 0.1 * (x - 0.3) + 0.02)

    def df(x):
        return 1.0 if x - 0.3 <= 0.1 * (x - 0.3) + 0.02 else 0.1

    found, values, _ = _newton(f, df, 0.0, 1.0)
    assert abs(found - 0.3) <= 1e-8 and all(0.0 < x < 1.0 for x in values)
    # A derivative that lies (sign and size wrong) cannot take it out of the bracket.
    found, values, _ = _newton(lambda x: x - 0.61, lambda x: -1e-3, 0.0, 1.0)
    assert abs(found - 0.61) <= 1e-8 and all(0.0 < x < 1.0 for x in values)


def test_newton_bisects_where_the_slope_is_not_a_number():
    """A slope that could not be computed (NaN, docs/theory.md §20.2's unreliable roots): no
    interpolant, no Newton step; the bracket is bisected to the tolerance (the root
    0.61 within 1e-8, every iterate inside, about log2(1/1e-8) ≈ 27 values)."""
    from hingeless.rootfinding import hermite_root

    assert hermite_root(0.0, -1.0, float("nan"), 1.0, 1.0, 1.0) is None
    found, values, _ = _newton(lambda x: x - 0.61, lambda x: float("nan"), 0.0, 1.0)
    assert abs(found - 0.61) <= 1e-8 and all(0.0 < x < 1.0 for x in values)
    assert 20 <= len(values) <= 40
    # NaN at the ends only: the midpoint first, then exact Newton steps, quickly.
    def slope(x):
        return float("nan") if x in (0.0, 1.0) else 3.0 * x * x

    found, values, _ = _newton(lambda x: x ** 3 - 0.2, slope, 0.0, 1.0)
    assert abs(found - 0.2 ** (1.0 / 3.0)) <= 1e-8 and values[0] == 0.5 and len(values) <= 8


def test_newton_takes_the_chord_step_only_inside_the_bracket():
    """(x − 0.6)(1 + 10 sin²3x) on [0, 1], root 0.6 exactly: the interpolant's root is
    x₀ = 0.339 (f < 0 there: the bracket is [x₀, 1]) and its slope 2.158 there would step to
    1.335, outside; the exact slope at x₀ is asked instead, and the root found within the
    tolerance with every iterate inside."""
    from hingeless.rootfinding import hermite_root

    def f(x):
        return (x - 0.6) * (1.0 + 10.0 * np.sin(3.0 * x) ** 2)

    def df(x):
        return 1.0 + 10.0 * np.sin(3.0 * x) ** 2 + (x - 0.6) * 30.0 * np.sin(6.0 * x)

    first, slope = hermite_root(0.0, f(0.0), df(0.0), 1.0, f(1.0), df(1.0))
    assert abs(first - 0.33908) < 1e-5 and f(first) < 0 and first - f(first) / slope > 1.0
    found, values, slopes = _newton(f, df, 0.0, 1.0)
    assert values[0] == first and slopes[:3] == [0.0, 1.0, first]
    assert abs(found - 0.6) <= 1e-8 and all(first <= x < 1.0 for x in values)


def test_newton_accepts_an_iterate_on_its_exact_slope_without_another_value():
    """x − (0.5 + 10⁻¹²) on [0, 1] without slopes at the ends: the midpoint 0.5 first, with
    no slope that predicted it; its exact slope 1 puts it 10⁻¹² from the root, below a
    quarter of the tolerance 10⁻⁸, so it is the root, with no further value of f."""
    def slope(x):
        return float("nan") if x in (0.0, 1.0) else 1.0

    found, values, slopes = _newton(lambda x: x - (0.5 + 1e-12), slope, 0.0, 1.0)
    assert found == 0.5 and values == [0.5] and slopes == [0.0, 1.0, 0.5]


@pytest.mark.parametrize("slope", [float("inf"), -float("inf")])
def test_newton_takes_an_infinite_slope_as_none(slope):
    """|f/f'| with f' = ±inf is 0, no estimate of the distance to the root: such a slope is
    taken as none, as NaN is (bisection). Without slopes at the ends the first iterate is
    the midpoint 0.5, which an infinite slope there would have accepted, 0.11 from the
    root 0.61; it is found within the tolerance."""
    def df(x):
        return float("nan") if x in (0.0, 1.0) else slope

    found, values, _ = _newton(lambda x: x - 0.61, df, 0.0, 1.0)
    assert values[0] == 0.5
    assert abs(found - 0.61) <= 1e-8 and all(0.0 < x < 1.0 for x in values)


def test_newton_refuses_a_bracket_without_a_sign_change():
    from hingeless.errors import BracketError
    from hingeless.rootfinding import newton_steps

    with pytest.raises(BracketError):
        next(newton_steps(0.0, 1.0, 1.0, 2.0, 1e-8, 1e-15))
