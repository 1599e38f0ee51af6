"""Figures drawn by worker processes while the next stage computes.

A run's figures cost more CPU than its physics (about 0.2 s a figure, and 0.5-0.8 s to import
matplotlib). A :class:`PlotPool` forks its workers once the deck is read; each imports matplotlib
while the main process computes the first stage. A stage hands
its plot function to :meth:`PlotPool.submit` once its disc file is written and goes on; every
worker runs the function on the disc file and draws the figures it claims
(:func:`otecdyn.plots.claim` within :func:`otecdyn.plots.drawing_share`). The main process waits
at the end (:meth:`PlotPool.result`). Plot functions read disc files only, so a
worker needs nothing from the main process but the file's path.

Workers: ``OTECDYN_PLOT_WORKERS`` (0 draws in the main process, as a study's cases do), else two
when the process may use two CPUs or more and the platform forks (a spawned worker would import
everything again), else none. Workers ignore SIGINT: Ctrl-C reaches the main process, which stops
them (:meth:`PlotPool.terminate`).
"""

from __future__ import annotations

import importlib
import multiprocessing
import os
import signal
import threading
import time
from concurrent.futures import Future, ProcessPoolExecutor
from pathlib import Path

WORKERS_ENV = "OTECDYN_PLOT_WORKERS"


PRELOAD = ("otecdyn.plots.pool", "otecdyn.plots.hydro", "otecdyn.plots.interact", "otecdyn.plots.motion",
           "otecdyn.plots.pipes", "otecdyn.plots.stats", "otecdyn.plots.simulate", "matplotlib.pyplot")
"""Modules a worker imports when it starts (the plot modules select the Agg backend before
pyplot is used)."""


def start_method() -> str | None:
    """"fork" where the platform has it (a worker starts with what this process has imported and
    imports matplotlib itself), else None (no workers: a spawned worker would import everything
    again). Not the forkserver: with it an interrupt during the run ended the command by SIGINT
    at exit (status -2) instead of its own status 130."""
    return "fork" if "fork" in multiprocessing.get_all_start_methods() else None


def default_workers() -> int:
    """Plot workers for this process: ``OTECDYN_PLOT_WORKERS`` if set, else 2 where two CPUs or
    more are available and fork exists, else 0 (figures drawn in the main process)."""
    text = os.environ.get(WORKERS_ENV, "").strip()
    if text:
        try:
            return max(0, int(text))
        except ValueError:
            return 0
    if start_method() is None:
        return 0
    try:
        cpus = len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        cpus = os.cpu_count() or 1
    return 2 if cpus >= 2 else 0


WORKER_NICENESS = 10
"""How much lower a worker's CPU priority is than the main process's (`os.nice`): where the run
and its figures want more CPUs than there are, the stages keep theirs and the figures take what is
left (on 2 CPUs the flagship's stages ran 1.3-1.8x slower beside two workers of equal priority)."""

PARENT_POLL = 0.5
"""How often a worker checks that the process that made it is alive [s]."""


def _exit_with_parent(parent: int) -> None:
    """A worker whose main process died (killed, or ended by SIGTERM before stopping its pool)
    would wait for work forever: it exits when it has been handed to another parent."""
    while os.getppid() == parent:
        time.sleep(PARENT_POLL)
    os._exit(1)


def _warm(parent: int) -> None:
    """Worker start: ignore Ctrl-C (the main process stops the pool), yield the CPU to the main
    process (:data:`WORKER_NICENESS`), exit with the main process, import matplotlib and the plot modules, and load the font, so the first figure costs no more
    than the others."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        os.nice(WORKER_NICENESS)
    except (AttributeError, OSError):  # no nice on the platform: equal priority, slower stages only
        pass
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True).start()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for module in PRELOAD:
        importlib.import_module(module)
    fig = plt.figure(figsize=(1, 1))
    fig.text(0.5, 0.5, "0")
    fig.canvas.draw()
    plt.close(fig)


def _noop() -> None:
    return None


def plot_function(name: str):
    """The function named "package.module:function"."""
    module, _, func = name.partition(":")
    return getattr(importlib.import_module(module), func)


def _draw_share(func: str, args, kwargs, part: int, parts: int) -> list[Path]:
    from otecdyn.plots import drawing_share

    with drawing_share(part, parts) as made:
        plot_function(func)(*args, **kwargs)
    return list(made)


class PlotPool:
    """Worker processes drawing the figures of plot functions (module docstring)."""

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self._used = False
        self._executor = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context(start_method()),
                                             initializer=_warm, initargs=(os.getpid(),))
        # with fork every worker starts at the first submit, before the executor's thread: now,
        # so that they import matplotlib while the main process computes
        self._executor.submit(_noop)

    def submit(self, func: str, *args, **kwargs) -> list[Future]:
        """Run the plot function named `func` ("module:function", saving its figures with
        :func:`otecdyn.plots.save`) on `*args, **kwargs` in every worker, each drawing its share;
        futures of the lists of paths each drew."""
        self._used = True
        return [self._executor.submit(_draw_share, func, args, kwargs, k, self.workers) for k in range(self.workers)]

    @staticmethod
    def result(futures: list[Future]) -> list[Path]:
        """The paths drawn by the futures of one :meth:`submit`, in the order the function saves
        them; a worker's exception is raised here."""
        shares = [f.result() for f in futures]
        made = []
        for i in range(max((len(s) for s in shares), default=0)):
            made += [s[i] for s in shares if i < len(s) and s[i] not in made]  # a figure drawn unclaimed: twice
        return made

    def close(self) -> None:
        """The end of a run whose figures are all collected: wait for the workers to exit, or
        stop them if they got no figure to draw (still importing matplotlib, perhaps)."""
        if self._used:
            self._executor.shutdown(wait=True)
        else:
            self.terminate()

    def terminate(self) -> None:
        """Stop at once (an interrupt or a failure): pending figures are dropped, workers killed."""
        for proc in list(getattr(self._executor, "_processes", {}).values()):
            proc.terminate()
        self._executor.shutdown(wait=False, cancel_futures=True)
