"""Memory of the residual's jet passes: an estimate, and a check before a large one.

The residual (:meth:`hingeless.model.equations.BladeEquations.jet_rows`) carries, for P
operating points at once, each field at the G quadrature nodes with its derivatives in D
directions (D = 3n + 2 for a full linearization of n coordinates: q, q̇, q̈, λ and θ): arrays of
P × D × G numbers, about :data:`LIVE_ARRAYS` of them alive at the peak. G is 16 + 4N for a
uniform blade and 8 per interval between stations for a large section table
(docs/theory.md §16.3), so the memory is linear in the stations: about 220 MB per point for
a 2000-station table with N = 6, 0.5 MB for the uniform blade (benchmarks/stations.py
measures it). No physical limit bounds the stations; memory does, and :func:`check_memory`
stops a pass that would not fit with a one-line :class:`hingeless.errors.ResourceError`
before it starts.
"""

from __future__ import annotations

import os

from .errors import ResourceError

__all__ = ["CGROUP_ROOT", "CGROUP_MEMORY", "CGROUP_QUOTAS", "NO_MEMORY_LIMIT", "cgroup_folders",
           "container_memory", "cpu_quota", "LIVE_ARRAYS",
           "TABLE_ARRAYS", "BATCH_BUDGET", "CHECKED_ABOVE", "SAFE_FRACTION", "jet_bytes",
           "table_bytes", "available_memory", "check_memory", "describe_bytes"]

LIVE_ARRAYS = 30
"""(P, D, G) float arrays alive at the peak of a jet pass, rounded up (tracemalloc: 23.9–24.8
for N = 6 and 12, 100 to 2000 stations, 1 and 8 points, benchmarks/stations.py, before the
jets kept their values repeated over the directions; 27.2–28.9 since, the soft-in-plane
example's linearization with the thrust the largest, tests/test_stations.py)."""

BATCH_BUDGET = 1 << 30
"""Bytes that a sweep's default chunk may hold in one jet pass (1 GiB): the default chunk
of a large table is cut to fit (at least one point), the same on every machine so that a
stored sweep resumes with the same chunks."""

CHECKED_ABOVE = 256 << 20
"""Passes estimated below this (256 MiB: every uniform blade, any table of up to ~2500
stations one point at a time) are not checked: no read of /proc/meminfo per pass."""

SAFE_FRACTION = 0.8
"""Share of the available memory a pass may take."""


def jet_bytes(points: int, nodes: int, directions: int) -> int:
    """Estimated peak bytes of one jet pass.

    Parameters
    ----------
    points : int
        Operating points carried together, P [-].
    nodes : int
        Quadrature nodes, G [-].
    directions : int
        Derivative directions carried, D (3n + 2 for a linearization with ∂/∂θ) [-].

    Returns
    -------
    int
        :data:`LIVE_ARRAYS` × P × (D + 1) × G × 8 (the +1: the values) [bytes].
    """
    return int(LIVE_ARRAYS * 8 * int(points) * (int(directions) + 1) * int(nodes))


TABLE_ARRAYS = 8
"""(G, n) float arrays of the mode tables and node properties of one BladeEquations
(tracemalloc: 6.2–7.0 for N = 6 and 12, 2000 and 8000 stations), rounded up."""


def table_bytes(nodes: int, size: int) -> int:
    """Estimated bytes of the mode tables of one blade: :data:`TABLE_ARRAYS` × G × (n + 1)
    × 8 for G nodes and n coordinates [bytes]."""
    return int(TABLE_ARRAYS * 8 * int(nodes) * (int(size) + 1))


CGROUP_ROOT = "/sys/fs/cgroup"
"""Where the cgroup hierarchies are mounted (v2 there, v1 one folder per controller)."""

CGROUP_MEMORY = None
"""The files a Linux container's memory limit is read from, as (limit, usage, statistics,
the statistics' reclaimable page-cache key), the least that a limit leaves counting;
None: this process's own cgroup's, its ancestors' and its hierarchy's root
(:func:`cgroup_folders`), in
cgroup v2 (``memory.max``) and v1 (``memory.limit_in_bytes``)."""


def cgroup_folders(controller: str, root: str | None = None,
                   membership: str = "/proc/self/cgroup") -> tuple[list, list]:
    """This process's cgroup folders for ``controller`` (``"memory"``, ``"cpu"``): (the v2
    folders, the v1 folders), each its own cgroup's first (read from ``membership``, where a
    batch job's or a service's cgroup shows), then its ancestors' (a limit set on a job
    holds for its steps' cgroups below it) up to the hierarchy's root (what a container's
    namespace shows as its own) [paths]."""
    root = CGROUP_ROOT if root is None else root
    own_v2 = own_v1 = None
    try:
        with open(membership, encoding="utf-8") as file:
            for line in file:
                ident, controllers, path = (line.rstrip("\n").split(":", 2) + ["", ""])[:3]
                if ident == "0" and controllers == "":
                    own_v2 = path
                elif controller in controllers.split(","):
                    own_v1 = path
    except OSError:
        pass

    def folders(base, own):
        parts = [] if own is None else [part for part in own.split("/") if part]
        if ".." in parts:  # a cgroup outside the namespace's root: the root alone
            parts = []
        return [os.path.join(base, *parts[:depth]) for depth in range(len(parts), 0, -1)] \
            + [base]

    return folders(root, own_v2), folders(os.path.join(root, controller), own_v1)


def _memory_files() -> tuple:
    v2, v1 = cgroup_folders("memory")
    return (tuple((os.path.join(f, "memory.max"), os.path.join(f, "memory.current"),
                   os.path.join(f, "memory.stat"), "inactive_file") for f in v2)
            + tuple((os.path.join(f, "memory.limit_in_bytes"),
                     os.path.join(f, "memory.usage_in_bytes"),
                     os.path.join(f, "memory.stat"), "total_inactive_file") for f in v1))


NO_MEMORY_LIMIT = 1 << 60
"""A cgroup limit at or above this is none (v1 writes 2^63 rounded to pages) [bytes]."""


def _read_int(path: str) -> int | None:
    try:
        with open(path, encoding="ascii") as file:
            text = file.read().strip()
    except OSError:
        return None
    try:
        return int(text)
    except ValueError:
        return None  # "max" (no limit) or unreadable


def container_memory(paths=None) -> int | None:
    """Memory a Linux container's (or a batch job's) cgroup limit leaves to a new
    allocation: the limit less the usage, the reclaimable page cache (inactive files)
    counted as free; None without a limit or where none can be read [bytes]; ``paths``: the
    files (default :data:`CGROUP_MEMORY`), the least that any limit leaves counting (a
    cgroup's own limit may be looser than its parent's)."""
    if paths is None:
        paths = _memory_files() if CGROUP_MEMORY is None else CGROUP_MEMORY
    left = []
    for limit_path, usage_path, stat_path, cache_key in paths:
        limit = _read_int(limit_path)
        if limit is None or limit >= NO_MEMORY_LIMIT:
            continue  # no file, "max", or v1's "no limit"
        usage = _read_int(usage_path) or 0
        cache = 0
        try:
            with open(stat_path, encoding="ascii") as stat:
                for line in stat:
                    key, _, value = line.partition(" ")
                    if key == cache_key:
                        cache = int(value)
                        break
        except (OSError, ValueError):
            pass
        left.append(max(0, limit - usage + min(cache, usage)))
    return min(left, default=None)


CGROUP_QUOTAS = None
"""The files a Linux container's CPU quota is read from, as (file, period file or None) in
order, the least quota counting (cgroup v2's ``cpu.max``, "QUOTA PERIOD" or "max
PERIOD"; v1's quota and period files, a quota of -1 for none); None: this process's own
cgroup's, its ancestors' and its hierarchy's root
(:func:`cgroup_folders`)."""


def _quota_files() -> tuple:
    v2, v1 = cgroup_folders("cpu")
    return (tuple((os.path.join(f, "cpu.max"), None) for f in v2)
            + tuple((os.path.join(f, "cpu.cfs_quota_us"), os.path.join(f, "cpu.cfs_period_us"))
                    for f in v1))


def cpu_quota(paths=None) -> int | None:
    """The CPUs a Linux container's cgroup quota allows this process, rounded up (a quota of
    1.5 CPUs: 2), or None without a quota or where none can be read [-]; ``paths``: the
    files to read (default :data:`CGROUP_QUOTAS`), the least quota counting (a cgroup's
    own may be looser than its parent's)."""
    if paths is None:
        paths = _quota_files() if CGROUP_QUOTAS is None else CGROUP_QUOTAS
    quotas = []
    for first, second in paths:
        try:
            with open(first) as file:
                fields = file.read().split()
            if second is not None:
                with open(second) as file:
                    fields = fields[:1] + file.read().split()[:1]
        except OSError:
            continue
        try:
            quota, period = int(fields[0]), int(fields[1])
        except (ValueError, IndexError):
            continue  # "max" (no quota), or not a quota
        if quota > 0 and period > 0:  # v1's -1: no quota
            quotas.append(max(1, -(-quota // period)))
    return min(quotas, default=None)


def available_memory() -> int | None:
    """Memory available to a new allocation without swapping: ``MemAvailable`` of
    /proc/meminfo, else the free physical pages (``os.sysconf``), at most what a Linux
    container's memory limit leaves (:func:`container_memory`: the host's figure is not the
    container's); None if none is known [bytes]."""
    host = None
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    host = int(line.split()[1]) * 1024
                    break
    except (OSError, ValueError, IndexError):
        pass
    if host is None:
        try:
            host = int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
        except (AttributeError, ValueError, OSError):
            host = None
    container = container_memory()
    if container is None:
        return host
    return container if host is None else min(host, container)


def describe_bytes(count: float) -> str:
    """``count`` bytes as "1.2 GB", "340 MB" (decimal units) [-]."""
    for unit, size in (("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if count >= size:
            value = count / size
            return f"{value:.1f} {unit}" if value < 10 else f"{value:.0f} {unit}"
    return f"{int(count)} B"


def check_memory(needed: int, what: str, advice: str, available: int | None = None) -> None:
    """Raise a one-line :class:`hingeless.errors.ResourceError` if ``needed`` bytes exceed
    :data:`SAFE_FRACTION` of the available memory.

    Parameters
    ----------
    needed : int
        Estimated bytes [bytes].
    what : str
        The computation, e.g. "the linearization of 64 points at a time on 15992 nodes".
    advice : str
        What makes it smaller, e.g. "fewer points at a time (--chunk-size)".
    available : int, optional
        Bytes available (default :func:`available_memory`; unknown: no check) [bytes].
    """
    if needed <= CHECKED_ABOVE:
        return
    available = available_memory() if available is None else available
    if available is None or needed <= SAFE_FRACTION * available:
        return
    raise ResourceError(
        f"{what} needs about {describe_bytes(needed)} of memory and "
        f"{describe_bytes(available)} is available: {advice}")
