"""The order-independent root comparison of tests/roots.py."""

import numpy as np
import pytest

from roots import assert_roots_close, match, matched

# The case of issue 18: two undamped roots whose rounding puts their real parts at ±1e-16
# in one eigen-solve and at ∓1e-16 (or 0) in the other.
PACKAGE = np.array([-3.36057519e-01 + 1.10009387j, 0.0 + 1.1956474j, 2.8e-16 + 2.56057461j])
REFERENCE = np.array([-3.36057519e-01 + 1.10009387j, -1.1e-16 + 2.56057461j, 0.0 + 1.1956474j])


def test_sorting_by_real_part_mismatches_the_undamped_roots():
    # the trap the helper avoids: np.sort_complex pairs 1.196j with 2.561j
    assert not np.allclose(np.sort_complex(PACKAGE), np.sort_complex(REFERENCE), rtol=1e-10)
    assert_roots_close(PACKAGE, REFERENCE, rtol=1e-10)
    np.testing.assert_array_equal(match(PACKAGE, REFERENCE), [0, 2, 1])


def test_permuted_and_perturbed_roots_are_paired_with_their_own():
    rng = np.random.default_rng(18)
    reference = rng.normal(size=40) + 1j * rng.uniform(0.5, 20.0, size=40)
    reference[::3] = rng.choice([-1e-16, 0.0, 1e-16], size=reference[::3].size) + 1j * (
        np.arange(reference[::3].size) + 1.0)  # undamped roots, 1/rev apart
    permutation = rng.permutation(40)
    actual = reference[permutation] * (1 + 1e-12 * rng.normal(size=40))
    actual.real[np.abs(actual.real) < 1e-15] *= -1  # rounding's sign flipped
    index = match(actual, reference)
    np.testing.assert_array_equal(permutation[index], np.arange(40))
    assert_roots_close(actual, reference, rtol=1e-11)
    np.testing.assert_array_equal(matched(reference[permutation], reference), reference)


def test_a_wrong_root_or_a_missing_one_fails():
    reference = np.array([-0.1 + 1.0j, -0.2 + 2.0j, 0.0 + 3.0j])
    with pytest.raises(AssertionError):
        assert_roots_close(reference[::-1] + np.array([0, 1e-6, 0]), reference, rtol=1e-8)
    with pytest.raises(AssertionError, match="2 roots against 3"):
        assert_roots_close(reference[:2], reference)
    with pytest.raises(AssertionError, match="NaN"):
        assert_roots_close(np.append(reference[:2], np.nan), reference)
    # bit for bit with zero tolerances: a one-ulp change is caught
    assert_roots_close(reference[::-1], reference, rtol=0, atol=0)
    with pytest.raises(AssertionError):
        assert_roots_close(np.nextafter(reference.real, 1) + 1j * reference.imag, reference,
                           rtol=0, atol=0)


def test_real_roots_and_frequencies_match_too():
    reference = np.array([3.0, 1.0, 2.0 + 1e-14, 2.0])
    assert_roots_close(reference[[1, 3, 0, 2]], reference, rtol=1e-15, atol=0)
