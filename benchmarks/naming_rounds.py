"""The largest rounds of a θ_crit map's lockstep engine: requests and bytes (issue 22).

A generator that asks several requests at once (``requests.Together``: the naming's
continuation steps between the scan's solved anchors, ``path.continuation_steps``) puts all
of them in one round, so a round can hold more requests than the window has generators;
a batch of one kind (``lockstep.LockstepEngine.answer``) is one Newton, jet pass and
eigen-analysis. This counts, over every chunk of the command line's map (``hingeless sweep
--critical --grid lambda_lag=0.02:0.2:K --grid kappa=0.001:0.006:K``, K = 100 by default:
40 chunks of 256 points), the requests of each round (``requests.run``'s) by kind and the
calls of the engine it was given in (at most the window of one kind and structure in one
call: ``requests._bounded_answers``), and reports the largest round and the largest call,
with the chunk's points and the window.

With ``--bytes`` the chunks holding the largest round and call are run again with ``tracemalloc``
on during their rounds of more than ``--above`` requests: the peak of the bytes numpy and
Python allocate during the round over those held when it starts (what the round adds at its
peak, its answers included), against the memory estimate of a chunk
(``grid.chunk_bytes``: the chunk's points in one jet pass) and one point's jet pass.

Counts are exact; the bytes are tracemalloc's (numpy's buffers are traced), not the RSS.
Run: ``.venv/bin/python benchmarks/naming_rounds.py [--size K] [--bytes] [--above N]
[--json]``.
"""

from __future__ import annotations

import argparse
import json
import sys
import tracemalloc
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


def _spec(size: int):
    from hingeless.interfaces.cli_sweep import _spec as command_spec

    grid = [f"lambda_lag=0.02:0.2:{size}", f"kappa=0.001:0.006:{size}"]
    return command_spec("seed-eq15", None, None, None, grid, True, None, False)[0]


def _rounds(spec, chunks, above=None):
    """Per chunk its rounds (``requests.run``'s requests of every generator under way), each
    with its request count by kind and the sizes of the engine's calls it was given in
    (``lockstep.LockstepEngine.answer``; and, with ``above``, the traced peak bytes of each
    round of more requests)."""
    from hingeless.analyses import lockstep, requests
    from hingeless.studies import sweeps

    answer, bounded = lockstep.LockstepEngine.answer, requests._bounded_answers
    found = {}

    def counted_answer(self, asked):
        if found[current] and found[current][-1]["calls"] is not None:
            found[current][-1]["calls"].append(len(asked))
        return answer(self, asked)

    def counted_round(engine, asked, limit):
        kinds = Counter(type(r).__name__ for r in asked)
        record = {"requests": len(asked), "kinds": dict(kinds), "calls": [],
                  "peak_bytes": None}
        found[current].append(record)
        traced = above is not None and len(asked) > above
        if traced:
            tracemalloc.start()
            before = tracemalloc.get_traced_memory()[0]
        try:
            return bounded(engine, asked, limit)
        finally:
            if traced:
                record["peak_bytes"] = tracemalloc.get_traced_memory()[1] - before
                tracemalloc.stop()

    lockstep.LockstepEngine.answer = counted_answer
    requests._bounded_answers = counted_round
    try:
        for current in chunks:
            found[current] = []
            sweeps.run_chunk(spec, current)
    finally:
        lockstep.LockstepEngine.answer, requests._bounded_answers = answer, bounded
    return found


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=100)
    parser.add_argument("--bytes", action="store_true")
    parser.add_argument("--above", type=int, default=512)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)

    from hingeless.analyses.lockstep import CRITICAL_WINDOW
    from hingeless.studies.grid import _point_bytes, chunk_bytes

    spec = _spec(args.size)
    found = _rounds(spec, range(spec.chunks))
    largest = max(((c, r) for c, rounds in found.items() for r in rounds),
                  key=lambda item: item[1]["requests"])
    call = max(((c, r, n) for c, rounds in found.items() for r in rounds
                for n in r["calls"]), key=lambda item: item[2])
    report = {
        "size": args.size, "chunks": spec.chunks, "chunk_points": spec.chunk_points,
        "window": CRITICAL_WINDOW,
        "rounds": sum(len(r) for r in found.values()),
        "largest_round": {"chunk": largest[0], **largest[1]},
        "largest_call": {"chunk": call[0], "requests": call[2]},
        "rounds_above_window": sum(r["requests"] > CRITICAL_WINDOW
                                   for rounds in found.values() for r in rounds),
        "chunk_estimate_bytes": chunk_bytes(spec),
        "point_jet_bytes": _point_bytes(spec.case)[0],
    }
    if args.bytes:
        chunks = sorted({largest[0], call[0]})
        traced = _rounds(spec, chunks, above=args.above)
        peaks = [(c, r) for c, rounds in traced.items() for r in rounds
                 if r["peak_bytes"] is not None]
        if peaks:
            c, r = max(peaks, key=lambda item: item[1]["peak_bytes"])
            report["largest_peak"] = {"chunk": c, **r}
    if args.json:
        print(json.dumps(report, indent=1))
        return
    print(f"{args.size} x {args.size} map: {spec.chunks} chunks of {spec.chunk_points} points,"
          f" window {CRITICAL_WINDOW}, {report['rounds']} rounds")
    r = report["largest_round"]
    print(f"largest round: {r['requests']} requests (chunk {r['chunk']}: {r['kinds']}), "
          f"given to the engine in calls of {r['calls']}")
    b = report["largest_call"]
    print(f"largest call of the engine: {b['requests']} requests (chunk {b['chunk']})")
    print(f"rounds of more requests than the window: {report['rounds_above_window']}")
    print(f"a chunk's estimate {report['chunk_estimate_bytes'] / 2**20:.1f} MiB "
          f"({report['point_jet_bytes'] / 2**10:.0f} KiB a point's jet pass)")
    if "largest_peak" in report:
        p = report["largest_peak"]
        print(f"largest traced peak of a round: {p['peak_bytes'] / 2**20:.1f} MiB "
              f"({p['requests']} requests in calls of {p['calls']}, chunk {p['chunk']})")


if __name__ == "__main__":
    main()
