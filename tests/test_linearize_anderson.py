"""Anderson mixing in the linearization loop (otecdyn.motion.linearize.AndersonMixer).

References: D.G. Anderson (1965, for nonlinear integral equations: the method); F.A. Potra &
H. Engler, "A characterization of the behavior of the Anderson acceleration on linear problems"
(arXiv:1102.0796), abstract: on a linear problem, Anderson acceleration that does
not stagnate up to the grade n of the initial residual reaches the exact solution, and is
essentially equivalent to GMRES up to there. So a linear fixed-point map x = A x + b of
dimension n, mixed with full history, is solved after n + 1 evaluations.
The loop with and without mixing must find the same fixed point.
"""

from __future__ import annotations

import numpy as np
import pytest

from otecdyn.errors import ConvergenceError
from otecdyn.motion import IrregularSea, IterationSettings, solve_linearized
from otecdyn.motion.linearize import AndersonMixer

from test_motion_solver import CubicSpringSDOF


def test_linear_fixed_point_is_reached_in_n_plus_one_steps():
    rng = np.random.default_rng(7)
    n = 4
    a = 0.3 * rng.normal(size=(n, n))
    b = rng.uniform(1.0, 2.0, n)
    exact = np.linalg.solve(np.eye(n) - a, b)
    mixer = AndersonMixer(depth=n, relaxation=1.0)
    x = {"s": np.ones(n)}
    for _ in range(n + 1):
        est = {"s": a @ x["s"] + b}
        x = mixer.step(x, est, change=0.0)  # change 0: no restarts, pure mixing
    np.testing.assert_allclose(x["s"], exact, rtol=1e-9)
    # plain relaxation is nowhere near after the same number of steps (a real test of the mixing)
    y = np.ones(n)
    for _ in range(n + 1):
        y = a @ y + b
    assert np.max(np.abs(y - exact) / np.abs(exact)) > 1e-4


def test_extrapolation_that_flips_a_sign_falls_back_to_the_relaxed_step():
    # a map with slope near one: the secant step would overshoot to x = -24
    mixer = AndersonMixer(depth=2, relaxation=1.0)
    x1 = mixer.step({"s": np.array([1.0])}, {"s": np.array([0.5])}, change=0.5)
    np.testing.assert_allclose(x1["s"], [0.5])  # first step: relaxed
    x2 = mixer.step(x1, {"s": np.array([0.01])}, change=0.49)
    np.testing.assert_allclose(x2["s"], [0.01])  # the relaxed step, not the extrapolation
    assert not mixer.dg  # and the history was restarted


def test_complex_states_are_mixed_as_real_and_imaginary_parts():
    mixer = AndersonMixer(depth=1, relaxation=1.0)
    z = {"c": np.array([1.0 + 1.0j, 2.0 - 0.5j])}
    back = mixer._unflat(mixer._flat(z), z)
    np.testing.assert_array_equal(back["c"], z["c"])


def _cubic_spring_sea(relaxation, acceleration):
    omega = np.linspace(0.2, 0.6, 5)
    weights = np.full((5, 1), 0.3)
    return solve_linearized([CubicSpringSDOF(k3=2.0)], omega, np.zeros(1), IrregularSea(weights),
                            IterationSettings(max_iterations=200, tolerance=1e-11, relaxation=relaxation,
                                              acceleration=acceleration))


@pytest.mark.parametrize("relaxation", [0.3, 0.5, 0.8])
def test_mixing_finds_the_same_fixed_point_as_plain_relaxation(relaxation):
    plain, mixed = _cubic_spring_sea(relaxation, "none"), _cubic_spring_sea(relaxation, "anderson")
    np.testing.assert_allclose(mixed.states["s"], plain.states["s"], rtol=1e-9)
    assert mixed.iterations <= plain.iterations


def test_mixing_converges_where_undamped_iteration_cycles():
    # k = 1 + 2 sigma^2 with relaxation 1: the plain iteration settles into a two-cycle
    with pytest.raises(ConvergenceError):
        _cubic_spring_sea(1.0, "none")
    np.testing.assert_allclose(_cubic_spring_sea(1.0, "anderson").states["s"],
                               _cubic_spring_sea(0.5, "none").states["s"], rtol=1e-9)


def test_unknown_acceleration_is_refused():
    with pytest.raises(ValueError, match="acceleration"):
        solve_linearized([CubicSpringSDOF()], np.array([0.5]), np.zeros(1), IrregularSea(np.ones((1, 1))),
                         IterationSettings(acceleration="aitken"))


def test_complex_states_are_not_held_to_a_sign():
    """A complex coefficient may turn through any phase: a mixed step that changes the sign of its
    imaginary part is kept (a real one with the same numbers would fall back to relaxation)."""
    results = {}
    for kind in (complex, float):
        mixer = AndersonMixer(depth=2, relaxation=1.0)
        one = np.array([1.0], kind) if kind is float else np.array([1.0 + 1.0j])
        x1 = mixer.step({"s": one}, {"s": 0.5 * one}, change=0.5)
        x2 = mixer.step(x1, {"s": 0.01 * one}, change=0.49)
        results[kind] = (x2["s"], len(mixer.dg))
    assert results[float][1] == 0 and results[complex][1] == 1  # restarted / kept its history
    np.testing.assert_allclose(results[float][0], [0.01])           # the relaxed step
    assert results[complex][0][0].real < 0 and results[complex][0][0].imag < 0  # the extrapolation


def test_every_pass_is_reported():
    seen = []
    sol = solve_linearized([CubicSpringSDOF()], np.linspace(0.2, 0.6, 5), np.zeros(1), IrregularSea(np.full((5, 1), 0.1)),
                           IterationSettings(tolerance=1e-10), on_pass=lambda it, change: seen.append((it, change)))
    assert [it for it, _ in seen] == list(range(1, sol.iterations + 1))
    assert [c for _, c in seen] == list(sol.history)
