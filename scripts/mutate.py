"""Mutation check of the physics guards (issue 21): does an independent test catch each error?

Each mutant is one plausible physics error, written as an exact piece of the package source
and its replacement. For each mutant the package source tree ``src/`` is copied to a
temporary directory, the one replacement is made in the copy (the real tree is never
edited), and the test suite is run against the copy (``PYTHONPATH`` pointing at it; the
script checks that ``import hingeless`` resolves to the copy) with ``-x``, so it stops at the
first failing test: that test is the mutant's first catcher, or the mutant SURVIVED.

Left out of the run, because they check figures the package computed for its own documents
(so they would catch a change, not an error): ``test_golden.py``, ``test_cli.py``,
``test_validation_numbers.py``, ``test_docs.py``. The test files run in the order of
``ORDER`` (the fast independent references first), then every other file.

Usage (from the repository root; ``make mutate`` runs all of it)::

    python scripts/mutate.py                 # every mutant, after a baseline run
    python scripts/mutate.py --list          # the mutants, with their ids
    python scripts/mutate.py apparent-mass twist-aero-pitch   # some of them
    python scripts/mutate.py --no-baseline --markdown

The baseline run (the unmutated copy, the same test selection, without ``-x``) must pass;
tests that fail in it are reported and deselected from the mutant runs (a test failing
anyway would otherwise "catch" every mutant). Exit status 0 when every mutant is caught,
1 when one survived or could not be applied, 2 for bad arguments.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

EXCLUDED = ("test_golden.py", "test_cli.py", "test_validation_numbers.py", "test_docs.py")
"""Test files left out: they pin numbers the package computed for its own documents."""

ORDER = (
    "test_modes.py", "test_structure.py", "test_rigid_blade.py", "test_equilibrium.py",
    "test_offsets.py", "test_twist.py", "test_damping.py", "test_reference_air.py",
    "test_inflow_dynamics.py", "test_quasi_steady.py", "test_limits.py", "test_nonuniform.py",
    "test_nonuniform_oracle.py", "test_rotary_inertia.py", "test_tension_offsets.py",
)
"""The fast files with independent references first (closed forms, limits, symmetries,
the second model in air, the finite-element oracle); then the rest in name order."""


@dataclass(frozen=True)
class Mutant:
    """One physics error: in ``path`` (relative to src/hingeless) replace ``old`` (which must
    occur exactly once) by ``new``."""

    name: str
    path: str
    old: str
    new: str
    description: str


EQ = "model/equations.py"
PHYS = "model/physics.py"
CONST = "model/constants.py"
AERO = "model/aerodynamics.py"

MUTANTS = (
    # Inertia, centrifugal and Coriolis terms (theory.md §3).
    Mutant("coriolis-foreshortening", PHYS,
           "lag = s.vdd - s.v + (2.0 * c) * k.ud - (2.0 * s_) * s.wd",
           "lag = s.vdd - s.v - (2.0 * c) * k.ud - (2.0 * s_) * s.wd",
           "sign of the foreshortening Coriolis force −2c_p∫(v′v̇′ + w′ẇ′) in lag"),
    Mutant("coriolis-precone-lag", PHYS,
           "lag = s.vdd - s.v + (2.0 * c) * k.ud - (2.0 * s_) * s.wd",
           "lag = s.vdd - s.v + (2.0 * c) * k.ud + (2.0 * s_) * s.wd",
           "sign of the precone Coriolis force −2s_pẇ in lag"),
    Mutant("coriolis-precone-flap", PHYS,
           "flap = s.wdd + (2.0 * s_) * s.vd + (s_ * c) * (x + k.u) - (s_ * s_) * s.w",
           "flap = s.wdd - (2.0 * s_) * s.vd + (s_ * c) * (x + k.u) - (s_ * s_) * s.w",
           "sign of the precone Coriolis force +2s_pv̇ in flap"),
    Mutant("precone-load-u", PHYS,
           "flap = s.wdd + (2.0 * s_) * s.vd + (s_ * c) * (x + k.u) - (s_ * s_) * s.w",
           "flap = s.wdd + (2.0 * s_) * s.vd + (s_ * c) * x - (s_ * s_) * s.w",
           "precone load s_pc_p(x + u) without the foreshortening u"),
    Mutant("precone-softening", PHYS,
           "flap = s.wdd + (2.0 * s_) * s.vd + (s_ * c) * (x + k.u) - (s_ * s_) * s.w",
           "flap = s.wdd + (2.0 * s_) * s.vd + (s_ * c) * (x + k.u) + (s_ * s_) * s.w",
           "sign of the precone centrifugal term −s_p²w"),
    Mutant("tension-precone", PHYS,
           'out = tension_base - (c * s_) * to_tip["mass_flap"]',
           'out = tension_base + (c * s_) * to_tip["mass_flap"]',
           "sign of the precone part −c_ps_p∫w of the tension"),
    Mutant("coriolis-tension", PHYS,
           'out = out + (2.0 * c) * to_tip["mass_lag_rate"]',
           'out = out + (4.0 * c) * to_tip["mass_lag_rate"]',
           "factor 2 in the Coriolis tension 2c_p∫v̇"),
    Mutant("centrifugal-tension", CONST,
           "tension_base = cos_precone**2 * 0.5 * (1.0 - x * x)",
           "tension_base = cos_precone**2 * 1.0 * (1.0 - x * x)",
           "factor 2 in the centrifugal tension c_p²(1 − x²)/2"),
    # Torsion (theory.md §6).
    Mutant("propeller-moment", CONST,
           'k["propeller"] = mu2 * (1.0 - r2) / (1.0 + r2) * cos_precone**2',
           'k["propeller"] = mu2 * cos_precone**2',
           "propeller moment with μ² instead of the inertia difference μ²(1 − r²)/(1 + r²)"),
    Mutant("tension-torsion", CONST,
           "blade.kappa + blade.trapeze_ratio * mu2 * tension_base",
           "blade.kappa + 2.0 * blade.trapeze_ratio * mu2 * tension_base",
           "factor 2 in the tension–torsion stiffness μ²(k_A/k_m)²T₀"),
    # Kinematic pitch and section velocities (theory.md §4, §7.1).
    Mutant("kinematic-pitch", PHYS,
           'pitch = pitch + from_root["kinematic_pitch"]',
           'pitch = pitch - from_root["kinematic_pitch"]',
           "sign of the kinematic pitch ∫w″v′"),
    Mutant("spin-flap-slope", PHYS,
           "spin = spin_rel + s_ * (1.0 - 0.5 * (v1 * v1 + w1 * w1)) + c * w1",
           "spin = spin_rel + s_ * (1.0 - 0.5 * (v1 * v1 + w1 * w1)) - c * w1",
           "sign of the rotor's rotation seen along the flapped span, c_p w′, in the spin ω₁"),
    Mutant("spin-rate", PHYS,
           "spin_rate = spin_rel_rate + c * wd1",
           "spin_rate = spin_rel_rate - c * wd1",
           "sign of c_p ẇ′ in the spin rate ω̇₁ (Greenberg)"),
    Mutant("tangential-lag-rate", PHYS,
           "tangential = (c * (x + k.u) + vd - s_ * w",
           "tangential = (c * (x + k.u) - vd - s_ * w",
           "sign of the lag rate v̇ in U_T"),
    Mutant("normal-precone-lag", PHYS,
           "normal = inflow * c + wd + s_ * v + c * v * w1",
           "normal = inflow * c + wd - s_ * v + c * v * w1",
           "sign of the precone term s_p v in U_P"),
    # Section loads (theory.md §7).
    Mutant("three-quarter-chord", AERO,
           "circulation = downwash + b * spin if coef.chordwise",
           "circulation = downwash + 0.5 * b * spin if coef.chordwise",
           "3/4-chord downwash b·ω₁ taken at the half chord (½b·ω₁)"),
    Mutant("drag-in-flap", AERO,
           "flap_force = g * (tangential * circulation - coef.drag_ratio * tangential * normal)",
           "flap_force = g * (tangential * circulation + coef.drag_ratio * tangential * normal)",
           "sign of the profile-drag part of the flap force"),
    Mutant("drag-in-lag", AERO,
           "lag_force = -g * (normal * circulation + coef.drag_ratio * tangential * tangential)",
           "lag_force = -g * (normal * circulation + 2.0 * coef.drag_ratio * tangential * tangential)",
           "factor 2 in the profile drag (c_d0/a)U_T² of the lag force"),
    Mutant("apparent-mass-lift", AERO,
           "noncirculatory = potential * 0.5 * b * (downwash_rate + spin_acceleration)",
           "noncirculatory = potential * b * (downwash_rate + spin_acceleration)",
           "factor 2 in Greenberg's apparent-mass lift (2π/a)(b/2)ẇ"),
    Mutant("spin-acceleration", AERO,
           "spin_acceleration = 0.5 * b * spin_rate",
           "spin_acceleration = 0.25 * b * spin_rate",
           "(b/4) instead of (b/2) ω̇₁ in the apparent-mass lift"),
    Mutant("pitch-damping", AERO,
           "downwash_rate + tangential * spin + 1.5 * spin_acceleration",
           "downwash_rate + 0.5 * tangential * spin + 1.5 * spin_acceleration",
           "half the quarter-chord pitch damping U_Tω₁ in the moment"),
    Mutant("plate-normal", AERO,
           "lag_force = lag_force - pitch * noncirculatory",
           "lag_force = lag_force",
           "the apparent-mass force normal to the chord instead of to the plate"),
    Mutant("follower-flap", PHYS,
           "flap = flap - loads.flap * (1.0 - 0.5 * w1 * w1) + loads.lag * v1 * w1",
           "flap = flap - loads.flap * (1.0 - 0.5 * w1 * w1) - loads.lag * v1 * w1",
           "sign of F₂v′w′ in the follower resolution of the flap load"),
    Mutant("axial-load", PHYS,
           "axial = -(f_lag * v1 + f_flap * w1)",
           "axial = -(f_lag * v1 - f_flap * w1)",
           "sign of the flap part −F₃w′ of the axial aerodynamic load"),
    Mutant("moment-to-tip", PHYS,
           "flap = flap + moment_to_tip * s.v2",
           "flap = flap - moment_to_tip * s.v2",
           "sign of the pitching moment's work through the flap slope (m_tip v″)"),
    # Inflow (theory.md §8, §8.4).
    Mutant("inflow-factor", "model/inflow.py",
           "factor * pitch_75 - inflow_factor * inflow",
           "factor * pitch_75 - inflow",
           "blade-element thrust with λ instead of λ/2"),
    Mutant("inflow-elastic-twist", EQ,
           "pitch_75 = theta + (q[..., 2 * self.nb:] @ self.basis.twist_75 if self.nt else 0.0)",
           "pitch_75 = theta + (0.0 * q[..., 2 * self.nb:] @ self.basis.twist_75 if self.nt else 0.0)",
           "inflow without the elastic twist φ(0.75)"),
    Mutant("apparent-mass", "analyses/state_space.py",
           "INFLOW_APPARENT_MASS = 8.0 / (3.0 * np.pi)",
           "INFLOW_APPARENT_MASS = 8.0 / (3.0 * np.pi) * 1.1",
           "Pitt–Peters apparent mass 8/(3π) ten per cent too large"),
    Mutant("momentum-slope", "analyses/state_space.py",
           "stiffness=4.0 * np.abs(np.ravel(np.asarray(inflow, dtype=float))) - t.inflow,",
           "stiffness=2.0 * np.abs(np.ravel(np.asarray(inflow, dtype=float))) - t.inflow,",
           "momentum-theory slope d(2λ|λ|)/dλ = 4|λ₀| taken as 2|λ₀|"),
    # Rigid blade (theory.md §12).
    Mutant("rigid-flap-spring", CONST,
           'k["stiff_flap"] = (flap * flap - 1.0) * inertia',
           'k["stiff_flap"] = flap * flap * inertia',
           "rigid flap spring without the centrifugal part (ω_β² instead of ω_β² − 1)"),
    # Structural damping (theory.md §9.1).
    Mutant("damping-factor-2", EQ,
           "damping = (left * (2.0 * ratios * frequencies)) @ left.T",
           "damping = (left * (ratios * frequencies)) @ left.T",
           "structural damping ζω instead of 2ζω"),
    Mutant("damping-modes-in-air", EQ,
           "bare = dataclasses.replace(blade, lock_number=0.0, damping_flap=0.0,",
           "bare = dataclasses.replace(blade, damping_flap=0.0,",
           "structural damping from the modes in air instead of in vacuo"),
    # Centre-of-mass offset (theory.md §16.4).
    Mutant("cg-lag-inertia", EQ,
           "lag, flap = lag + offset.lag, flap + offset.flap",
           "lag, flap = lag - offset.lag, flap + offset.flap",
           "sign of the offset's inertia in the lag equation"),
    Mutant("cg-precone-flap", PHYS,
           "along_z = (c * s_) * chord_x - (s_ * s_) * sp",
           "along_z = (c * s_) * chord_x + (s_ * s_) * sp",
           "sign of the offset's precone centrifugal term −s_p² sin ϑ in flap"),
    Mutant("cg-coriolis", PHYS,
           "a_z = a_z + (2.0 * s_) * s.vd",
           "a_z = a_z - (2.0 * s_) * s.vd",
           "sign of the precone Coriolis acceleration in the offset's torque"),
    Mutant("cg-torque-lag", PHYS,
           "torque = offset * (a_x * cross - a_y * sp + a_z * cp)",
           "torque = offset * (a_x * cross + a_y * sp + a_z * cp)",
           "sign of the lag acceleration in the offset's torque"),
    # Aerodynamic-centre offset (theory.md §16.5).
    Mutant("ac-normal-velocity", PHYS,
           "normal = normal + aero_offset * vel.spin",
           "normal = normal - aero_offset * vel.spin",
           "sign of the a.c.'s normal velocity x_A ω₁"),
    Mutant("ac-normal-rate", PHYS,
           "normal_rate = normal_rate + aero_offset * vel.spin_rate",
           "normal_rate = normal_rate - aero_offset * vel.spin_rate",
           "sign of the a.c.'s normal acceleration x_A ω̇₁ (Greenberg)"),
    Mutant("ac-moment-lag-force", PHYS,
           "moment = moment + aero_offset * (f_flap - vel.pitch * f_lag)",
           "moment = moment + aero_offset * (f_flap + vel.pitch * f_lag)",
           "sign of the lag force's share −θ₁F₂ of the a.c. moment (acts at θ > 0)"),
    # Pretwist (theory.md §16.6).
    Mutant("twist-aero-pitch", EQ,
           "section, motion, from_root, pitch, c, s, x, inflow,",
           "section, motion, from_root, (theta + section.phi if torsion else theta), "
           "c, s, x, inflow,",
           "pretwist dropped from the aerodynamic pitch"),
    Mutant("twist-inflow", EQ,
           "pitch_75 = pitch_75 + self.twist_equivalent",
           "pitch_75 = pitch_75",
           "pretwist dropped from the inflow balance"),
    Mutant("twist-inflow-weight", CONST,
           "weight = basis.weights * chord * x * x",
           "weight = basis.weights * chord * x",
           "pretwist's equivalent collective weighted by c̄x instead of c̄x²"),
    Mutant("twist-curvature", PHYS,
           "flap_curvature, lag_curvature = s.w2 * ct - s.v2 * st, s.v2 * ct + s.w2 * st",
           "flap_curvature, lag_curvature = s.w2 * ct + s.v2 * st, s.v2 * ct - s.w2 * st",
           "curvatures rotated by −θ_tw instead of θ_tw in the bending of a twisted blade"),
    Mutant("twist-untwisting", CONST,
           'k["twist_torque"] = (props.tension_radius_squared',
           'k["twist_torque"] = (-props.tension_radius_squared',
           "sign of the tension's untwisting torque k_A²T₀θ_tw′"),
    # The hub's in-plane acceleration (theory.md §17).
    Mutant("hub-tension", PHYS,
           "out = out - (c * hub[0]) * mass_to_tip",
           "out = out + (c * hub[0]) * mass_to_tip",
           "sign of the radial hub acceleration's tension −c_p a_X ∫m"),
    Mutant("hub-precone-flap", PHYS,
           "flap = flap - (s_ * hub[0]) * spread",
           "flap = flap + (s_ * hub[0]) * spread",
           "sign of the radial hub acceleration's flap component −s_p a_X under precone"),
    # The bending rotary inertia (theory.md §6.1, rotary_inertia = true).
    Mutant("rotary-centrifugal-flap", PHYS,
           "flap = (propeller * s.v1 - cos_2precone * (flap_inertia * s.w1 + product * s.v1)",
           "flap = (propeller * s.v1 + cos_2precone * (flap_inertia * s.w1 + product * s.v1)",
           "sign of the rotary inertia's centrifugal flap term −cos2β_p(I_ww w′ + I_vw v′)"),
    Mutant("rotary-lag-inertia", PHYS,
           "lag = lag + lag_inertia * s.vdd1 + product * s.wdd1",
           "lag = lag + flap_inertia * s.vdd1 + product * s.wdd1",
           "the lag slope's rotary inertia I_vv = I₁sin²ϑ + I₂cos²ϑ taken as I_ww"),
    # The flapwise centre of mass and the tension centre (theory.md §16.8).
    Mutant("flap-cg-quarter-turn", PHYS,
           "return centre_of_mass_offset(s, offset_flap, (cp, -sp), cos_precone, sin_precone, x,",
           "return centre_of_mass_offset(s, offset_flap, (cp, sp), cos_precone, sin_precone, x,",
           "the flapwise c.g.'s direction e₃ = e₂(ϑ + π/2) turned the wrong way, e₂(π/2 − ϑ)"),
    Mutant("tension-centre-moment", PHYS,
           "lag = -tension_ * (chordwise * cp - normal * sp)",
           "lag = tension_ * (chordwise * cp - normal * sp)",
           "sign of the tension's moment −T(x_T cos ϑ − z_T sin ϑ) on the lag curvature"),
    Mutant("tension-centre-torque", PHYS,
           "torque = -tension_ * (chordwise * normal_curvature - normal * chord_curvature)",
           "torque = tension_ * (chordwise * normal_curvature - normal * chord_curvature)",
           "sign of the tension centre's bending–torsion torque −T(x_T κ_n − z_T κ_c)"),
    Mutant("tension-centre-stretch", PHYS,
           'return Kinematics(motion.u + from_root["tension_stretch"],',
           "return Kinematics(motion.u,",
           "the tension centre's stretch ∫ε_T left out of the axial displacement u"),
    Mutant("tension-centre-stretch-rate", PHYS,
           "motion.ud if rate is None else motion.ud + rate)",
           "motion.ud)",
           "the stretch's rate ∫ε̇_T left out of u̇ (the Coriolis partner of the tension's)"),
    # The inflow rate in Greenberg's apparent mass (theory.md §8.4, dynamic inflow).
    Mutant("inflow-rate-apparent-mass", PHYS,
           "normal_rate = (normal_rate + inflow_rate * (c * np.ones_like(x))",
           "normal_rate = (normal_rate - inflow_rate * (c * np.ones_like(x))",
           "sign of the air's acceleration c_pλ̇ in U̇_P (Greenberg, dynamic inflow)"),
    # The offset's precone share of the axial force in the tension–torsion (theory.md §16.4).
    Mutant("offset-tension-torsion", PHYS,
           "twist_moment = twist_moment + (k.offset_tension_radius * s.phi1) * offset_tension",
           "twist_moment = twist_moment - (k.offset_tension_radius * s.phi1) * offset_tension",
           "sign of the offset's precone share −c_ps_p∫m x_I sin ϑ in the tension–torsion"),
    # The energy shares' structural mass (theory.md §11 "Mode labels").
    Mutant("energy-offset-cross", "model/energy.py",
           "add(flap, torsion, basis.shape, first_moment * cos, basis.twist)",
           "add(flap, torsion, basis.shape, -first_moment * cos, basis.twist)",
           "sign of the offset's flap–torsion inertia m x_I cos ϑ in the energy fractions"),
    # The flapwise c.g. offset with both (issue 23 item 1 with issue 21 item 3; §16.8).
    Mutant("flap-cg-tension-torsion", CONST,
           'if "offset" in k or "offset_flap" in k:  # their share of the axial force',
           'if "offset" in k:  # their share of the axial force',
           "the flapwise c.g.'s precone share −c_ps_p∫m z_I cos ϑ left out of the "
           "tension–torsion"),
    Mutant("energy-flap-cg-lag", "model/energy.py",
           "add(lag, torsion, basis.shape, -normal_moment * cos, basis.twist)",
           "add(lag, torsion, basis.shape, normal_moment * cos, basis.twist)",
           "sign of the flapwise offset's lag–torsion inertia −m z_I cos ϑ in the energy "
           "fractions"),
    Mutant("energy-flap-cg-flap", "model/energy.py",
           "add(flap, torsion, basis.shape, -normal_moment * sin, basis.twist)",
           "add(flap, torsion, basis.shape, -normal_moment * cos, basis.twist)",
           "the flapwise offset's flap–torsion inertia −m z_I sin ϑ taken with cos ϑ "
           "(the direction not turned) in the energy fractions"),
    # The hub's velocity in the air loads (theory.md §17.5).
    Mutant("hub-air-tangential", PHYS,
           "tangential = tangential + hub_velocity[1] * nodes - radial * v1",
           "tangential = tangential - hub_velocity[1] * nodes - radial * v1",
           "sign of the hub's in-plane velocity v_Y in U_T (the H-force)"),
    Mutant("hub-air-slope", PHYS,
           "normal = normal - hub_velocity[0] * (s_ * nodes) - radial * w1",
           "normal = normal - hub_velocity[0] * (s_ * nodes) + radial * w1",
           "sign of the radial hub velocity seen by a flapped section, −c_p v_X w′ in U_P"),
)


def _names() -> list[str]:
    return [m.name for m in MUTANTS]


def _check_unique() -> None:
    names = _names()
    if len(set(names)) != len(names):
        raise SystemExit("mutate.py: duplicated mutant names")


def _copy_tree(destination: Path) -> Path:
    source = ROOT / "src"
    target = destination / "src"
    shutil.copytree(source, target, ignore=shutil.ignore_patterns("__pycache__", "*.pyc",
                                                                   "*.egg-info"))
    return target


def _apply(tree: Path, mutant: Mutant) -> None:
    path = tree / "hingeless" / mutant.path
    text = path.read_text(encoding="utf-8")
    count = text.count(mutant.old)
    if count != 1:
        raise ValueError(f"{mutant.name}: the text to replace occurs {count} times in "
                         f"{mutant.path} (must be once)")
    path.write_text(text.replace(mutant.old, mutant.new), encoding="utf-8")


def _environment(tree: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(tree) + (os.pathsep + env["PYTHONPATH"]
                                     if env.get("PYTHONPATH") else "")
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    env.setdefault("OPENBLAS_NUM_THREADS", "1")
    return env


def _check_import(tree: Path) -> None:
    out = subprocess.run([sys.executable, "-c", "import hingeless; print(hingeless.__file__)"],
                         cwd=ROOT, env=_environment(tree), capture_output=True, text=True)
    imported = Path(out.stdout.strip()).resolve()
    if out.returncode != 0 or tree.resolve() not in imported.parents:
        raise SystemExit(f"mutate.py: the copy is not what gets imported ({imported}); "
                         f"{out.stderr.strip()}")


def test_files() -> list[str]:
    """The test files of a run, in order: :data:`ORDER`, then the rest by name."""
    present = sorted(p.name for p in (ROOT / "tests").glob("test_*.py"))
    first = [f for f in ORDER if f in present]
    rest = [f for f in present if f not in first and f not in EXCLUDED]
    return [f"tests/{f}" for f in first + rest]


FAILED = re.compile(r"^(?:FAILED|ERROR) (\S+)", re.MULTILINE)


def _pytest(tree: Path, files, *, stop: bool, deselect=(), timeout: float):
    command = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--tb=no",
               "-rfE", *files]
    if stop:
        command.insert(3, "-x")
    for node in deselect:
        command += ["--deselect", node]
    start = time.monotonic()
    try:
        out = subprocess.run(command, cwd=ROOT, env=_environment(tree), capture_output=True,
                             text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, time.monotonic() - start, ""
    return out, time.monotonic() - start, out.stdout


def run_mutant(mutant: Mutant, files, deselect, timeout: float) -> tuple[str, float]:
    """Apply ``mutant`` to a fresh copy and run the tests; the first failing test or
    ``SURVIVED`` (``TIMEOUT``, ``NOT APPLIED: ...``)."""
    with tempfile.TemporaryDirectory(prefix="hingeless-mutant-") as tmp:
        tree = _copy_tree(Path(tmp))
        try:
            _apply(tree, mutant)
        except ValueError as error:
            return f"NOT APPLIED: {error}", 0.0
        _check_import(tree)
        out, seconds, stdout = _pytest(tree, files, stop=True, deselect=deselect,
                                       timeout=timeout)
        if out is None:
            return "TIMEOUT", seconds
        failed = FAILED.findall(stdout)
        if failed:
            return failed[0], seconds
        if out.returncode == 0:
            return "SURVIVED", seconds
        tail = stdout.strip().splitlines()[-1:] or out.stderr.strip().splitlines()[-1:]
        return f"ERROR (pytest exit {out.returncode}: {' '.join(tail)})", seconds


def baseline(files, timeout: float) -> list[str]:
    """Failing tests of the unmutated copy (to be deselected)."""
    with tempfile.TemporaryDirectory(prefix="hingeless-baseline-") as tmp:
        tree = _copy_tree(Path(tmp))
        _check_import(tree)
        out, seconds, stdout = _pytest(tree, files, stop=False, timeout=timeout)
        if out is None:
            raise SystemExit("mutate.py: the baseline run timed out")
        failed = FAILED.findall(stdout)
        print(f"baseline: {len(failed)} failing test(s) in {seconds:.0f} s", flush=True)
        for node in failed:
            print(f"  deselected (fails unmutated): {node}", flush=True)
        return failed


def main(argv=None) -> int:
    _check_unique()
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help="mutants to run (default: all)")
    parser.add_argument("--list", action="store_true", help="list the mutants and exit")
    parser.add_argument("--no-baseline", action="store_true",
                        help="skip the unmutated run (nothing is deselected)")
    parser.add_argument("--deselect", action="append", default=[],
                        help="a test id to leave out (repeatable)")
    parser.add_argument("--markdown", action="store_true",
                        help="print the result as a Markdown table at the end")
    parser.add_argument("--tests", nargs="+", metavar="FILE",
                        help="run these test files (in this order) instead of the selection")
    parser.add_argument("--timeout", type=float, default=1200.0,
                        help="seconds per pytest run (default 1200)")
    args = parser.parse_args(argv)
    if args.list:
        for m in MUTANTS:
            print(f"{m.name:24s} {m.path:22s} {m.description}")
        return 0
    unknown = [n for n in args.names if n not in _names()]
    if unknown:
        print(f"mutate.py: error: unknown mutant(s) {', '.join(unknown)}; "
              f"see --list", file=sys.stderr)
        return 2
    chosen = [m for m in MUTANTS if not args.names or m.name in args.names]
    files = [f if "/" in f else f"tests/{f}" for f in args.tests] if args.tests else test_files()
    deselect = list(args.deselect)
    if not args.no_baseline:
        deselect += baseline(files, args.timeout)
    results = []
    for m in chosen:
        outcome, seconds = run_mutant(m, files, deselect, args.timeout)
        results.append((m, outcome))
        print(f"{m.name:24s} {outcome}  ({seconds:.0f} s)", flush=True)
    bad = [m.name for m, outcome in results if not outcome.startswith("tests/")]
    print(f"{len(results) - len(bad)} of {len(results)} mutants caught"
          + (f"; not caught: {', '.join(bad)}" if bad else ""))
    if args.markdown:
        print("\n| Mutant | Error | First catcher |\n|---|---|---|")
        for m, outcome in results:
            catcher = outcome.replace("tests/", "`", 1) + "`" if outcome.startswith(
                "tests/") else f"**{outcome}**"
            description = m.description.replace("|", "\\|")
            print(f"| `{m.name}` | {description} ({m.path}) | {catcher} |")
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
