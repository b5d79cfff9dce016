"""Exceptions raised by hingeless.

Every error a user can cause by their input is a :class:`HingelessError`. Each class
also subclasses the matching built-in (``ValueError``, ``RuntimeError``), so callers can
catch either. The message is one line that names the parameter and what is allowed; the
command-line interface prints it and exits with status 2.
"""

from __future__ import annotations

__all__ = [
    "HingelessError",
    "ParameterError",
    "CaseFileError",
    "ConvergenceError",
    "ResourceError",
    "SweepError",
    "WorkerLostError",
    "StoreError",
    "DifferentSweepError",
    "HingelessWarning",
    "BracketError",
]


class HingelessError(Exception):
    """Base class of every error hingeless raises for a user's input or a failed solve."""


class ParameterError(HingelessError, ValueError):
    """A parameter is unknown, missing, of the wrong type or out of its allowed range."""


class CaseFileError(HingelessError, ValueError):
    """A case file cannot be read, is not valid TOML, or has an unknown key."""


class ConvergenceError(HingelessError, RuntimeError):
    """A nonlinear solve (equilibrium Newton iteration, root bracketing) did not converge.

    Attributes
    ----------
    theta : float or None
        Collective pitch at which the solve failed [rad].
    residual : float or None
        Norm of the residual at the last iterate [-].
    iterations : int or None
        Iterations taken.
    reached : list
        What a sweep had solved before the failure, in the order it was asked for (a
        sweep over several pitches sets it: :func:`hingeless.stability_sweep` gives the
        results at the requested pitches it reached, ``None`` at the others); empty
        otherwise.
    """

    def __init__(self, message: str, *, theta=None, residual=None, iterations=None):
        super().__init__(message)
        self.theta = theta
        self.residual = residual
        self.iterations = iterations
        self.reached = []


class ResourceError(HingelessError, MemoryError):
    """A computation would need more memory than is available (estimated before it starts;
    :mod:`hingeless.resources`). The message says what it needs and what is available."""


class SweepError(HingelessError, ValueError):
    """A sweep cannot run as asked (no executor, scheduler unreachable, ...)."""


class WorkerLostError(SweepError):
    """A local worker process of a study ended abruptly (killed from outside, or by the
    system when memory ran out): what a caller that kept some results can say so by."""


class StoreError(HingelessError, ValueError):
    """A sweep's output cannot be created or resumed (exists, belongs to another sweep)."""


class DifferentSweepError(StoreError):
    """A resumed sweep's store or file was made by a different sweep.

    Attributes
    ----------
    found : str
        What was found, e.g. ``"map.nc.parts was made by"`` or ``"map.nc holds the result
        of"`` (the message goes on "a different sweep").
    stored, current : dict
        The specifications (:meth:`hingeless.studies.grid.SweepSpec.to_dict`) of the sweep
        that made it and of the one asked for, so that the command line can name the
        options and files that differ.
    made_with : dict
        Where the stored sweep's grid and θ axis were taken from, as its store recorded it
        (``{"grid": "--grid", "theta": "[sweep]"}``; :meth:`hingeless.studies.store.
        SweepStore.open`); {} where nothing was recorded (a finished file, an older store,
        one made by the library).
    """

    def __init__(self, message: str, *, found: str, stored: dict, current: dict,
                 made_with: dict | None = None):
        super().__init__(message)
        self.found = found
        self.stored = stored
        self.current = current
        self.made_with = dict(made_with or {})


class HingelessWarning(UserWarning):
    """Something the caller should know that is not an error (e.g. fewer worker processes
    than asked for, because there are fewer tasks). The library warns; it never prints."""


class BracketError(HingelessError, ValueError):
    """A root-finding bracket whose ends do not enclose a sign change (Brent's method of the
    critical pitch, :mod:`hingeless.analyses.critical`)."""
