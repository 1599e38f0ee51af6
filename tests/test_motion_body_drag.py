"""Linearized Morison drag on a rigid body's members (Paulling eq. 3-4).

Reference: the fundamental Fourier coefficient of |cos t| cos t is 8/(3 pi) (so a quadratic drag
(1/2) rho A |U| U with U = V cos t has the first harmonic (8/3pi)(1/2) rho A V * V cos t), and for a
Gaussian velocity E[v F(v)]/E[v^2] = sqrt(8/pi) (1/2) rho A sigma (Paulling eq. 4).
"""

from __future__ import annotations

import numpy as np
import pytest

from test_motion_closedform import RHO, box_body

from otecdyn.motion import IrregularSea, IterationSettings, RegularSea, RigidBody, solve_linearized
from otecdyn.motion.body_drag import BodyDrag
from otecdyn.waves.kinematics import velocity


def held_body(omega, beta):
    # stiff (1e15) and light (1e3): its natural frequency, 1e6 rad/s, is far above the waves
    nw, nb = omega.size, beta.size
    return RigidBody("held", np.eye(6) * 1e3, np.zeros((nw, 6, 6)), np.zeros((nw, 6, 6)), np.eye(6) * 1e15,
                     np.zeros((nw, nb, 6), complex))


def drag_nodes(ref=(0.0, 0.0, 0.0), vector_drag=False):
    # a vertical node (column) and a horizontal node along y (a pontoon); per component unless
    # `vector_drag` (the 2-D normal drag, the default of BodyDrag)
    return BodyDrag("drag", "held", np.array(ref), np.array([[2.0, 0.0, -5.0], [0.0, 3.0, -8.0]]),
                    np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]), np.array([4.0, 6.0]), np.array([1.0, 2.0]),
                    water_density=RHO, vector_drag=vector_drag)


def _normals(drag, omega, beta):
    """Local components (axis, n1, n2) of the incident velocity at the two nodes [nw, nbeta, node, 3]."""
    U = velocity(omega, beta, np.array([2.0, 0.0]), np.array([0.0, 3.0]), np.array([-5.0, -8.0]))
    return np.einsum("nij,wbnj->wbni", drag.frames(), U)


def test_2d_drag_in_a_random_sea_closed_forms():
    """The 2-D normal drag (BodyDrag's default) of held nodes in a long-crested deep-water sea, against
    closed forms of E[J(u)], J = |u| I + u u^T / |u|, for Gaussian u (derived; drag_vector docstring):
    the pontoon across the waves sees an isotropic orbital velocity in its normal plane (equal,
    uncorrelated horizontal and vertical parts): E[J] = (3/2) E|u| I = (3/2) sqrt(pi/2) sigma I, against
    sqrt(8/pi) sigma per component (0.85 of it); the column sees flow along one normal: sqrt(8/pi)
    sigma along it and sqrt(2/pi) sigma across."""
    omega = np.linspace(0.3, 1.2, 10)
    beta = np.deg2rad([180.0])
    weights = np.full((10, 1), 0.05)
    drag = drag_nodes(vector_drag=True)
    sol = solve_linearized([held_body(omega, beta), drag], omega, beta, IrregularSea(weights))
    state = sol.states["drag"][0, 0]  # [node, 3, 3], local axes
    local = _normals(drag, omega, beta)
    sigma = np.sqrt(np.sum(np.abs(local) ** 2 * weights[..., None, None], axis=(0, 1)))  # [node, 3]
    q = 0.5 * RHO * np.array([[1.0, 4.0, 4.0], [2.0, 6.0, 6.0]])
    pontoon = state[1, 1:, 1:]
    assert sigma[1, 1] == pytest.approx(sigma[1, 2], rel=1e-12)  # isotropic in the normal plane
    np.testing.assert_allclose(pontoon, 1.5 * np.sqrt(np.pi / 2) * q[1, 1] * sigma[1, 1] * np.eye(2),
                               rtol=1e-8, atol=1e-8 * pontoon.max())
    i = 1 + int(np.argmax(sigma[0, 1:]))  # the column's normal along the waves
    j = 3 - i
    assert sigma[0, j] <= 1e-12 * sigma[0, i]
    assert state[0, i, i] == pytest.approx(np.sqrt(8 / np.pi) * q[0, i] * sigma[0, i], rel=1e-8)
    assert state[0, j, j] == pytest.approx(np.sqrt(2 / np.pi) * q[0, j] * sigma[0, i], rel=1e-8)
    assert abs(state[0, i, j]) <= 1e-8 * state[0, i, i]


def test_2d_drag_in_regular_waves_closed_forms():
    """Regular waves: on a circular orbit (the pontoon's normal plane, deep water) |u| = A is constant
    and |u| u = A u is linear: D = A I exactly; along the column's straight flow the describing
    function 8 A / (3 pi), across it 4 A / (3 pi) (the sin^2-weighted Jacobian)."""
    omega = np.array([0.4, 0.8, 1.2])
    beta = np.deg2rad([180.0])
    amp = 1.5
    drag = drag_nodes(vector_drag=True)
    sol = solve_linearized([held_body(omega, beta), drag], omega, beta, RegularSea(np.array(amp)))
    state = sol.states["drag"][:, 0]  # [nw, node, 3, 3]
    local = _normals(drag, omega, beta)[:, 0]  # [nw, node, 3]
    q = 0.5 * RHO * np.array([[1.0, 4.0, 4.0], [2.0, 6.0, 6.0]])
    a = amp * np.abs(local[:, 1, 1])  # the orbit's radius [m/s]
    np.testing.assert_allclose(amp * np.abs(local[:, 1, 2]), a, rtol=1e-12)
    np.testing.assert_allclose(state[:, 1, 1:, 1:], q[1, 1] * a[:, None, None] * np.eye(2),
                               rtol=1e-8, atol=1e-8 * state[:, 1].max())
    i = 1 + int(np.argmax(np.abs(local[0, 0, 1:])))
    j = 3 - i
    along = amp * np.abs(local[:, 0, i])
    np.testing.assert_allclose(state[:, 0, i, i], 8 / (3 * np.pi) * q[0, i] * along, rtol=1e-8)
    np.testing.assert_allclose(state[:, 0, j, j], 4 / (3 * np.pi) * q[0, j] * along, rtol=1e-8)


def test_held_body_drag_is_the_first_harmonic_of_quadratic_drag():
    omega = np.array([0.4, 0.8, 1.2])
    beta = np.deg2rad([180.0, 120.0])
    amp = 1.5
    drag = drag_nodes()
    sol = solve_linearized([held_body(omega, beta), drag], omega, beta, RegularSea(np.array(amp)))
    state = sol.states["drag"]
    U = velocity(omega, beta, np.array([2.0, 0.0]), np.array([0.0, 3.0]), np.array([-5.0, -8.0]))
    local = np.einsum("nij,wbnj->wbni", drag.frames(), U)  # (axis, n1, n2)
    q = 0.5 * RHO * np.array([[1.0, 4.0, 4.0], [2.0, 6.0, 6.0]])
    ref = 8 / (3 * np.pi) * q * amp * np.abs(local)
    # atol: the held body still moves ~1e-12 m under the drag force, shifting v by that much
    np.testing.assert_allclose(state, ref, rtol=1e-9, atol=1e-9 * ref.max())
    assert sol.iterations <= 2  # the body does not move: the first guess is the answer


def test_random_sea_uses_sqrt_8_over_pi_of_the_rms():
    omega = np.linspace(0.3, 1.2, 10)
    beta = np.deg2rad([180.0])
    weights = np.full((10, 1), 0.05)
    drag = drag_nodes()
    sol = solve_linearized([held_body(omega, beta), drag], omega, beta, IrregularSea(weights))
    U = velocity(omega, beta, np.array([2.0, 0.0]), np.array([0.0, 3.0]), np.array([-5.0, -8.0]))
    local = np.einsum("nij,wbnj->wbni", drag.frames(), U)
    sigma = np.sqrt(np.sum(np.abs(local) ** 2 * weights[..., None, None], axis=(0, 1)))
    q = 0.5 * RHO * np.array([[1.0, 4.0, 4.0], [2.0, 6.0, 6.0]])
    np.testing.assert_allclose(sol.states["drag"][0, 0], np.sqrt(8 / np.pi) * q * sigma, rtol=1e-9)


def test_floating_body_drag_converges_to_its_own_relative_velocity():
    omega = np.linspace(0.3, 1.5, 8)
    beta = np.deg2rad([180.0, 90.0])
    body = box_body("held", omega, beta)  # named "held" to reuse the drag nodes
    drag = drag_nodes()  # per component, as the closed form below
    amp = 2.0
    settings = IterationSettings(max_iterations=100, tolerance=1e-8, relaxation=0.5)
    sol = solve_linearized([body, drag], omega, beta, RegularSea(np.array(amp)), settings)
    v = drag.relative_velocity(omega, beta, sol.x)
    np.testing.assert_allclose(sol.states["drag"], 8 / (3 * np.pi) * drag.quadratic() * amp * np.abs(v), rtol=1e-6)
    free = solve_linearized([body], omega, beta, RegularSea(np.array(amp))).x["body:held"]
    # drag damps the heave resonance of the box
    assert np.abs(sol.x["body:held"][..., 2]).max() < np.abs(free[..., 2]).max()


def test_geometry_and_wave_kinematics_are_computed_once_across_passes(monkeypatch):
    """The frames, point maps and fluid velocities do not change between the passes of the
    linearization: each is computed once per drag component (the passes used to redo them)."""
    import otecdyn.motion.body_drag as module

    calls = {"velocity": 0, "frame": 0}
    real_velocity, real_frame = module.velocity, module.frame_from_axis

    def counted_velocity(*a, **k):
        calls["velocity"] += 1
        return real_velocity(*a, **k)

    def counted_frame(*a, **k):
        calls["frame"] += 1
        return real_frame(*a, **k)

    monkeypatch.setattr(module, "velocity", counted_velocity)
    monkeypatch.setattr(module, "frame_from_axis", counted_frame)
    n = 5
    drag = module.BodyDrag("d", "b", np.zeros(3), np.column_stack([np.arange(n), np.zeros(n), -np.arange(n) - 1.0]),
                           np.tile([0.0, 0.0, 1.0], (n, 1)), np.ones(n), np.ones(n))
    omega, beta = np.linspace(0.3, 1.5, 7), np.array([np.pi, 0.5 * np.pi])
    first = drag.fluid_velocity(omega, beta).copy()
    for _ in range(5):
        drag.frames(), drag.fluid_velocity(omega, beta)
    assert calls == {"velocity": 1, "frame": n}
    np.testing.assert_array_equal(drag.fluid_velocity(omega, beta), first)
    drag.fluid_velocity(omega[:3], beta)  # another grid is computed anew
    assert calls["velocity"] == 2
