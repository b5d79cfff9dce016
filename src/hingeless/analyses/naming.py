"""The names of the roots: the in-vacuo mode each root continues from.

:func:`label_roots` (used by every output: :mod:`hingeless.analyses.analysis`, the command
line, the critical pitch, sweeps, the report) names each root by the in-vacuo mode it
continues from (``"torsion 1"``), keeping the largest-share direction as ``dominant`` and the
shares as ``fractions``. The roots at θ = 0 are named from vacuum by a continuation in the
Lock number (:func:`vacuum_names`: new equations at each Lock-number step), then carried
along θ by the mode tracker (:func:`carry_names`). Both continuations are request
generators (:mod:`hingeless.analyses.requests`), so the names of many points are found in
lockstep with the same code (:class:`hingeless.analyses.lockstep.LockstepEngine`).
"""

from __future__ import annotations

import weakref
from dataclasses import replace

import numpy as np

from ..model.equations import DIRECTIONS, BladeEquations
from .equilibrium import Equilibrium, continuation_path
from .linear import (LinearAnalysis, Root, Stability, _structural, _with_inflow, has_inflow_root,
                     stability_record)
from .path import continuation_steps
from .requests import BranchTracking, ContinuationStep, FullAnalysis, LockNumberStep, solve
from .tracking import pair_roots

__all__ = ["LOCK_STEP", "vacuum_names", "carry_names", "names_by_branch", "label_roots",
           "label_roots_steps"]


LOCK_STEP = 1.0
"""Largest Lock-number step of the continuation from vacuum that names the roots [-]."""


def _lock_path(lock_number: float) -> np.ndarray:
    """Lock numbers from 0 to ``lock_number`` in equal steps of at most :data:`LOCK_STEP`
    (at least four)."""
    count = max(4, int(np.ceil(lock_number / LOCK_STEP - 1e-9)))
    return np.linspace(0.0, lock_number, count + 1)


def vacuum_names(equations: BladeEquations, equilibrium: Equilibrium, eigenvalues, modes,
                 fractions):
    """Name each root by the in-vacuo mode it continues from.

    The roots at the equilibrium are continued from the blade in vacuo at the same θ,
    raising the Lock number from 0 to the blade's in steps of at most :data:`LOCK_STEP`
    (equilibrium re-solved at each step from the last), and followed with the
    mode tracker (:func:`hingeless.analyses.tracking.track_branches`: mass-weighted MAC with
    optimal assignment and linearly predicted eigenvalues). The in-vacuo modes are named
    by their dominant direction, numbered in ascending frequency in each direction
    (``flap 1``, ``lag 1``, ``flap 2``, ``torsion 1``, ...). A root that continues no
    in-vacuo mode (the second real root of a pair that damping split in two) is named
    after the mode of its sibling, e.g. ``"flap 1 (2nd real)"``.

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium
        The equilibrium the roots belong to.
    eigenvalues, modes, fractions : ndarray
        As :func:`eigen_analysis` at that equilibrium.

    Returns
    -------
    names : list of str
    labels : list of str
        Direction of each root's in-vacuo mode.
    vacuum_frequencies : list of float
        Its frequency in vacuo [per rev] (NaN for a root without one).
    """
    return solve(_vacuum_names_steps(equations, equilibrium, eigenvalues, modes, fractions))


def _vacuum_names_steps(equations, equilibrium, eigenvalues, modes, fractions):
    """:func:`vacuum_names` as a generator of analysis requests
    (:mod:`hingeless.analyses.requests`)."""
    eigenvalues = np.asarray(eigenvalues)
    if has_inflow_root(equations):  # the inflow root (last) is named "inflow"
        names, labels, frequencies = yield from _structural_names_steps(
            equations, equilibrium, eigenvalues[:-1], np.asarray(modes)[:, :-1],
            np.asarray(fractions)[:-1], strip=True)
        return names + ["inflow"], labels + ["inflow"], frequencies + [float("nan")]
    return (yield from _structural_names_steps(equations, equilibrium, eigenvalues, modes,
                                               fractions))


def _vacuum_names(equations, equilibrium, eigenvalues, modes, fractions, strip=False):
    """:func:`vacuum_names` of the structural roots (``strip``: drop each Lock step's
    inflow root, the last)."""
    return solve(_structural_names_steps(equations, equilibrium, eigenvalues, modes,
                                         fractions, strip))


def _structural_names_steps(equations, equilibrium, eigenvalues, modes, fractions,
                            strip=False):
    """:func:`_vacuum_names` as a generator of analysis requests."""
    gamma = float(equations.blade.lock_number)
    steps = [(equations, equilibrium, eigenvalues, modes, fractions)]
    if gamma > 0.0:
        guess, jacobian = equilibrium, None
        for value in _lock_path(gamma)[-2::-1]:
            # The blade's equations at this Lock number, without rebuilding what γ does not
            # enter (BladeEquations.with_lock_number: the same constants).
            eqs = equations.with_lock_number(float(value))
            answer = yield LockNumberStep(eqs, equilibrium.theta, guess, jacobian)
            state, values, vectors, shares, jacobian = (
                answer.equilibrium, answer.eigenvalues, answer.modes, answer.fractions,
                answer.static_jacobian)
            if strip:
                values, vectors, shares = values[:-1], vectors[:, :-1], shares[:-1]
            steps.append((eqs, state, values, vectors, shares))
            guess = state
        steps.reverse()  # from vacuum up to the blade's Lock number
    gammas = tuple(float(st[0].blade.lock_number) for st in steps)
    tracked = yield BranchTracking(equations, tuple(st[2] for st in steps),
                                   tuple(st[3] for st in steps), gammas)
    vacuum_values, vacuum_fractions = steps[0][2], steps[0][4]
    index0 = tracked.index[0].tolist()
    # Each vacuum root's largest share (argmax per row: the first of equal shares) and
    # frequency |ω| [per rev], for all roots at once.
    vacuum_tops = np.argmax(vacuum_fractions, axis=1).tolist() if len(index0) else []
    vacuum_omegas = np.abs(np.asarray(vacuum_values).imag).tolist()
    count = {d: 0 for d in DIRECTIONS}
    branch_names, branch_labels, branch_freq = [], [], []
    for b in range(tracked.branches):  # branches 0.. are the vacuum roots, by frequency
        if b < len(index0) and index0[b] >= 0:
            direction = DIRECTIONS[vacuum_tops[index0[b]]]
            count[direction] += 1
            branch_names.append(f"{direction} {count[direction]}")
            branch_labels.append(direction)
            branch_freq.append(vacuum_omegas[index0[b]])
        else:
            branch_names.append(None)
            branch_labels.append(None)
            branch_freq.append(float("nan"))
    # Branches born on the way (a pair split into two real roots): named after the branch
    # whose root at the birth step is the nearest real one.
    for b in range(tracked.branches):
        if branch_names[b] is not None:
            continue
        born = int(np.flatnonzero(tracked.index[:, b] >= 0)[0])
        values = steps[born][2]
        mine = values[tracked.index[born, b]]
        best, sibling = np.inf, None
        for other in range(tracked.branches):
            j = tracked.index[born, other]
            if other == b or j < 0 or branch_names[other] is None:
                continue
            distance = abs(values[j] - mine)
            if distance < best:
                best, sibling = distance, other
        if sibling is None:
            direction = DIRECTIONS[int(np.argmax(steps[born][4][tracked.index[born, b]]))]
            branch_names[b], branch_labels[b] = f"{direction} (new root)", direction
        else:
            branch_names[b] = f"{branch_names[sibling]} (2nd real)"
            branch_labels[b] = branch_labels[sibling]
            branch_freq[b] = branch_freq[sibling]
    last = tracked.index[-1]
    names = [None] * len(eigenvalues)
    labels = [None] * len(eigenvalues)
    frequencies = [float("nan")] * len(eigenvalues)
    for b, j in enumerate(last):
        if j >= 0:
            names[j], labels[j], frequencies[j] = branch_names[b], branch_labels[b], \
                branch_freq[b]
    fractions = np.asarray(fractions)
    for j in range(len(eigenvalues)):  # never happens with a complete tracking
        if names[j] is None:
            labels[j] = DIRECTIONS[int(np.argmax(fractions[j]))]
            names[j] = f"{labels[j]} (new root)"
    return names, labels, frequencies


def _renamed(root: Root, label, name, dominant, vacuum_frequency) -> Root:
    """The root with its name, label, dominant direction and vacuum frequency [per rev]."""
    return replace(root, label=label, name=name, dominant=dominant,
                   vacuum_frequency=vacuum_frequency)


def _label_direct_structural_steps(equations, stability):
    """:func:`_label_direct` of an analysis whose inflow root is stripped already (a
    generator of analysis requests)."""
    names, labels, frequencies = yield from _structural_names_steps(
        equations, stability.equilibrium, stability.eigenvalues, stability.modes,
        stability.fractions, strip=has_inflow_root(equations))
    roots = tuple(
        replace(root, label=label, name=name, dominant=root.label,
                vacuum_frequency=None if not np.isfinite(freq) else freq)
        for root, name, label, freq in zip(stability.roots, names, labels, frequencies))
    return replace(stability, roots=roots)


def _label_direct_steps(equations: BladeEquations, stability: Stability):
    """The analysis with its roots named by :func:`vacuum_names` at its own θ (a
    generator of analysis requests)."""
    names, labels, frequencies = yield from _vacuum_names_steps(
        equations, stability.equilibrium, stability.eigenvalues, stability.modes,
        stability.fractions)
    roots = tuple(
        _renamed(root, label, name, root.dominant if root.label == "inflow" else root.label,
                 None if not np.isfinite(freq) else freq)
        for root, name, label, freq in zip(stability.roots, names, labels, frequencies))
    return replace(stability, roots=roots)


_ZERO_NAMES = weakref.WeakKeyDictionary()
"""The named analysis at θ = 0 of each equations object (dropped with the object)."""


def _named_at_zero_steps(equations: BladeEquations, solved: Stability | None = None):
    """The analysis at θ = 0 (from the undeformed blade), its roots named from vacuum;
    cached per equations object (a generator of analysis requests). ``solved``: that
    equilibrium solved already (:func:`label_roots_steps`' ``zero``): its full analysis
    as it is, or made there (a :class:`~hingeless.analyses.requests.FullAnalysis`
    request) when it is light, instead of the continuation step that solves it again."""
    hit = _ZERO_NAMES.get(equations)
    if hit is not None:
        return hit
    if solved is None:
        zero = yield ContinuationStep(equations, 0.0, ())
    elif solved.light:
        zero = yield FullAnalysis(equations, solved.equilibrium)
    else:
        zero = solved
    named = yield from _label_direct_steps(equations, zero)
    _ZERO_NAMES[equations] = named
    return named


def _transfer(named: Stability, target: Stability) -> Stability:
    """``target`` with the names of ``named``'s roots (the same roots, to rounding: paired
    by optimal assignment on the eigenvalues)."""
    if target.inflow is not None and target.roots and target.roots[-1].label == "inflow":
        source = _structural(named) if named.inflow is not None else named
        return _with_inflow(_transfer(source, _structural(target)), target)

    a = np.array([complex(r.real, r.imag) for r in named.roots])
    b = np.array([complex(r.real, r.imag) for r in target.roots])
    rows, cols, _ = pair_roots(a, b)
    roots = list(target.roots)
    for i, j in zip(rows, cols):
        source = named.roots[i]
        roots[j] = replace(target.roots[j], label=source.label, name=source.name,
                           dominant=target.roots[j].dominant or target.roots[j].label,
                           vacuum_frequency=source.vacuum_frequency)
    for j, root in enumerate(roots):
        if root.name is None:  # a root without a partner: named where it is
            roots[j] = _label_direct_root(root)
    return replace(target, roots=tuple(roots))


def _recorded(equations: BladeEquations, stability: Stability) -> Stability:
    """A continuation step answered without root records
    (:class:`~hingeless.analyses.requests.TrackingStep`) with them: the records
    :func:`~hingeless.analyses.linear.stability_record` makes of its fields (the same as
    those of the step made with them)."""
    return stability_record(equations, stability.equilibrium, LinearAnalysis(
        stability.mass, stability.damping, stability.stiffness, stability.eigenvalues,
        stability.modes, stability.fractions, stability.static_jacobian, stability.tangent,
        stability.inflow))


def _label_direct_root(root):
    return replace(root, name=f"{root.label} (new root)", dominant=root.label)


def carry_names(equations: BladeEquations, steps) -> list:
    """Name the roots of a continuation that starts at θ = 0 (``steps``: Stability along
    the path, ascending from θ = 0): named from vacuum at θ = 0, then carried step by step
    with the mode tracker (:func:`hingeless.analyses.tracking.track_branches`). A step where a root
    continues no named branch (a pair split into two real roots) is named from vacuum at
    its own θ."""
    return solve(_carry_names_steps(equations, steps))


def _named_first(named: Stability, first: Stability) -> Stability:
    """A continuation's first step ``first`` (at θ = 0) with the names of ``named`` (the
    named analysis at θ = 0): ``named`` itself where the path starts from it (the naming's
    own path, :func:`label_roots_steps`), else :func:`_transfer`."""
    return named if first is named else _transfer(named, first)


def _carry_names_steps(equations: BladeEquations, steps, last_only: bool = False):
    """:func:`carry_names` as a generator of analysis requests (``last_only``: only the
    last step named, returned alone in the list: what :func:`label_roots` needs; its names
    are the same, since each step's come from the first step's and the tracking)."""
    if has_inflow_root(equations):
        originals = list(steps)
        first = _named_first((yield from _named_at_zero_steps(equations)), steps[0])
        named = yield from _carry_structural_steps(equations, _structural(first),
                                                   [_structural(st) for st in steps],
                                                   last_only)
        originals = originals[-len(named):]
        return [_with_inflow(st, original) for st, original in zip(named, originals)]
    first = _named_first((yield from _named_at_zero_steps(equations)), steps[0])
    return (yield from _carry_structural_steps(equations, first, steps, last_only))


def _carry_structural_steps(equations, first, steps, last_only: bool = False):
    """:func:`carry_names` from the named first step ``first`` (a generator of analysis
    requests; ``last_only`` as :func:`_carry_names_steps`)."""
    count = len(first.roots)
    tracked = yield BranchTracking(equations, tuple(st.eigenvalues for st in steps),
                                   tuple(st.modes for st in steps),
                                   tuple(st.theta for st in steps), np.arange(count))
    out = [first]
    for k in range(max(1, len(steps) - 1) if last_only else 1, len(steps)):
        carried = names_by_branch(first, steps[k], tracked.index[k])
        if carried is None:
            carried = yield from _label_direct_structural_steps(equations, steps[k])
        out.append(carried)
    return out[-1:] if last_only else out


def names_by_branch(named: Stability, target: Stability, row) -> Stability | None:
    """``target`` with the names of ``named``'s roots carried by the mode tracker: root
    ``row[b]`` of ``target`` continues branch b, ``named``'s root b (``row`` a row of
    :attr:`~hingeless.analyses.tracking.TrackedBranches.index`, −1 where a branch is absent,
    ``named``'s roots the first branches); the one rule of the θ continuation
    (:func:`carry_names`) and the rotor speed's (:mod:`hingeless.analyses.elastic_hub`).
    Its ``label`` and ``name`` are the branch's, ``dominant`` its own direction,
    ``vacuum_frequency`` the branch's. None where the counts differ, a root of ``named``
    continues to no root, or a branch starts at ``target``: those are named where they are.
    """
    count = len(named.roots)
    row = np.asarray(row)
    if len(target.roots) != count or np.any(row[:count] < 0) or np.any(row[count:] >= 0):
        return None
    roots = list(target.roots)
    for branch, j in enumerate(row[:count].tolist()):
        source, root = named.roots[branch], target.roots[j]
        roots[j] = _renamed(root, source.label, source.name, root.label,
                            source.vacuum_frequency)
    return replace(target, roots=tuple(roots))


def label_roots(equations: BladeEquations, stability: Stability) -> Stability:
    """The analysis with every root named by the in-vacuo mode it continues from.

    One naming for every output: the roots at θ = 0 are named by :func:`vacuum_names`
    (followed from Lock number 0 to the blade's), then followed along the continuation in
    θ from 0 to the analysis' θ (:func:`hingeless.analyses.equilibrium.continuation_path`, steps of
    at most 0.05 rad) with the mode tracker (:func:`carry_names`), as a sweep's branches
    are. ``label`` becomes the direction of that in-vacuo mode, ``name`` the mode (e.g.
    ``"torsion 1"``), ``vacuum_frequency`` its in-vacuo frequency at θ = 0; ``dominant``
    keeps the direction with the largest kinetic-energy share, ``fractions`` the shares.
    """
    return solve(label_roots_steps(equations, stability))


def label_roots_steps(equations: BladeEquations, stability: Stability, *,
                      on_path: bool = False, anchors=(), zero: Stability | None = None):
    """:func:`label_roots` as a generator of analysis requests
    (:mod:`hingeless.analyses.requests`),
    so that the names of many points can be found in lockstep.

    Three shortcuts for an analysis whose equilibrium was continued along θ from the
    undeformed blade (a θ_crit search's results,
    :func:`hingeless.analyses.critical.critical_result_steps`); the path, its steps and the
    tracking stay :func:`label_roots`'s, the steps' equilibria the same points to Newton's
    convergence.

    Parameters
    ----------
    on_path : bool
        ``stability``'s equilibrium is the one the continuation from θ = 0 reaches at its
        θ: it is the path's last step itself, instead of a step solved again at its θ.
    anchors : sequence of Stability
        Solved points of that continuation (light analyses will do), ascending in θ: each
        step of the path between two of them starts from them
        (:func:`hingeless.analyses.path.continuation_steps`).
    zero : Stability, optional
        The equilibrium at θ = 0 solved from the undeformed blade already (a θ_crit scan's
        first point: the same Newton as the naming's first step), light or full: the
        naming's analysis at θ = 0 is made at it (a full one as it is) instead of solving
        it again. On the one-point path the two equilibria are the same bit for bit; in a
        lockstep batch of other points Newton's last bits may differ (docs/speed-history.md,
        "Target 2").
    """
    if stability.roots and stability.roots[0].name is not None:
        return stability
    path = continuation_path([stability.theta])[0]
    zero = yield from _named_at_zero_steps(equations, zero)
    end = on_path and len(path) > 1 and float(path[-1]) == float(stability.theta)
    # The steps between θ = 0 and the last one are only tracked (eigenvalues and modes):
    # their analyses come without root records; the last one's are made (or it is
    # ``stability`` itself), the same as a recorded step's.
    along = yield from continuation_steps(
        equations, [float(t) for t in path[1:len(path) - end]], [zero], anchors=anchors,
        records=False)
    if not along.success:
        raise along.failure
    steps = [zero] + along.records + ([stability] if end else [])
    if not end and len(steps) > 1:
        steps[-1] = _recorded(equations, steps[-1])
    named = (yield from _carry_names_steps(equations, steps, last_only=True))[-1]
    return named if end else _transfer(named, stability)  # at the end: stability named

