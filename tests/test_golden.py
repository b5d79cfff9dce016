"""Golden results: the solver pinned against itself (tests/data/golden.json).

These catch unintended changes; the references are in the other test files. The file is
written only by scripts/make_golden.py after a reviewed model change. Tolerances: the
critical pitch is found to 1e-8 rad; equilibria to a residual of 1e-12; eigenvalues are
reproducible to ~1e-12 on one machine, 1e-9 allows for other BLAS builds.
"""

import json
from pathlib import Path

import numpy as np
import pytest

import hingeless as h

GOLDEN = json.loads((Path(__file__).parent / "data" / "golden.json").read_text())


@pytest.mark.parametrize("name", sorted(GOLDEN["critical_pitch"]))
def test_critical_pitch_is_unchanged(name):
    ref = GOLDEN["critical_pitch"][name]
    filters = ref.get("filters", {})
    got = h.critical_pitch("seed-eq15", **ref["settings"],
                           band=filters.get("band"), min_growth=filters.get("min_growth", 0.0))
    # Roots unstable at the start of the range (θ_crit is then the start): a stored case
    # without the key has none. Same count, labels, frequencies and growth rates.
    by_frequency = lambda roots: sorted(roots, key=lambda r: r["frequency"])
    want = by_frequency(ref.get("unstable_at_start", []))
    have = by_frequency(got.to_dict().get("unstable_at_start", []))
    assert [r["label"] for r in have] == [r["label"] for r in want]
    for a, b in zip(have, want):
        assert a["frequency"] == pytest.approx(b["frequency"], rel=1e-7)
        assert a["real"] == pytest.approx(b["real"], rel=1e-5, abs=1e-11)
    if ref["theta_crit"] is None:
        assert got.theta_crit is None
        return
    # The references are the scan over every grid point with full analyses; the
    # eigenvalues-only scan with the adaptive stride equals it to the refinement tolerance,
    # 1e-8 rad (measured ≤ 1.5e-12), not bit for bit.
    assert got.theta_crit == pytest.approx(ref["theta_crit"], abs=1e-8)
    assert got.label == ref["label"]
    assert got.frequency == pytest.approx(ref["frequency"], rel=1e-7)


@pytest.mark.parametrize("name", sorted(GOLDEN["stability_0.2"]))
def test_stability_at_0_2_is_unchanged(name):
    ref = GOLDEN["stability_0.2"][name]
    st = h.stability_at("seed-eq15", 0.2, **ref["settings"])
    for key, value in ref["tip"].items():
        assert st.equilibrium.tip()[key] == pytest.approx(value, rel=1e-9, abs=1e-13)
    assert st.equilibrium.inflow == pytest.approx(ref["inflow"], rel=1e-10)
    got = np.array([[r.real, r.imag] for r in st.by_frequency()[:8]])
    np.testing.assert_allclose(got, np.array(ref["roots"]), rtol=1e-9, atol=1e-11)
