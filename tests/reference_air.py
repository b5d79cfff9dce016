"""Independent reference model of the elastic hingeless blade in air (hover).

Written from ``docs/theory.md`` (sections 1-11) and the physics specification of issue 11
(quasi-steady with pitch-rate terms, ``steady``, ``coupling_model``), **not** from the
package's ``equations.py`` or ``aerodynamics.py``. It is deliberately built differently
from the package:

* the mode shapes are the textbook cantilever formula (no stable rewriting; fine for the
  one- and two-mode truncations used here) and the torsion sines, written here;
* every span integral is a Gauss-Legendre rule applied directly, and every running
  integral is a *nested* Gauss rule on its own interval: ``∫_0^x f`` is a Gauss rule on
  ``[0, x]`` at each outer node and ``∫_x^1 g`` a Gauss rule on ``[x, 1]`` whose integrand
  ``g`` (the aerodynamic load, itself containing ``∫_0^ξ``) is evaluated on a third,
  innermost grid. No cumulative (spectral) integration matrices are used;
* the bending moments and the coupling moment come from explicit 2×2 matrix algebra
  (``Q``, its derivative, a matrix inverse), not from closed-form entries;
* the linearization is the complex-step derivative of this residual with respect to
  ``q``, ``q̇`` and ``q̈`` (exact to rounding), and the equilibrium is found by
  ``scipy.optimize.root`` on ``(q, λ)`` with the inflow written as ``λ - λ_closed(θ75)``.

Physics included (theory.md §2-9, spec A-C): exact precone trigonometry in the
accelerations, velocities and tension; inextensional foreshortening u and its rate; the
tension T = c_p²(1−x²)/2 + 2c_p∫ₓ¹v̇ − c_p s_p∫ₓ¹w + ∫ₓ¹L_u with the axial aerodynamic load
L_u = −(F₂v′ + F₃w′); the Coriolis terms (2c_p u̇, ∓2s_p ẇ/v̇, the Coriolis tension);
centrifugal softening and the precone load −s_p²w, s_pc_p(x+u); the kinematic pitch
θ₁ = θ + φ + ∫₀ˣw″v′, ω_rel, θ̇₁, the spin ω₁ and its rate; U_T, U_P and their rates to
second order; Greenberg, quasi-steady (with the pitch-rate terms L_Q and the quarter-chord
pitch damping) and steady section loads, resolved as follower loads on the unpitched
section axes; the pitching moment working through δφ and, as moment-to-tip, through the
bending rotations; the bending models "compliance" (S = (1−R̄)D(0)⁻¹ + R̄D(θ+φ)⁻¹) and
"axes" (D(R̄θ+φ)) with their coupling moments on δφ; the propeller moment
μ²p c_p² sin ϑ cos ϑ at ϑ = θ + φ, tension–torsion μ²(k_A/k_m)²c_p²(1−x²)/2, κ, μ²φ̈; and
the uniform momentum inflow at θ + φ(0.75). Not included: rigid torsion, the rigid-blade
model, ``inflow="seed"`` (not needed for the comparisons).

Coordinates are ``q = (V_1..V_N, W_1..W_N, Φ_1..Φ_N)``: lag, flap, torsion, with
``v = Σ V_j ψ_j``, ``w = Σ W_j ψ_j``, ``φ = Σ Φ_j ϑ_j``. The residual rows are the weak
form of theory.md §9 with ``δv = ψ_i``, ``δw = ψ_i``, ``δφ = ϑ_i``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, root

AERO_MODELS = ("greenberg", "quasi-steady", "steady")
COUPLING_MODELS = ("compliance", "axes")


# --------------------------------------------------------------------------- shapes


def cantilever_beta(j):
    """j-th root (j = 1, 2, ...) of ``cos β cosh β = -1`` [-]."""
    mid = (j - 0.5) * math.pi
    return brentq(lambda b: math.cos(b) + 1.0 / math.cosh(b), mid - 0.5, mid + 0.5,
                  xtol=1e-15, rtol=1e-15)


def bending_shape(j, x):
    """Textbook clamped-free mode ψ_j and its first two derivatives at ``x``.

    ψ = cosh βx − cos βx − α (sinh βx − sin βx), α = (sinh β − sin β)/(cosh β + cos β);
    normalized by construction to ∫ψ² = 1 (tip value 2(−1)^{j+1}).
    """
    beta = cantilever_beta(j)
    alpha = (math.sinh(beta) - math.sin(beta)) / (math.cosh(beta) + math.cos(beta))
    bx = beta * np.asarray(x, dtype=float)
    ch, sh, c, s = np.cosh(bx), np.sinh(bx), np.cos(bx), np.sin(bx)
    return (ch - c - alpha * (sh - s),
            beta * (sh + s - alpha * (ch - c)),
            beta**2 * (ch + c - alpha * (sh + s)))


def torsion_shape(j, x):
    """Clamped-free torsion mode ϑ_j = √2 sin γ_j x, γ_j = π(j − ½), and ϑ_j'."""
    g = math.pi * (j - 0.5)
    x = np.asarray(x, dtype=float)
    return math.sqrt(2.0) * np.sin(g * x), math.sqrt(2.0) * g * np.cos(g * x)


def closed_form_inflow(theta75, solidity, lift_slope):
    """Momentum inflow of theory.md §8 (analytic form: |θ| written √(θ²)) [ΩR]."""
    sa = solidity * lift_slope
    mag = np.sqrt(theta75 * theta75)
    return theta75 / mag * sa / 16.0 * (np.sqrt(1.0 + 64.0 * mag / (3.0 * sa)) - 1.0)


# --------------------------------------------------------------------------- parameters


@dataclass(frozen=True)
class AirBlade:
    """The blade data of theory.md §1 (nondimensional), read off any object with the
    package's Blade field names (or given directly)."""

    lambda_flap: float = 0.0105
    lambda_lag: float = 0.1
    kappa: float = 0.001
    precone: float = 0.0
    coupling: float = 1.0
    lock_number: float = 5.0
    solidity: float = 0.1
    chord: float = 0.07854
    lift_slope: float = 2.0 * math.pi
    drag_coefficient: float = 0.01
    gyration_radius: float = 0.025
    trapeze_ratio: float = 1.5
    gyration_ratio: float = 0.0

    @classmethod
    def like(cls, blade):
        """Copy the same-named fields of ``blade``."""
        return cls(**{k: float(getattr(blade, k)) for k in cls.__dataclass_fields__})


# --------------------------------------------------------------------------- model


class AirReference:
    """Nonlinear residual, equilibrium and exact linearization of the blade in air.

    Parameters
    ----------
    blade : AirBlade or object with the Blade field names
    modes : int
        Modes per direction N (1 or 2 are what the tests use).
    aero : {'greenberg', 'quasi-steady', 'steady'}
    coupling_model : {'compliance', 'axes'}
    nodes : int, optional
        Gauss-Legendre nodes of *each* level of the nested rules; default 16 + 4N
        (converged to ~1e-15 for N <= 2: see the tests).
    """

    def __init__(self, blade, modes=1, aero="greenberg", coupling_model="compliance",
                 nodes=None):
        if not isinstance(blade, AirBlade):
            blade = AirBlade.like(blade)
        assert aero in AERO_MODELS and coupling_model in COUPLING_MODELS
        self.blade, self.n, self.aero, self.coupling_model = blade, modes, aero, coupling_model
        t, wt = np.polynomial.legendre.leggauss(16 + 4 * modes if nodes is None else nodes)
        self.t, self.wt = 0.5 * (t + 1.0), 0.5 * wt
        # outer nodes x, mid nodes ξ ∈ [x, 1] and their weights
        x = self.t
        xi = x[:, None] + (1.0 - x[:, None]) * self.t[None, :]
        self.x, self.xi = x, xi
        self.wx = self.wt
        self.wxi = (1.0 - x[:, None]) * self.wt[None, :]
        self.grid_x = self._grid(x)
        self.grid_xi = self._grid(xi)

    # ---- tables of shapes at a point set and at the points of its ∫_0^· rules
    def _tables(self, pts):
        bend = np.array([bending_shape(j, pts) for j in range(1, self.n + 1)])
        tors = np.array([torsion_shape(j, pts) for j in range(1, self.n + 1)])
        # bend: (N, 3, *P) -> (3, N, *P)
        return np.moveaxis(bend, 1, 0), np.moveaxis(tors, 1, 0)

    def _grid(self, pts):
        inner = pts[..., None] * self.t  # Gauss rule on [0, p] for each point p
        return dict(pts=pts, tab=self._tables(pts), inner_tab=self._tables(inner),
                    inner_w=pts[..., None] * self.wt)

    # ---- fields (leading batch axis b)
    @staticmethod
    def _field(coef, table):
        """Σ_j coef[b, j] table[j, ...] -> (B, *P); zero rates are not multiplied out."""
        shape = (coef.shape[0],) + table.shape[1:]
        if not np.any(coef):
            return np.zeros(shape)
        flat = table.reshape(table.shape[0], -1)
        out = coef.real @ flat
        if np.iscomplexobj(coef) and np.any(coef.imag):
            out = out + 1j * (coef.imag @ flat)
        return out.reshape(shape)

    def _fields(self, tab, V, W, P, Vd, Wd, Pd, Vdd, Wdd, Pdd):
        bend, tors = tab
        f = {}
        for name, c in (("v", V), ("w", W), ("vd", Vd), ("wd", Wd), ("vdd", Vdd), ("wdd", Wdd)):
            for k in range(3):
                f[name + str(k)] = self._field(c, bend[k])
        for name, c in (("p", P), ("pd", Pd), ("pdd", Pdd)):
            for k in range(2):
                f[name + str(k)] = self._field(c, tors[k])
        return f

    def _section(self, grid, st, theta, lam):
        """All section quantities at the points of ``grid`` (theory.md §2, §4, §7)."""
        bl = self.blade
        cp, sp = math.cos(bl.precone), math.sin(bl.precone)
        f = self._fields(grid["tab"], *st)
        g = self._fields(grid["inner_tab"], *st)
        wq = grid["inner_w"]

        def run(integrand):  # ∫_0^x by the nested Gauss rule (last axis)
            return np.sum(integrand * wq, axis=-1)

        x = grid["pts"]
        lam = np.reshape(lam, np.shape(lam) + (1,) * x.ndim)  # per batch member
        u = -0.5 * run(g["v1"] ** 2 + g["w1"] ** 2)
        ud = -run(g["v1"] * g["vd1"] + g["w1"] * g["wd1"])
        theta1 = theta + f["p0"] + run(g["w2"] * g["v1"])
        omega_rel = f["pd0"] + run(g["w2"] * g["vd1"] - g["wd1"] * g["v2"])
        omega_rel_d = f["pdd0"] + run(g["wd2"] * g["vd1"] + g["w2"] * g["vdd1"]
                                      - g["wdd1"] * g["v2"] - g["wd1"] * g["vd2"])
        v, v1, vd, vd1, vdd = f["v0"], f["v1"], f["vd0"], f["vd1"], f["vdd0"]
        w, w1, wd, wd1, wdd = f["w0"], f["w1"], f["wd0"], f["wd1"], f["wdd0"]
        theta1_d = omega_rel + wd1 * v1
        omega1 = omega_rel + sp * (1.0 - 0.5 * (v1**2 + w1**2)) + cp * w1
        omega1_d = omega_rel_d + cp * wd1 - sp * (v1 * vd1 + w1 * wd1)
        UT = cp * (x + u) + vd - sp * w + cp * v * v1 - 0.5 * cp * x * v1**2 - lam * sp * v1
        UP = lam * cp + wd + sp * v + cp * v * w1 - lam * sp * w1
        UT_d = (cp * ud + vdd - sp * wd + cp * (vd * v1 + v * vd1) - cp * x * v1 * vd1
                - lam * sp * vd1)
        UP_d = wdd + sp * vd + cp * (vd * w1 + v * wd1) - lam * sp * wd1

        gam6 = bl.lock_number / 6.0
        b = 0.5 * bl.chord
        cda = bl.drag_coefficient / bl.lift_slope
        nc = gam6 * 2.0 * math.pi / bl.lift_slope  # (γ/6)(2π/a)
        if self.aero == "steady":
            wc = UT * theta1 - UP
            normal = 0.0 * UT
            moment = 0.0 * UT
        elif self.aero == "quasi-steady":
            wc = UT * theta1 - UP + b * omega1
            normal = nc * (b / 2) * UT * theta1_d
            moment = -nc * (b**2 / 4) * (UT * theta1_d + UT * omega1)
        else:  # greenberg
            wc = UT * theta1 - UP + b * omega1
            wqc_d = UT_d * theta1 + UT * theta1_d - UP_d
            normal = nc * (b / 2) * (wqc_d + (b / 2) * omega1_d)
            moment = -nc * (b**2 / 4) * (wqc_d + UT * omega1 + 0.75 * b * omega1_d)
        F3 = gam6 * (UT * wc - cda * UT * UP) + normal
        F2 = -gam6 * (UP * wc + cda * UT**2) - theta1 * normal
        return dict(f=f, x=x, u=u, ud=ud, theta1=theta1, F2=F2, F3=F3, Mphi=moment,
                    Lu=-(F2 * v1 + F3 * w1))

    def _bending(self, theta, phi, w2, v2):
        """(M_w, M_v, coupling moment on δφ) of theory.md §5 / spec C, by 2×2 algebra."""
        bl = self.blade
        L = np.array([bl.lambda_flap, bl.lambda_lag])

        def qmat(a):  # Q(ϑ) and dQ/dϑ, shape (2, 2, ...)
            c, s = np.cos(a), np.sin(a)
            return np.array([[c, -s], [s, c]]), np.array([[-s, -c], [c, -s]])

        def sandwich(A, diag, B):  # Aᵀ diag B, entrywise over the trailing axes
            return np.einsum("ki...,k,kj...->ij...", A, diag, B)

        kap = np.array([w2, v2])
        if self.coupling_model == "axes":
            ang = bl.coupling * theta + phi
            Q, dQ = qmat(ang)
            D = sandwich(Q, L, Q)
            dD = sandwich(dQ, L, Q) + sandwich(Q, L, dQ)
            M = np.einsum("ij...,j...->i...", D, kap)
            torque = 0.5 * np.einsum("i...,ij...,j...->...", kap, dD, kap)
            return M[0], M[1], torque
        Rb = bl.coupling
        ang = theta + phi
        Q, dQ = qmat(ang)
        Q0, _ = qmat(0.0 * ang)
        S = (1 - Rb) * sandwich(Q0, 1 / L, Q0) + Rb * sandwich(Q, 1 / L, Q)
        dS = Rb * (sandwich(dQ, 1 / L, Q) + sandwich(Q, 1 / L, dQ))
        det = S[0, 0] * S[1, 1] - S[0, 1] * S[1, 0]
        Sinv = np.array([[S[1, 1], -S[0, 1]], [-S[1, 0], S[0, 0]]]) / det
        M = np.einsum("ij...,j...->i...", Sinv, kap)
        torque = -0.5 * np.einsum("i...,ij...,j...->...", M, dS, M)
        return M[0], M[1], torque

    # ---- residual
    def residual(self, q, qd=None, qdd=None, *, theta, inflow):
        """Residual vector R(q, q̇, q̈; θ, λ) (batched: q may be (B, 3N)); theory.md §9."""
        q = np.atleast_2d(q)
        z = np.zeros_like(q)
        qd = z if qd is None else np.atleast_2d(qd) + z
        qdd = z if qdd is None else np.atleast_2d(qdd) + z
        n, bl = self.n, self.blade
        split = lambda a: (a[:, :n], a[:, n:2 * n], a[:, 2 * n:])  # noqa: E731
        V, W, P = split(q)
        Vd, Wd, Pd = split(qd)
        Vdd, Wdd, Pdd = split(qdd)
        st = (V, W, P, Vd, Wd, Pd, Vdd, Wdd, Pdd)
        cp, sp = math.cos(bl.precone), math.sin(bl.precone)

        s = self._section(self.grid_x, st, theta, inflow)
        m = self._section(self.grid_xi, st, theta, inflow)
        f, x = s["f"], s["x"]
        # tension and moment-to-tip: Gauss rules on [x, 1] of loads evaluated on ξ
        T = (cp**2 * 0.5 * (1 - x**2)
             + np.sum(self.wxi * (2 * cp * m["f"]["vd0"] - cp * sp * m["f"]["w0"] + m["Lu"]),
                      axis=-1))
        mtip = np.sum(self.wxi * m["Mphi"], axis=-1)
        v0, v1, v2, w0, w1, w2 = f["v0"], f["v1"], f["v2"], f["w0"], f["w1"], f["w2"]
        Mw, Mv, torque = self._bending(theta, f["p0"], w2, v2)
        F2, F3 = s["F2"], s["F3"]

        lag0 = (f["vdd0"] - v0 + 2 * cp * s["ud"] - 2 * sp * f["wd0"]
                - F2 * (1 - 0.5 * v1**2))
        lag1 = T * v1 - mtip * w2
        flap0 = (f["wdd0"] + 2 * sp * f["vd0"] + sp * cp * (x + s["u"]) - sp**2 * w0
                 - F3 * (1 - 0.5 * w1**2) + F2 * v1 * w1)
        flap1 = T * w1 + mtip * v2
        mu2 = bl.gyration_radius**2
        r2 = bl.gyration_ratio**2
        pp = (1 - r2) / (1 + r2)
        vt = theta + f["p0"]
        tor0 = (mu2 * f["pdd0"] + mu2 * pp * cp**2 * np.sin(vt) * np.cos(vt) + torque
                - s["Mphi"])
        tor1 = (bl.kappa + mu2 * bl.trapeze_ratio * cp**2 * 0.5 * (1 - x**2)) * f["p1"]

        bend, tors = self.grid_x["tab"]
        w_ = self.wx
        r_lag = (np.einsum("bx,jx,x->bj", lag0, bend[0], w_)
                 + np.einsum("bx,jx,x->bj", lag1, bend[1], w_)
                 + np.einsum("bx,jx,x->bj", Mv, bend[2], w_))
        r_flap = (np.einsum("bx,jx,x->bj", flap0, bend[0], w_)
                  + np.einsum("bx,jx,x->bj", flap1, bend[1], w_)
                  + np.einsum("bx,jx,x->bj", Mw, bend[2], w_))
        r_tor = (np.einsum("bx,jx,x->bj", tor0, tors[0], w_)
                 + np.einsum("bx,jx,x->bj", tor1, tors[1], w_))
        return np.concatenate([r_lag, r_flap, r_tor], axis=1)

    def phi_at(self, q, x):
        """Elastic twist φ(x)."""
        q = np.asarray(q)
        return sum(q[2 * self.n + j] * torsion_shape(j + 1, x)[0] for j in range(self.n))

    def tip(self, q):
        """Tip (w, v, φ)."""
        q = np.asarray(q)
        one = np.array(1.0)
        v = sum(q[j] * bending_shape(j + 1, one)[0] for j in range(self.n))
        w = sum(q[self.n + j] * bending_shape(j + 1, one)[0] for j in range(self.n))
        return float(np.real(w)), float(np.real(v)), float(np.real(self.phi_at(q, one)))

    # ---- static problem in z = (q, λ)
    def static_equations(self, z, theta):
        """Batched static residual (q̇ = q̈ = 0) and inflow balance λ − λ_closed(θ+φ(0.75))."""
        z = np.atleast_2d(z)
        q, lam = z[:, :-1], z[:, -1]
        rows = self.residual(q, theta=theta, inflow=lam)
        if self.blade.lock_number == 0:
            balance = lam
        else:
            th75 = theta + np.array([self.phi_at(qk, 0.75) for qk in q])
            balance = lam - closed_form_inflow(th75, self.blade.solidity,
                                               self.blade.lift_slope)
        return np.concatenate([rows, balance[:, None]], axis=1)

    def equilibrium(self, theta, tol=1e-13, step=0.35):
        """(q, λ) at collective θ by ``scipy.optimize.root`` (hybr, complex-step Jacobian).

        Started from the undeformed blade with the closed-form inflow at θ (continued from
        θ = 0 in steps of at most ``step`` rad when |θ| is larger), then one Newton step
        with the exact Jacobian to polish.
        """
        size = 3 * self.n + 1
        h = 1e-30

        def jac(z, th):
            pert = z[None, :] + 1j * h * np.eye(size)
            return np.imag(self.static_equations(pert, th)).T / h

        z = np.zeros(size)
        steps = max(1, int(math.ceil(abs(theta) / step)))
        for th in np.linspace(0, theta, steps + 1)[1:]:
            if z[-1] == 0 and self.blade.lock_number > 0:
                z[-1] = closed_form_inflow(th, self.blade.solidity, self.blade.lift_slope)
            sol = root(lambda zz: self.static_equations(zz, th)[0].real, z,
                       jac=lambda zz: jac(zz, th), method="hybr", tol=tol)
            self.calls = sol.nfev
            z = sol.x
            z = z - np.linalg.solve(jac(z, th), self.static_equations(z, th)[0].real)
        res = np.max(np.abs(self.static_equations(z, theta)[0]))
        if not res < 1e-11:
            raise RuntimeError(f"reference equilibrium failed at θ={theta}: {res}")
        return z[:-1], z[-1]

    def linearize(self, q, theta, inflow):
        """M, C, K = ∂R/∂q̈, ∂R/∂q̇, ∂R/∂q at (q, 0, 0), by complex step (h = 1e-30)."""
        size = 3 * self.n
        h = 1e-30
        base = np.asarray(q, dtype=complex)[None, :] + np.zeros((size, 1))
        E = 1j * h * np.eye(size)
        zero = np.zeros((size, size))
        K = np.imag(self.residual(base + E, zero, zero, theta=theta, inflow=inflow)).T / h
        C = np.imag(self.residual(base, E, zero, theta=theta, inflow=inflow)).T / h
        M = np.imag(self.residual(base, zero, E, theta=theta, inflow=inflow)).T / h
        return M, C, K
