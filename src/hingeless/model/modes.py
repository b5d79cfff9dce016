"""Assumed mode shapes, quadrature and the tables the residual is built from.

The bending shapes are the non-rotating, uncoupled modes of a uniform cantilever,
normalised so that :math:`\\int_0^1 \\psi_j^2\\,dx = 1` (tip value :math:`2(-1)^{j+1}`);
the torsion shapes are :math:`\\vartheta_j = \\sqrt{2}\\sin\\gamma_j x` with
:math:`\\gamma_j = \\pi(j-1/2)`. See ``docs/theory.md`` (section "Galerkin reduction").

Everything here is computed once per number of modes and kept in a :class:`ModeBasis`:
the shapes and their derivatives at the Gauss-Legendre nodes, the quadrature weights and
the spectral matrices that give :math:`\\int_0^x` and :math:`\\int_x^1` at the nodes. The
residual then only multiplies these tables A blade with a section table
is integrated by a composite rule, one Gauss rule per interval between its stations
(:func:`composite_quadrature`); for a large table its running integrals are applied panel by
panel (:class:`PanelIntegral`), so that memory and work stay linear in the stations.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import legendre as _legendre

from ..errors import ParameterError
from ..rootfinding import brent_root

__all__ = [
    "MAX_MODES",
    "cantilever_roots",
    "cantilever_alpha",
    "bending_shapes",
    "cantilever_functions",
    "torsion_shapes",
    "quadrature",
    "composite_quadrature",
    "composite_nodes",
    "PanelIntegral",
    "DENSE_NODES",
    "panel_nodes",
    "ModeBasis",
    "elastic_basis",
    "basis_nodes",
    "rigid_basis",
    "ModeConvergence",
]

MAX_MODES = 40
"""Largest number of modes per direction that the stable evaluation is verified for."""


def _check_modes(count: int) -> int:
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)):
        raise ParameterError(f"modes must be an integer from 1 to {MAX_MODES}, got {count!r}")
    if not 1 <= int(count) <= MAX_MODES:
        raise ParameterError(f"modes must be an integer from 1 to {MAX_MODES}, got {count}")
    return int(count)


def _sech(beta):
    e = np.exp(-beta)
    return 2.0 * e / (1.0 + e * e)


@functools.lru_cache(maxsize=None)
def cantilever_roots(count: int) -> tuple[float, ...]:
    """Roots of the clamped-free frequency equation :math:`\\cos\\beta\\cosh\\beta = -1`.

    Parameters
    ----------
    count : int
        Number of roots, 1 to 40 [-].

    Returns
    -------
    tuple of float
        :math:`\\beta_1 < \\beta_2 < \\dots` [-] (1.8751041, 4.6940911, 7.8547574, ...).

    Notes
    -----
    The equation is solved as :math:`\\cos\\beta + \\operatorname{sech}\\beta = 0`, which has
    exactly one root in each interval :math:`((j-1)\\pi, j\\pi)` for j >= 1 and stays well
    conditioned for large :math:`\\beta`; by Brent's method
    (:func:`hingeless.rootfinding.brent_root`, scipy's ``brentq`` bit for bit, without
    importing scipy.optimize).
    """
    count = _check_modes(count)

    def f(beta):
        return np.cos(beta) + _sech(beta)

    roots = []
    for j in range(1, count + 1):
        lo, hi = (j - 1) * np.pi + 1e-9, j * np.pi
        roots.append(brent_root(f, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps,
                                maxiter=200))
    return tuple(roots)


def cantilever_alpha(beta: float) -> tuple[float, float]:
    """Mode constant :math:`\\alpha` of a cantilever mode and the growing-exponential amplitude.

    Parameters
    ----------
    beta : float
        Root of the frequency equation [-].

    Returns
    -------
    alpha : float
        :math:`\\alpha = (\\sinh\\beta - \\sin\\beta)/(\\cosh\\beta + \\cos\\beta)` [-].
    growing : float
        :math:`A = \\tfrac12 e^{\\beta}(1-\\alpha)`, the coefficient of :math:`e^{\\beta(x-1)}`,
        computed without the cancellation in :math:`1-\\alpha` [-].
    """
    e = np.exp(-beta)
    sinh_b = 0.5 * (1.0 - e * e)  # sinh(beta) * e^{-beta}
    cosh_b = 0.5 * (1.0 + e * e)  # cosh(beta) * e^{-beta}
    s, c = np.sin(beta), np.cos(beta)
    alpha = (sinh_b - s * e) / (cosh_b + c * e)
    # 1 - alpha = (cosh b - sinh b + cos b + sin b)/(cosh b + cos b), and
    # cosh b - sinh b = e^{-b}; so A = (1/2)(e^{-b} + cos b + sin b)/(e^{-b} cosh b + e^{-b} cos b).
    growing = 0.5 * (e + c + s) / (cosh_b + c * e)
    return float(alpha), float(growing)


def bending_shapes(x: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cantilever mode shapes and their first two derivatives.

    Parameters
    ----------
    x : array_like
        Stations :math:`0 \\le x \\le 1` [-, fraction of R].
    count : int
        Number of modes, 1 to 40 [-].

    Returns
    -------
    shape, slope, curvature : ndarray, shape (count, len(x))
        :math:`\\psi_j(x)`, :math:`\\psi_j'(x)`, :math:`\\psi_j''(x)` [-].

    Notes
    -----
    Evaluated as :math:`\\psi = A e^{\\beta(x-1)} + \\tfrac12(1+\\alpha)e^{-\\beta x}
    - \\cos\\beta x + \\alpha\\sin\\beta x`, which is algebraically the textbook
    :math:`\\cosh\\beta x - \\cos\\beta x - \\alpha(\\sinh\\beta x - \\sin\\beta x)` but has no
    difference of large numbers.
    """
    return cantilever_functions(x, cantilever_roots(count))


def cantilever_functions(x: np.ndarray, roots) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The cantilever functions of the given roots β_j and their first two derivatives, by
    the evaluation of :func:`bending_shapes` (which takes the first N roots); the blade's own
    modes (:mod:`hingeless.model.blade_modes`) expand in more of them [-]."""
    x = np.asarray(x, dtype=float)
    shape = np.empty((len(roots), x.size))
    slope = np.empty_like(shape)
    curvature = np.empty_like(shape)
    for j, beta in enumerate(roots):
        alpha, growing = cantilever_alpha(beta)
        grow = growing * np.exp(beta * (x - 1.0))
        decay = 0.5 * (1.0 + alpha) * np.exp(-beta * x)
        c, s = np.cos(beta * x), np.sin(beta * x)
        shape[j] = grow + decay - c + alpha * s
        slope[j] = beta * (grow - decay + s + alpha * c)
        curvature[j] = beta**2 * (grow + decay + c - alpha * s)
    return shape, slope, curvature


def torsion_shapes(x: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Clamped-free torsion shapes :math:`\\sqrt2\\sin\\gamma_j x` and their slopes.

    Parameters
    ----------
    x : array_like
        Stations [-, fraction of R].
    count : int
        Number of modes [-].

    Returns
    -------
    shape, slope : ndarray, shape (count, len(x))
        :math:`\\vartheta_j(x)` and :math:`\\vartheta_j'(x)` [-].
    """
    x = np.asarray(x, dtype=float)
    gamma = np.pi * (np.arange(1, count + 1) - 0.5)[:, None]
    return np.sqrt(2.0) * np.sin(gamma * x), np.sqrt(2.0) * gamma * np.cos(gamma * x)


@functools.lru_cache(maxsize=None)
def quadrature(nodes: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes on [0, 1] with weights and a spectral integration matrix.

    Parameters
    ----------
    nodes : int
        Number of nodes [-].

    Returns
    -------
    x : ndarray, shape (nodes,)
        Nodes [-].
    weights : ndarray, shape (nodes,)
        Weights; ``weights @ f(x)`` integrates polynomials of degree < 2*nodes exactly [-].
    from_root : ndarray, shape (nodes, nodes)
        ``from_root @ f(x)`` gives :math:`\\int_0^{x_k} p(\\xi)\\,d\\xi` at each node, with
        p the interpolating polynomial of degree nodes-1 through the nodal values [-].
    """
    t, w = _legendre.leggauss(nodes)
    x = 0.5 * (t + 1.0)
    vander = _legendre.legvander(t, nodes - 1)  # vander[k, n] = P_n(t_k)
    integrated = np.empty_like(vander)
    for n in range(nodes):
        coef = np.zeros(nodes)
        coef[n] = 1.0
        integrated[:, n] = _legendre.legval(t, _legendre.legint(coef, lbnd=-1.0, scl=0.5))
    # Orthogonality gives the inverse of the Vandermonde matrix in closed form.
    norm = (2.0 * np.arange(nodes) + 1.0) / 2.0
    inverse = (vander * w[:, None]).T * norm[:, None]
    from_root = integrated @ inverse
    return x, 0.5 * w, from_root


MIN_PANEL_NODES = 8
"""Fewest Gauss points of one panel of the composite rule (:func:`panel_nodes`)."""


def panel_nodes(breaks: tuple[float, ...], nodes: int) -> tuple[int, ...]:
    """Gauss points per panel of a composite rule with ``nodes`` points in all.

    Parameters
    ----------
    breaks : tuple of float
        Panel ends on [0, 1], from 0 to 1, strictly increasing [-].
    nodes : int
        Total budget [-].

    Returns
    -------
    tuple of int
        :data:`MIN_PANEL_NODES` per panel, the rest of the budget shared in proportion to
        the panels' lengths (largest remainders); the sum is ``nodes`` unless the minimum
        alone exceeds it.
    """
    length = np.diff(np.asarray(breaks, dtype=float))
    count = np.full(length.size, MIN_PANEL_NODES)
    spare = int(nodes) - int(count.sum())
    if spare > 0:
        share = spare * length / length.sum()
        extra = np.floor(share).astype(int)
        order = np.argsort(-(share - extra), kind="stable")
        extra[order[:spare - int(extra.sum())]] += 1
        count = count + extra
    return tuple(int(c) for c in count)


DENSE_NODES = 128
"""Largest composite rule whose running integrals are dense (G, G) matrices; a larger one
applies them panel by panel (:class:`PanelIntegral`), in memory and work linear in G."""


class PanelIntegral:
    """The running integral of a composite Gauss rule as a (G, G) operator, never formed.

    ``A = PanelIntegral(counts, lengths)`` is the matrix ``from_root`` of
    :func:`composite_quadrature` (``tip=True``: ``weights - from_root``, the integral to the
    tip): its rows are the full weights of the panels inboard (outboard) plus the panel's own
    spectral matrix, so ``A @ f`` is, at every node, the running sum of the panels' totals
    plus one small (count × count) product per panel: O(G) memory and work, where the dense
    matrix holds G² numbers (2 GB at G = 16,000). ``A @ f``, ``f @ A``, ``A.T`` (so
    ``f @ A.T``) and :meth:`toarray` behave as with the dense matrix, along the last axis of
    ``f`` (``A @ f`` also takes f of shape (G, m)); results agree with it to rounding.

    Parameters
    ----------
    counts : tuple of int
        Nodes per panel, from the root [-].
    lengths : sequence of float
        Panel lengths, from the root [R]; the weights are ``lengths[p]`` times those of
        :func:`quadrature` (``counts[p]``).
    tip : bool
        False: ∫ from the root to each node; True: ∫ from each node to the tip.
    """

    __array_ufunc__ = None  # ndarray @ PanelIntegral -> PanelIntegral.__rmatmul__

    def __init__(self, counts, lengths, tip: bool = False, _transposed: bool = False):
        self.counts = tuple(int(c) for c in counts)
        self.lengths = np.asarray(lengths, dtype=float)
        self.tip = bool(tip)
        self._transposed = bool(_transposed)
        size = sum(self.counts)
        self.shape = (size, size)
        starts = np.concatenate([[0], np.cumsum(self.counts)[:-1]]).astype(int)
        groups = []
        for count in sorted(set(self.counts)):
            panels = np.flatnonzero(np.asarray(self.counts) == count)
            _, local_w, local_from_root = quadrature(count)
            local = local_w[None, :] - local_from_root if self.tip else local_from_root
            nodes = starts[panels][:, None] + np.arange(count)[None, :]
            groups.append((panels, nodes, self.lengths[panels], local_w, local))
        self._groups = groups
        self._contiguous = len(groups) == 1

    @property
    def T(self) -> "PanelIntegral":
        """The transposed operator: one object, sharing the tables (so that equations of
        one basis hold the same operators, as the lockstep stacks expect)."""
        other = self.__dict__.get("_other")
        if other is None:
            other = object.__new__(PanelIntegral)
            other.__dict__.update(self.__dict__)
            other._transposed = not self._transposed
            other._other = self
            self._other = other
        return other

    @property
    def ndim(self) -> int:
        return 2

    def _gather(self, f, group):
        nodes = group[1]
        if self._contiguous:
            return f.reshape(f.shape[:-1] + nodes.shape)
        return f[..., nodes]

    def _apply(self, f, transposed):
        """A f (or Aᵀ f with ``transposed``) along the last axis of f."""
        f = np.asarray(f)
        panels_count = len(self.counts)
        out = np.empty(f.shape, dtype=np.result_type(f, float))
        totals = np.empty(f.shape[:-1] + (panels_count,), dtype=out.dtype)
        own = []
        for group in self._groups:
            panels, nodes, lengths, local_w, local = group
            part = self._gather(f, group)  # (..., panels, count)
            matrix = local if transposed else local.T
            own.append(lengths[:, None] * (part @ matrix))
            # A: the panel totals ∫ f (weights); Aᵀ: the plain sums Σ f, times the weights.
            totals[..., panels] = (lengths * (part @ local_w)) if not transposed \
                else part.sum(axis=-1)
        # The panels inboard (from the root) or outboard (to the tip) of each panel; for
        # Aᵀ the roles swap: node j of panel p collects the rows of the panels beyond it.
        outward = self.tip != transposed
        if outward:
            running = np.cumsum(totals[..., ::-1], axis=-1)[..., ::-1]
            before = np.concatenate([running[..., 1:], np.zeros_like(running[..., :1])],
                                    axis=-1)
        else:
            running = np.cumsum(totals, axis=-1)
            before = np.concatenate([np.zeros_like(running[..., :1]), running[..., :-1]],
                                    axis=-1)
        for group, part in zip(self._groups, own):
            panels, nodes, lengths, local_w, _ = group
            if transposed:
                part = part + (lengths[:, None] * local_w[None, :]) * before[..., panels, None]
            else:
                part = part + before[..., panels, None]
            if self._contiguous:
                out[...] = part.reshape(out.shape)
            else:
                out[..., nodes] = part
        return out

    def __matmul__(self, other):
        """A @ f: f of shape (G,) or (G, m)."""
        other = np.asarray(other)
        if other.ndim == 1:
            return self._apply(other, self._transposed)
        return self._apply(other.T, self._transposed).T

    def __rmatmul__(self, other):
        """f @ A along the last axis of f (= Aᵀ f)."""
        return self._apply(other, not self._transposed)

    def toarray(self) -> np.ndarray:
        """The dense (G, G) matrix (for tests and small rules)."""
        return self @ np.eye(self.shape[0])


@functools.lru_cache(maxsize=64)
def composite_quadrature(breaks: tuple[float, ...],
                         counts: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Composite Gauss-Legendre rule on [0, 1]: ``counts[k]`` nodes on [breaks[k], breaks[k+1]].

    Parameters
    ----------
    breaks : tuple of float
        Panel ends, from 0 to 1, strictly increasing [-].
    counts : tuple of int
        Nodes per panel [-].

    Returns
    -------
    x, weights, from_root : ndarray
        As :func:`quadrature`: ``from_root @ f(x)`` gives :math:`\\int_0^{x_k}` of the
        piecewise polynomial interpolating f on each panel; its rows are the full weights of
        the panels inboard and the panel's own spectral matrix, so that
        ``weights - from_root`` is :math:`\\int_{x_k}^1` with the same rule [-].
    """
    x, weights = composite_nodes(breaks, counts)
    total = x.size
    from_root = np.zeros((total, total))
    start = 0
    for k, count in enumerate(counts):
        length = breaks[k + 1] - breaks[k]
        stop = start + count
        from_root[start:stop, :start] = weights[None, :start]
        from_root[start:stop, start:stop] = length * quadrature(count)[2]
        start = stop
    return x, weights, from_root


def composite_nodes(breaks: tuple[float, ...],
                    counts: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of the composite rule of :func:`composite_quadrature` (no matrix:
    O(G) memory) [-]."""
    total = sum(counts)
    x = np.empty(total)
    weights = np.empty(total)
    start = 0
    for k, count in enumerate(counts):
        lo, length = breaks[k], breaks[k + 1] - breaks[k]
        local_x, local_w, _ = quadrature(count)
        stop = start + count
        x[start:stop] = lo + length * local_x
        weights[start:stop] = length * local_w
        start = stop
    return x, weights


@dataclass(frozen=True, eq=False)
class ModeBasis:
    """Shapes, derivatives and quadrature tables of one Galerkin basis.

    Built once per analysis (per kind and number of modes); every array is read-only.

    Attributes
    ----------
    kind : str
        ``"elastic"`` (cantilever bending modes) or ``"rigid"`` (one shape, x).
    bending_count, torsion_count : int
        Shapes per bending direction and torsion shapes (0 when torsion is rigid) [-].
    x, weights : ndarray
        Quadrature nodes and weights on [0, 1] [-].
    from_root, to_tip : ndarray or PanelIntegral
        Matrices giving :math:`\\int_0^{x}` and :math:`\\int_{x}^1` at the nodes: dense
        (G, G) arrays, or for a composite rule of more than :data:`DENSE_NODES` nodes (a large
        section table) the same operators applied panel by panel (:class:`PanelIntegral`,
        O(G) memory) [-].
    shape, slope, curvature : ndarray, shape (bending_count, nodes)
        Bending shapes and derivatives at the nodes [-].
    twist, twist_slope : ndarray, shape (torsion_count, nodes)
        Torsion shapes and slopes at the nodes [-].
    tip_bending, tip_twist : ndarray
        Shape values at x = 1 [-].
    twist_75 : ndarray
        Torsion shape values at x = 0.75, for the inflow [-].
    """

    kind: str
    bending_count: int
    torsion_count: int
    x: np.ndarray
    weights: np.ndarray
    from_root: np.ndarray
    to_tip: np.ndarray
    shape: np.ndarray
    slope: np.ndarray
    curvature: np.ndarray
    twist: np.ndarray
    twist_slope: np.ndarray
    tip_bending: np.ndarray
    tip_twist: np.ndarray
    twist_75: np.ndarray

    @property
    def size(self) -> int:
        """Number of generalized coordinates, 2 * bending_count + torsion_count [-]."""
        return 2 * self.bending_count + self.torsion_count


def default_nodes(count: int) -> int:
    """Quadrature nodes used for ``count`` modes: exact to rounding for every modal integral."""
    return 16 + 4 * count


def _freeze(**arrays):
    out = {}
    for key, value in arrays.items():
        value = np.ascontiguousarray(value, dtype=float)
        value.setflags(write=False)
        out[key] = value
    return out


def elastic_basis(count: int, torsion: bool = True, nodes: int | None = None,
                  root: float = 0.0, stations=None) -> ModeBasis:
    """Galerkin basis of ``count`` cantilever bending modes per direction and torsion modes.

    Parameters
    ----------
    count : int
        N, modes per direction, 1 to 40 [-].
    torsion : bool
        Include N torsion modes (False: torsionally rigid blade, φ ≡ 0).
    nodes : int, optional
        Quadrature nodes (default :func:`default_nodes`).
    root : float, default 0
        Radius e of the clamped root from the rotation axis (root cutout), 0 <= e < 0.75
        [R]. The shapes are those of the cantilever of length L = 1 - e clamped at x = e,
        ψ_j((x - e)/L)/√L and ϑ_j((x - e)/L)/√L, so that they stay orthonormal on [e, 1];
        the nodes, weights and integration matrices are mapped onto [e, 1]
        (docs/theory.md §16.2).

    stations : sequence of float, optional
        Radii of a section table's stations [R]. Those strictly between ``root`` and 1
        split the span into panels, each integrated by its own Gauss rule
        (:func:`composite_quadrature`, :func:`panel_nodes` shares the ``nodes`` among them),
        so that properties interpolated linearly between stations are smooth on every
        panel (docs/theory.md §16.3). Without interior stations: the single Gauss rule.
        A rule of more than :data:`DENSE_NODES` nodes gets :class:`PanelIntegral` operators
        for ``from_root`` and ``to_tip`` (linear in the stations), a smaller one the dense
        matrices.

    Returns
    -------
    ModeBasis
        ``x`` is the radius from the rotation axis [R]; derivatives are in x. Equal
        arguments (the same interior stations) give the same, shared object.
    """
    count = _check_modes(count)
    nodes = default_nodes(count) if nodes is None else int(nodes)
    if nodes < 1:
        raise ParameterError(f"nodes must be a positive integer, got {nodes}")
    root = float(root)
    if not 0.0 <= root < 0.75:
        raise ParameterError(f"root must be >= 0 and < 0.75 (fraction of R), got {root!r}")
    return _elastic_basis(count, bool(torsion), nodes, root, _interior(root, stations))


def _interior(root: float, stations) -> tuple[float, ...]:
    """The stations that split the span [root, 1] into panels."""
    if stations is None:
        return ()
    # Stations within rounding of the clamp or of the tip split nothing.
    tolerance = 1e-12
    return tuple(sorted(float(r) for r in stations
                        if root + tolerance < float(r) < 1.0 - tolerance))


def basis_nodes(count: int, nodes: int | None = None, root: float = 0.0,
                stations=None) -> int:
    """Quadrature nodes G of :func:`elastic_basis` with these arguments, without building
    it: ``nodes`` (default :func:`default_nodes`) or :data:`MIN_PANEL_NODES` per panel,
    whichever is more [-]."""
    nodes = default_nodes(count) if nodes is None else int(nodes)
    panels = len(_interior(float(root), stations)) + 1
    return nodes if panels == 1 else max(nodes, MIN_PANEL_NODES * panels)


@functools.lru_cache(maxsize=64)
def _elastic_basis(count: int, torsion: bool, nodes: int, root: float,
                   interior: tuple[float, ...]) -> ModeBasis:
    operator = None
    if interior:
        # Panel ends in ξ = (x - e)/(1 - e), the cantilever's own coordinate.
        length = 1.0 - root
        breaks = (0.0,) + tuple((r - root) / length for r in interior) + (1.0,)
        counts = panel_nodes(breaks, nodes)
        if sum(counts) > DENSE_NODES:
            # A large table: the running integrals panel by panel, linear in the stations.
            x, weights = composite_nodes(breaks, counts)
            from_root = None
            operator = counts, length * np.diff(np.asarray(breaks))
        else:
            x, weights, from_root = composite_quadrature(breaks, counts)
    else:
        x, weights, from_root = quadrature(nodes)
    shape, slope, curvature = bending_shapes(x, count)
    n_twist = count if torsion else 0
    twist, twist_slope = torsion_shapes(x, n_twist)
    tip = bending_shapes(np.array([1.0]), count)[0][:, 0]
    tip_twist = torsion_shapes(np.array([1.0]), n_twist)[0][:, 0]
    twist_75 = torsion_shapes(np.array([(0.75 - root) / (1.0 - root)]), n_twist)[0][:, 0]
    if root > 0.0:
        # x = e + L ξ: d/dx = (1/L) d/dξ, dx = L dξ; the factor 1/√L keeps ∫_e^1 ψ_i ψ_j = δ_ij.
        length = 1.0 - root
        scale = 1.0 / np.sqrt(length)
        x = root + length * x
        weights = length * weights
        if from_root is not None:
            from_root = length * from_root
        shape, slope, curvature = (scale * shape, scale / length * slope,
                                   scale / length**2 * curvature)
        twist, twist_slope = scale * twist, scale / length * twist_slope
        tip, tip_twist, twist_75 = scale * tip, scale * tip_twist, scale * twist_75
    if operator is None:
        integrals = _freeze(from_root=from_root, to_tip=weights[None, :] - from_root)
    else:
        integrals = {"from_root": PanelIntegral(*operator),
                     "to_tip": PanelIntegral(*operator, tip=True)}
    return ModeBasis(
        kind="elastic",
        bending_count=count,
        torsion_count=n_twist,
        **integrals,
        **_freeze(
            x=x, weights=weights, shape=shape,
            slope=slope, curvature=curvature, twist=twist, twist_slope=twist_slope,
            tip_bending=tip, tip_twist=tip_twist, twist_75=twist_75,
        ),
    )


@functools.lru_cache(maxsize=4)
def rigid_basis(nodes: int = 24) -> ModeBasis:
    """Basis of the rigid blade hinged at the root: v = x ζ, w = x β, no torsion.

    Parameters
    ----------
    nodes : int
        Quadrature nodes [-].

    Returns
    -------
    ModeBasis
        With ``bending_count = 1``, ``torsion_count = 0``; the generalized coordinates are
        the lag angle ζ and the flap angle β [rad].
    """
    x, weights, from_root = quadrature(nodes)
    empty = np.zeros((0, nodes))
    return ModeBasis(
        kind="rigid",
        bending_count=1,
        torsion_count=0,
        **_freeze(
            x=x, weights=weights, from_root=from_root, to_tip=weights[None, :] - from_root,
            shape=x[None, :], slope=np.ones((1, nodes)), curvature=np.zeros((1, nodes)),
            twist=empty, twist_slope=empty, tip_bending=np.ones(1), tip_twist=np.zeros(0),
            twist_75=np.zeros(0),
        ),
    )


@dataclass(frozen=True)
class ModeConvergence:
    """How a case with ``modes = "auto"`` chose its number of modes N, and the error left.

    Made by :func:`hingeless.analyses.convergence.resolve_modes`; the case then has
    ``modes = count`` and keeps this record (``Case.mode_convergence``) for its outputs.

    Attributes
    ----------
    count : int
        N chosen: the first of :attr:`tried` whose :attr:`estimated_error` is within the
        tolerance, else the last [-].
    estimated_error : float
        Estimated largest relative error of the checked frequencies at N [-].
    tolerance : float
        Relative tolerance asked for [-].
    tried : tuple of int
        The numbers of modes computed, ascending [-].
    errors : tuple of float
        The estimate at each of :attr:`tried` (NaN at the first, which has no
        predecessor) [-].
    changes : tuple of float
        The largest relative change of the checked frequencies from the previous N [-].
    roots : int
        Number of frequencies checked [-].
    basis : str
        The Galerkin basis, ``"cantilever"`` or ``"blade"`` (the blade's own modes, whose
        estimate includes the error of their expansion, docs/theory.md §16.11).
    tip_pitch : float or None
        With the blade's own modes turning: the collective pitch θ of the equilibrium whose
        tip deflections (flap, lag, twist) the estimate also covers (docs/theory.md §16.11)
        [rad]; None when only the frequencies are checked.
    """

    count: int
    estimated_error: float
    tolerance: float
    tried: tuple
    errors: tuple
    changes: tuple
    roots: int
    basis: str = "cantilever"
    tip_pitch: float | None = None

    @property
    def converged(self) -> bool:
        """True when :attr:`estimated_error` is within :attr:`tolerance`."""
        return bool(self.estimated_error <= self.tolerance)

    def to_dict(self) -> dict:
        """The JSON record ``"mode_convergence"``."""
        return {"modes": self.count, "estimated_error": self.estimated_error,
                "tolerance": self.tolerance, "converged": self.converged,
                "modes_tried": list(self.tried), "basis": self.basis}

    def text(self) -> str:
        """One line for the text outputs."""
        relation = "<=" if self.converged else ">"
        what = ("the frequencies may be high" if self.tip_pitch is None
                else "the results may be off")
        note = "" if self.converged else (f"; not converged within N <= {self.tried[-1]}: "
                                          f"{what} by about that much")
        basis = "" if self.basis == "cantilever" else f", basis {self.basis}"
        tip = ("" if self.tip_pitch is None else
               f" and the equilibrium tip at θ = {self.tip_pitch:g} rad")
        if math.isfinite(self.estimated_error):
            error = f"estimated error {self.estimated_error:.1e} {relation}"
        else:  # the tip's equilibrium was not found at this N or the one before
            error = (f"estimated error unknown: the equilibrium at θ = {self.tip_pitch:g} rad "
                     f"not found at N = {self.tried[-2]} or {self.count};")
            note = f"; not converged within N <= {self.tried[-1]}"
        return (f"modes: auto{basis}, N = {self.count} ({error} "
                f"tolerance {self.tolerance:.0e} on the lowest {self.roots} "
                f"in-vacuo frequencies{tip}{note})")
