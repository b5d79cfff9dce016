"""The eigen-analysis of P stacked points at once: one :func:`numpy.linalg.eig` (or
:func:`numpy.linalg.eigvals`) on the stack of their state matrices
(:func:`hingeless.analyses.state_space.state_matrix` with a batch axis), the roots kept and
ordered, and the kinetic-energy fractions vectorized, each point's as
:func:`hingeless.analyses.linear.eigen_analysis` and
:func:`hingeless.analyses.linear.light_analysis` make them for one (the lockstep's,
:mod:`hingeless.analyses.lockstep`).
"""

from __future__ import annotations

import numpy as np

from .linear import eigen_parts, energy_fractions, equal_root_order, kept_roots, root_order
from .state_space import state_matrix

__all__ = ["stacked_eigen_analysis", "stacked_eigenvalues", "uncoupled_lag", "block_eig",
           "block_eigvals"]


def uncoupled_lag(matrices, directions):
    """The states (q, q̇) of the lag coordinates and of the others, where the state matrices
    ``matrices`` (P, 2n, 2n) couple none of the one to the other at any of the P points
    (their blocks exactly zero both ways: e.g. the untwisted blade without precone at
    θ = 0, whose equilibrium deflects only in lag, where M, C and K have no lag–flap or
    lag–torsion terms; a flapwise offset of the centre of mass couples them there); None
    where some point couples them, or where there are no lag coordinates or only lag
    ones."""
    n = len(directions)
    lag = np.asarray(directions) == "lag"
    if not lag.any() or lag.all() or matrices.shape[-1] != 2 * n:
        return None
    mine = np.flatnonzero(np.concatenate([lag, lag]))
    others = np.flatnonzero(~np.concatenate([lag, lag]))
    if matrices[:, mine[:, None], others].any() or matrices[:, others[:, None], mine].any():
        return None
    return mine, others


def block_eig(matrices, blocks):
    """:func:`numpy.linalg.eig` of a stack of state matrices (P, m, m) that no two of the
    state groups ``blocks`` (index arrays that partition the m states) couple: each group's
    block on its own (about half the time of the whole at N = 6 with the lag block of 12
    states and the flap–torsion block of 24). The eigenvalues are the whole matrix's to
    rounding (each block's eig is its own factorization), group by group; each eigenvector
    is its block's, zero outside its group (the whole matrix's eigenvector there is zero to
    rounding), of unit norm, as ``eig`` scales them."""
    P, m, _ = matrices.shape
    values = np.empty((P, m), dtype=complex)
    vectors = np.zeros((P, m, m), dtype=complex)
    start = 0
    for group in blocks:
        part, shapes = np.linalg.eig(matrices[:, group[:, None], group])
        columns = np.arange(start, start + len(group))
        values[:, columns] = part
        vectors[:, group[:, None], columns] = shapes
        start += len(group)
    return values, vectors


def block_eigvals(matrices, blocks):
    """:func:`numpy.linalg.eigvals` of a stack of state matrices (P, m, m) that no two of
    the state groups ``blocks`` couple (as :func:`block_eig`): each group's block on its
    own, the eigenvalues group by group, the whole matrix's to rounding (at N = 6 the lag
    block of 12 states and the flap–torsion block of 24: about a third of the 36 × 36)."""
    return np.concatenate([np.linalg.eigvals(matrices[:, group[:, None], group])
                           for group in blocks], axis=1)


def stacked_eigen_analysis(mass, damping, stiffness, structural_mass, directions,
                           inflow=None, *, split=False):
    """:func:`hingeless.analyses.linear.eigen_analysis` of P points at once.

    Parameters
    ----------
    mass, damping, stiffness : ndarray, shape (P, n, n)
    structural_mass : ndarray, shape (P, n) or (P, n, n)
        Each point's structural mass for the energy fractions: its diagonal, or the full
        matrix (a blade with a section table: ``BladeEquations.energy_metric``).
    directions : ndarray of str, shape (n,)
    inflow : InflowCoupling, optional
        The dynamic inflow state of the P points, stacked
        (:func:`~hingeless.analyses.state_space.inflow_perturbation` with ``point=None``):
        each point's inflow root last, as ``eigen_analysis`` places it (the same
        :func:`~hingeless.analyses.linear.root_order` on the eigenvectors' inflow
        components), its energy fractions those of its structural part.
    split : bool
        Where the lag states are uncoupled from the others at every point
        (:func:`uncoupled_lag`; without the dynamic inflow state), the two blocks' eig
        (:func:`block_eig`) instead of the whole matrix's: the same roots, modes and
        fractions to rounding (the naming's Lock-number steps at θ = 0,
        :class:`~hingeless.analyses.requests.LockNumberStep`).

    Returns
    -------
    list of (eigenvalues, modes, fractions)
        Per point, as :func:`~hingeless.analyses.linear.eigen_analysis` returns them
        (kept and ordered by :func:`~hingeless.analyses.linear.root_order`).
    """
    P, n, _ = mass.shape
    matrices = state_matrix(mass, damping, stiffness, inflow)
    blocks = uncoupled_lag(matrices, directions) if split and inflow is None else None
    values, vectors = (np.linalg.eig(matrices) if blocks is None
                       else block_eig(matrices, blocks))
    counts = kept_roots(values).sum(axis=1)
    if inflow is None and np.all(counts == counts[0]):
        keep, order = root_order(values)
        k = int(counts[0])
        v = values[keep].reshape(P, k)
        x = vectors[:, :n, :].transpose(0, 2, 1)[keep].reshape(P, k, n).transpose(0, 2, 1)
        fractions, x = energy_fractions(x, structural_mass, directions)
        ordered = np.take_along_axis(v, order, axis=1)
        equal = (np.abs(np.diff(ordered, axis=1))
                 <= 1e-11 * np.maximum(np.abs(ordered[:, 1:]), 1.0)).any(axis=1)
        for p in np.flatnonzero(equal):  # rare: a double root (eigen_parts' rule)
            order[p] = order[p][equal_root_order(ordered[p], fractions[p, order[p]])]
        # Each point's roots, modes and fractions in its order (the same copies as
        # v[p, order[p]], x[p][:, order[p]], fractions[p, order[p]], made at once).
        values_out = np.ascontiguousarray(np.take_along_axis(v, order, axis=1))
        # Each point's modes in the layout x[p][:, order[p]] has (Fortran order): later
        # products (the tracking's MAC) may round by layout.
        modes_out = np.take_along_axis(x.transpose(0, 2, 1), order[:, :, None],
                                       axis=1).transpose(0, 2, 1)
        fractions_out = np.ascontiguousarray(
            np.take_along_axis(fractions, order[:, :, None], axis=1))
        return [(values_out[p], modes_out[p], fractions_out[p]) for p in range(P)]
    # One by one: with the dynamic inflow state (each point's inflow root placed by its
    # eigenvectors), or where a pair turned real somewhere (the points keep other counts).
    return [eigen_parts(values[p], vectors[p], n, structural_mass[p], directions,
                        inflow is not None) for p in range(P)]


def stacked_eigenvalues(mass, damping, stiffness, inflow=None, *, directions=None):
    """Eigenvalues only of P points' state matrices (:func:`numpy.linalg.eigvals` on the
    stack), each kept and ordered by :func:`~hingeless.analyses.linear.root_order`.

    With ``inflow`` (the dynamic inflow state, a stacked
    :class:`~hingeless.analyses.state_space.InflowCoupling`) the order needs the
    eigenvectors' inflow components, so the stack takes :func:`numpy.linalg.eig`, as
    :func:`hingeless.analyses.linear.light_analysis` does.

    With ``directions`` (the coordinates' directions, shape (n,)) and without ``inflow``,
    where the lag states are uncoupled from the others at every point
    (:func:`uncoupled_lag`: exact zeros, a NaN counts as coupling), the two blocks'
    eigenvalues (:func:`block_eigvals`) instead of the whole matrix's: the same roots to
    rounding (the θ_crit scan's first analyses, at θ = 0).

    Returns
    -------
    list of ndarray
        Per point, as :func:`hingeless.analyses.linear.light_analysis` gives them.
    """
    matrices = state_matrix(mass, damping, stiffness, inflow)
    if inflow is None:
        blocks = None if directions is None else uncoupled_lag(matrices, directions)
        values = (np.linalg.eigvals(matrices) if blocks is None
                  else block_eigvals(matrices, blocks))
        component = None
    else:
        values, vectors = np.linalg.eig(matrices)
        component = vectors[:, mass.shape[1] * 2, :]
    counts = kept_roots(values).sum(axis=1)
    if np.all(counts == counts[0]):
        keep, order = root_order(values, component)
        kept = values[keep].reshape(values.shape[0], int(counts[0]))
        return list(np.take_along_axis(kept, order, axis=1))
    out = []
    for p, row in enumerate(values):  # rare: a pair turned real somewhere
        keep, order = root_order(row, None if component is None else component[p])
        out.append(row[keep][order])
    return out
