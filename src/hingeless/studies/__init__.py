"""Studies at scale: parameter sweeps and stability maps, lockstep batches of operating
points, the resumable store and the dask scheduler."""
