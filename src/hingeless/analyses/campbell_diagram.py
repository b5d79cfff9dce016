"""Campbell diagram: the blade's frequencies and damping against the rotor speed.

The blade is nondimensional with the rotor speed (stiffnesses divided by m Ω² R⁴, time by
1/Ω), so a change of speed Ω = s Ω₀ from the case's nominal speed Ω₀ is a change of the
stiffnesses alone: Λ1/s², Λ2/s², κ/s² (the rigid blade's root springs likewise), with the
Lock number, chord, inflow model and precone unchanged, because the aerodynamic loads also
scale with Ω² (``docs/theory.md``, "Campbell diagram: rotor-speed scaling"). The roots of
that blade come out per rev of Ω; multiplied by s (real and imaginary parts) they are per
rev of the nominal speed Ω₀, the unit of every frequency here. At s = 0 the blade does not
turn, and the limit is taken exactly: the equations multiplied by s² leave the nonrotating
problem M q̈ + K_E q = 0, with K_E the elastic stiffness of the nominal blade about the
undeformed state.

Branches are named at the nominal speed s = 1 as ``frequencies``/``stability`` name the roots
there (:func:`hingeless.analyses.naming.label_roots`; the dynamic inflow root is
``inflow``) and followed from s = 1 up and down the speeds with the
modal-assurance-criterion tracker of :mod:`hingeless.analyses.tracking` (each step with its
confidence), so one root has one name in every output, whatever the speed range. Functions
here never print.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

from .analysis import build_equations, equilibria, equivalent_rigid_frequencies, resolve_case
from ..model.dimensional import reference_attrs
from ..model.equations import DIRECTIONS
from ..model.energy import kinetic_energy_metric
from ..errors import ParameterError
from ..model.parameters import Case
from ..model.summary import section_summary
from ..validation import check_theta
from .linear import (MIXED_THRESHOLD, analyze, eigen_analysis, has_inflow_root,
                     inflow_label_confidence)
from .naming import label_roots
from .tracking import LOW_CONFIDENCE, track_branches

__all__ = ["Campbell", "campbell", "scaled_case", "at_speed", "DEFAULT_SPEEDS", "MAX_SPEED",
           "PER_REV", "BRIDGE_STEP"]

DEFAULT_SPEEDS = (0.0, 1.2, 25)
"""Default speed axis: START, STOP, COUNT as fractions of the nominal rotor speed."""

MAX_SPEED = 10.0
"""Largest speed ratio Ω/Ω₀ accepted [-]."""

PER_REV = 6
"""Default highest per-rev line nP whose crossings :meth:`Campbell.crossings` reports (the
lines the diagram draws, 1P–6P)."""


def _rotor(case):
    """The dimensional rotor of a case, when it has one (``Case.rotor``), else None."""
    return getattr(case, "rotor", None)


def _frozen_rigid(case: Case) -> Case:
    """The case with the rigid blade's root springs fixed by its nominal frequencies.

    The rigid blade's springs are given (or derived from the elastic blade) at the nominal
    speed; its rotating frequencies at another speed follow from the springs, so they are
    written into the case before the speed changes.
    """
    blade = case.blade
    if case.options.model != "rigid" or (blade.flap_frequency is not None
                                         and blade.lag_frequency is not None):
        return case
    flap, lag = equivalent_rigid_frequencies(blade, case.options.modes)
    return case.replace(
        flap_frequency=flap if blade.flap_frequency is None else blade.flap_frequency,
        lag_frequency=lag if blade.lag_frequency is None else blade.lag_frequency,
    )


def scaled_case(case: Case, factor: float) -> Case:
    """The case with every structural stiffness multiplied by ``factor`` (1/s² at speed s).

    Λ1, Λ2 and κ are multiplied by ``factor``; for the rigid blade the root springs are:
    ω_β² − 1 and ω_ζ² (per rev², the springs over the rotating inertia) are multiplied
    by ``factor``. Everything else is unchanged.

    Parameters
    ----------
    case : Case
    factor : float
        > 0 [-].

    Returns
    -------
    Case
    """
    if not (math.isfinite(factor) and factor > 0):
        raise ParameterError(f"stiffness factor must be a finite number > 0, got {factor:g}")
    case = _frozen_rigid(case)
    if factor == 1.0:
        return case
    b = case.blade
    settings = dict(lambda_flap=b.lambda_flap * factor, lambda_lag=b.lambda_lag * factor,
                    kappa=b.kappa * factor)
    if case.options.model == "rigid":
        settings["flap_frequency"] = math.sqrt(1.0 + (b.flap_frequency**2 - 1.0) * factor)
        settings["lag_frequency"] = b.lag_frequency * math.sqrt(factor)
    return case.replace(**settings)


def at_speed(case: Case, speed: float) -> Case:
    """The case turning at ``speed`` = Ω/Ω₀ > 0 times its nominal rotor speed.

    Its roots come out per rev of Ω; multiplied by ``speed`` (real and imaginary parts)
    they are per rev of the nominal speed Ω₀ (docs/theory.md, "Campbell diagram: rotor-speed
    scaling"). The Campbell diagram and the ``rotor_speed`` sweep axis both use this.

    Parameters
    ----------
    case : Case
    speed : float
        Speed ratio s = Ω/Ω₀, > 0 [-].

    Returns
    -------
    Case
        :func:`scaled_case` with the factor 1/s².

    Raises
    ------
    hingeless.errors.ParameterError
        If ``speed`` is not a finite number > 0, or is so small that a scaled stiffness
        leaves its allowed range; the message names the speed ratio.
    """
    speed = float(speed)
    if not (math.isfinite(speed) and speed > 0):
        raise ParameterError(f"rotor speed ratio must be a finite number > 0, got {speed:g}")
    square = speed * speed
    factor = 1.0 / square if square > 0.0 else math.inf
    if not math.isfinite(factor):
        raise ParameterError(f"rotor speed ratio {speed:g} is too small: the stiffnesses "
                             "scale as 1/s², which overflows (s = 0, the blade at rest, is "
                             "solved exactly by the Campbell diagram)")
    try:
        return scaled_case(case, factor)
    except ParameterError as exc:
        raise ParameterError(f"rotor speed ratio {speed:g} is too small for this blade (its "
                             f"stiffnesses scale as 1/s² = {factor:.3g}): {exc}") from None


def _nonrotating(case: Case, theta: float):
    """Eigen-analysis of the blade at rest (s = 0): M q̈ + K_E q = 0 about q = 0.

    M is the mass matrix of the nominal case at the undeformed state (with the
    aerodynamic apparent mass when there is air, which does not depend on the speed);
    K_E, the elastic stiffness, is the part of K that is linear in the stiffnesses:
    K(2Λ) − K(Λ) about q = 0, in vacuo (every other stiffness term cancels).
    """
    equations = build_equations(case)
    zero = np.zeros(equations.size)
    inflow = equations.initial_inflow(theta)
    mass, _ = equations.mass_and_force(zero, None, theta=theta, inflow=inflow)
    bare = case.replace(lock_number=0.0)
    _, _, single = build_equations(bare).linearize(zero, theta, 0.0)
    _, _, double = build_equations(scaled_case(bare, 2.0)).linearize(zero, theta, 0.0)
    elastic = double - single
    values, modes, fractions = eigen_analysis(
        mass, np.zeros_like(mass), elastic, kinetic_energy_metric(equations, theta),
        equations.directions
    )
    return values, modes, fractions, equations.structural_mass


@dataclass(frozen=True)
class Campbell:
    """Tracked roots of a blade against the rotor speed.

    Every frequency and real part is per rev of the case's **nominal** rotor speed Ω₀.

    Attributes
    ----------
    case : Case
        The case analysed (nominal speed; in vacuo unless ``aero``).
    speed : ndarray, shape (k,)
        Rotor speed ratios s = Ω/Ω₀ [-].
    theta : float
        Collective pitch [rad].
    aero : bool
        True when the aerodynamic loads are included.
    eigenvalues : ndarray of complex, shape (k, branches)
        Root on each tracked branch at each speed, NaN where the branch has no root
        [per rev of Ω₀].
    fractions : ndarray, shape (k, branches, 3)
        Kinetic-energy fractions in (lag, flap, torsion) [-].
    confidence : ndarray, shape (k, branches)
        Tracking confidence of the step that reached each root from the nominal speed's
        side (1 at s = 1; the weakest step of the ones carrying the names to a range
        without s = 1; the ``inflow`` branch: the inflow root's label confidence; NaN where
        the branch has no root) [-].
    names : tuple of str
        Branch names, those ``frequencies``/``stability`` give the roots at the nominal
        speed (:func:`hingeless.analyses.naming.label_roots`: the in-vacuo mode each
        continues from, ``"flap 1"``, ``"lag 1"``, ``"torsion 1"``, ...; ``"inflow"``),
        in ascending frequency there; a branch that has no root at s = 1 (a pair split into
        two real roots) is named after its nearest real sibling (``"flap 1 (2nd real)"``).
    rotor_speed : float or None
        Nominal rotor speed Ω₀ of a dimensional case [rad/s]; None otherwise.
    rpm : float or None
        Nominal rotor speed [rev/min]; None when the case is not dimensional.
    modes : ndarray of complex, shape (k, n, branches), or None
        Generalized-coordinate part of each root's eigenvector (NaN where the branch has
        no root), for :func:`hingeless.analyses.mode_shapes.mode_shape` [-].
    """

    case: Case
    speed: np.ndarray
    theta: float
    aero: bool
    eigenvalues: np.ndarray = field(repr=False)
    fractions: np.ndarray = field(repr=False)
    confidence: np.ndarray = field(repr=False)
    names: tuple
    rotor_speed: float | None = None
    rpm: float | None = None
    modes: np.ndarray | None = field(default=None, repr=False)

    @property
    def branches(self) -> int:
        """Number of tracked branches."""
        return self.eigenvalues.shape[1]

    @property
    def frequency(self) -> np.ndarray:
        """Damped frequencies Im s ≥ 0, shape (k, branches) [per rev of Ω₀]."""
        return np.maximum(self.eigenvalues.imag, 0.0)

    @property
    def real(self) -> np.ndarray:
        """Real parts σ, shape (k, branches) [per rev of Ω₀]; positive is unstable."""
        return self.eigenvalues.real

    @property
    def damping_ratio(self) -> np.ndarray:
        """−σ/|s|, shape (k, branches) [-] (0 for a zero root)."""
        modulus = np.abs(self.eigenvalues)
        with np.errstate(invalid="ignore", divide="ignore"):
            out = np.where(modulus > 0, -self.real / modulus, 0.0)
        out[np.isnan(self.real)] = np.nan
        return out

    @property
    def labels(self) -> np.ndarray:
        """Kinetic-energy label of each root, shape (k, branches) (``""`` where none;
        ``"inflow"`` on the inflow branch, as ``stability`` labels that root)."""
        top = np.argmax(np.nan_to_num(self.fractions, nan=-1.0), axis=2)
        names = np.array(DIRECTIONS, dtype=object)[top]
        names[:, [j for j, name in enumerate(self.names) if name == "inflow"]] = "inflow"
        names[np.isnan(self.real)] = ""
        return names.astype(str)

    @property
    def mixed(self) -> np.ndarray:
        """True where no direction holds :data:`MIXED_THRESHOLD` of a root's energy."""
        share = np.max(np.nan_to_num(self.fractions, nan=1.0), axis=2)
        return share < MIXED_THRESHOLD

    @property
    def low_confidence(self) -> np.ndarray:
        """True where the tracking step's confidence is below :data:`LOW_CONFIDENCE`."""
        return np.isfinite(self.confidence) & (self.confidence < LOW_CONFIDENCE)

    @property
    def frequency_hz(self) -> np.ndarray | None:
        """Frequencies in Hz (frequency × Ω₀ / 2π), or None when the case is not dimensional."""
        if self.rotor_speed is None:
            return None
        return self.frequency * self.rotor_speed / (2.0 * math.pi)

    @property
    def speed_rpm(self) -> np.ndarray | None:
        """Rotor speed of each step [rev/min], or None when the case is not dimensional."""
        return None if self.rpm is None else self.speed * self.rpm

    def branch(self, name: str) -> int:
        """Index of the branch called ``name`` (e.g. ``"flap 1"``)."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no branch {name!r}; branches are {', '.join(self.names)}") from None

    def roots(self, step: int) -> list[dict]:
        """Records of the roots at one speed, in branch order (the JSON contract)."""
        hz = self.frequency_hz
        out = []
        for j in range(self.branches):
            value = self.eigenvalues[step, j]
            if np.isnan(value.real):
                continue
            out.append({
                "frequency": float(self.frequency[step, j]),
                "frequency_hz": None if hz is None else float(hz[step, j]),
                "label": self.branch_labels[j],
                "dominant": str(self.labels[step, j]),
                "real": float(value.real),
                "damping_ratio": float(self.damping_ratio[step, j]),
                "name": self.names[j],
                "confidence": float(self.confidence[step, j]),
                "mixed": bool(self.mixed[step, j]),
            })
        return out

    def crossings(self, per_rev: int = PER_REV) -> list[dict]:
        """Speeds where a tracked branch's frequency crosses a per-rev line nP.

        The excitation nP is the line ω = n s (per rev of Ω₀), so a branch crosses it where
        g(s) = ω(s) − n s changes sign; the crossing speed is interpolated linearly in g
        between the two speeds that bracket it (error O(h²) in the step h; exact where
        the branch's frequency is linear in s).

        Parameters
        ----------
        per_rev : int, default :data:`PER_REV`
            Report the lines 1P to ``per_rev``P; >= 1 [-].

        Returns
        -------
        list of dict
            One record per crossing, by branch (in branch order), then n, then speed:
            ``name`` (the branch's), ``dominant`` (the direction with the largest
            kinetic-energy share of the branch's root at the computed speed nearer the
            crossing: a branch keeps its name through a veering, where its character
            changes), ``per_rev`` (n), ``speed`` (s = Ω/Ω₀ at the crossing), ``frequency``
            (n s, per rev of Ω₀), ``rpm`` and ``frequency_hz`` (None unless dimensional),
            ``low_confidence`` (the step that brackets it was tracked with confidence
            below :data:`LOW_CONFIDENCE`). Steps where the branch has no root or a zero
            frequency (a real root) bracket no crossing.
        """
        if (isinstance(per_rev, bool) or not isinstance(per_rev, (int, np.integer))
                or per_rev < 1):
            raise ParameterError(f"per_rev must be an integer >= 1, got {per_rev!r}")
        speed = self.speed
        frequency = np.where(np.isnan(self.real), np.nan, self.frequency)
        low = self.low_confidence
        labels = self.labels
        out = []
        for j in range(self.branches):
            for n in range(1, int(per_rev) + 1):
                g = frequency[:, j] - n * speed
                for k in range(len(speed) - 1):
                    a, b = g[k], g[k + 1]
                    if not (np.isfinite(a) and np.isfinite(b)) or frequency[k, j] <= 0.0 \
                            or frequency[k + 1, j] <= 0.0:
                        continue
                    if a == 0.0:
                        at = speed[k]
                    elif a * b < 0.0:
                        at = speed[k] + a * (speed[k + 1] - speed[k]) / (a - b)
                    elif b == 0.0 and k + 2 == len(speed):
                        at = speed[k + 1]  # on the line at the last speed
                    else:
                        continue
                    near = k if at - speed[k] <= speed[k + 1] - at else k + 1
                    out.append({
                        "name": self.names[j],
                        "dominant": str(labels[near, j]),
                        "per_rev": n,
                        "speed": float(at),
                        "frequency": float(n * at),
                        "rpm": None if self.rpm is None else float(at * self.rpm),
                        "frequency_hz": None if self.rotor_speed is None
                        else float(n * at * self.rotor_speed / (2.0 * math.pi)),
                        "low_confidence": bool(low[k + 1, j]),
                    })
        return out

    def to_dict(self) -> dict:
        """JSON-ready record (the ``campbell --json`` contract)."""
        rpm = self.speed_rpm
        return {
            "speed": [float(s) for s in self.speed],
            "rpm": None if rpm is None else [float(r) for r in rpm],
            "theta": self.theta,
            "aero": self.aero,
            "names": list(self.names),
            "roots": [self.roots(step) for step in range(len(self.speed))],
            "crossings": self.crossings(),
        }

    @property
    def branch_labels(self) -> tuple:
        """Direction of each branch's in-vacuo mode (``"lag"`` for ``"lag 1"``; ``"inflow"``
        for the inflow branch)."""
        return tuple(name.split(" ", 1)[0] for name in self.names)

    CSV_COLUMNS = ("speed", "rpm", "name", "label", "frequency", "frequency_hz", "real",
                   "damping_ratio", "dominant", "mixed", "confidence", "fractions_lag",
                   "fractions_flap", "fractions_torsion")
    """Columns of :meth:`to_csv` (``rpm`` and ``frequency_hz`` only for a dimensional
    case)."""

    def csv_rows(self) -> tuple[list, list]:
        """The table of :meth:`to_csv`: its header and one row per root (by speed, then in
        branch order; a branch without a root at a speed has no row there)."""
        dimensional = self.rotor_speed is not None
        header = [c for c in self.CSV_COLUMNS
                  if dimensional or c not in ("rpm", "frequency_hz")]
        hz, rpm, labels = self.frequency_hz, self.speed_rpm, self.labels
        damping, mixed, kinds = self.damping_ratio, self.mixed, self.branch_labels
        rows = []
        for k, s in enumerate(self.speed):
            for j in range(self.branches):
                value = self.eigenvalues[k, j]
                if np.isnan(value.real):
                    continue
                record = {
                    "speed": float(s), "rpm": None if rpm is None else float(rpm[k]),
                    "name": self.names[j], "label": kinds[j],
                    "frequency": float(self.frequency[k, j]),
                    "frequency_hz": None if hz is None else float(hz[k, j]),
                    "real": float(value.real), "damping_ratio": float(damping[k, j]),
                    "dominant": str(labels[k, j]), "mixed": bool(mixed[k, j]),
                    "confidence": float(self.confidence[k, j]),
                }
                for d, direction in enumerate(DIRECTIONS):
                    record[f"fractions_{direction}"] = float(self.fractions[k, j, d])
                rows.append([record[c] for c in header])
        return header, rows

    def to_csv(self, path) -> None:
        """Write the roots as CSV: one row per root (speed, branch), columns
        :data:`CSV_COLUMNS` — ``frequency`` and ``real`` per rev of the nominal speed,
        ``frequency_hz`` [Hz] and ``rpm`` [rev/min] for a dimensional case, ``name`` the
        branch, ``label`` the direction of its in-vacuo mode, ``dominant`` the direction
        with the root's largest kinetic-energy share, ``fractions_*`` the shares [-]."""
        import csv

        header, rows = self.csv_rows()
        with open(path, "w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(header)
            for row in rows:
                writer.writerow([f"{v:.12g}" if isinstance(v, float) else
                                 str(v).lower() if isinstance(v, bool) else v for v in row])

    def to_dataset(self):
        """The result as an :class:`xarray.Dataset` (dimensions ``speed``, ``mode``,
        ``direction``)."""
        import xarray as xr

        dims = ("speed", "mode")
        data = {
            "frequency": (dims, np.where(np.isnan(self.real), np.nan, self.frequency), {
                "units": "per rev of the nominal speed", "long_name": "damped frequency"}),
            "real": (dims, self.real, {
                "units": "per rev of the nominal speed",
                "long_name": "real part of the root (> 0 unstable)"}),
            "damping_ratio": (dims, self.damping_ratio, {
                "units": "1", "long_name": "damping ratio -Re s / |s|"}),
            "dominant": (dims, self.labels, {
                "long_name": "direction holding the largest share of the kinetic energy"}),
            "mixed": (dims, self.mixed, {
                "long_name": f"no direction holds {MIXED_THRESHOLD:.0%} of the energy"}),
            "fractions": (dims + ("direction",), self.fractions, {
                "units": "1", "long_name": "kinetic-energy fraction in each direction"}),
            "confidence": (dims, self.confidence, {
                "units": "1", "long_name": "tracking confidence of the step that reached "
                "this root"}),
            "low_confidence": (dims, self.low_confidence, {
                "long_name": f"tracking confidence below {LOW_CONFIDENCE:g}"}),
        }
        if self.rotor_speed is not None:
            data["frequency_hz"] = (dims, self.frequency_hz, {"units": "Hz",
                                                               "long_name": "frequency"})
        coords = {
            "speed": ("speed", self.speed, {
                "units": "1", "long_name": "rotor speed / nominal rotor speed"}),
            "mode": ("mode", np.arange(self.branches), {"long_name": "tracked branch"}),
            "name": ("mode", np.array(self.names, dtype=str), {
                "long_name": "branch name: the in-vacuo mode its root at the nominal speed "
                "continues from, as frequencies and stability name it"}),
            "direction": ("direction", np.array(DIRECTIONS)),
        }
        if self.rpm is not None:
            coords["rpm"] = ("speed", self.speed_rpm, {"units": "rev/min"})
        attrs = {"case": self.case.name, "case_toml": self.case.to_toml(),
                 "theta": self.theta, "aero": int(self.aero),
                 "low_confidence_threshold": LOW_CONFIDENCE}
        rotor = _rotor(self.case)
        if rotor is not None:  # the reference scales, as in a sweep's Dataset
            attrs.update(reference_attrs(rotor))
        sections = section_summary(self.case.blade, _rotor(self.case))
        if sections is not None:  # the section table's description, as in every output
            attrs["sections"] = json.dumps(sections, sort_keys=True)
        return xr.Dataset(data, coords=coords, attrs=attrs)


def _speeds(speeds) -> np.ndarray:
    allowed = (f"a number or a sequence of rotor speed ratios Ω/Ω₀ (finite numbers from 0 to "
               f"{MAX_SPEED:g}, strictly increasing)")
    text = repr(speeds)
    text = text if len(text) <= 60 else text[:57] + "..."
    if isinstance(speeds, (str, bytes, bool, dict)):
        raise ParameterError(f"speeds must be {allowed}, got {text}")
    try:
        values = np.atleast_1d(np.asarray(speeds, dtype=float))
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(f"speeds must be {allowed}, got {text}") from None
    if values.ndim != 1 or values.size == 0:
        raise ParameterError(f"speeds must be {allowed}, got {text}")
    if not np.all(np.isfinite(values)) or values.min() < 0 or values.max() > MAX_SPEED:
        raise ParameterError(
            f"speeds must be {allowed}, got " + ", ".join(f"{v:g}" for v in values[:8]))
    if values.size > 1 and not np.all(np.diff(values) > 0):
        raise ParameterError(f"speeds must be {allowed}, got "
                             + ", ".join(f"{v:g}" for v in values[:8]))
    return values


BRIDGE_STEP = 0.05
"""Largest speed step [-] of the extra speeds, not shown, that carry the names from the
nominal speed s = 1 to a speed range that does not contain it (the default axis' step)."""


def _computed_speeds(speeds: np.ndarray):
    """The speeds solved: the requested ones, the nominal speed 1 (where the branches are
    named) and, when the range does not contain 1, a bridge of steps of at most
    :data:`BRIDGE_STEP` from 1 to the range's nearer end. A requested speed within
    rounding of 1 (``linspace(0, 1.2, 25)`` gives 0.9999999999999999) is the nominal one.
    Returns the speeds (ascending), a mask of the requested ones among them and the index
    of the nominal speed."""
    near = np.flatnonzero(np.abs(speeds - 1.0) <= 1e-12)
    extra = [] if near.size else [1.0]
    low, high = float(speeds.min()), float(speeds.max())
    nearer = high if high < 1.0 else low if low > 1.0 else None
    if nearer is not None:
        count = int(math.ceil(abs(nearer - 1.0) / BRIDGE_STEP - 1e-9))
        extra += [float(v) for v in np.linspace(1.0, nearer, count + 1)[1:-1]]
    computed = np.union1d(speeds, np.asarray(extra, dtype=float))
    nominal = int(np.argmin(np.abs(computed - 1.0)))
    return computed, np.isin(computed, speeds), nominal


def _born_name(values, index, fractions, named_index, names) -> str:
    """Name of a branch that starts away from the nominal speed (a pair split into two
    real roots on the way, as :func:`hingeless.analyses.naming.vacuum_names` names one):
    after the nearest real root of a named branch (``"flap 1 (2nd real)"``), else by its
    own largest kinetic-energy share (``"flap (new root)"``)."""
    mine = values[index]
    scale = max(abs(mine), 1.0)
    best, sibling = math.inf, None
    if abs(mine.imag) <= 1e-9 * scale:
        for j, name in zip(named_index, names):
            if j < 0 or abs(values[j].imag) > 1e-9 * max(abs(values[j]), 1.0):
                continue
            if abs(values[j] - mine) < best:
                best, sibling = abs(values[j] - mine), name
    if sibling is not None:
        return f"{sibling} (2nd real)"
    return f"{DIRECTIONS[int(np.argmax(fractions[index]))]} (new root)"


def _name_branches(computed, nominal, values, vectors, fractions, inflow_confidence,
                   reference, weights):
    """Branches over the computed speeds, named at the nominal speed and tracked from it.

    The roots at s = 1 (``reference``, the :class:`Stability` named by
    :func:`hingeless.analyses.naming.label_roots`, as ``frequencies``/``stability``
    name them) start the branches, in ascending frequency; the structural roots are
    tracked from s = 1 up to the top speed and down to the lowest one. The dynamic inflow
    root (the last of each analysis at s > 0) is the ``inflow`` branch.

    Returns
    -------
    index : ndarray of int, shape (speeds, branches)
        Root of each branch at each computed speed, −1 where it has none.
    confidence : ndarray, shape (speeds, branches)
        Confidence of the tracking step that reached the root from the nominal speed's
        side (1 at s = 1; the inflow branch: the inflow root's label confidence).
    names : list of str
    """
    steps = len(computed)
    has_inflow = [inflow_confidence[k] is not None for k in range(steps)]
    structural = [len(values[k]) - (1 if has_inflow[k] else 0) for k in range(steps)]
    ref_values = values[nominal]
    ref_names = [root.name for root in reference.roots]
    order = np.lexsort((ref_values.real, ref_values.imag))  # ascending frequency
    inflow_at = len(ref_values) - 1 if has_inflow[nominal] else None
    tracked_order = np.array([j for j in order if j != inflow_at], dtype=int)
    halves = []
    for path in (np.arange(nominal, steps), np.arange(nominal, -1, -1)):
        tracked = track_branches(
            [values[k][:structural[k]] for k in path],
            [vectors[k][:, :structural[k]] for k in path], computed[path],
            weights=weights, first_order=tracked_order)
        halves.append((path, tracked))
    count = len(tracked_order)
    columns = [("reference", int(j)) for j in order]  # branch order: by frequency at s = 1
    for half, (path, tracked) in enumerate(halves):
        columns += [("born", half, b) for b in range(count, tracked.branches)]
    index = np.full((steps, len(columns)), -1, dtype=int)
    confidence = np.full((steps, len(columns)), np.nan)
    names: list = []
    position = {int(j): b for b, j in enumerate(tracked_order)}
    for c, column in enumerate(columns):
        if column[0] == "reference" and column[1] == inflow_at:
            for k in range(steps):
                if has_inflow[k]:
                    index[k, c] = len(values[k]) - 1
                    confidence[k, c] = inflow_confidence[k]
            names.append("inflow")
            continue
        if column[0] == "reference":
            branch = position[column[1]]
            for path, tracked in halves:
                index[path, c] = tracked.index[:, branch]
                confidence[path, c] = tracked.confidence[:, branch]
            names.append(ref_names[column[1]])
            continue
        _, half, branch = column
        path, tracked = halves[half]
        index[path, c] = tracked.index[:, branch]
        confidence[path, c] = tracked.confidence[:, branch]
        born = int(path[np.flatnonzero(tracked.index[:, branch] >= 0)[0]])
        named = [c2 for c2 in range(len(columns)) if columns[c2][0] == "reference"]
        names.append(_born_name(values[born], index[born, c], fractions[born],
                                [index[born, c2] for c2 in named],
                                [names[c2] for c2 in named]))
    confidence[index < 0] = np.nan
    return index, confidence, names


def _unique(names, index) -> tuple:
    """Branches with the same name (a root born both above and below s = 1) merged when
    they never have a root at the same speed, else numbered; returns the groups of
    columns and their names."""
    groups: list = []
    for c, name in enumerate(names):
        for group in groups:
            if group[0] == name and not np.any((index[:, group[1]] >= 0).any(axis=1)
                                               & (index[:, c] >= 0)):
                group[1].append(c)
                break
        else:
            groups.append([name, [c]])
    seen: dict = {}
    out = []
    for name, columns in groups:
        seen[name] = seen.get(name, 0) + 1
        out.append((name if seen[name] == 1 else f"{name} ({seen[name]})", columns))
    return out


def campbell(case: Case | str | None = None, speeds=None, *, theta: float | None = None,
             aero: bool | None = None, **settings) -> Campbell:
    """Frequencies and damping of a case against the rotor speed (a Campbell diagram).

    Parameters
    ----------
    case : Case or str, optional
        A case or a built-in name or a case file (default ``"seed-eq15"``).
    speeds : array_like, optional
        Strictly increasing rotor speed ratios s = Ω/Ω₀ ≥ 0 [-]; default 25 values
        from 0 to 1.2.
    theta : float, optional
        Collective pitch [rad]. Giving it turns the aerodynamics on (unless ``aero`` is
        False), at that pitch.
    aero : bool, optional
        Include the aerodynamic loads (the case's Lock number and aero model). Default:
        True when ``theta`` is given, else False (in vacuo).
    **settings
        Blade or Options fields applied to the case first.

    Returns
    -------
    Campbell
        Roots per rev of the nominal speed, named at s = 1 and tracked from there (s = 1
        is solved even when ``speeds`` does not contain it, with steps of at most
        :data:`BRIDGE_STEP` to the nearer end of ``speeds``; only ``speeds`` are in the
        result).

    Raises
    ------
    hingeless.errors.ParameterError
        If ``theta`` is not a finite number, ``aero`` not a bool or None, ``speeds`` not
        finite increasing ratios from 0 to :data:`MAX_SPEED`, a setting is invalid, or
        ``lock_number`` is given for a diagram in vacuo; the message names the argument.
    """
    if aero is None:
        aero = theta is not None
    if not isinstance(aero, (bool, np.bool_)):
        raise ParameterError(f"aero must be True, False or None, got {aero!r}")
    theta = 0.0 if theta is None else check_theta(theta, "theta")
    if not aero and settings.get("lock_number", 0.0) != 0.0:
        raise ParameterError(
            f"lock_number={settings['lock_number']!r} has no effect in vacuo: the Campbell "
            "diagram has the aerodynamic loads only with theta or aero=True")
    case = resolve_case(case, vacuum=not aero, **settings)
    speeds = _speeds(np.linspace(*DEFAULT_SPEEDS) if speeds is None else speeds)
    case = _frozen_rigid(case)
    computed, shown, nominal = _computed_speeds(speeds)
    values, vectors, fractions, inflow_confidence = [], [], [], []
    weights = build_equations(case).structural_mass
    reference = None
    for k, s in enumerate(computed):
        if s == 0.0:
            v, m, f, weights = _nonrotating(case, theta)
            inflow_confidence.append(None)
        else:
            equations = build_equations(at_speed(case, s))
            result = analyze(equations, equilibria(equations, [theta])[0])
            if k == nominal:  # named as frequencies/stability name them
                result = reference = label_roots(equations, result)
            v, m, f = result.eigenvalues * s, result.modes, result.fractions
            inflow_confidence.append(
                inflow_label_confidence(result.state_matrix()) if has_inflow_root(equations)
                else None)
        values.append(v)
        vectors.append(m)
        fractions.append(f)
    index, tracked_confidence, raw_names = _name_branches(
        computed, nominal, values, vectors, fractions, inflow_confidence, reference, weights)
    groups = _unique(raw_names, index)
    rows = np.flatnonzero(shown)
    eigenvalues = np.full((len(rows), len(groups)), np.nan + 1j * np.nan)
    fraction = np.full((len(rows), len(groups), 3), np.nan)
    confidence = np.full((len(rows), len(groups)), np.nan)
    modes = np.full((len(rows), len(weights), len(groups)), np.nan + 1j * np.nan)
    walks = (range(nominal, len(computed)), range(nominal, -1, -1))
    for b, (name, columns) in enumerate(groups):
        for c in columns:
            for walk in walks:  # from s = 1 outward: the weakest step since a shown speed
                carried = 1.0
                for k in walk:
                    j = index[k, c]
                    if j < 0:
                        continue
                    step = tracked_confidence[k, c]
                    carried = step if name == "inflow" else min(carried, step)
                    if shown[k]:
                        row = int(np.searchsorted(rows, k))
                        eigenvalues[row, b] = values[k][j]
                        fraction[row, b] = fractions[k][j]
                        confidence[row, b] = carried
                        modes[row, :, b] = vectors[k][:, j]
                        carried = 1.0
    # a branch with no root at any speed shown (only at the nominal speed or the bridge)
    keep = ~np.all(np.isnan(eigenvalues.real), axis=0)
    names = tuple(name for (name, _), k in zip(groups, keep) if k)
    eigenvalues, fraction, confidence = eigenvalues[:, keep], fraction[:, keep], \
        confidence[:, keep]
    modes = modes[:, :, keep]
    speeds = computed[shown]
    rotor = _rotor(case)
    rotor_speed = None if rotor is None else float(rotor.rotor_speed)
    rpm = None if rotor is None else float(rotor.rpm)
    return Campbell(
        case=case, speed=speeds, theta=theta, aero=bool(aero), eigenvalues=eigenvalues,
        fractions=fraction, confidence=confidence, names=names,
        rotor_speed=rotor_speed, rpm=rpm, modes=modes,
    )
