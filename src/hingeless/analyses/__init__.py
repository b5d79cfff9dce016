"""Analyses of one case built on the residual: equilibrium, linear stability, the same
analyses for many operating points at once (:mod:`.lockstep`: a θ sweep's segments, a
grid's points), root tracking, the nonlinear time response, the Campbell diagram, and the
user pipeline (:mod:`.analysis`)."""
