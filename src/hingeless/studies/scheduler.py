"""Check that an address is a reachable dask.distributed scheduler, quickly.

``distributed.Client`` pointed at something that is not a scheduler (a web server, a
database) can wait for minutes, or read the other side's first bytes as a message length
and try to allocate exabytes. :func:`scheduler_problem` instead opens one comm with a time
limit on everything (connection, handshake and reply), asks the other side who it is
(the ``identity`` operation every dask server answers) and accepts only a scheduler.
"""

from __future__ import annotations

import asyncio
from typing import Any

__all__ = ["scheduler_problem", "parse_timeout"]


def parse_timeout(timeout: Any) -> float:
    """A timeout in seconds from a number or a dask time string (``"10s"``)."""
    if isinstance(timeout, (int, float)) and not isinstance(timeout, bool):
        return float(timeout)
    from dask.utils import parse_timedelta

    return float(parse_timedelta(timeout, default="seconds"))


async def _identity(address: str, timeout: float) -> Any:
    from distributed.comm import connect

    comm = await connect(address, timeout=timeout)
    try:
        await comm.write({"op": "identity", "reply": True})
        return await comm.read()
    finally:
        comm.abort()


def scheduler_problem(address: str, timeout: Any = 10.0) -> str | None:
    """Why ``address`` is not a usable dask scheduler, or None if it is one.

    Parameters
    ----------
    address : str
        E.g. ``"tcp://10.0.0.5:8786"``.
    timeout : float or str
        Limit of the whole check [s], or a dask time string.

    Returns
    -------
    str or None
        A short reason (for a one-line message), or None.
    """
    seconds = parse_timeout(timeout)
    if not isinstance(address, str) or not address.strip():
        return f"the address must be a string such as 'tcp://HOST:8786', got {address!r}"
    try:
        # The connection itself gives up after ``seconds``; the whole exchange (a server
        # that accepts but never answers in dask's protocol) a moment later.
        reply = asyncio.run(asyncio.wait_for(_identity(address, seconds), seconds + 1.0))
    except (asyncio.TimeoutError, TimeoutError):
        return (f"the server there did not answer as a dask scheduler within {seconds:g} s "
                "(is this the address of a dask scheduler, e.g. tcp://HOST:8786?)")
    except OSError as exc:
        text = " ".join(str(exc).split()) or type(exc).__name__
        return f"cannot connect ({text[:160]})"
    except ValueError as exc:  # a malformed address
        text = " ".join(str(exc).split()) or type(exc).__name__
        return f"not a valid address ({text[:160]})"
    except Exception as exc:  # noqa: BLE001 - the other side spoke another protocol
        return (f"the server there does not speak the dask protocol "
                f"({type(exc).__name__}); is it a dask scheduler?")
    if not isinstance(reply, dict) or reply.get("type") != "Scheduler":
        kind = reply.get("type") if isinstance(reply, dict) else type(reply).__name__
        return (f"the server there is not a dask scheduler (it is a {kind}); give the "
                "scheduler's address, e.g. tcp://HOST:8786")
    return None
