"""Many scenes, each to its own file, rendered in parallel over the cores.

``svgfacets render a.toml b.toml ... -o DIR/`` plans one :class:`Job` per
scene (``DIR/<stem>.svg``, or the ``--format``'s extension), then runs them
in worker processes (:func:`run`, one per core by default). A worker loads
the scene, renders it and writes the file atomically exactly as a render of
that scene alone does (:func:`run_job` calls the same ``load_scene`` and
``render``), so the bytes are the same. A bad scene comes back as its
one-line error and nothing is written for it; the others are still written.
"""

from __future__ import annotations

import functools
import os
import signal
import sys
import time
import traceback
import warnings
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from . import animation
from .animation import is_terminal
from .meshfile import is_mesh_file
from .ordering import PairBudgetWarning
from .render import render
from .scene import load_scene, mesh_scene
from .validate import SceneError
from .writer import FORMATS, OutputError, check_folder, check_raster


@dataclass(frozen=True)
class Job:
    """One scene file and the file it is written to."""

    source: str
    target: str
    scale: float = 1.0
    allow_read: tuple = ()      # folders the scene may read beyond its own (svgfacets.reads)


@dataclass(frozen=True)
class Outcome:
    """What became of a :class:`Job`: ``error`` is its one-line error, or ``None``
    when ``target`` was written (``size`` bytes of SVG). ``crash`` holds the
    traceback of an unexpected exception (a bug, not a bad scene)."""

    job: Job
    error: str | None = None
    warnings: tuple = ()
    size: int = 0
    seconds: float = 0.0
    crash: str | None = None


def is_folder_output(output: str) -> bool:
    """``-o DIR/``: an output that ends with a path separator names a folder."""
    return output.endswith("/") or output.endswith(os.sep)


def plan(sources, folder, suffix: str = ".svg", scale: float = 1.0, allow_read: tuple = ()) -> list[Job]:
    """One job per scene file, ``folder/<stem><suffix>``; refused before any work
    when the folder cannot be one or two scenes would write the same file."""
    if suffix not in FORMATS:
        raise OutputError(f"--format: must be one of {', '.join(s[1:] for s in FORMATS)}, got {suffix[1:]!r}")
    folder = check_folder(folder)
    jobs, seen = [], {}
    for source in sources:
        target = folder / (Path(source).stem + suffix)
        if target in seen:
            raise OutputError(f"{target}: both {seen[target]} and {source} would be written there "
                              "(scenes in one batch need different file names)")
        seen[target] = source
        jobs.append(Job(str(source), str(target), scale, tuple(map(str, allow_read))))
    return jobs


def load(source: str, allow_read: tuple = ()):
    """A scene file (TOML), or a mesh file on a default scene, as ``svgfacets render`` reads it;
    a scene file reads only from its folder and ``allow_read`` (:mod:`svgfacets.reads`)."""
    return mesh_scene(source) if is_mesh_file(source) else load_scene(source, allow_read)


def run_job(job: Job) -> Outcome:
    """Load, render and write one scene; never raises for a bad scene or output."""
    started = time.perf_counter()
    try:
        scene = load(job.source, job.allow_read)
        if job.target.lower().endswith(".png"):
            check_raster(scene.canvas.width, scene.canvas.height, job.scale)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", PairBudgetWarning)
            try:
                text = render(scene, job.target, scale=job.scale)
            except SceneError as error:               # found while rendering: name the file too
                raise SceneError(error.key, error.message, error.file or job.source) from None
        notes = tuple(f"{job.source}: {w.message}" for w in caught if issubclass(w.category, PairBudgetWarning))
        return Outcome(job, None, notes, len(text.encode()), time.perf_counter() - started)
    except (SceneError, OutputError) as error:
        return Outcome(job, str(error), seconds=time.perf_counter() - started)
    except Exception as error:                         # a bug: report it, keep the others going
        return Outcome(job, f"{job.source}: unexpected {type(error).__name__}: {error}",
                       seconds=time.perf_counter() - started, crash=traceback.format_exc())


def _worker_signals() -> None:
    # Ctrl-C reaches the whole process group: the parent alone handles it,
    # so workers print no tracebacks. The parent stops a worker with SIGTERM:
    # inside a job it unwinds the job like an exception, so the atomic write
    # it was in removes its temporary file and the old output stays whole;
    # then (or at once, between jobs) the worker exits.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _stop_worker)


class _Stopped(BaseException):
    """Raised in a worker's job by SIGTERM: unwinds the job, then the worker exits."""


_in_job = False


def _stop_worker(signum, frame):
    if _in_job:
        raise _Stopped
    os._exit(128 + signum)


def _pooled_job(job: Job) -> Outcome:
    """:func:`run_job` in a worker process, stoppable by SIGTERM at any point."""
    global _in_job
    _in_job = True
    try:
        return run_job(job)
    except _Stopped:
        os._exit(128 + signal.SIGTERM)
    finally:
        _in_job = False


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during a batch: ``outcomes`` holds the jobs finished before it,
    ``written`` the jobs whose file was written (finished, or renamed into
    place as the batch stopped), ``missing`` the others, in the jobs' order."""

    def __init__(self, outcomes: list[Outcome], written: list[Job], missing: list[Job]):
        super().__init__()
        self.outcomes, self.written, self.missing = outcomes, written, missing


def worker_count(workers: int | None, jobs: int) -> int:
    """The processes a batch of ``jobs`` uses: ``workers`` or the CPU count, at most one per job."""
    return max(1, min(workers or os.cpu_count() or 1, jobs))


def run(jobs: list[Job], workers: int | None = None, progress=None) -> list[Outcome]:
    """Every job's :class:`Outcome`, in the jobs' order.

    ``workers`` processes (default: the CPU count, never more than the jobs);
    one worker runs the jobs in this process, one after the other.
    ``progress(done, total)`` is called after each job. Ctrl-C stops the
    batch at once: the running scenes are stopped (their temporary files
    removed, their old outputs left whole), the others are not started, and
    :class:`Interrupted` says which files were written.
    """
    workers = worker_count(workers, len(jobs))
    outcomes: dict[int, Outcome] = {}
    before = [_identity(job.target) for job in jobs]
    try:
        if workers == 1:
            for index, job in enumerate(jobs):
                outcomes[index] = run_job(job)
                if progress:
                    progress(len(outcomes), len(jobs))
        else:
            pool = ProcessPoolExecutor(max_workers=workers, initializer=_worker_signals)
            futures = {pool.submit(_pooled_job, job): index for index, job in enumerate(jobs)}
            try:
                for future in as_completed(futures):
                    outcomes[futures[future]] = future.result()
                    if progress:
                        progress(len(outcomes), len(jobs))
            except KeyboardInterrupt:
                for future in futures:
                    future.cancel()
                _stop(pool)
                for future, index in futures.items():
                    if future.done() and not future.cancelled() and future.exception() is None:
                        outcomes[index] = future.result()
                raise
            finally:
                pool.shutdown(wait=True, cancel_futures=True)
    except KeyboardInterrupt:
        finished = [outcomes[i] for i in sorted(outcomes)]
        written = [job for i, job in enumerate(jobs)
                   if (i in outcomes and outcomes[i].error is None)
                   or (i not in outcomes and _identity(job.target) not in (None, before[i]))]
        missing = [job for job in jobs if job not in written]
        raise Interrupted(finished, written, missing) from None
    return [outcomes[i] for i in range(len(jobs))]


def _stop(pool: ProcessPoolExecutor) -> None:
    """Stop the pool's workers now (SIGTERM, which each worker turns into an exit that
    cleans up its atomic write), and wait for them to end."""
    processes = list(getattr(pool, "_processes", {}).values())
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=30)


def _identity(path: str):
    """``(device, inode, mtime)`` of the file at ``path``, or ``None``: an atomic write
    replaces the file, so a changed identity means it was written."""
    try:
        info = os.stat(path)
    except OSError:
        return None
    return info.st_dev, info.st_ino, info.st_mtime_ns


def progress_bar(stream=None):
    """``progress(done, total)`` drawing ``[####......] 3/22 scenes`` in place on a
    terminal, or ``None`` when ``stream`` (default stderr) is not one: logs get no
    carriage returns, only the summary line."""
    stream = stream or sys.stderr
    if not is_terminal(stream):
        return None
    return functools.partial(animation.progress_bar, stream=stream, noun="scenes")


def summary(outcomes: list[Outcome], folder, workers: int, seconds: float) -> str:
    """One line: how many scenes were written where, how many failed, the wall time."""
    written = sum(o.error is None for o in outcomes)
    failed = len(outcomes) - written
    noun = "scene" if len(outcomes) == 1 else "scenes"
    tail = f"; {failed} failed" if failed else ""
    return (f"svgfacets: {written} of {len(outcomes)} {noun} written to {folder}{tail} "
            f"in {seconds:.2f} s ({workers} {'process' if workers == 1 else 'processes'})")
