"""The cost-saving paths of the rotor analyses against their references: the elastic
blade's names carried over the speeds from an anchor (analyses/elastic_hub.py) against the
names from vacuum at every speed (``stability_at``, the package's naming of one point), and
the Floquet monodromy by Magnus steps against DOP853 at tight tolerances."""

from pathlib import Path

import numpy as np
import pytest

from hingeless.analyses import elastic_hub
from hingeless.analyses.analysis import stability_at
from hingeless.analyses.ground_resonance import multiblade_stability
from hingeless.model.rotor import load_rotor_case

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.fixture(scope="module")
def hingeless():
    return load_rotor_case(EXAMPLES / "ground-resonance-hingeless.toml")


def _names_from_vacuum(blade, omega, damper):
    case = elastic_hub._speed_case(blade, omega, damper)
    return tuple(r.name or r.label for r in stability_at(case, blade.theta).roots)


@pytest.mark.parametrize("damper", [True, False])
def test_carried_names_are_the_names_from_vacuum(hingeless, damper):
    """Over 0.6 to 1.4 times the nominal speed, in steps that put points on both sides of
    each anchor and halfway between two, the names carried from the anchor are those the
    blade gets from vacuum at the speed itself, and the mode shapes are its own."""
    blade = hingeless.blade
    nominal = blade.scales[2]
    carried = 0
    for ratio in (0.6, 0.67, 0.7, 0.83, 0.9, 0.97, 1.0, 1.06, 1.1, 1.19, 1.3, 1.4):
        omega = ratio * nominal
        matrices = elastic_hub.elastic_hub_matrices(blade, omega, damper=damper)
        assert matrices.mode_labels == _names_from_vacuum(blade, omega, damper)
        reference = stability_at(elastic_hub._speed_case(blade, omega, damper), blade.theta)
        np.testing.assert_allclose(matrices.mode_shapes, reference.modes, rtol=0, atol=1e-9)
        carried += elastic_hub.anchor_speed(blade, omega) != omega
    assert carried >= 8  # most points were carried, not named from vacuum


def test_anchor_speeds(hingeless):
    blade = hingeless.blade
    nominal = blade.scales[2]
    spacing = elastic_hub.ANCHOR_SPACING * nominal
    assert elastic_hub.anchor_speed(blade, nominal) == pytest.approx(nominal, rel=1e-15)
    assert elastic_hub.anchor_speed(blade, 1.09 * nominal) == pytest.approx(nominal)
    assert elastic_hub.anchor_speed(blade, 1.11 * nominal) == pytest.approx(nominal + spacing)
    low = 0.4 * spacing
    assert elastic_hub.anchor_speed(blade, low) == low  # below half a spacing: itself


def test_one_point_is_the_batch_of_one(hingeless):
    """The rotor's names at one speed do not depend on what was computed before."""
    rpm = 1.07 * hingeless.rpm
    elastic_hub.elastic_hub_matrices.cache_clear()
    elastic_hub._anchor_stability.cache_clear()
    alone = multiblade_stability(hingeless, rpm)
    for other in np.linspace(0.8, 1.2, 5) * hingeless.rpm:
        multiblade_stability(hingeless, other)
    elastic_hub.elastic_hub_matrices.cache_clear()
    again = multiblade_stability(hingeless, rpm)
    assert [r.name for r in alone.roots] == [r.name for r in again.roots]
    np.testing.assert_allclose([r.eigenvalue for r in alone.roots],
                               [r.eigenvalue for r in again.roots], rtol=1e-12)


@pytest.mark.parametrize("example, changes, rpm", [
    ("ground-resonance-articulated.toml", {"inoperative_dampers": ()}, 230.0),
    ("ground-resonance-hingeless.toml", {"support_stiffness_y": 2.0e5}, None)])
def test_cyclic_floquet_is_dop853_over_the_revolution(example, changes, rpm):
    """The monodromy from one N-th of the revolution and the blades' cyclic symmetry
    against DOP853 over the whole revolution (the reference, both at rtol 1e-12): the
    multipliers to 1e-8 and the roots' harmonic content to 1e-8, for the rigid lag blades
    (anisotropic support, identical blades) and the elastic blades."""
    from hingeless.analyses.ground_resonance import floquet_modes
    from hingeless.analyses.tracking import pair_roots

    case = load_rotor_case(EXAMPLES / example).replace(**changes)
    rpm = rpm or case.rpm
    fast = floquet_modes(case, rpm, integrator="cyclic")
    reference = floquet_modes(case, rpm, integrator="dop853")
    rows, cols, _ = pair_roots(reference.multipliers, fast.multipliers)
    assert len(rows) == len(reference.multipliers)
    np.testing.assert_allclose(fast.multipliers[cols], reference.multipliers[rows],
                               rtol=0, atol=1e-8)
    for i, j in zip(rows, cols):
        np.testing.assert_allclose(fast.energy[j] / fast.energy[j].sum(),
                                   reference.energy[i] / reference.energy[i].sum(),
                                   rtol=0, atol=1e-8)


def test_floquet_integrator_is_checked():
    from hingeless.analyses.ground_resonance import floquet_modes
    from hingeless.errors import ParameterError

    case = load_rotor_case(EXAMPLES / "ground-resonance-articulated.toml")
    with pytest.raises(ParameterError, match="integrator must be 'cyclic' or 'dop853'"):
        floquet_modes(case, 230.0, integrator="rk4")
