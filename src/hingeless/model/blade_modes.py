"""The blade's own modes as a Galerkin basis (``basis = "blade"``, docs/theory.md §16.11).

A section table changes abruptly where the uniform-cantilever shapes are smooth, so the
cantilever basis converges slowly in N (about N⁻², docs/theory.md §16.9). The non-rotating,
in-vacuo, uncoupled modes of the blade itself converge much faster as a Ritz basis of the
rotating, coupled problem: they already carry the table's kinks. They are computed here by a
Rayleigh–Ritz eigen-solve in :data:`EXPANSION_MODES` cantilever functions (bending:
∫ EI(x) ψ_i'' ψ_j'' and ∫ m(x) ψ_i ψ_j for flap and lag; torsion: ∫ GJ(x) ϑ_i' ϑ_j' and
∫ m k_m²(x) ϑ_i ϑ_j), integrated by the package's composite rule on the table's panels.

The residual uses one set of bending shapes for both lag and flap (:class:`ModeBasis`).
The blade's flap and lag modes differ, so the N bending shapes are the flap and lag modes
interleaved (flap 1, lag 1, flap 2, lag 2, ...) and made orthonormal in the mass,
∫ m ψ_i ψ_j = δ_ij, a candidate that adds less than :data:`INDEPENDENCE` of a new direction
being skipped: for the uniform blade (flap modes = lag modes = cantilever modes) the basis
*is* the cantilever basis, sign for sign.
"""

from __future__ import annotations

import functools

import numpy as np

from ..errors import ParameterError
from . import modes as _modes
from .modes import ModeBasis

__all__ = ["EXPANSION_MODES", "INDEPENDENCE", "blade_basis", "blade_coefficients",
           "expansion_error"]

EXPANSION_MODES = 120
"""Cantilever functions per direction in the Rayleigh–Ritz solve of the blade's modes [-]."""

INDEPENDENCE = 1e-3
"""Smallest mass-norm of a candidate shape's part orthogonal to the shapes before it, for it to
join the bending basis [-]."""

RESIDUAL_NODES = _modes.default_nodes(_modes.MAX_MODES)
"""Quadrature nodes of the residual with the blade's modes: those of 40 cantilever modes, for
the upper functions of the expansion (a section table's rule has at least 8 per panel) [-]."""

def _expansion_roots(count: int) -> tuple[float, ...]:
    """Cantilever roots β_j beyond :data:`~hingeless.model.modes.MAX_MODES`: the first 40 from
    :func:`~hingeless.model.modes.cantilever_roots`, the rest by the asymptote
    β_j = π(j − 1/2), exact in double precision for j > 40 (the correction is of order
    e^{−β} < 1e-53)."""
    first = _modes.cantilever_roots(min(count, _modes.MAX_MODES))
    rest = tuple(np.pi * (j - 0.5) for j in range(_modes.MAX_MODES + 1, count + 1))
    return first + rest


def _bending(x: np.ndarray, count: int):
    """Cantilever shapes, slopes, curvatures of ``count`` functions on ξ in [0, 1] (the
    evaluation of :func:`~hingeless.model.modes.bending_shapes`, past its N ≤ 40)."""
    return _modes.cantilever_functions(x, _expansion_roots(count))


def _mapped(xi, root, count, torsion_count):
    """The expansion functions at ξ = (x − e)/(1 − e), in x, orthonormal on [e, 1]."""
    length = 1.0 - root
    scale = 1.0 / np.sqrt(length)
    shape, slope, curvature = _bending(xi, count)
    twist, twist_slope = _modes.torsion_shapes(xi, torsion_count)
    return (scale * shape, scale / length * slope, scale / length**2 * curvature,
            scale * twist, scale / length * twist_slope)


def _signed(vectors: np.ndarray) -> np.ndarray:
    """Each column with its largest coefficient positive (the cantilever mode's own sign)."""
    index = np.argmax(np.abs(vectors), axis=0)
    return vectors * np.sign(vectors[index, np.arange(vectors.shape[1])])


def _interleaved(flap: np.ndarray, lag: np.ndarray, mass: np.ndarray, count: int):
    """``count`` mass-orthonormal columns from flap 1, lag 1, flap 2, ... (Gram–Schmidt in
    the inner product aᵀ M b, twice for rounding), skipping dependent candidates."""
    chosen = []
    for candidate in (v for pair in zip(flap.T, lag.T) for v in pair):
        v = candidate.copy()
        for _ in range(2):
            for u in chosen:
                v = v - (u @ mass @ v) * u
        norm = np.sqrt(max(float(v @ mass @ v), 0.0))
        if norm < INDEPENDENCE:
            continue
        chosen.append(v / norm)
        if len(chosen) == count:
            break
    if len(chosen) < count:
        raise ParameterError(f"basis = 'blade' finds only {len(chosen)} independent bending "
                             f"shapes in {EXPANSION_MODES} cantilever functions; use fewer modes")
    return np.column_stack(chosen)


@functools.lru_cache(maxsize=32)
def blade_coefficients(sections, root: float, count: int,
                       torsion: bool) -> tuple[np.ndarray, np.ndarray]:
    """The blade's own modes as coefficients of :data:`EXPANSION_MODES` cantilever functions.

    Parameters
    ----------
    sections : Sections or None
        The blade's section table (None: the uniform blade).
    root : float
        The clamp's radius e, the root cutout [R].
    count : int
        N, bending shapes (shared by lag and flap) and torsion modes [-].
    torsion : bool
        Include N torsion modes.

    Returns
    -------
    bending : ndarray, shape (EXPANSION_MODES, count)
        Columns: the bending shapes ψ_k = Σ_i c_ik ψ_i^cantilever, mass-orthonormal [-].
    twist : ndarray, shape (EXPANSION_MODES, count or 0)
        Columns: the lowest torsion modes, ∫ m k_m² ϑ_k ϑ_l = δ_kl times the mean polar
        inertia [-].
    """
    size = EXPANSION_MODES
    return _solve(count, torsion, *_properties(sections, root, size, torsion))


def _properties(sections, root: float, size: int, torsion: bool):
    """The expansion functions and the table's distributions on the eigen-solve's rule."""
    interior = _modes._interior(root, sections.r if sections is not None else None)
    breaks = (0.0,) + tuple((r - root) / (1.0 - root) for r in interior) + (1.0,)
    xi, weights = _modes.composite_nodes(breaks, _modes.panel_nodes(
        breaks, _modes.default_nodes(size)))
    x = root + (1.0 - root) * xi
    weights = (1.0 - root) * weights
    shape, _, curvature, twist, twist_slope = _mapped(xi, root, size, size if torsion else 0)
    if sections is None:  # the uniform blade: its modes are the cantilever modes
        ones = np.ones_like(x)
        return weights, shape, curvature, twist, twist_slope, ones, ones, ones, ones, ones
    r = np.asarray(sections.r)

    def at(name):  # interpolated linearly, as the residual's (sections.py)
        return np.interp(x, r, np.asarray(getattr(sections, name)))

    mass = at("mass")
    polar = mass * (at("mass_radius_flap") ** 2 + at("mass_radius_lag") ** 2)
    return (weights, shape, curvature, twist, twist_slope, mass, at("flap_stiffness"),
            at("lag_stiffness"), at("torsion_stiffness"), polar)


def _matrices(weights, shape, curvature, twist, twist_slope, mass, flap, lag,
              torsion_stiffness, polar):
    """Mass and stiffness of the uncoupled flap, lag and torsion problems in the expansion."""
    bending_mass = (shape * (mass * weights)) @ shape.T
    flap_matrix = (curvature * (flap * weights)) @ curvature.T
    lag_matrix = (curvature * (lag * weights)) @ curvature.T
    # Scaled to the mean polar inertia, so that a uniform blade's torsion modes keep
    # ∫ ϑ² = 1 (the cantilever basis' normalisation) whatever its k_m.
    mean = float(np.sum(polar * weights) / np.sum(weights))
    inertia = (twist * (polar / mean * weights)) @ twist.T
    stiffness = (twist_slope * (torsion_stiffness * weights)) @ twist_slope.T
    return bending_mass, flap_matrix, lag_matrix, inertia, stiffness


@functools.lru_cache(maxsize=32)
def expansion_error(blade, torsion: bool, count: int = 6) -> float:
    """Estimated relative error of the blade's lowest frequencies from the expansion alone.

    The lowest ``count`` non-rotating, in-vacuo frequencies of the uncoupled flap, lag and
    torsion problems together (scaled by the blade's Λ1, Λ2, κ and μ, so that they compare)
    and the lowest torsion frequency, as the roots ``modes = "auto"`` checks, in the first
    2/3 of the :data:`EXPANSION_MODES` functions and in all of them: nested spaces, whose
    Rayleigh–Ritz values fall as functions are added. Their largest relative
    change divided by (3/2)^p − 1 with p = 1, the slowest rate of a table (docs/theory.md
    §16.9, §16.11), so that the estimate errs high [-].
    """
    size = EXPANSION_MODES
    sections = getattr(blade, "sections", None)
    properties = _properties(sections, float(getattr(blade, "root_cutout", 0.0)), size, torsion)
    weights, polar = properties[0], properties[-1]
    mass, flap, lag, inertia, stiffness = _matrices(*properties)
    mean = float(np.sum(polar * weights) / np.sum(weights))
    pairs = [(blade.lambda_flap, flap, mass), (blade.lambda_lag, lag, mass)]
    if torsion:
        pairs.append((blade.kappa / (blade.gyration_radius**2 * mean), stiffness, inertia))
    fewer = (2 * size) // 3
    full, part = [], []
    for scale, matrix, inertia_matrix in pairs:
        for store, n in ((full, size), (part, fewer)):
            store.append(scale * _lowest_modes(matrix[:n, :n], inertia_matrix[:n, :n],
                                               count)[0])
    full, part = np.concatenate(full), np.concatenate(part)
    lowest = list(np.argsort(full, kind="stable")[:count])
    if torsion and 2 * count not in lowest:  # the lowest torsion frequency, checked too
        lowest.append(2 * count)
    change = np.sqrt(part[lowest] / full[lowest]) - 1.0
    return float(np.max(np.abs(change)) / (size / fewer - 1.0))


def _lowest_modes(stiffness, mass, count):
    """The ``count`` lowest modes of K c = λ M c, columns with cᵀ M c = 1, ascending in λ.

    Solved as the largest of M̃ y = (1/λ) K̃ y, K̃ = D K D, M̃ = D M D, D = diag(K)^-1/2:
    the generalized eigen-solver's error is of the order of rounding times the largest
    eigenvalue, here 1/λ₁, so that the lowest modes come out to rounding (solved directly,
    the range λ_max/λ₁ ≈ 1e10 of the expansion would cost them about 1e-6 of a shape).
    """
    from ..blas_threads import scipy_linalg  # scipy's BLAS on the threads in force

    eigh = scipy_linalg().eigh
    scale = 1.0 / np.sqrt(np.diag(stiffness))
    size = stiffness.shape[0]
    values, vectors = eigh(scale[:, None] * mass * scale[None, :],
                           scale[:, None] * stiffness * scale[None, :],
                           subset_by_index=(size - count, size - 1))
    vectors = scale[:, None] * vectors[:, ::-1]
    norms = np.sqrt(np.einsum("ik,ij,jk->k", vectors, mass, vectors))
    return 1.0 / values[::-1], vectors / norms


def _solve(count, torsion, *properties):
    """The coefficient matrices of :func:`blade_coefficients` from :func:`_properties`."""
    mass, flap, lag, inertia, stiffness = _matrices(*properties)
    modes = [_signed(_lowest_modes(matrix, mass, count)[1]) for matrix in (flap, lag)]
    bending = _interleaved(modes[0], modes[1], mass, count)
    if not torsion:
        return _frozen(bending), _frozen(np.zeros((mass.shape[0], 0)))
    return _frozen(bending), _frozen(_signed(_lowest_modes(stiffness, inertia, count)[1]))


def _frozen(array):
    array = np.ascontiguousarray(array, dtype=float)
    array.setflags(write=False)
    return array


def blade_basis(blade, count: int, torsion: bool = True, nodes: int | None = None) -> ModeBasis:
    """The Galerkin basis of the blade's own non-rotating modes (``basis = "blade"``).

    Parameters
    ----------
    blade : Blade
        The blade; its section table (if any) and ``root_cutout`` decide the modes.
    count : int
        N, bending shapes shared by lag and flap, and torsion modes, 1 to 40 [-].
    torsion : bool
        Include N torsion modes (False: torsionally rigid).
    nodes : int, optional
        Quadrature nodes of the residual (default :data:`RESIDUAL_NODES`).

    Returns
    -------
    ModeBasis
        On the nodes, weights and running integrals of the cantilever basis of the same
        arguments (:func:`~hingeless.model.modes.elastic_basis`), with the shapes, slopes,
        curvatures, tip and 0.75 R values of the blade's modes. The same table, cutout and
        arguments give the same, shared object (the points of a sweep share it).
    """
    count = _modes._check_modes(count)
    nodes = RESIDUAL_NODES if nodes is None else int(nodes)
    return _blade_basis(getattr(blade, "sections", None),
                        float(getattr(blade, "root_cutout", 0.0)), count, bool(torsion), nodes)


@functools.lru_cache(maxsize=32)
def _blade_basis(sections, root: float, count: int, torsion: bool, nodes: int) -> ModeBasis:
    grid = _modes.elastic_basis(1, torsion=False, nodes=nodes, root=root,
                                stations=sections.r if sections is not None else None)
    bending, twist_coefficients = blade_coefficients(sections, root, count, torsion)
    size = EXPANSION_MODES
    n_twist = count if torsion else 0
    xi = (grid.x - root) / (1.0 - root)
    shape, slope, curvature, twist, twist_slope = _mapped(xi, root, size, size if torsion else 0)
    ends = np.array([1.0, (0.75 - root) / (1.0 - root)])
    tip_shape, _, _, end_twist, _ = _mapped(ends, root, size, size if torsion else 0)
    arrays = {
        "shape": bending.T @ shape, "slope": bending.T @ slope,
        "curvature": bending.T @ curvature, "tip_bending": bending.T @ tip_shape[:, 0],
    }
    if torsion:
        arrays.update(twist=twist_coefficients.T @ twist,
                      twist_slope=twist_coefficients.T @ twist_slope,
                      tip_twist=twist_coefficients.T @ end_twist[:, 0],
                      twist_75=twist_coefficients.T @ end_twist[:, 1])
    else:
        empty = np.zeros((0, grid.x.size))
        arrays.update(twist=empty, twist_slope=empty, tip_twist=np.zeros(0),
                      twist_75=np.zeros(0))
    return ModeBasis(kind="elastic", bending_count=count, torsion_count=n_twist,
                     x=grid.x, weights=grid.weights, from_root=grid.from_root,
                     to_tip=grid.to_tip, **{k: _frozen(v) for k, v in arrays.items()})
