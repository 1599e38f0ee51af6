"""Figures drawn by worker processes (otecdyn.plots.pool): each once, the same as drawn in the main
process, listed after they are written, and no worker left behind by an interrupt."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from otecdyn.plots import claim, drawing_share
from otecdyn.plots.pool import WORKER_NICENESS, PlotPool, default_workers

DECKS = Path(__file__).resolve().parents[1] / "decks"
ROOT = Path(__file__).resolve().parents[1]


def _claims(n_figures: int) -> list[int]:
    return [i for i in range(n_figures) if claim()]


@pytest.mark.parametrize("parts", [1, 2, 3])
def test_every_figure_is_claimed_by_exactly_one_share(parts):
    shares = []
    for part in range(parts):
        with drawing_share(part, parts):
            shares.append(_claims(7))
    drawn = sorted(i for s in shares for i in s)
    assert drawn == list(range(7)), "each figure once, none left out"
    assert claim() and claim(), "outside a share every figure is this process's"


def test_a_worker_error_reaches_the_main_process():
    pool = PlotPool(2)
    try:
        futures = pool.submit("otecdyn.plots.pool:no_such_plot_function", Path("x.h5"))
        with pytest.raises(AttributeError, match="no_such_plot_function"):
            pool.result(futures)
    finally:
        pool.terminate()


@pytest.mark.skipif(not hasattr(os, "getpriority"), reason="no process priorities on this platform")
def test_workers_yield_the_cpu_to_the_main_process():
    """The stages keep their CPU where the figures want more than is left."""
    pool = PlotPool(2)
    try:
        niceness = pool._executor.submit(os.getpriority, os.PRIO_PROCESS, 0).result(timeout=120)
    finally:
        pool.terminate()
    main = os.getpriority(os.PRIO_PROCESS, 0)
    assert niceness == min(19, main + WORKER_NICENESS) and niceness > main or main == 19


def test_workers_from_the_environment(monkeypatch):
    monkeypatch.setenv("OTECDYN_PLOT_WORKERS", "0")
    assert default_workers() == 0
    monkeypatch.setenv("OTECDYN_PLOT_WORKERS", "3")
    assert default_workers() == 3


def _run(deck: Path, out: Path, workers: int, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "OTECDYN_PLOT_WORKERS": str(workers), "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "otecdyn", "run", str(deck), "-o", str(out), "-q", *args],
                          env=env, capture_output=True, text=True, timeout=600)


def test_workers_draw_the_figures_the_main_process_draws(tmp_path):
    """Byte for byte: the same matplotlib, fonts and layout in either process."""
    deck = DECKS / "hydro_box_barge.toml"
    for workers in (0, 2):
        res = _run(deck, tmp_path / f"w{workers}", workers)
        assert res.returncode == 0, res.stderr
    inline = sorted(p.name for p in (tmp_path / "w0").glob("*.png"))
    pooled = sorted(p.name for p in (tmp_path / "w2").glob("*.png"))
    assert inline == pooled and len(inline) >= 4
    for name in inline:
        assert (tmp_path / "w0" / name).read_bytes() == (tmp_path / "w2" / name).read_bytes(), name
    listed = [n for f in (tmp_path / "w2").glob("*.plots.json") for n in json.loads(f.read_text())["plots"]]
    assert sorted(listed) == pooled, "the stages' lists name every figure the workers drew, once"
    rerun = _run(deck, tmp_path / "w2", 2)
    assert rerun.returncode == 0 and not rerun.stderr, "figures listed and intact: the stage is up to date"


# The command with the workers' watch on their parent slowed to an hour: only the main process
# stopping them (PlotPool.terminate) can end them within a test's patience.
_NO_PARENT_WATCH = ("import sys; from otecdyn.cli import main; import otecdyn.plots.pool as pool; "
                    "pool.PARENT_POLL = 3600.0; main(sys.argv[1:])")


def test_an_interrupt_stops_the_workers_and_keeps_earlier_disc_files(tmp_path):
    env = {**os.environ, "OTECDYN_PLOT_WORKERS": "2", "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, "-c", _NO_PARENT_WATCH, "run", str(DECKS / "rotec_fig7.toml"), "-o",
                             str(tmp_path), "--force"], env=env, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        for line in proc.stderr:  # interrupt once the first stage's figures are being drawn
            if line.startswith("motion: running"):
                break
        os.killpg(proc.pid, signal.SIGINT)  # as Ctrl-C: to every process of the group
        # not reading stderr to its end: a worker left alive would hold it open
        assert proc.wait(timeout=120) == 130
        assert _group_gone(proc.pid, 30.0), "a plot worker outlived the interrupted run"
    finally:
        if not _group_gone(proc.pid, 0.0):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.stderr.close()
    assert (tmp_path / "rotec_fig7.hydro.h5").is_file()


def _group_gone(pgid: int, seconds: float) -> bool:
    """Whether every process of the group has ended, within `seconds` (looked at least once)."""
    deadline = time.monotonic() + seconds
    while True:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        if time.monotonic() >= deadline:
            return False
        time.sleep(0.1)


def test_workers_exit_when_the_main_process_is_killed(tmp_path):
    """kill -9 (or a scheduler's SIGTERM) leaves the workers no one to draw for: they exit within
    the parent poll (otecdyn.plots.pool.PARENT_POLL), not wait on their pipe for ever."""
    from otecdyn.plots.pool import PARENT_POLL

    env = {**os.environ, "OTECDYN_PLOT_WORKERS": "2", "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, "-m", "otecdyn", "run", str(DECKS / "rotec_fig7.toml"), "-o",
                             str(tmp_path), "--force"], env=env, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        for line in proc.stderr:
            if line.startswith("motion: running"):
                break
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=60)
        assert _group_gone(proc.pid, 10 * PARENT_POLL + 5.0), "a plot worker outlived its killed main process"
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)


class _Done:
    def __init__(self, paths, done=True):
        self.paths, self._done = paths, done

    def done(self):
        return self._done

    def result(self):
        return self.paths


def test_an_interrupted_run_writes_the_lists_of_the_stages_whose_figures_are_drawn(tmp_path):
    """finish_plots(wait=False), as an interrupt calls it: the stages in order up to the first
    whose figures are still being drawn get their list of plots; that one and the later wait."""
    from types import SimpleNamespace

    from otecdyn.deck import parse_deck
    from otecdyn.stages import StageContext

    deck = parse_deck('[case]\nname = "demo"\n[[bodies]]\nname = "b"\nkind = "box"\nlength = 10.0\n'
                      'beam = 4.0\ndraft = 2.0\n', "demo.toml", tmp_path)
    ctx = StageContext(deck, tmp_path, quiet=True)
    ctx.plot_pool = SimpleNamespace(workers=1, result=PlotPool.result)
    png = tmp_path / "demo.hydro.a.png"
    png.write_bytes(b"png")
    ctx.pending_plots = [("hydro", "sha-h", [_Done([png])]), ("motion", "sha-m", [_Done([], done=False)]),
                         ("stats", "sha-s", [_Done([])])]
    ctx.finish_plots(wait=False)
    listing = json.loads((tmp_path / "demo.hydro.plots.json").read_text())
    assert listing["disc_file_sha256"] == "sha-h" and list(listing["plots"]) == [png.name]
    assert not (tmp_path / "demo.motion.plots.json").exists() and not (tmp_path / "demo.stats.plots.json").exists()
    assert [p[0] for p in ctx.pending_plots] == ["motion", "stats"]
