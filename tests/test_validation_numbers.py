"""The numbers docs/validation.md §3 states, recomputed.

The tables are read from the document itself, so a number in it that the code does not give
fails here. Tolerances: θ_crit is refined to 1e-8 rad, the tables print 4 (main table) or 5
(convergence table) decimals, so the check is half a unit of the last printed digit; the
frequency is printed to 1e-3/rev.
"""

import re
from pathlib import Path

import pytest

import hingeless as h

DOC = (Path(__file__).resolve().parents[1] / "docs" / "validation.md").read_text()
SECTION = DOC[DOC.index("## 3. The seed's verification case"):DOC.index("## 4. Speed")]


def _table(header_start):
    lines = SECTION[SECTION.index(header_start):].splitlines()
    rows = []
    for line in lines[2:]:
        if not line.startswith("|"):
            break
        rows.append([cell.strip() for cell in line.strip("|").split("|")])
    return rows


MAIN = _table("| aero | coupling_model |")
CONVERGENCE = _table("| model | 1 |")
MODES = (1, 2, 3, 4, 5, 6, 8, 10)


def _critical(**settings):
    return h.critical_pitch("seed-eq15", **settings)


@pytest.mark.parametrize("row", MAIN, ids=lambda r: "-".join(r[:4]))
def test_verification_table_row(row):
    aero, model, coupling, torsion, theta_text, label, frequency = row[:7]
    settings = dict(aero=aero, coupling=float(coupling), torsion=torsion,
                    coupling_model="axes" if model == "either" else model)
    result = _critical(**settings)
    if theta_text.startswith("none"):
        assert result.theta_crit is None
    else:
        assert result.theta_crit == pytest.approx(float(theta_text), abs=5e-5)
        assert result.label == label
        assert result.frequency == pytest.approx(float(frequency), abs=5e-4)
    note = row[7] if len(row) > 7 else ""
    unstable = list(getattr(result, "unstable_at_start", None) or [])
    if note:
        assert len(unstable) == int(note.split()[0])
        assert result.theta_crit == 0.0  # a blade unstable at the start: θ_crit = start
    else:
        assert not unstable
    banded_text = row[8] if len(row) > 8 else ""
    if banded_text:
        banded = _critical(**settings, band=(0.0, 10.0))
        if banded_text.startswith("none"):
            assert banded.theta_crit is None
        else:
            theta, label, frequency = re.fullmatch(r"(\S+) \((\w+), (\S+)/rev\)",
                                                   banded_text).groups()
            assert banded.theta_crit == pytest.approx(float(theta), abs=5e-5)
            assert banded.label == label
            assert banded.frequency == pytest.approx(float(frequency), abs=5e-4)


@pytest.mark.parametrize("row", CONVERGENCE, ids=lambda r: r[0])
def test_convergence_table_row(row):
    aero, model, coupling = re.fullmatch(r"(\S+), (\S+), R̄ = (\S+)", row[0]).groups()
    for modes, text in zip(MODES, row[1:]):
        result = _critical(aero=aero, coupling_model=model, coupling=float(coupling),
                           modes=modes)
        if text == "none":
            assert result.theta_crit is None, modes
        else:
            assert result.theta_crit == pytest.approx(float(text), abs=5e-6), modes


CONCLUSION4 = _table("| coupling model, R̄ | torsion |")


@pytest.mark.parametrize("row", CONCLUSION4, ids=lambda r: f"{r[0]}-{r[1]}")
def test_conclusion4_table_row(row):
    model, coupling = row[0].split(", ")
    torsion = row[1]
    settings = dict(lambda_lag=0.024, coupling=float(coupling),
                    coupling_model="axes" if model == "either" else model)
    if torsion == "rigid":
        settings.update(torsion="rigid")
    else:
        settings.update(kappa=float(torsion.split("=")[1]))
    lag = [float(v.replace("−", "-")) for v in row[2].split(",")]
    flap = [float(v.replace("−", "-")) for v in row[3].split(",")]
    stabilities = h.stability_sweep("seed-eq15", [0.0, 0.1, 0.2, 0.3, 0.4], **settings)
    for k in (0, 2, 4):
        roots = stabilities[k].roots
        first_lag = min((r for r in roots if r.label == "lag"), key=lambda r: r.imag)
        first_flap = min((r for r in roots if r.label == "flap"), key=lambda r: r.imag)
        assert first_lag.real == pytest.approx(lag[k], abs=5e-5)
        assert first_flap.real == pytest.approx(flap[k], abs=5e-5)


INFLOW = _table("| aero | case | coupling | frozen | quasi-static | dynamic |")
INFLOW_SETTINGS = {"R̄ = 1": {}, "R̄ = 0, axes": {"coupling": 0.0},
                   "R̄ = 0, compliance": {"coupling": 0.0, "coupling_model": "compliance"}}


@pytest.mark.parametrize("row", INFLOW, ids=lambda r: f"{r[0]}-{r[1]}-{r[2]}")
def test_inflow_dynamics_table_row(row):
    aero, case, coupling = row[0], row[1], row[2]
    for option, text in zip(("frozen", "quasi-static", "dynamic"), row[3:6]):
        result = h.critical_pitch(case, aero=aero, inflow_dynamics=option,
                                  **INFLOW_SETTINGS[coupling])
        if text.startswith("none"):
            assert result.theta_crit is None, option
        else:
            theta, name, frequency = re.fullmatch(r"(\S+) \((.+), (\S+)/rev\)", text).groups()
            assert result.theta_crit == pytest.approx(float(theta), abs=5e-6), option
            assert result.name == name
            assert result.frequency == pytest.approx(float(frequency), abs=5e-4)


def test_the_fig4_case_is_the_eq15_blade():
    """The inflow table's `seed-eq15` rows stand for the Fig. 4 case too."""
    from hingeless.model.parameters import builtin_case

    assert builtin_case("seed-fig4").blade == builtin_case("seed-eq15").blade
    assert builtin_case("seed-fig4").options == builtin_case("seed-eq15").options


RIGID_INFLOW = _table("| θ [rad] | λ₀ | σ frozen | σ quasi-static |")
RIGID = dict(model="rigid", aero="steady", precone=0.0, drag_coefficient=0.0,
             flap_frequency=1.15, lag_frequency=3.0)


@pytest.mark.parametrize("row", RIGID_INFLOW, ids=lambda r: r[0])
def test_rigid_collective_flap_damping_row(row):
    """σ to half a unit of the printed 5th decimal; the ratio against the closed form
    (u + 1/9)/(u + 1), computed here from λ₀, exactly at θ = 0 and to 0.2 % above."""
    theta = float(row[0])
    values = [float(v.replace("−", "-")) for v in row[1:]]
    lam, frozen, quasi, ratio, closed, dynamic, inflow_root = values
    roots = {}
    for option in ("frozen", "quasi-static", "dynamic"):
        st = h.stability_at("seed-eq15", theta, inflow_dynamics=option, **RIGID)
        roots[option] = st
        assert st.equilibrium.inflow == pytest.approx(lam, abs=5e-6)
    flap = {o: next(r for r in st.roots if r.label == "flap").real for o, st in roots.items()}
    assert flap["frozen"] == pytest.approx(frozen, abs=5e-6)
    assert flap["quasi-static"] == pytest.approx(quasi, abs=5e-6)
    assert flap["dynamic"] == pytest.approx(dynamic, abs=5e-6)
    assert roots["dynamic"].roots[-1].label == "inflow"
    assert roots["dynamic"].roots[-1].real == pytest.approx(inflow_root, abs=5e-6)
    blade = h.build_equations("seed-eq15", **RIGID).blade
    u = 16.0 * roots["frozen"].equilibrium.inflow / (blade.solidity * blade.lift_slope)
    factor = (u + 1.0 / 9.0) / (u + 1.0)
    assert factor == pytest.approx(closed, abs=5e-6)
    computed = flap["quasi-static"] / flap["frozen"]
    assert computed == pytest.approx(ratio, abs=5e-6)
    assert computed == pytest.approx(factor, rel=1e-10 if theta == 0.0 else 2e-3)
