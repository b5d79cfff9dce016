"""Studies at scale: parameter sweeps and stability maps (their grid points batched by
:mod:`hingeless.analyses.lockstep`), the resumable store and the dask scheduler."""
