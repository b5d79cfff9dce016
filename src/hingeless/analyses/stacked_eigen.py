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

__all__ = ["stacked_eigen_analysis", "stacked_eigenvalues"]


def stacked_eigen_analysis(mass, damping, stiffness, structural_mass, directions,
                           inflow=None):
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

    Returns
    -------
    list of (eigenvalues, modes, fractions)
        Per point, as :func:`~hingeless.analyses.linear.eigen_analysis` returns them
        (kept and ordered by :func:`~hingeless.analyses.linear.root_order`).
    """
    P, n, _ = mass.shape
    values, vectors = np.linalg.eig(state_matrix(mass, damping, stiffness, inflow))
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


def stacked_eigenvalues(mass, damping, stiffness, inflow=None):
    """Eigenvalues only of P points' state matrices (:func:`numpy.linalg.eigvals` on the
    stack), each kept and ordered by :func:`~hingeless.analyses.linear.root_order`.

    With ``inflow`` (the dynamic inflow state, a stacked
    :class:`~hingeless.analyses.state_space.InflowCoupling`) the order needs the
    eigenvectors' inflow components, so the stack takes :func:`numpy.linalg.eig`, as
    :func:`hingeless.analyses.linear.light_analysis` does.

    Returns
    -------
    list of ndarray
        Per point, as :func:`hingeless.analyses.linear.light_analysis` gives them.
    """
    matrices = state_matrix(mass, damping, stiffness, inflow)
    if inflow is None:
        values, component = np.linalg.eigvals(matrices), None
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
