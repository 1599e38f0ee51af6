"""Stages glue deck -> physics -> disc file. One module per stage, each with

    needed(deck) -> bool                whether `otecdyn run` runs it for this deck
    upstream(deck) -> tuple[str, ...]   the stages whose disc files it reads for this deck
    run(deck, ctx) -> Path              compute and write `<case>.<stage>.h5`

The CLI only calls these; no physics here, no click there.
"""

from __future__ import annotations

import hashlib
import importlib
import json
import sys
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

import h5py

from otecdyn.deck import Deck, deck_json
from otecdyn.atomic import write_atomically
from otecdyn.discfile import (DiscWriter, disc_path, file_sha256, is_up_to_date, make_output_folder, open_upstream,
                              outputs_intact, read_provenance, remove_temporaries, stale_message, write_disc)
from otecdyn.errors import DiscFileError, InputError

ORDER = ("hydro", "interact", "motion", "stats", "simulate")
T = TypeVar("T")

if TYPE_CHECKING:
    from otecdyn.plots.pool import PlotPool


@dataclass(frozen=True)
class OutputNamer:
    """`ctx.output(suffix)`: a side output beside the disc files, e.g.
    `output("hydro.added_mass.png")` -> `<out_dir>/<case>.hydro.added_mass.png` (an object, not a
    bound method, so that plot functions given it can run in another process)."""

    out_dir: Path
    case: str

    def __call__(self, suffix: str) -> Path:
        return self.out_dir / f"{self.case}.{suffix}"


def stage_module(name: str):
    return importlib.import_module(f"otecdyn.stages.{name}")


@dataclass
class StageContext:
    """What a stage needs besides the deck: where files go, and how to report."""

    deck: Deck
    out_dir: Path
    force: bool = False
    quiet: bool = False
    plots: bool = True
    inputs: dict[str, str] = field(default_factory=dict)
    deck_path: str = ""
    """The deck file as the user named it, for messages (`otecdyn hydro DECK`)."""
    strict: bool = False
    """Warnings are errors (`--strict`)."""
    warnings: list[str] = field(default_factory=list)
    """Warnings so far, `<stage>: warning: ...`; each disc file keeps its stage's."""
    plots_made: list[Path] = field(default_factory=list)
    """Plots of the running stage, made from its disc file once that is in place."""
    outputs: dict[str, str] = field(default_factory=dict)
    """Side outputs of the running stage written before its disc file (tables, exports): name ->
    SHA-256, kept in the disc file so a cut or deleted table makes the stage out of date."""
    plot_pool: PlotPool | None = None
    """Workers drawing the figures while the next stage computes (the CLI's `run` and stage
    commands); None draws them in this process."""
    plots_drawing: list = field(default_factory=list)
    """Futures of the running stage's figures in the plot pool."""
    pending_plots: list[tuple[str, str, list]] = field(default_factory=list)
    """(stage, disc file SHA-256, futures of :meth:`PlotPool.submit`) of figures still being drawn."""
    upstream_checked: set[str] = field(default_factory=set)
    """Upstream stages the running stage found fresh before it began (:func:`refuse_stale_upstream`):
    :meth:`open_upstream` does not read their provenance again."""

    def __post_init__(self) -> None:
        self.out_dir = Path(self.out_dir)
        self.output = OutputNamer(self.out_dir, self.deck.case.name)
        # once: the canonical JSON hashes every side file's bytes (a BEM file may be large)
        self._deck_json = deck_json(self.deck)
        self._sections = json.loads(self._deck_json)

    def section_sha256(self, section: str) -> str:
        """SHA-256 of one section of the canonical deck JSON (side files by content)."""
        return hashlib.sha256(json.dumps(self._sections.get(section), sort_keys=True,
                                         separators=(",", ":")).encode()).hexdigest()

    def stage_sha256(self, stage: str) -> str:
        """SHA-256 of the deck sections `stage` declares it reads (`reads(deck)`): what makes its
        disc file stale. A section it does not read (hydro: [waves]) changes nothing for it."""
        sections = stage_reads(stage, self.deck)
        return hashlib.sha256(json.dumps({s: self.section_sha256(s) for s in sections},
                                         sort_keys=True).encode()).hexdigest()

    def path(self, stage: str) -> Path:
        return disc_path(self.out_dir, self.deck.case.name, stage)

    def open_upstream(self, stage: str) -> h5py.File:
        """Open an upstream disc file (checked for freshness) and record it as an input."""
        path = self.path(stage)
        if not path.is_file():
            raise DiscFileError(f"{path}: no {stage} disc file; run `otecdyn {stage}` on this deck first "
                                f"(or `otecdyn run`, which runs every stage in order)")
        if not self.force and stage not in self.upstream_checked:
            refuse_stale(self, [stage])
        h5 = open_upstream(path, stage, self.stage_sha256(stage), force=True, deck=self.deck_path)
        self.inputs[path.name] = file_sha256(path)
        return h5

    @contextmanager
    def writer(self, stage: str) -> Iterator[DiscWriter]:
        """The stage's disc file; the stage's warnings go into its root attribute `warnings`
        (a JSON list) when the block ends, so warn before it does."""
        reads = {s: self.section_sha256(s) for s in stage_reads(stage, self.deck)}
        with write_disc(self.path(stage), stage, self.stage_sha256(stage), dict(self.inputs),
                        self._deck_json) as w:
            yield w
            w.attrs("/", warnings=json.dumps([x for x in self.warnings if x.startswith(f"{stage}:")]),
                    outputs=json.dumps(self.outputs, sort_keys=True), reads=json.dumps(reads, sort_keys=True))

    def side_output(self, suffix: str, data: bytes) -> Path:
        """Write a side output (`output(suffix)`) whole or not at all, and record it for the disc
        file (call before the stage's `writer` block ends)."""
        path = self.output(suffix)
        make_output_folder(path.parent)
        write_atomically(path, data)
        self.outputs[path.name] = hashlib.sha256(data).hexdigest()
        return path

    def plotted(self, stage: str, path: Path) -> None:
        """A plot the stage made (after its disc file): said, and listed for `plots_intact`."""
        self.plots_made.append(Path(path))
        self.say(f"{stage}: plot {Path(path).name}")

    def draw(self, stage: str, func: str, *args, **kwargs) -> None:
        """The stage's figures by the plot function named `func` ("module:function", so that this
        process need not import matplotlib) called with `*args, **kwargs`; it reads the stage's
        disc file, written by now. In the plot pool's workers if there is one (the plots' list is
        then written by :meth:`finish_plots`), else here."""
        if self.plot_pool is None:
            from otecdyn.plots.pool import plot_function

            made = plot_function(func)(*args, **kwargs)
            for p in [made] if isinstance(made, (str, Path)) else made:
                self.plotted(stage, p)
        else:
            self.plots_drawing.extend(self.plot_pool.submit(func, *args, **kwargs))

    def finish_plots(self, wait: bool = True) -> None:
        """Wait for the figures the workers are drawing; say them and write each stage's list of
        plots (`plots_intact`), stage by stage in the order they ran. With `wait` false, only for
        the stages (in that order) whose figures are all drawn by now: an interrupted run keeps
        them."""
        if self.plot_pool is None:
            return
        while self.pending_plots:
            stage, disc_sha, futures = self.pending_plots[0]
            if not wait and not all(f.done() for f in futures):
                return
            made = []
            for i in range(0, len(futures), self.plot_pool.workers):
                made += self.plot_pool.result(futures[i:i + self.plot_pool.workers])
            for p in made:
                self.say(f"{stage}: plot {Path(p).name}")
            _write_plot_list(self, stage, disc_sha, made)
            self.pending_plots.pop(0)

    def record_output(self, path: Path) -> None:
        """Record a side output another writer made (an export), as `side_output` does."""
        self.outputs[Path(path).name] = file_sha256(path)

    def progress(self, items: Iterable[T], label: str, length: int | None = None) -> Iterator[T]:
        """Iterate with a progress bar on stderr when it is a terminal; silent with --quiet and in
        logs (a bar there leaves only its bare label; the CLI reports each stage in a sentence)."""
        if self.quiet or not sys.stderr.isatty():
            yield from items
            return
        import click

        with click.progressbar(items, label=label, length=length, file=sys.stderr) as bar:
            yield from bar

    def warn(self, stage: str, text: str) -> None:
        """A warning: on stderr even with --quiet (a batch log must show it), kept in the stage's
        disc file; with --strict an error instead (exit 2)."""
        line = f"{stage}: warning: {text}"
        if self.strict:
            raise InputError(f"{line} (--strict makes warnings errors)")
        self.warnings.append(line)
        print(line, file=sys.stderr, flush=True)

    def say(self, text: str) -> None:
        """A line of report on stderr (silent with --quiet)."""
        if not self.quiet:
            print(text, file=sys.stderr, flush=True)


LOCK_NAME = ".otecdyn.lock"


@contextmanager
def output_lock(ctx: StageContext) -> Iterator[None]:
    """Hold the output folder for one command: a second run into the same folder exits 2 at once
    instead of interleaving its files with ours. Files a killed run left half-written are removed
    here, where no other writer can be at work. An advisory lock (fcntl.flock), released by the
    system if the process dies; where fcntl does not exist (Windows) the folder is not locked."""
    make_output_folder(ctx.out_dir)
    lock_path = ctx.out_dir / LOCK_NAME
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows
        yield
        return
    try:
        fh = open(lock_path, "a+")
    except OSError as exc:
        raise InputError(f"{ctx.out_dir}: cannot write in the output folder ({exc.strerror or exc})") from None
    with fh:
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise InputError(f"{ctx.out_dir}: another otecdyn run is writing into this folder (lock "
                             f"{LOCK_NAME}); wait for it to finish, or give another -o") from None
        try:
            for stale in remove_temporaries(ctx.out_dir, ctx.deck.case.name):
                ctx.say(f"removed {stale.name}, left by an interrupted run")
            yield
        finally:
            fcntl.flock(fh.fileno(), fcntl.LOCK_UN)


def upstream_inputs(ctx: StageContext, name: str) -> dict[str, str] | None:
    """The inputs a stage would record now, or None if an upstream file is missing."""
    inputs = {}
    for stage in stage_module(name).upstream(ctx.deck):
        path = ctx.path(stage)
        if not path.is_file():
            return None
        inputs[path.name] = file_sha256(path)
    return inputs


def up_to_date(ctx: StageContext, name: str) -> bool:
    inputs = upstream_inputs(ctx, name)
    return (inputs is not None and is_up_to_date(ctx.path(name), ctx.stage_sha256(name), inputs)
            and outputs_intact(ctx.path(name)) and (not ctx.plots or plots_intact(ctx, name)))


def stage_reads(name: str, deck: Deck) -> tuple[str, ...]:
    """The deck sections a stage reads for this deck (its module's `reads(deck)`; every section if
    it declares none)."""
    reads = getattr(stage_module(name), "reads", None)
    return tuple(Deck.model_fields) if reads is None else tuple(reads(deck))


class UndeclaredSection(RuntimeError):
    """A stage read a deck section it does not declare in `reads`: a bug in otecdyn, since its
    disc file would not go stale when that section changes. Not an AttributeError, so that
    `getattr(deck, name, default)` cannot swallow it."""


class DeckView:
    """The deck as a stage sees it: the sections it declares (and [case]); any other section is
    refused, so a stage cannot come to depend on input its freshness does not cover."""

    __slots__ = ("_deck", "_allowed", "_stage")

    def __init__(self, deck: Deck, allowed: tuple[str, ...], stage: str) -> None:
        object.__setattr__(self, "_deck", deck)
        object.__setattr__(self, "_allowed", frozenset(allowed) | {"case"})
        object.__setattr__(self, "_stage", stage)

    def __getattr__(self, name: str):
        if name in Deck.model_fields and name not in self._allowed:
            raise UndeclaredSection(f"the {self._stage} stage read [{name}], which its reads() does not declare "
                                    f"({', '.join(sorted(self._allowed))})")
        return getattr(self._deck, name)


def run_stage(ctx: StageContext, name: str) -> Path:
    ctx.finish_plots(wait=False)  # the lists of earlier stages whose figures are drawn
    ctx.inputs, ctx.outputs, ctx.plots_made, ctx.plots_drawing = {}, {}, [], []
    ctx.upstream_checked = set()
    refuse_stale_upstream(ctx, name)
    path = stage_module(name).run(DeckView(ctx.deck, stage_reads(name, ctx.deck), name), ctx)
    if ctx.plots:  # the plots' list, last: a run cut before it leaves the stage out of date
        if ctx.plots_drawing:
            ctx.pending_plots.append((name, file_sha256(path), ctx.plots_drawing))
        else:
            _write_plot_list(ctx, name, file_sha256(path), ctx.plots_made)
    return path


def _write_plot_list(ctx: StageContext, name: str, disc_sha256: str, plots: list[Path]) -> None:
    listing = {"disc_file_sha256": disc_sha256, "plots": {Path(p).name: file_sha256(p) for p in plots}}
    write_atomically(_plot_list(ctx, name), json.dumps(listing, indent=1, sort_keys=True).encode())


def _plot_list(ctx: StageContext, name: str) -> Path:
    return ctx.output(f"{name}.plots.json")


def plots_intact(ctx: StageContext, name: str) -> bool:
    """True if the plots of the stage's disc file as it is now are all there, unchanged: the list
    `<case>.<stage>.plots.json` names the disc file (SHA-256) they were made from and each plot."""
    try:
        listing = json.loads(_plot_list(ctx, name).read_text())
        if listing["disc_file_sha256"] != file_sha256(ctx.path(name)):
            return False
        return all((ctx.out_dir / n).is_file() and file_sha256(ctx.out_dir / n) == sha
                   for n, sha in listing["plots"].items())
    except (OSError, ValueError, KeyError, TypeError):
        return False


def refuse_stale_upstream(ctx: StageContext, name: str) -> None:
    """Every stale upstream file of a stage, one line each, before the stage reads any: `stats`
    reads hydro and motion, and both are stale after a deck change, not just the first opened."""
    if not ctx.force:
        present = [s for s in stage_module(name).upstream(ctx.deck) if ctx.path(s).is_file()]
        refuse_stale(ctx, present)
        ctx.upstream_checked = set(present)


def refuse_stale(ctx: StageContext, stages: list[str]) -> None:
    """DiscFileError naming each of these stages' files made from other deck sections than the
    ones it reads now, and which sections changed."""
    problems = []
    for stage in stages:
        path = ctx.path(stage)
        attrs = read_provenance(path)
        if attrs["deck_sha256"] == ctx.stage_sha256(stage):
            continue
        try:
            made = json.loads(str(attrs.get("reads", "")))
        except ValueError:
            made = {}
        changed = [s for s in stage_reads(stage, ctx.deck) if made.get(s) != ctx.section_sha256(s)]
        problems.append(stale_message(path, stage, attrs["deck_sha256"], ctx.stage_sha256(stage), ctx.deck_path,
                                      changed))
    if problems:
        raise DiscFileError(problems)


MAY_NEED = {"hydro": ("bodies",), "interact": ("interactions",), "motion": ("bodies", "pipes"),
            "stats": ("stats",), "simulate": ("simulate",)}
"""A stage can be needed only by a deck that gives one of these sections; its module's `needed`
decides, and is not imported for a deck without them (a command imports only what it runs)."""


def may_be_needed(name: str, deck: Deck) -> bool:
    return any(getattr(deck, section) for section in MAY_NEED.get(name, tuple(Deck.model_fields)))


def needed_stages(deck: Deck) -> list[str]:
    return [name for name in ORDER if may_be_needed(name, deck) and stage_module(name).needed(deck)]
