"""Morison loads on the pipe (Paulling eq. 6-11) and the equivalent drag linearization (eq. 3-4).

References nobody here wrote:
* the energy-equivalent linearization of quadratic drag (Paulling 1979 eq. 3, after Oakley,
  Paulling & Wood 1974): the linear coefficient dissipating, over a cycle of u = V cos(wt), the
  same energy as (1/2) rho C_D D |u| u; for a Gaussian velocity (eq. 4) the statistical
  linearization E[v F(v)] / E[v^2]. Both are checked here by direct quadrature of those
  definitions, not by the closed forms (8/3pi) V and sqrt(8/pi) sigma.
* deep-water linear wave kinematics: a_x = i w^2 e^{kz} cos(beta) e^{-ik x cos beta} per unit
  amplitude, whose depth integrals are elementary.
"""

from __future__ import annotations

import numpy as np
import pytest

from otecdyn.motion import IterationSettings, RegularSea, IrregularSea, solve_linearized
from otecdyn.motion.pipe_component import PipeAttachment, PipeComponent, attachment_springs
from otecdyn.motion.pipe_morison import (RANDOM_FACTOR, REGULAR_FACTOR, drag_per_velocity, inertia_loads,
                                         linear_drag)
from otecdyn.structure.pipe import PipeProperties, build_pipe, mesh

RHO, G = 1025.0, 9.80665


def props(n, e=3.0e10, d_o=10.0, d_i=9.0, ca=1.0, cd=0.8):
    f = lambda v: np.full(n, float(v))  # noqa: E731
    return PipeProperties(f(d_o), f(d_i), f(e), f(e / 2.4), f(2400.0), f(cd), f(ca), f(0.0), f(1.0), f(0.0))


def pipe(length=300.0, n=60, z_top=-5.0, **kw):
    s, lj = mesh(length, n)
    return build_pipe(12.0, -3.0, z_top, s, lj, props(n, **kw), water_density=RHO, gravity=G)


def test_regular_drag_linearization_is_energy_equivalent():
    # Mean power of (1/2) rho C_D D |u| u against u = V cos t, by quadrature over a cycle.
    v_amp, q = 2.3, 0.5 * RHO * 0.8 * 10.0
    t = np.linspace(0, 2 * np.pi, 20001)[:-1]
    u = v_amp * np.cos(t)
    p_quad = np.mean(q * np.abs(u) * u * u)
    c_l = linear_drag(v_amp, q, "regular")
    assert np.mean(c_l * u * u) == pytest.approx(p_quad, rel=1e-9)
    assert REGULAR_FACTOR == pytest.approx(8 / (3 * np.pi))


def test_random_drag_linearization_is_the_statistical_one():
    # E[v F(v)] / E[v^2] for Gaussian v, by adaptive quadrature over the normal density
    # (|v|^3 is not smooth at 0, so Gauss-Hermite would converge slowly).
    from scipy.integrate import quad

    sigma, q = 0.7, 123.0
    pdf = lambda v: np.exp(-0.5 * (v / sigma) ** 2) / (sigma * np.sqrt(2 * np.pi))  # noqa: E731
    e_vfv = 2 * quad(lambda v: v * q * v * v * pdf(v), 0, np.inf, epsabs=0, epsrel=1e-13)[0]
    e_v2 = 2 * quad(lambda v: v * v * pdf(v), 0, np.inf, epsabs=0, epsrel=1e-13)[0]
    c_stat = e_vfv / e_v2
    assert linear_drag(sigma, q, "random") == pytest.approx(c_stat, rel=1e-10)
    assert RANDOM_FACTOR == pytest.approx(np.sqrt(8 / np.pi))
    with pytest.raises(ValueError, match="regular"):
        linear_drag(1.0, 1.0, "sinusoidal")


@pytest.mark.parametrize("beta_deg", [180.0, 135.0, 90.0])
def test_inertia_load_resultant_and_moment_equal_the_depth_integrals(beta_deg):
    model = pipe()
    omega = np.array([0.4, 0.8, 1.3])
    beta = np.deg2rad([beta_deg])
    nodal, _ = inertia_loads(model, omega, beta)
    k = omega**2 / G
    coef = RHO * 2.0 * np.pi / 4 * 10.0**2  # (1 + C_a) rho A_o
    z_t, z_b = model.z[0], model.z[-1]
    phase = np.exp(-1j * k * (model.x * np.cos(beta[0]) + model.y * np.sin(beta[0])))
    amp = 1j * omega**2 * phase * coef
    force = amp * (np.exp(k * z_t) - np.exp(k * z_b)) / k
    # Moment about the top node of the horizontal load: int (z - z_t) q dz (about y for q_x: r x F).
    d = z_t - z_b
    lever = amp * np.exp(k * z_t) * ((1 - np.exp(-k * d) * (1 + k * d)) / k**2)
    fx = np.sum(nodal[:, 0, :, 0], axis=-1)
    fy = np.sum(nodal[:, 0, :, 1], axis=-1)
    np.testing.assert_allclose(fx, force * np.cos(beta[0]), rtol=1e-6, atol=1e-9 * np.abs(force).max())
    np.testing.assert_allclose(fy, force * np.sin(beta[0]), rtol=1e-6, atol=1e-9 * np.abs(force).max())
    # M_y = sum(r x F)_y + nodal M_y with r = (0, 0, z - z_t): (r x F)_y = (z - z_t) F_x.
    my = np.sum((model.z - z_t) * nodal[:, 0, :, 0], axis=-1) + np.sum(nodal[:, 0, :, 4], axis=-1)
    np.testing.assert_allclose(my, -lever * np.cos(beta[0]), rtol=1e-6, atol=1e-9 * np.abs(lever).max())


def test_finite_depth_kinematics_tend_to_deep_water():
    model = pipe()
    omega = np.array([0.6, 1.0])
    deep, _ = inertia_loads(model, omega, np.array([np.pi]))
    finite, _ = inertia_loads(model, omega, np.array([np.pi]), depth=3000.0)
    np.testing.assert_allclose(finite, deep, rtol=1e-6, atol=1e-9 * np.abs(deep).max())
    shallow, _ = inertia_loads(model, omega, np.array([np.pi]), depth=320.0)
    assert not np.allclose(shallow, deep, rtol=1e-3)


def held_cylinder(sea, omega, beta, vector_drag=True):
    """A short, very stiff pipe clamped to the earth at its top: it barely moves."""
    model = pipe(length=20.0, n=4, z_top=-2.0, e=3e14)
    comp = PipeComponent("cyl", model, vector_drag=vector_drag)
    k1, b1 = attachment_springs("rigid", model)
    att = PipeAttachment("cyl:attachment", comp.owns[0].name, None, (0.0, 0.0, 0.0), k1, b1)
    sol = solve_linearized([att, comp], omega, beta, sea, IterationSettings(tolerance=1e-8, relaxation=1.0))
    return model, comp, sol


def _along_and_across(state: np.ndarray, vector_drag: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x-x, y-y, x-y) drag coefficients of a pipe's state ([.., 2] per component, [.., 2, 2] 2-D)."""
    if vector_drag:
        return state[..., 0, 0], state[..., 1, 1], state[..., 0, 1]
    return state[..., 0], state[..., 1], np.zeros_like(state[..., 0])


@pytest.mark.parametrize("vector_drag", [True, False])
def test_linearized_drag_of_a_held_cylinder_in_regular_waves(vector_drag):
    """Along the flow the describing function 8 A |u| / (3 pi) (Paulling eq. 4) in either form; across
    it the 2-D form's 4 A |u| / (3 pi) (the cycle mean of |u| sin^2: J = |u| I + u u^T / |u|), the
    per-component form's zero."""
    omega, beta, amp = np.array([0.5, 0.9]), np.array([np.pi]), 1.7
    model, comp, sol = held_cylinder(RegularSea(np.full((2, 1), amp)), omega, beta, vector_drag)
    u = np.abs(np.exp(omega[:, None] ** 2 / G * model.z[None, :]) * omega[:, None])  # |u| per unit amplitude
    expect = 8 / (3 * np.pi) * amp * u * drag_per_velocity(model)[None, :]
    along, across, coupling = _along_and_across(sol.states["cyl"][:, 0], vector_drag)
    np.testing.assert_allclose(along, expect, rtol=1e-6)
    np.testing.assert_allclose(across, 0.5 * expect if vector_drag else 0.0, rtol=1e-6, atol=1e-9 * expect.max())
    np.testing.assert_allclose(coupling, 0.0, atol=1e-9 * expect.max())


@pytest.mark.parametrize("vector_drag", [True, False])
def test_linearized_drag_of_a_held_cylinder_in_a_random_sea(vector_drag):
    """Along the flow sqrt(8/pi) sigma (Borgman's Gaussian linearization) in either form; across it
    the 2-D form's E|u| = sqrt(2/pi) sigma, half of it."""
    omega, beta = np.linspace(0.3, 1.5, 30), np.array([np.pi])
    weights = np.full((30, 1), 0.02)
    model, comp, sol = held_cylinder(IrregularSea(weights), omega, beta, vector_drag)
    u2 = np.sum((np.exp(omega[:, None] ** 2 / G * model.z[None, :]) * omega[:, None]) ** 2 * weights, axis=0)
    expect = np.sqrt(8 / np.pi) * np.sqrt(u2) * drag_per_velocity(model)
    along, across, coupling = _along_and_across(sol.states["cyl"][0, 0], vector_drag)
    np.testing.assert_allclose(along, expect, rtol=1e-6)
    np.testing.assert_allclose(across, 0.5 * expect if vector_drag else 0.0, rtol=1e-6, atol=1e-9 * expect.max())
    np.testing.assert_allclose(coupling, 0.0, atol=1e-9 * expect.max())


def test_power_of_the_wave_load_is_dissipated_by_the_drag_damping():
    # Energy identity of the linearized system (no other damping): the mean power of the
    # exciting load, 1/2 Re[F^* (i w X)], equals the mean dissipation 1/2 w^2 X^* B X of the
    # linearized drag. A sign error in the drag force or damping would break it.
    model = pipe(length=200.0, n=40, z_top=-3.0, e=3e10)
    comp = PipeComponent("p", model)
    k1, b1 = attachment_springs("gimbal", model)
    att = PipeAttachment("p:attachment", comp.owns[0].name, None, (0.0, 0.0, 0.0), k1, b1)
    omega, beta = np.array([0.4, 0.7, 1.0]), np.array([np.pi])
    sol = solve_linearized([att, comp], omega, beta, RegularSea(np.full((3, 1), 2.0)),
                           IterationSettings(tolerance=1e-6))
    x = comp.node_motion(sol.x)[:, 0]                       # [nw, node, 6]
    state = sol.states["p"][:, 0]                          # [nw, node, 2, 2]
    node = {g.name: k for k, g in enumerate(comp.owns)}
    force = np.zeros(x.shape, complex)                      # [nw, node, 6], every block's share summed
    for b in comp.blocks(omega, beta, sol.states["p"]):
        if b.force is not None:
            force[:, node[b.acts_on[0]]] += b.force[:, 0]
    p_in = 0.5 * np.real(np.sum(np.conj(force) * 1j * omega[:, None, None] * x, axis=(1, 2)))
    p_out = 0.5 * omega**2 * np.real(np.einsum("wni,wnij,wnj->w", np.conj(x[..., :2]), state, x[..., :2]))
    np.testing.assert_allclose(p_in, p_out, rtol=1e-6)
    assert np.all(p_out > 0)
