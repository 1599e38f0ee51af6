"""The one linearization loop: non-linear springs (MACOF App. C) and quadratic drag (Paulling eq. 3-4).

Steps (Paulling's steps 1-5, MACOF's cross point of Fig. C-7): assume coefficients, assemble and
solve, recompute the coefficients from the response level (amplitude per frequency and height in
regular waves, RMS over the sea state in random seas), relax
``state = (1 - r) state_old + r state_new`` (r = 0.5 is Paulling's average of assumed and computed
values) and repeat until the largest relative change of any coefficient is below the tolerance.

Acceleration (default): Anderson mixing of depth m (D.G. Anderson 1965; on linear maps it is
essentially GMRES, Potra & Engler, arXiv:1102.0796) over all coefficients, each weighted by its
first estimate so that the least squares measures relative changes as the stopping test does:

    x_{k+1} = x_k + r g_k - (dX + r dG) gamma,   gamma = argmin || W (g_k - dG gamma) ||

with g = update - state and dX, dG the last m differences of states and of g. A step that would
flip the sign of a real coefficient against the relaxed step (a negative drag or spring
coefficient), or follows a change more than twice the previous one, is replaced by the plain
relaxed step and the history restarts, so the loop never does worse than plain relaxation for
long. The converged answer is the same fixed
point; only the number of passes changes.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from otecdyn.errors import ComputationError, ConvergenceError
from otecdyn.motion.assemble import PassAssembler, System, assemble
from otecdyn.motion.components import Response, Sea
from otecdyn.motion.solve import Method, solution_ok, solve_system


@dataclass(frozen=True)
class IterationSettings:
    """Controls of the loop (the deck's `[analysis.iteration]`)."""

    max_iterations: int = 50
    tolerance: float = 1e-3
    relaxation: float = 0.5
    acceleration: str = "anderson"
    """"anderson" (mixing of depth `history`) or "none" (plain relaxation, Paulling's steps)."""
    history: int = 3


@dataclass(frozen=True)
class MotionSolution:
    """The solved system.

    Attributes
    ----------
    x
        DOF group name -> transfer function [nw, nbeta, size] complex per unit wave amplitude.
    states
        Component name -> final linearized coefficients (only amplitude-dependent components).
    iterations
        Number of assemble/solve passes of the loop (1 for a linear system).
    history
        Largest relative change of the coefficients after each pass.
    system
        The last assembled system.
    """

    x: dict[str, np.ndarray]
    states: dict[str, np.ndarray]
    iterations: int
    history: tuple[float, ...]
    system: System = field(repr=False)

    @property
    def converged(self) -> bool:
        return True


def node_matrices(state: np.ndarray) -> bool:
    """Whether a state is a real matrix per node, [.., node, k, k] of 5 dimensions (the 2-D drag's):
    its entries are measured and mixed as a matrix (:func:`relative_change`, the sign guard of
    :class:`AndersonMixer`)."""
    return state.ndim == 5 and state.shape[-1] == state.shape[-2] and not np.iscomplexobj(state)


def relative_change(new: np.ndarray, old: np.ndarray) -> float:
    """max |new - old| / max(|new|, |old|) elementwise, over the entries that matter.

    Entries below 1e-6 of the array's largest magnitude are measured against that floor (a
    coefficient that vanishes by symmetry, or a spring at rest, must not stall the loop on
    round-off: they carry no weight in the solution). The entries of a matrix per node (a real
    state [.., node, k, k] of 5 dimensions: the 2-D drag's) are measured against the largest of
    their matrix: an off-diagonal coupling that passes through zero along the pipe or over the
    frequencies matters as much as the matrix it sits in, not more.
    """
    new = np.asarray(new)
    old = np.asarray(old)
    scale = np.maximum(np.abs(new), np.abs(old))
    if node_matrices(new):
        scale = np.broadcast_to(scale.max(axis=(-2, -1), keepdims=True), scale.shape)
    floor = 1e-6 * max(float(scale.max(initial=0.0)), 1e-300)
    return float(np.max(np.abs(new - old) / np.maximum(scale, floor), initial=0.0))


def solve_linearized(components: Sequence[Any], omega: np.ndarray, wave_direction: np.ndarray,
                     sea: Sea, settings: IterationSettings = IterationSettings(),
                     method: Method = "auto", on_pass: Callable[[int, float], None] | None = None
                     ) -> MotionSolution:
    """Solve the system of `components`, iterating the amplitude-dependent ones to convergence.

    `on_pass(iteration, change)` is called after every pass of the loop (a progress report).

    Raises
    ------
    ConvergenceError
        If the relative change is still above the tolerance after `max_iterations` passes.
    """
    omega = np.asarray(omega, float)
    wave_direction = np.asarray(wave_direction, float)
    nonlinear = [c for c in components if hasattr(c, "update_state")]
    states = {c.name: np.asarray(c.initial_state(omega, wave_direction, sea)) for c in nonlinear}
    if settings.acceleration not in ("anderson", "none"):
        raise ValueError(f"IterationSettings.acceleration must be 'anderson' or 'none', got {settings.acceleration!r}")
    mixer = None
    if nonlinear and settings.acceleration == "anderson":
        mixer = AndersonMixer(settings.history, settings.relaxation)
    history: list[float] = []
    assembler = PassAssembler(components, omega, wave_direction, states, method) if nonlinear else None
    for it in range(1, settings.max_iterations + 1):
        system = assembler(states) if assembler is not None else assemble(components, omega, wave_direction, states)
        # the block-LU residual is checked once, on the converged solution (below)
        x = solve_system(system, method, check=not nonlinear)
        if not nonlinear:
            return MotionSolution(x, {}, 1, (), system)
        response = Response(x, sea, omega, wave_direction)
        estimates = {c.name: np.asarray(c.update_state(response, states[c.name])) for c in nonlinear}
        change = max(relative_change(estimates[n], states[n]) for n in states)
        history.append(change)
        if on_pass is not None:
            on_pass(it, change)
        if change < settings.tolerance:
            if method != "dense" and not solution_ok(system, x, method):
                # an inaccurate block LU (a near-singular pivot block): redo the loop densely
                return solve_linearized(components, omega, wave_direction, sea, settings, "dense", on_pass)
            # The coefficients used for x are the ones that reproduce themselves: keep them.
            return MotionSolution(x, states, it, tuple(history), system)
        if mixer is None:
            r = settings.relaxation
            states = {n: (1.0 - r) * states[n] + r * estimates[n] for n in states}
        else:
            states = mixer.step(states, estimates, change)
    names = ", ".join(c.name for c in nonlinear)
    raise ConvergenceError(
        f"the linearization of {names} did not converge in {settings.max_iterations} iterations: "
        f"last relative change {history[-1]:.3g} > tolerance {settings.tolerance:g} "
        f"(changes: {', '.join(f'{h:.2g}' for h in history[-5:])}); raise "
        f"[analysis.iteration].max_iterations or lower relaxation (now {settings.relaxation:g}"
        f"{', acceleration ' + settings.acceleration if settings.acceleration != 'none' else ''})")


RESTART_GROWTH = 2.0
"""The mixing restarts from a plain relaxed step when a pass's relative change exceeds this
multiple of the previous one. Mixed steps are not monotone: restarting on any growth (factor 1)
cost up to 5x the passes on hard linear test maps (spectral radius 0.9, 6 unknowns), never
restarting lost the guard against a mixing that diverges; the sample decks converge in the same
number of passes with 1, 2 or 10."""


class AndersonMixer:
    """Anderson mixing of the linearized coefficients (Anderson 1965; damped by the relaxation r).

    The states of all components are flattened into one real vector x (complex states as
    real and imaginary parts); weights 1 / max(|x|, 1e-6 max|x|) from the first estimate make
    the least squares relative, like :func:`relative_change`. The sign safeguard applies to
    real states (coefficients that must not change sign); complex ones have no sign to keep.
    """

    def __init__(self, depth: int, relaxation: float):
        self.depth = max(int(depth), 0)
        self.r = float(relaxation)
        self.weight: np.ndarray | None = None
        self.signed: np.ndarray | None = None
        self.x_prev: np.ndarray | None = None
        self.g_prev: np.ndarray | None = None
        self.change_prev = np.inf
        self.dx: list[np.ndarray] = []
        self.dg: list[np.ndarray] = []

    @staticmethod
    def _flat(states: dict[str, np.ndarray]) -> np.ndarray:
        parts = []
        for v in states.values():
            v = np.asarray(v)
            parts.append(np.concatenate([v.real.ravel(), v.imag.ravel()]) if np.iscomplexobj(v)
                         else v.astype(float).ravel())
        return np.concatenate(parts)

    @staticmethod
    def _signed(states: dict[str, np.ndarray]) -> np.ndarray:
        """True for the entries of :meth:`_flat` whose sign a mixed step must keep: those of real
        states, but of a matrix per node (a real state [.., node, k, k] of 5 dimensions: the 2-D
        drag's) only the diagonal, the damping coefficients; its off-diagonal couplings take either
        sign (and are round-off of zero for a flow along one axis, whose sign flips at random)."""
        parts = []
        for v in states.values():
            v = np.asarray(v)
            if np.iscomplexobj(v):
                parts.append(np.zeros(2 * v.size, bool))
            elif node_matrices(v):
                parts.append(np.broadcast_to(np.eye(v.shape[-1], dtype=bool), v.shape).ravel())
            else:
                parts.append(np.ones(v.size, bool))
        return np.concatenate(parts)

    @staticmethod
    def _unflat(vec: np.ndarray, like: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        out, i = {}, 0
        for n, v in like.items():
            v = np.asarray(v)
            size = v.size
            if np.iscomplexobj(v):
                out[n] = (vec[i:i + size] + 1j * vec[i + size:i + 2 * size]).reshape(v.shape)
                i += 2 * size
            else:
                out[n] = vec[i:i + size].reshape(v.shape)
                i += size
        return out

    def restart(self) -> None:
        self.dx.clear()
        self.dg.clear()

    def step(self, states: dict[str, np.ndarray], estimates: dict[str, np.ndarray],
             change: float) -> dict[str, np.ndarray]:
        """The next states from the current ones and their updates (`change`: this pass's relative change)."""
        x = self._flat(states)
        g = self._flat(estimates) - x
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(g))):
            # LAPACK would print its own complaint and fail; say what it is instead
            raise ComputationError("linearization: the linearized coefficients are not finite (they overflow): "
                                   "check the drag coefficients, areas and spring curves of the deck")
        if self.weight is None:
            self.signed = self._signed(states)
            scale = np.maximum(np.abs(x), np.abs(x + g))
            self.weight = 1.0 / np.maximum(scale, 1e-6 * max(float(scale.max(initial=0.0)), 1e-300))
        if self.x_prev is not None:
            self.dx.append(x - self.x_prev)
            self.dg.append(g - self.g_prev)
            del self.dx[:-self.depth or len(self.dx)], self.dg[:-self.depth or len(self.dg)]
        if change > RESTART_GROWTH * self.change_prev:  # the mixing made things worse: start again
            self.restart()
        self.x_prev, self.g_prev, self.change_prev = x, g, change
        plain = x + self.r * g
        new = plain
        if self.dg:
            dG = np.stack(self.dg, axis=1)
            dX = np.stack(self.dx, axis=1)
            gamma = np.linalg.lstsq(self.weight[:, None] * dG, self.weight * g, rcond=1e-10)[0]
            new = plain - (dX + self.r * dG) @ gamma
            new = np.where(plain == 0.0, 0.0, new)
            if not np.all(np.isfinite(new)) or np.any((new * plain < 0.0) & self.signed):
                self.restart()
                new = plain
        return self._unflat(new, states)
