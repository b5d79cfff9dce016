"""The blade's fields at the quadrature nodes, from its generalized coordinates.

The deflections v, w and the twist φ of the elastic axis and their span derivatives and
rates are the Galerkin sums over the mode shapes (docs/theory.md "Galerkin projection"):
one matrix product per block of coordinates, on plain arrays (:func:`plain_fields`: the
residual, complex steps) or as forward-mode jets carrying their derivatives in the
coordinates, rates and accelerations (:func:`jet_fields`, :mod:`hingeless.model.jets`).
Both return the :class:`hingeless.model.physics.Section` the physics reads.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np

from .jets import Jet, times
from .modes import ModeBasis
from .physics import Section

__all__ = ["BasisTables", "basis_tables", "plain_fields", "jet_fields", "plain_arguments",
           "plain_hub", "jet_hub"]


class BasisTables(NamedTuple):
    """The residual's stacked tables of one basis (read-only, :func:`basis_tables`)."""

    bending: np.ndarray
    """(shape, slope, curvature) side by side, (N, 3G)."""
    twist: np.ndarray
    """(twist, twist slope) side by side, (N_t, 2G)."""
    projection: np.ndarray
    """The weighted shapes, slopes and curvatures stacked, (3G, N)."""
    twist_projection: np.ndarray
    """The weighted twists and twist slopes stacked, (2G, N_t)."""
    from_root: object
    """f @ from_root: ∫ from the root at the nodes (dense or panel by panel)."""
    to_tip: object
    """f @ to_tip: ∫ to the tip at the nodes."""
    span_integral: np.ndarray
    """The span weights as a column, (G, 1)."""


@functools.lru_cache(maxsize=64)
def basis_tables(basis: ModeBasis) -> BasisTables:
    """The residual's stacked tables of one basis (read-only): the bending and torsion
    shapes side by side, the weighted projections, the running integrals transposed (f @
    from_root is ∫ from the root at the nodes: dense, or panel by panel for a large table,
    hingeless.model.modes.PanelIntegral) and the span weights as a column."""
    wt = basis.weights
    tables = (np.hstack([basis.shape, basis.slope, basis.curvature]),
              np.hstack([basis.twist, basis.twist_slope]),
              np.vstack([(basis.shape * wt).T, (basis.slope * wt).T, (basis.curvature * wt).T]),
              np.vstack([(basis.twist * wt).T, (basis.twist_slope * wt).T]))
    out = []
    for table in tables + (_transposed(basis.from_root), _transposed(basis.to_tip),
                           np.ascontiguousarray(wt[:, None])):
        if isinstance(table, np.ndarray):
            table.setflags(write=False)
        out.append(table)
    return BasisTables(*out)


def _transposed(matrix):
    """A running-integral matrix's transpose, contiguous if dense."""
    if isinstance(matrix, np.ndarray):
        return np.ascontiguousarray(matrix.T)
    return matrix.T


def _columns(array, count):
    """Split an array's columns into ``count`` equal views."""
    width = array.shape[1] // count
    return [array[:, k * width:(k + 1) * width] for k in range(count)]


def _section(bending, rate, acceleration, twist, twist_rate, twist_acceleration):
    """The :class:`~hingeless.model.physics.Section` of the field blocks (no torsion:
    ``twist`` None, φ and its rates 0.0)."""
    vdd, vdd1, _, wdd, wdd1, _ = acceleration
    phi, phi1 = (0.0, 0.0) if twist is None else twist
    return Section(*bending, *rate, vdd, vdd1, wdd, wdd1, phi, phi1, twist_rate,
                   twist_acceleration)


def plain_fields(basis: ModeBasis, tables: BasisTables, q, qd, qdd, *, rigid: bool,
                 damped: bool) -> dict:
    """Fields at the quadrature nodes of plain coordinate arrays: one product per block.

    Returns ``{"section": Section}``, with the rigid blade's angles (ζ, β) as
    ``"coordinates"`` and, ``damped`` and moving, the raw rates q̇ as ``"velocity"``.
    """
    nb, nt = basis.bending_count, basis.torsion_count
    table = tables.bending

    def bending(coordinates):
        if coordinates is None:
            return (0.0,) * 6
        coordinates = np.atleast_2d(coordinates)
        lag = times(coordinates[:, :nb], table)
        flap = times(coordinates[:, nb:2 * nb], table)
        return (*_columns(lag, 3), *_columns(flap, 3))

    def twist(coordinates):
        if coordinates is None or not nt:
            return 0.0
        return times(np.atleast_2d(coordinates)[:, 2 * nb:], basis.twist)

    twist_fields = _columns(times(q[:, 2 * nb:], tables.twist), 2) if nt else None
    fields = {"section": _section(bending(q), bending(qd), bending(qdd), twist_fields,
                                  twist(qd), twist(qdd))}
    if rigid:
        fields["coordinates"] = (q[:, :1], q[:, nb:nb + 1])
    if damped and qd is not None:
        fields["velocity"] = np.atleast_2d(qd)
    return fields


def jet_fields(basis: ModeBasis, tables: BasisTables, q, qd, blocks, *, rigid: bool,
               damped: bool, seeds=None) -> dict:
    """Fields of coordinates q (and rates q̇, if given) as jets about q̈ = 0 (and q̇ = 0
    if not given), carrying the derivative blocks named in ``blocks``; as
    :func:`plain_fields` (with ``damped``, the rates as a jet whenever they carry blocks).

    ``seeds`` (optional): per block name a (P or 1, D, width) array; the fields then
    carry one block, ``"seed"``, of the D directions the seeds give together (row d of
    each block's seed: direction d's components in that block's coordinates) instead of
    one direction per coordinate (the directional derivatives of
    :meth:`hingeless.model.linearization.JetDerivatives.directional_derivatives`)."""
    nb, nt = basis.bending_count, basis.torsion_count
    b = basis
    shapes = [b.shape[None], b.slope[None], b.curvature[None]]
    table = tables.bending
    seeded = {} if seeds is None else seeds

    def seed(key, tab):
        """The block ``key`` of a field whose per-coordinate block is ``tab`` (1, N, G)."""
        direction = seeded.get(key)
        return tab if direction is None else direction @ tab[0]

    def name(key):
        """The name of the block ``key`` in the fields' jets."""
        return key if seeds is None else "seed"

    def bending(values, lag_block, flap_block):
        if values is None:
            lag, flap = (None,) * 3, (None,) * 3
        else:
            lag = _columns(values[:, :nb] @ table, 3)
            flap = _columns(values[:, nb:2 * nb] @ table, 3)
        out = []
        for key, parts in ((lag_block, lag), (flap_block, flap)):
            wanted = key in blocks
            for part, tab in zip(parts, shapes):
                out.append(Jet(part, {name(key): seed(key, tab)} if wanted else {}))
        return tuple(out)

    def twist(values, key, table_, count):
        parts = (None,) * count if values is None else _columns(
            values[:, 2 * nb:] @ table_, count)
        if count == 1:
            tabs = [b.twist[None]]
        else:
            tabs = [b.twist[None], b.twist_slope[None]]
        return [Jet(p, {name(key): seed(key, t)} if key in blocks else {})
                for p, t in zip(parts, tabs)]

    if nt:
        twist_fields = twist(q, "qf", tables.twist, 2)
        twist_rate = twist(qd, "df", b.twist, 1)[0]
        twist_acceleration = twist(None, "af", b.twist, 1)[0]
    else:
        twist_fields, twist_rate, twist_acceleration = None, 0.0, 0.0
    fields = {"section": _section(bending(q, "qv", "qw"), bending(qd, "dv", "dw"),
                                  bending(None, "av", "aw"), twist_fields, twist_rate,
                                  twist_acceleration)}
    if rigid:
        one = np.ones((1, 1, 1))
        fields["coordinates"] = (
            Jet(q[:, :1], {name("qv"): seed("qv", one)} if "qv" in blocks else {}),
            Jet(q[:, nb:nb + 1], {name("qw"): seed("qw", one)} if "qw" in blocks else {}))
    if damped:
        # The raw rates, for the structural damping force C_s q̇.
        n, identity = basis.size, np.eye(basis.size)[None]
        spans = {"dv": (0, nb), "dw": (nb, 2 * nb), "df": (2 * nb, n)}
        rates = {}
        for key, (a, b) in spans.items():
            if key in blocks and b > a:
                block = seed(key, identity[:, a:b])
                rates[name(key)] = block + rates[name(key)] if name(key) in rates else block
        if qd is not None or rates:
            fields["velocity"] = Jet(qd, rates)
    return fields


def plain_arguments(q, qd, qdd, theta, inflow, hub=None, hub_velocity=None):
    """The plain residual's arguments in its layout: (the given coordinate arrays (and the
    hub's acceleration and velocity), q as (batch, n), θ and λ as (batch, 1) columns or
    scalars, and whether all were given for one point, so that the result drops its batch
    axis)."""
    arrays = [np.asarray(a) for a in (q, qd, qdd, hub, hub_velocity) if a is not None]
    inflow, theta = np.asarray(inflow), np.asarray(theta)
    single = all(a.ndim == 1 for a in arrays) and inflow.ndim == 0 and theta.ndim == 0
    inflow = inflow[:, None] if inflow.ndim == 1 else inflow
    theta = theta[:, None] if theta.ndim == 1 else theta  # one pitch per batch row
    return arrays, np.atleast_2d(arrays[0]), theta, inflow, single


def plain_hub(hub):
    """The hub's acceleration (a_X, a_Y), shape (2,) or (batch, 2), as the two (batch, 1)
    columns the physics reads, or None [Ω²R]."""
    if hub is None:
        return None
    hub = np.atleast_2d(np.asarray(hub))
    return hub[:, 0:1], hub[:, 1:2]


def jet_hub(hub, blocks, points, keys=("hx", "hy")):
    """The hub's acceleration (a_X, a_Y) (shape (2,) or (P, 2), or None: zero) as two
    (P, 1) jets carrying the blocks ``"hx"``, ``"hy"`` if in ``blocks``; None when neither
    the acceleration nor its blocks are asked for [Ω²R]. With ``keys`` ``("vx", "vy")``
    the same for the hub's velocity (v_X, v_Y) [ΩR]."""
    if hub is None and keys[0] not in blocks and keys[1] not in blocks:
        return None
    hub = np.broadcast_to(np.zeros(2) if hub is None else np.asarray(hub, float), (points, 2))
    one = np.ones((1, 1, 1))
    return tuple(Jet(hub[:, j:j + 1], {key: one} if key in blocks else {})
                 for j, key in enumerate(keys))
