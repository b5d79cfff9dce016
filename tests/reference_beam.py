"""An independent finite-element oracle for the in-vacuo vibration of a rotating blade.

The linear free vibration of a rotating, nonuniform, pretwisted cantilever blade (flap, lag
and torsion; chordwise and flapwise centre-of-mass offsets, tension-centre offsets, root
cutout, precone), about the undeformed
state at a collective pitch θ. It is written from first principles and deliberately shares
nothing with the package (``hingeless``: cantilever-mode Galerkin of a residual written term by
term, docs/theory.md §9–§10):

* **Energy, not equations.** The Lagrangian density is the kinetic energy of the section's
  mass points, ``½∫|Ṙ + Ω×R|² dm`` with ``R = r + η e₂ + ζ e₃`` (the centrifugal potential
  and the Coriolis terms are parts of it), minus the strain energy
  ``½[EI_flap κ_flap² + EI_lag κ_lag² + GJ φ'² + T k_A² φ'²]``. The section frame
  ``(e₁, e₂, e₃)`` is built with the exact trigonometry of the *lag-then-flap* Euler sequence
  (the package uses flap-then-lag) and a pitch ``θ₁ = θ + twist + φ − ∫v''w'`` about the
  tangent (φ' is the torsional curvature minus the pretwist rate). The quadratic part of the
  Lagrangian at the undeformed state is obtained *numerically and exactly* with a
  second-order Taylor arithmetic (value, gradient, Hessian) run through that kinematics; no
  term is written by hand except the strain energy.
* **Inextensibility by its multiplier.** The axial displacement u = −½∫(v'² + w'²) and the
  second-order pitch integral enter the Lagrangian linearly (they are second order); their
  coefficients integrated to the tip give the axial force T(r) (for a blade without offsets
  Ω²c_p²∫_r^R m r' dr', the centrifugal tension with the precone factor) and the matching
  moments, evaluated by Gauss quadrature of the running integrals.
* **The tension centre.** With the tension centre (x_T ahead, z_T along e₃) off the elastic
  axis, the fibre that does not stretch is the tension centre's: the elastic axis stretches
  by ε = x_T k·e₃ − z_T k·e₂, with the curvature k of the same lag-then-flap frame (ζ′ẑ −
  β′e₂′ + θ₁′e₁, the angles' span derivatives in place of their rates), so
  u = ∫(ε − ½(v'² + w'²)). Its second-order part works with the axial force T (by Taylor
  arithmetic as above); its first-order part ∫ε is an axial displacement of first order that
  every term of the kinetic energy in u and u̇ sees (centrifugal, Coriolis, precone), a
  nonlocal coupling assembled with the running integral of the elements' shape functions.
  The terms of second order in the offsets (u̇², the centrifugal u², x_I x_T) are left out,
  as in the package.
* **Finite elements.** Hermite-cubic elements in lag and flap, quadratic Lagrange elements
  in torsion, element matrices by Gauss quadrature (6 points) of the linearly interpolated
  section properties, mesh nodes at every table station; clamped at the root cutout.
  ``scipy.linalg.eigh``: of (K, M) without gyroscopic terms, of the Hermitian pencil of the
  first-order form with them (precone, offsets).

Rotary inertia (``rotary``): ``"full"`` keeps the whole section inertia (k_m1, k_m2) in the
kinetic energy, including the O(μ²) bending rotary inertia and gyroscopic terms that the
package drops (docs/theory.md §6); ``"twist"`` keeps of it only what the package keeps, the
twist inertia ½ m k_m² φ̇² and the propeller potential at the structural pitch θ + twist + φ
(the cg-offset terms ``m e V₀·(ω×e₂)`` are kept in full in both, and the tension–torsion
takes the whole axial force in both).

Units: any consistent set. Nondimensional (docs/theory.md §1: R = 1, m = 1, Ω = 1, the
stiffnesses Λ, κ) gives frequencies per rev; SI tables with the rotor speed in rad/s give
rad/s, divided by Ω for per rev (the reference mass cancels). With ``rotor_speed = 0`` the
frequencies are in rad/s of the stiffnesses' time unit.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import eigh

__all__ = ["BeamBlade", "Vibration", "uniform_blade", "sections_blade", "vibration", "extrapolated"]


# --------------------------------------------------------------------------------------------
# Second-order Taylor arithmetic: value, gradient and Hessian at P points in n variables.


class _Q:
    __slots__ = ("v", "g", "h")
    __array_ufunc__ = None  # ndarray * _Q defers to _Q.__rmul__

    def __init__(self, v, g, h):
        self.v, self.g, self.h = v, g, h

    @staticmethod
    def constant(c, P, n, second=True):
        return _Q(np.broadcast_to(np.asarray(c, float), (P,)).copy(), np.zeros((P, n)),
                  np.zeros((P, n, n)) if second else None)

    def _lift(self, other):
        if isinstance(other, _Q):
            return other
        P, n = self.g.shape
        return _Q.constant(other, P, n, self.h is not None)

    def __add__(self, other):
        other = self._lift(other)
        return _Q(self.v + other.v, self.g + other.g,
                  None if self.h is None else self.h + other.h)

    __radd__ = __add__

    def __neg__(self):
        return _Q(-self.v, -self.g, None if self.h is None else -self.h)

    def __sub__(self, other):
        return self + (-self._lift(other))

    def __rsub__(self, other):
        return self._lift(other) - self

    def __mul__(self, other):
        if not isinstance(other, _Q):
            c = np.asarray(other, float)
            h = None if self.h is None else (self.h * c[..., None, None] if c.ndim
                                             else self.h * c)
            return _Q(self.v * c, self.g * c[..., None] if c.ndim else self.g * c, h)
        gradient = self.v[:, None] * other.g + other.v[:, None] * self.g
        if self.h is None:
            return _Q(self.v * other.v, gradient, None)
        outer = self.g[:, :, None] * other.g[:, None, :]
        return _Q(self.v * other.v, gradient,
                  self.v[:, None, None] * other.h + other.v[:, None, None] * self.h
                  + outer + outer.transpose(0, 2, 1))

    __rmul__ = __mul__

    def __truediv__(self, other):
        return self * _apply(self._lift(other), lambda x: 1 / x, lambda x: -1 / x**2,
                             lambda x: 2 / x**3)


def _apply(a, f0, f1, f2):
    x = a.v
    d1 = f1(x)
    if a.h is None:
        return _Q(f0(x), d1[:, None] * a.g, None)
    d2 = f2(x)
    return _Q(f0(x), d1[:, None] * a.g,
              d1[:, None, None] * a.h + d2[:, None, None] * a.g[:, :, None] * a.g[:, None, :])


def _sin(a):
    return _apply(a, np.sin, np.cos, lambda x: -np.sin(x))


def _cos(a):
    return _apply(a, np.cos, lambda x: -np.sin(x), lambda x: -np.cos(x))


def _sqrt(a):
    return _apply(a, np.sqrt, lambda x: 0.5 / np.sqrt(x), lambda x: -0.25 * x**-1.5)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _scale(c, a):
    return (c * a[0], c * a[1], c * a[2])


def _plus(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


# --------------------------------------------------------------------------------------------
# The blade.


_OPTIONAL_OFFSETS = ("cg_offset_flap", "tension_offset", "tension_offset_flap")


@dataclass(frozen=True)
class BeamBlade:
    """Section properties at stations, linearly interpolated in between.

    Parameters
    ----------
    r : array_like
        Stations, distance from the rotation axis along the (preconed) blade, increasing,
        from the clamped root (the root cutout) to the tip [length].
    mass : array_like
        Mass per unit length m [mass/length].
    flap_stiffness, lag_stiffness : array_like
        EI about the flapwise and edgewise principal axes [force length²].
    torsion_stiffness : array_like
        GJ [force length²].
    mass_radius_flap, mass_radius_lag : array_like
        k_m1 (about the chord) and k_m2 (about the normal to the chord), about the elastic
        axis, so that k_m2² contains the offset's share e² [length].
    tension_radius : array_like
        k_A [length].
    twist : array_like
        Pretwist, added to the collective pitch [rad].
    cg_offset : array_like
        Centre of mass ahead of (toward the leading edge of) the elastic axis, e [length].
    precone : float
        β_pc, the blade axis tilted up from the disk plane at the rotation axis [rad].
    mass_radius : array_like, optional
        k_m, about the elastic axis; default √(k_m1² + k_m2²) at the stations. Not used: the
        twist inertia is m (k_m1² + k_m2²) of the interpolated radii, between stations too
        (a linearly interpolated k_m differs from it when k_m1/k_m2 varies along the span).
    cg_offset_flap : array_like, optional
        Centre of mass along the normal e₃ to the chord (up at zero pitch); default 0
        [length].
    tension_offset, tension_offset_flap : array_like, optional
        Tension centre ahead of the elastic axis and along e₃; default 0 [length].
    """

    r: np.ndarray
    mass: np.ndarray
    flap_stiffness: np.ndarray
    lag_stiffness: np.ndarray
    torsion_stiffness: np.ndarray
    mass_radius_flap: np.ndarray
    mass_radius_lag: np.ndarray
    tension_radius: np.ndarray
    twist: np.ndarray
    cg_offset: np.ndarray
    precone: float = 0.0
    mass_radius: np.ndarray | None = None
    cg_offset_flap: np.ndarray | None = None
    tension_offset: np.ndarray | None = None
    tension_offset_flap: np.ndarray | None = None

    def __post_init__(self):
        r = np.asarray(self.r, float)
        for name in _OPTIONAL_OFFSETS:
            if getattr(self, name) is None:
                object.__setattr__(self, name, 0.0)
        if self.mass_radius is None:
            k1 = np.broadcast_to(np.asarray(self.mass_radius_flap, float), r.shape)
            k2 = np.broadcast_to(np.asarray(self.mass_radius_lag, float), r.shape)
            object.__setattr__(self, "mass_radius", np.hypot(k1, k2))
        for name in ("r", "mass", "flap_stiffness", "lag_stiffness", "torsion_stiffness",
                     "mass_radius_flap", "mass_radius_lag", "tension_radius", "twist",
                     "cg_offset", "mass_radius") + _OPTIONAL_OFFSETS:
            value = np.broadcast_to(np.asarray(getattr(self, name), float), r.shape).copy()
            object.__setattr__(self, name, value)
        if r.size < 2 or np.any(np.diff(r) <= 0):
            raise ValueError("stations r must increase")

    @property
    def root(self) -> float:
        return float(self.r[0])

    @property
    def tip(self) -> float:
        return float(self.r[-1])

    def at(self, x):
        """Properties interpolated linearly at the points ``x``, as a dict of arrays."""
        names = ("mass", "flap_stiffness", "lag_stiffness", "torsion_stiffness",
                 "mass_radius_flap", "mass_radius_lag", "tension_radius", "twist", "cg_offset",
                 "mass_radius") + _OPTIONAL_OFFSETS
        return {name: np.interp(x, self.r, getattr(self, name)) for name in names}

    @property
    def has_tension_offset(self) -> bool:
        return bool(np.any(self.tension_offset != 0.0) or np.any(self.tension_offset_flap != 0.0))


def uniform_blade(lambda_flap, lambda_lag, kappa, gyration_radius=0.025, trapeze_ratio=1.5,
                  gyration_ratio=0.0, precone=0.0, cg_offset=0.0, twist=(0.0, 0.0),
                  root=0.0, cg_offset_flap=0.0, tension_offset=0.0, tension_offset_flap=0.0):
    """The nondimensional uniform blade of docs/theory.md §1 (R = 1, m = 1, Ω = 1).

    ``gyration_ratio`` is k_m1/k_m2, ``trapeze_ratio`` (k_A/k_m)²; ``twist`` is the pretwist
    at the root and the tip (linear) [rad]; ``cg_offset`` is e/R; ``root`` the cutout x₀;
    ``cg_offset_flap``, ``tension_offset``, ``tension_offset_flap`` z_I, x_T, z_T [R].
    """
    k2 = gyration_radius**2 / (1.0 + gyration_ratio**2)
    return BeamBlade(r=np.array([root, 1.0]), mass=1.0, flap_stiffness=lambda_flap,
                     lag_stiffness=lambda_lag, torsion_stiffness=kappa,
                     mass_radius_flap=np.sqrt(k2) * gyration_ratio,
                     mass_radius_lag=np.sqrt(k2),
                     tension_radius=gyration_radius * np.sqrt(trapeze_ratio),
                     twist=np.asarray(twist, float), cg_offset=cg_offset, precone=precone,
                     cg_offset_flap=cg_offset_flap, tension_offset=tension_offset,
                     tension_offset_flap=tension_offset_flap)


def sections_blade(columns: dict, precone: float = 0.0) -> BeamBlade:
    """A blade from a section table with the case-file column names (SI or any units)."""
    zeros = np.zeros(len(columns["r"]))
    return BeamBlade(r=columns["r"], mass=columns["mass"],
                     flap_stiffness=columns["flap_stiffness"],
                     lag_stiffness=columns["lag_stiffness"],
                     torsion_stiffness=columns["torsion_stiffness"],
                     mass_radius_flap=columns["mass_radius_flap"],
                     mass_radius_lag=columns["mass_radius_lag"],
                     tension_radius=columns["tension_radius"],
                     twist=columns.get("twist", zeros), cg_offset=columns.get("cg_offset", zeros),
                     precone=precone, mass_radius=columns.get("mass_radius"),
                     **{name: columns[name] for name in _OPTIONAL_OFFSETS if name in columns})


# --------------------------------------------------------------------------------------------
# The quadratic Lagrangian density at the undeformed state.

# Taylor variables: first-order displacements and rates, then the second-order ones.
_V, _VP, _W, _WP, _PH, _VD, _VPD, _WD, _WPD, _PHD, _U, _UD, _I, _ID = range(14)
# Local field vector z (and its rate): v, v', v'', w, w', w'', φ, φ'.
_DISP = {_V: 0, _VP: 1, _W: 3, _WP: 4, _PH: 6}
_RATE = {_VD: 0, _VPD: 1, _WD: 3, _WPD: 4, _PHD: 6}


def _kinetic(x, props, theta, speed, precone, rotary, second=True):
    """Value, gradient and (if ``second``) Hessian of the kinetic energy density at x."""
    P, n = len(x), 14
    var = [_Q(np.zeros(P), np.tile(np.eye(n)[k], (P, 1)),
              np.zeros((P, n, n)) if second else None) for k in range(n)]
    v, vp, w, wp, ph, vd, vpd, wd, wpd, phd, u, ud, integral, integral_d = var
    m = props["mass"]
    e = props["cg_offset"]
    f = props.get("cg_offset_flap", 0.0)  # the flapwise c.g. (optional)
    k1s = props["mass_radius_flap"] ** 2
    k2s = props["mass_radius_lag"] ** 2
    pitch = theta + props["twist"]
    spin = (speed * np.sin(precone), 0.0, speed * np.cos(precone))
    spin = tuple(_Q.constant(c, P, n, second) for c in spin)

    # lag-then-flap Euler angles: sin β = w', sin ζ = v'/cos β (exact)
    sb = wp
    cb = _sqrt(1.0 - wp * wp)
    sz = vp / cb
    cz = _sqrt(1.0 - sz * sz)
    zero = _Q.constant(0.0, P, n, second)
    e1 = (cb * cz, cb * sz, sb)
    e2p = (-sz, cz, zero)
    e3p = (-sb * cz, -sb * sz, cb)
    th1 = ph + integral + pitch
    c1, s1 = _cos(th1), _sin(th1)
    e2 = _plus(_scale(c1, e2p), _scale(s1, e3p))
    e3 = _plus(_scale(-s1, e2p), _scale(c1, e3p))
    beta_rate = wpd / cb
    sz_rate = vpd / cb + vp * wp * wpd / (cb * cb * cb)
    zeta_rate = sz_rate / cz
    relative = _plus(_plus((zero, zero, zeta_rate), _scale(-beta_rate, e2p)),
                     _scale(phd + integral_d, e1))
    omega = _plus(spin, relative)

    position = (u + x, v, w)
    velocity = _plus((ud, vd, wd), _cross(spin, position))
    a = _cross(omega, e2)
    b = _cross(omega, e3)
    energy = (0.5 * m * _dot(velocity, velocity) + m * e * _dot(velocity, a)
              + m * f * _dot(velocity, b))
    if rotary == "full":
        energy = energy + 0.5 * m * (k2s * _dot(a, a) + k1s * _dot(b, b))
    elif rotary == "twist":
        structural = ph + pitch
        cs, ss = _cos(structural), _sin(structural)
        e2s = (zero, cs, ss)
        e3s = (zero, -ss, cs)
        a_s, b_s = _cross(spin, e2s), _cross(spin, e3s)
        energy = energy + 0.5 * m * ((k1s + k2s) * phd * phd + k2s * _dot(a_s, a_s)
                                     + k1s * _dot(b_s, b_s))
    else:
        raise ValueError(f"rotary must be 'full' or 'twist', got {rotary!r}")
    return energy


def _stretch(x, props, theta, second=True):
    """The elastic axis's stretch ε = x_T k·e₃ − z_T k·e₂ when the tension centre's fibre
    does not stretch, as a Taylor polynomial in the local fields z = (v, v', v'', w, w', w'',
    φ, φ') at the undeformed state (value, gradient and, if ``second``, Hessian)."""
    P, n = len(x), 8
    z = [_Q(np.zeros(P), np.tile(np.eye(n)[k], (P, 1)),
            np.zeros((P, n, n)) if second else None) for k in range(n)]
    vp, vpp, wp, wpp, ph = z[1], z[2], z[4], z[5], z[6]
    zero = _Q.constant(0.0, P, n, second)
    # the frame of _kinetic: lag-then-flap angles, sin β = w', sin ζ = v'/cos β
    cb = _sqrt(1.0 - wp * wp)
    sz = vp / cb
    cz = _sqrt(1.0 - sz * sz)
    e2p = (-sz, cz, zero)
    e3p = (-wp * cz, -wp * sz, cb)
    th1 = ph + theta + props["twist"]
    c1, s1 = _cos(th1), _sin(th1)
    e2 = _plus(_scale(c1, e2p), _scale(s1, e3p))
    e3 = _plus(_scale(-s1, e2p), _scale(c1, e3p))
    # the curvature: ζ'ẑ − β'e₂' (+ θ₁'e₁, normal to e₂ and e₃), the span derivatives
    beta_slope = wpp / cb
    zeta_slope = (vpp / cb + vp * wp * wpp / (cb * cb * cb)) / cz
    curvature = _plus((zero, zero, zeta_slope), _scale(-beta_slope, e2p))
    return (props["tension_offset"] * _dot(curvature, e3)
            - props["tension_offset_flap"] * _dot(curvature, e2))


def _gauss(count):
    nodes, weights = np.polynomial.legendre.leggauss(count)
    return 0.5 * (nodes + 1.0), 0.5 * weights


@dataclass
class _Mesh:
    nodes: np.ndarray
    gauss: int = 6
    xi: np.ndarray = field(init=False)
    wt: np.ndarray = field(init=False)

    def __post_init__(self):
        self.xi, self.wt = _gauss(self.gauss)

    def points(self):
        """Gauss points (elements × gauss) and weights (with the Jacobian)."""
        a, h = self.nodes[:-1, None], np.diff(self.nodes)[:, None]
        return a + h * self.xi, h * self.wt


def _mesh(blade: BeamBlade, elements: int) -> np.ndarray:
    """Nodes: every station, each interval split evenly, about ``elements`` in all."""
    span = blade.tip - blade.root
    nodes = [blade.root]
    for a, b in zip(blade.r[:-1], blade.r[1:]):
        count = max(1, int(round(elements * (b - a) / span)))
        nodes.extend(np.linspace(a, b, count + 1)[1:])
    return np.array(nodes)


def _tail(function, mesh: _Mesh, x):
    """∫_x^tip of ``function`` (points (N,) → values (N, k)) at the Gauss points x (E, G).

    Returns (E, G, k): the element's own part by a Gauss rule on [x, element end], the
    elements outboard by their Gauss rules."""
    nodes = mesh.nodes
    xg, wg = mesh.points()
    values = function(xg.ravel())
    per_element = (values.reshape(xg.shape + (-1,)) * wg[..., None]).sum(axis=1)
    outboard = np.concatenate([np.cumsum(per_element[::-1], axis=0)[::-1][1:],
                               np.zeros((1, values.shape[1]))])
    lengths = nodes[1:, None] - x
    sub = x[..., None] + lengths[..., None] * mesh.xi  # (E, G, G)
    partial = (function(sub.ravel()).reshape(sub.shape + (-1,))
               * mesh.wt[:, None]).sum(axis=-2) * lengths[..., None]
    return partial + outboard[:, None, :]


def _hermite(xi, h):
    """Hermite cubic shapes on [0, 1] and their x-derivatives: (4,), (4,), (4,) per point."""
    n = np.stack([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
                  3 * xi**2 - 2 * xi**3, h * (-xi**2 + xi**3)], axis=-1)
    d = np.stack([-6 * xi + 6 * xi**2, h * (1 - 4 * xi + 3 * xi**2), 6 * xi - 6 * xi**2,
                  h * (-2 * xi + 3 * xi**2)], axis=-1) / h
    dd = np.stack([-6 + 12 * xi, h * (-4 + 6 * xi), 6 - 12 * xi, h * (-2 + 6 * xi)],
                  axis=-1) / h**2
    return n, d, dd


def _lagrange2(xi, h):
    n = np.stack([2 * (xi - 0.5) * (xi - 1), -4 * xi * (xi - 1), 2 * xi * (xi - 0.5)], axis=-1)
    d = np.stack([4 * xi - 3, -8 * xi + 4, 4 * xi - 1], axis=-1) / h
    return n, d


@dataclass(frozen=True)
class Vibration:
    """Roots of the oracle.

    Attributes
    ----------
    frequency : ndarray
        ω, ascending [per rev of ``rotor_speed``; rad per time unit if it is 0].
    label : ndarray of str
        ``"lag"``, ``"flap"`` or ``"torsion"``: the largest kinetic-energy share.
    share : ndarray, shape (modes, 3)
        Kinetic-energy shares (lag, flap, torsion) with the mass blocks.
    dofs : int
        Free degrees of freedom.
    """

    frequency: np.ndarray
    label: np.ndarray
    share: np.ndarray
    dofs: int

    def of(self, label: str, count: int = 3) -> np.ndarray:
        """The lowest ``count`` frequencies labelled ``label``."""
        return self.frequency[self.label == label][:count]


def matrices(blade: BeamBlade, *, theta=0.0, rotor_speed=1.0, coupling=1.0, elements=60,
             rotary="twist", gauss=6):
    """Mass, gyroscopic and stiffness matrices (free dofs), and the dof directions."""
    mesh = _Mesh(_mesh(blade, elements), gauss)
    nodes = mesh.nodes
    E = len(nodes) - 1
    xg, wg = mesh.points()
    h = np.diff(nodes)
    precone = blade.precone

    def kinetic(x, second):
        return _kinetic(x, blade.at(x), theta, rotor_speed, precone, rotary, second)

    hess = kinetic(xg.ravel(), True).h.reshape(E, len(mesh.xi), 14, 14)
    # ∫_x^tip of ∂L/∂u (the axial force T), ∂L/∂I, ∂L/∂İ, ∂L/∂u̇
    tails = _tail(lambda x: kinetic(x, False).g[:, [_U, _I, _ID, _UD]], mesh, xg)
    axial, pitch_moment, pitch_rate, axial_rate = np.moveaxis(tails, -1, 0)
    # The tension–torsion with the whole axial force about the undeformed state: the
    # centrifugal T₀ and, with precone and a cg offset, −Ω²c_p s_p ∫m e sin ϑ (the package
    # keeps that share too since issue 21, docs/theory.md §16.4).
    trapeze = axial

    props = blade.at(xg)
    angle = coupling * theta + props["twist"]
    c, s = np.cos(angle), np.sin(angle)
    l1, l2 = props["flap_stiffness"], props["lag_stiffness"]
    # D in the order (w'', v''), docs/theory.md §5
    d_ww = l1 * c**2 + l2 * s**2
    d_vv = l1 * s**2 + l2 * c**2
    d_wv = (l2 - l1) * s * c

    # local matrices over z = (v, v', v'', w, w', w'', φ, φ')
    P = (E, len(mesh.xi))
    mloc = np.zeros(P + (8, 8))
    aloc = np.zeros(P + (8, 8))
    kloc = np.zeros(P + (8, 8))
    for i, zi in _RATE.items():
        for j, zj in _RATE.items():
            mloc[..., zi, zj] = hess[..., i, j]
        for j, zj in _DISP.items():
            aloc[..., zi, zj] = hess[..., i, j]
    for i, zi in _DISP.items():
        for j, zj in _DISP.items():
            kloc[..., zi, zj] = -hess[..., i, j]
    kloc[..., 1, 1] += axial
    kloc[..., 4, 4] += axial
    kloc[..., 2, 4] += pitch_moment  # L ∋ −T_I v''w' (θ₁ ∋ −∫v''w')
    kloc[..., 4, 2] += pitch_moment
    aloc[..., 2, 4] -= pitch_rate  # L ∋ −T_İ (v̇''w' + v''ẇ')
    aloc[..., 4, 2] -= pitch_rate
    aloc[..., 1, 1] -= axial_rate  # L ∋ −T_u̇ (v'v̇' + w'ẇ'): symmetric, no force
    aloc[..., 4, 4] -= axial_rate
    kloc[..., 5, 5] += d_ww
    kloc[..., 2, 2] += d_vv
    kloc[..., 5, 2] += d_wv
    kloc[..., 2, 5] += d_wv
    kloc[..., 7, 7] += props["torsion_stiffness"] + trapeze * props["tension_radius"] ** 2

    # dofs: v (2 per node), w (2 per node), φ (end nodes and mid-nodes)
    nv = 2 * (E + 1)
    nphi = 2 * E + 1
    total = 2 * nv + nphi
    M = np.zeros((total, total))
    A = np.zeros((total, total))
    K = np.zeros((total, total))
    for k in range(E):
        hn, hd, hdd = _hermite(mesh.xi, h[k])
        ln, ld = _lagrange2(mesh.xi, h[k])
        bend = np.arange(2 * k, 2 * k + 4)
        dofs = np.concatenate([bend, nv + bend, 2 * nv + np.arange(2 * k, 2 * k + 3)])
        B = np.zeros((len(mesh.xi), 8, 11))
        B[:, 0, 0:4], B[:, 1, 0:4], B[:, 2, 0:4] = hn, hd, hdd
        B[:, 3, 4:8], B[:, 4, 4:8], B[:, 5, 4:8] = hn, hd, hdd
        B[:, 6, 8:11], B[:, 7, 8:11] = ln, ld
        weights = wg[k][:, None, None]
        Bt = B.transpose(0, 2, 1)
        index = np.ix_(dofs, dofs)
        M[index] += (weights * Bt @ mloc[k] @ B).sum(axis=0)
        A[index] += (weights * Bt @ aloc[k] @ B).sum(axis=0)
        K[index] += (weights * Bt @ kloc[k] @ B).sum(axis=0)
    if blade.has_tension_offset:
        def axis_kinetic(x, second):  # the mass at the elastic axis: no x_I x_T products
            props = dict(blade.at(x), cg_offset=0.0 * x, cg_offset_flap=0.0 * x)
            return _kinetic(x, props, theta, rotor_speed, precone, rotary, second)

        _tension_centre(blade, mesh, theta, axis_kinetic, axial, M, A, K)
    clamped = [0, 1, nv, nv + 1, 2 * nv]
    free = np.setdiff1d(np.arange(total), clamped)
    direction = np.array(["lag"] * nv + ["flap"] * nv + ["torsion"] * nphi)[free]
    M, A, K = (X[np.ix_(free, free)] for X in (M, A, K))
    return M, A - A.T, 0.5 * (K + K.T), direction, K


def _element_fields(k, xi, h, nv):
    """The local fields z (8) at local coordinates ``xi`` of element k as rows over the
    global dofs: (len(xi), 8, total)."""
    E = (nv - 2) // 2
    total = 2 * nv + 2 * E + 1
    hn, hd, hdd = _hermite(xi, h)
    ln, ld = _lagrange2(xi, h)
    bend = np.arange(2 * k, 2 * k + 4)
    out = np.zeros((len(xi), 8, total))
    out[:, 0, bend], out[:, 1, bend], out[:, 2, bend] = hn, hd, hdd
    out[:, 3, nv + bend], out[:, 4, nv + bend], out[:, 5, nv + bend] = hn, hd, hdd
    torsion = 2 * nv + np.arange(2 * k, 2 * k + 3)
    out[:, 6, torsion], out[:, 7, torsion] = ln, ld
    return out


def _tension_centre(blade, mesh, theta, kinetic, axial, M, A, K):
    """Add the tension centre's terms to the global M, A (gyroscopic, before A − Aᵀ), K.

    The second-order stretch works with the axial force T (``axial`` at the Gauss points):
    L ∋ T ε⁽²⁾. The first-order axial displacement u⁽¹⁾ = ∫ε⁽¹⁾ and its rate enter every
    term of the kinetic energy linear in u and u̇: L ∋ (∂²L/∂u∂z) u z + (∂²L/∂u̇∂z) u̇ z and
    the same with the rates ż, from its Hessian at the undeformed state (``kinetic``: that of
    the mass at the elastic axis, the products of x_T with the c.g. offsets left out).
    """
    nodes, xi, wt = mesh.nodes, mesh.xi, mesh.wt
    E, G = len(nodes) - 1, len(xi)
    nv = 2 * (E + 1)
    h = np.diff(nodes)
    xg, wg = mesh.points()

    def gradient(x):  # ε⁽¹⁾ = gradient · z at the points x
        return _stretch(x, blade.at(x), theta, second=False).g

    running = np.zeros(M.shape[0])
    for k in range(E):
        fields = _element_fields(k, xi, h[k], nv)  # (G, 8, total)
        stretch = _stretch(xg[k], blade.at(xg[k]), theta)
        hess = kinetic(xg[k], True).h
        for g in range(G):
            # u⁽¹⁾ at the Gauss point: the elements inboard, and the element's own part
            # by a Gauss rule on [node, point]
            sub = xi[g] * xi
            length = h[k] * xi[g]
            inner = np.einsum("j,jz,jzt->t", length * wt, gradient(nodes[k] + h[k] * sub),
                              _element_fields(k, sub, h[k], nv))
            u_row = running + inner
            z = fields[g]  # (8, total)
            w = wg[k, g]
            # T ε⁽²⁾: K ∋ −T ∂²ε
            K -= w * axial[k, g] * (z.T @ stretch.h[g] @ z)
            u_disp = np.zeros(8)
            u_rate = np.zeros(8)
            ud_disp = np.zeros(8)
            ud_rate = np.zeros(8)
            for j, zj in _DISP.items():
                u_disp[zj] = hess[g, _U, j]
                ud_disp[zj] = hess[g, _UD, j]
            for j, zj in _RATE.items():
                u_rate[zj] = hess[g, _U, j]
                ud_rate[zj] = hess[g, _UD, j]
            a = z.T @ u_disp
            K -= w * (np.outer(a, u_row) + np.outer(u_row, a))
            A += w * (np.outer(z.T @ u_rate, u_row) + np.outer(u_row, z.T @ ud_disp))
            b = z.T @ ud_rate
            M += w * (np.outer(b, u_row) + np.outer(u_row, b))
        running = running + np.einsum("j,jz,jzt->t", h[k] * wt, gradient(xg[k]), fields)


def vibration(blade: BeamBlade, *, theta=0.0, rotor_speed=1.0, coupling=1.0, elements=60,
              rotary="twist", count=12) -> Vibration:
    """In-vacuo roots about the undeformed state at pitch θ.

    Parameters
    ----------
    blade : BeamBlade
    theta : float
        Collective pitch θ [rad]; the chord is at θ + twist.
    rotor_speed : float
        Ω [rad per time unit]; 0 for the nonrotating blade.
    coupling : float
        R̄ of ``coupling_model="axes"``: the bending principal axes at R̄θ + twist [-].
    elements : int
        About this many elements over the span (more where stations are dense) [-].
    rotary : {'twist', 'full'}
        The section's rotary inertia: as the package keeps it, or all of it.
    count : int
        Roots returned [-].
    """
    M, G, K, direction, _ = matrices(blade, theta=theta, rotor_speed=rotor_speed,
                                     coupling=coupling, elements=elements, rotary=rotary)
    n = len(M)
    # Jacobi scaling (the slope and torsion dofs differ from the deflections by orders of
    # magnitude), then every mode of (K, M) by the divide-and-conquer solver.
    scale = 1.0 / np.sqrt(np.diag(M))
    M, G, K = (scale[:, None] * X * scale[None, :] for X in (M, G, K))
    values, modes = eigh(K, M, driver="gvd")
    if np.max(np.abs(G), initial=0.0) <= 1e-14 * np.max(np.abs(K)):
        omega, vectors = np.sqrt(values[:count]), modes[:, :count]
    else:
        # In the modal coordinates η of (K, M), with ξ = Ω_k η and the rates u = η̇:
        # ξ̇ = diag(Ω_k) u, u̇ = −diag(Ω_k) ξ − Φᵀ G Φ u, a skew-symmetric system (G is skew),
        # whose roots s = iω are the eigenvalues of the Hermitian matrix −i S.
        natural = np.sqrt(values)
        gyro = modes.T @ G @ modes
        S = np.zeros((2 * n, 2 * n))
        S[:n, n:] = np.diag(natural)
        S[n:, :n] = -np.diag(natural)
        S[n:, n:] = -gyro
        # the spectrum is symmetric (±ω): the lowest ``count`` positive ones are n … n+count−1
        omega, z = eigh(-1j * S, subset_by_index=(n, n + count - 1), driver="evr")
        vectors = modes @ (z[:n] / natural[:, None])
    vectors = scale[:, None] * vectors
    M = M / (scale[:, None] * scale[None, :])
    shares = []
    for vector in vectors.T:
        parts = [np.real(np.conj(vector[direction == d]) @ M[np.ix_(direction == d,
                                                                    direction == d)]
                         @ vector[direction == d]) for d in ("lag", "flap", "torsion")]
        shares.append(np.array(parts) / sum(parts))
    shares = np.array(shares)
    labels = np.array(["lag", "flap", "torsion"])[np.argmax(shares, axis=1)]
    scale = rotor_speed if rotor_speed > 0 else 1.0
    return Vibration(frequency=omega / scale, label=labels, share=shares, dofs=n)


def extrapolated(blade: BeamBlade, *, elements=(30, 60), **settings) -> Vibration:
    """:func:`vibration` on two meshes, Richardson-extrapolated for the h⁴ convergence of the
    elements: f = f₂ + (f₂ − f₁)/15 (the meshes must give the same mode order)."""
    coarse, fine = (vibration(blade, elements=n, **settings) for n in elements)
    if list(coarse.label) != list(fine.label):
        raise ValueError("the two meshes order the modes differently: give more elements")
    ratio = (elements[1] / elements[0]) ** 4
    frequency = fine.frequency + (fine.frequency - coarse.frequency) / (ratio - 1)
    return Vibration(frequency=frequency, label=fine.label, share=fine.share, dofs=fine.dofs)
