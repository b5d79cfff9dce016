"""Analyses of one case built on the residual, one job to a module:

* equilibrium (:mod:`.equilibrium`: Newton, the continuation of equilibria, ``PathResult``);
* the linear analysis at one θ and its results (:mod:`.linear`: M, C, K, the state matrix,
  the eigen-analysis, the energy fractions, the root order, ``Stability``, ``Root``);
* continuation in θ (:mod:`.continuation`: one step; :mod:`.path`: a path of steps);
* the requests between the algorithms and the engines that answer them (:mod:`.requests`:
  typed requests, the one-point engine, ``run``), and the batch engine (:mod:`.lockstep`:
  many operating points carried together);
* the names of the roots (:mod:`.naming`), the critical pitch (:mod:`.critical`), one case's
  θ sweep (:mod:`.segments`), root tracking (:mod:`.tracking`);
* the nonlinear time response (:mod:`.response`, :mod:`.motion`, :mod:`.response_result`,
  :mod:`.signals`, :mod:`.integrator`), the Campbell diagram (:mod:`.campbell_diagram`),
  mode shapes (:mod:`.mode_shapes`);
* the user pipeline (:mod:`.analysis`); :mod:`.stability` is the documented module
  ``hingeless.stability`` (names re-exported from the rooms).
"""
