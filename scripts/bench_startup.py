"""Benchmark of the whole process: start-up, `check`, a hydro-only run, the flagship's stats share and plots.

Every measurement is a fresh process (a user waits for the whole process), repeated `--repeat`
times with the cases interleaved (floor, help, check, ... then again), so a neighbour's load on
the shared 2-core machines falls on all of them alike; each ratio is reported as the ratio of the
minima and the median of the per-round ratios.

* floor: `python -c "import numpy, scipy.linalg, h5py, pydantic, click"`, the libraries a stage
  needs; `otecdyn --help` and `otecdyn check DECK` against it (target 1.5x).
* `otecdyn hydro --no-plots` (decks/hydro_box_barge.toml) against floor + the stage's own time
  (hydro compute and writing, timed inside the process): what the run costs beyond that.
* the flagship, decks/rotec_fig7.toml, `run --no-plots`: the share of the stats stage in the
  process's wall time (target 10 %), and a default run with plots against it (target 2x).

Modules are compiled once into a temporary cache (as an installed package has them), even where
the host sets PYTHONDONTWRITEBYTECODE. With `--before CHECKOUT` every case also runs with that checkout's code (PYTHONPATH), interleaved
with this one's, and the table gives both. Run:
`/work/venv/bin/python scripts/bench_startup.py --before /path/to/main --repeat 5`.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FLOOR = "import numpy, scipy.linalg, h5py, pydantic, click"

# Runs the command line in-process, timing each stage: prints {"stages": {name: s}} last.
DRIVER = r"""
import json, sys, time
from otecdyn.cli import main  # first, as `python -m otecdyn`: it sets the BLAS threads before numpy loads
import otecdyn.stages as st
times = {}
real = st.run_stage
def timed(ctx, name):
    t0 = time.perf_counter()
    try:
        return real(ctx, name)
    finally:
        times[name] = time.perf_counter() - t0
st.run_stage = timed
try:
    main(sys.argv[1:])
except SystemExit as exc:
    if exc.code:
        raise
print(json.dumps({"stages": times}))
"""


_PYCACHE: dict[Path, Path] = {}


def _env(checkout: Path) -> dict:
    # compiled modules cached as an installed package has them (some hosts set
    # PYTHONDONTWRITEBYTECODE, which recompiles every module of otecdyn in every process), in a
    # temporary folder per checkout, not in the checkout
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    return {**env, "PYTHONPATH": str(checkout), "MPLBACKEND": "Agg",
            "PYTHONPYCACHEPREFIX": str(_PYCACHE[checkout])}


# The CPU time of one plot function's figures, drawn in this process once matplotlib is loaded
# (as a plot worker draws them): prints the seconds.
FIGURES = r"""
import sys, tempfile, time
from pathlib import Path
from otecdyn.plots.pool import _warm, plot_function
import os
_warm(os.getppid())
out = Path(tempfile.mkdtemp())
t0 = time.process_time()
plot_function(sys.argv[1])(Path(sys.argv[2]), lambda suffix: out / suffix)
print(time.process_time() - t0)
"""

CPU_TIME: dict[str, float] = {}
"""CPU time [s] (user + system) of the last `wall` run of each command, its workers included."""


def _children_cpu() -> float:
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def wall(argv: list[str], checkout: Path) -> tuple[float, str]:
    """Wall time [s] of a fresh process, and its stdout; its CPU time, and that of the processes it
    waited for (plot workers), in CPU_TIME."""
    cpu0, t0 = _children_cpu(), time.perf_counter()
    res = subprocess.run(argv, capture_output=True, text=True, env=_env(checkout), cwd=checkout, timeout=1800)
    dt = time.perf_counter() - t0
    CPU_TIME[" ".join(argv)] = _children_cpu() - cpu0
    if res.returncode:
        raise RuntimeError(f"{' '.join(argv)} failed: {res.stderr.strip()[-2000:]}")
    return dt, res.stdout


def cases(checkout: Path, tmp: Path, which: set[str]) -> dict[str, callable]:
    py = sys.executable
    otec = [py, "-m", "otecdyn"]
    decks = checkout / "decks"
    out = {"floor": lambda: wall([py, "-c", FLOOR], checkout)[0]}
    if "startup" in which:
        out["--help"] = lambda: wall(otec + ["--help"], checkout)[0]
        out["check rotec_fig7"] = lambda: wall(otec + ["check", str(decks / "rotec_fig7.toml")], checkout)[0]
        out["check stats_directional"] = lambda: wall(otec + ["check", str(decks / "stats_directional.toml")],
                                                      checkout)[0]

        def hydro():
            t, text = wall([py, "-c", DRIVER, "hydro", "--no-plots", "-q", "--force", "-o", str(tmp / "hydro"),
                            str(decks / "hydro_box_barge.toml")], checkout)
            return t, json.loads(text.strip().splitlines()[-1])["stages"]["hydro"]
        out["hydro hydro_box_barge --no-plots"] = hydro
    if "flagship" in which or "plots" in which:
        def flagship(plots: bool):
            args = [] if plots else ["--no-plots"]
            argv = [py, "-c", DRIVER, "run", *args, "-q", "--force", "-o", str(tmp / f"fig7{plots}"),
                    str(decks / "rotec_fig7.toml")]
            t, text = wall(argv, checkout)
            return t, json.loads(text.strip().splitlines()[-1])["stages"], CPU_TIME[" ".join(argv)]
        out["run rotec_fig7 --no-plots"] = lambda: flagship(False)
        if "plots" in which:
            out["run rotec_fig7 (plots)"] = lambda: flagship(True)

            def stats_figures():  # on the stats file the --no-plots case wrote
                stats = tmp / "fig7False" / "rotec_fig7.stats.h5"
                return float(wall([py, "-c", FIGURES, "otecdyn.plots.stats:plot_stats", str(stats)],
                                  checkout)[1].split()[-1])
            out["stats figures"] = stats_figures
    return out


def measure(checkouts: dict[str, Path], repeat: int, which: set[str]) -> dict[str, dict[str, list]]:
    """{label: {case: [result per round]}}, cases and checkouts interleaved in every round."""
    results: dict[str, dict[str, list]] = {label: {} for label in checkouts}
    with tempfile.TemporaryDirectory(prefix="otecdyn-bench-") as tmp:
        for label, path in checkouts.items():
            _PYCACHE[path] = Path(tmp) / label / "pycache"
        table = {label: cases(path, Path(tmp) / label, which) for label, path in checkouts.items()}
        for label in checkouts:  # warm the file cache and write the upstream files once
            for fn in table[label].values():
                fn()
        for _ in range(repeat):
            for name in table[next(iter(checkouts))]:
                for label in checkouts:
                    results[label].setdefault(name, []).append(table[label][name]())
    return results


def _ratio_line(what: str, num: np.ndarray, den: np.ndarray, target: str) -> str:
    return (f"  {what:46s} min {num.min() / den.min():5.2f}   median {np.median(num / den):5.2f}   "
            f"(target {target})")


def report(label: str, res: dict[str, list]) -> None:
    floor = np.array(res["floor"])
    print(f"[{label}]  floor ({FLOOR}): min {floor.min():.3f} s, median {np.median(floor):.3f} s")
    for name in ("--help", "check rotec_fig7", "check stats_directional"):
        if name in res:
            t = np.array(res[name])
            print(f"  {name:24s} min {t.min():6.3f} s  median {np.median(t):6.3f} s")
            print(_ratio_line(f"{name} / floor", t, floor, "<= 1.5"))
    if "hydro hydro_box_barge --no-plots" in res:
        t = np.array([r[0] for r in res["hydro hydro_box_barge --no-plots"]])
        stage = np.array([r[1] for r in res["hydro hydro_box_barge --no-plots"]])
        print(f"  hydro hydro_box_barge --no-plots: min {t.min():.3f} s, of which the hydro stage "
              f"(compute + write) {np.median(stage):.3f} s median")
        print(_ratio_line("hydro / (floor + hydro stage)", t, floor + stage, "~1"))
    if "run rotec_fig7 --no-plots" in res:
        runs = res["run rotec_fig7 --no-plots"]
        t = np.array([r[0] for r in runs])
        stats = np.array([r[1]["stats"] for r in runs])
        shares = ", ".join(f"{k} {np.median([r[1][k] for r in runs]):.2f} s" for k in runs[0][1])
        print(f"  run rotec_fig7 --no-plots: min {t.min():.3f} s, median {np.median(t):.3f} s ({shares}, medians)")
        print(_ratio_line("stats stage / whole run", stats, t, "<= 0.10"))
        if "run rotec_fig7 (plots)" in res:
            plotted = res["run rotec_fig7 (plots)"]
            p = np.array([r[0] for r in plotted])
            cpu = np.array([r[2] for r in plotted])
            print(f"  run rotec_fig7 with plots: min {p.min():.3f} s, median {np.median(p):.3f} s; "
                  f"CPU (workers included) min {cpu.min():.2f} s, median {np.median(cpu):.2f} s "
                  f"against {np.median([r[2] for r in runs]):.2f} s without plots")
            print(_ratio_line("with plots / --no-plots", p, t, "<= 2"))
            # what no scheduling can beat on this machine: the run's CPU spread over every core, and
            # the stats stage's figures, which can start only when the last stage has written its
            # file, shared by the workers after the --no-plots run's time
            cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
            print(_ratio_line(f"floor: CPU with plots / {cores} cores / --no-plots", cpu / cores, t, "<= 2"))
            if "stats figures" in res:
                figs = np.array(res["stats figures"])
                workers = max(1, min(2, cores))
                print(f"  stats figures (one process, matplotlib loaded): CPU min {figs.min():.2f} s, "
                      f"median {np.median(figs):.2f} s")
                print(_ratio_line(f"floor: (--no-plots + stats figures / {workers} workers) / --no-plots",
                                  t + figs / workers, t, "<= 2"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--before", type=Path, help="a baseline checkout, measured interleaved with this one")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--only", default="startup,flagship,plots",
                        help="comma-separated: startup, flagship, plots (default: all)")
    args = parser.parse_args()
    checkouts = {"after (this checkout)": ROOT}
    if args.before:
        checkouts = {"before": args.before.resolve(), **checkouts}
    res = measure(checkouts, args.repeat, set(args.only.split(",")))
    print(f"{args.repeat} interleaved rounds, {os.cpu_count()} cores, load average "
          f"{', '.join(f'{x:.2f}' for x in os.getloadavg())} at the end")
    for label in checkouts:
        report(label, res[label])


if __name__ == "__main__":
    main()
