"""The one timing loop: jobs run in interleaved rounds, medians in ms.

The machines are shared and noisy, so times are only compared as ratios
taken in one run: every job runs once per round, in the same order, and
the median of the rounds is kept.
"""

from __future__ import annotations

import statistics
import time


def interleaved(jobs: dict, runs: int, warm_up: bool = True) -> dict:
    """A warm-up round (unless the caller has just run every job), then ``runs`` rounds
    each running every job once, in the same order; medians in ms."""
    for job in jobs.values() if warm_up else ():
        job()
    times = {name: [] for name in jobs}
    for _ in range(runs):
        for name, job in jobs.items():
            started = time.perf_counter()
            job()
            times[name].append((time.perf_counter() - started) * 1e3)
    return {name: statistics.median(values) for name, values in times.items()}
