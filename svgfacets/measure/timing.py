"""The one timing loop: jobs run in interleaved rounds, medians in ms.

The machines are shared and noisy, so times are only compared as ratios
taken in one run: every job runs once per round, in the same order, and
the median of the rounds is kept.
"""

from __future__ import annotations

import gc
import statistics
import time


def samples(jobs: dict, runs: int, warm_up: bool = True, collect: bool = False) -> dict[str, list[float]]:
    """Every round's time of every job, ms: ``{name: [ms per round]}``.

    A warm-up round (unless the caller has just run every job), then ``runs``
    rounds each running every job once, in the same order. A job that returns
    a dict of sub-timings in ms (it timed its own parts) contributes those
    names, one sample each per round, instead of its own. ``collect``: run
    the garbage collector before each job, so that no job pays for another's
    garbage.
    """
    for job in jobs.values() if warm_up else ():
        job()
    times: dict[str, list[float]] = {}
    for _ in range(runs):
        for name, job in jobs.items():
            if collect:
                gc.collect()
            started = time.perf_counter()
            result = job()
            elapsed = (time.perf_counter() - started) * 1e3
            if isinstance(result, dict):
                for part, value in result.items():
                    times.setdefault(part, []).append(value)
            else:
                times.setdefault(name, []).append(elapsed)
    return times


def interleaved(jobs: dict, runs: int, warm_up: bool = True) -> dict:
    """A warm-up round (unless the caller has just run every job), then ``runs`` rounds
    each running every job once, in the same order; medians in ms."""
    return {name: statistics.median(values) for name, values in samples(jobs, runs, warm_up).items()}
