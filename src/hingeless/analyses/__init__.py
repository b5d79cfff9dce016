"""Analyses of one case built on the residual: equilibrium, linear stability, root
tracking, the nonlinear time response, the Campbell diagram, and the user pipeline
(:mod:`.analysis`)."""
