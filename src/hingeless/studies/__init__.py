"""Studies at scale: parameter sweeps (their grid points batched by
:mod:`hingeless.analyses.lockstep`) and the seed note's report.

* :mod:`~hingeless.studies.sweeps`: :func:`~hingeless.studies.sweeps.sweep`, in the rooms
  :mod:`~hingeless.studies.grid` (the axes, the specification),
  :mod:`~hingeless.studies.points` (what a point or a chunk computes),
  :mod:`~hingeless.studies.dataset` (the Dataset from the records),
  :mod:`~hingeless.studies.store` (the resumable store) and
  :mod:`~hingeless.studies.scheduler` (the dask scheduler's check);
* :mod:`~hingeless.studies.execution`: where the studies' tasks run (here, the package's one
  process pool, or dask);
* :mod:`~hingeless.studies.seed_report`: the seed note's study as one report (its figures
  drawn by :mod:`hingeless.plots`, the layer below).
"""
