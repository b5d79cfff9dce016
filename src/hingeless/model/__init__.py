"""The physics model: parameters and case files, modes, aerodynamics, inflow, the
forward-mode number type and the single nonlinear residual (:mod:`.equations`)."""
