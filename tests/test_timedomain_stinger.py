"""Stinger contact, the tensioner and the clamped (J-lay) top against closed forms.

Overbend: a pipe pulled over a circular stinger by a tension T conforms to it wherever the rollers
push (contact pressure ~ T / rho > 0), so its centreline follows the circle of radius
rho = R_rollers + D/2 and its curvature there is 1/rho (geometry of the circle; the S-lay
overbend, bending strain D / (2 rho) at the outer fibre). Away from the
contact ends (boundary layers of length sqrt(EI/T)) the link model's curvature (q_{j+1} - q_j)/l
differs from 1/rho only by (a) the chord polygon: consecutive joints on the circle turn the link
by 2 asin(l / 2 rho), a relative excess l^2 / (24 rho^2), and (b) the rollers' give: the joint
reaction T l / rho on springs k l' pushes the centreline in by delta = T / (rho k'), a relative
excess delta / rho. Both are derived here; the test allows five times their sum.
"""

from __future__ import annotations

import numpy as np
import pytest

from otecdyn.timedomain.chain import uniform_pipe
from otecdyn.timedomain.simulation import Boundary, simulate, spring_moments, static_equilibrium
from otecdyn.timedomain.stinger import Stinger


def test_pipe_over_a_circular_stinger_has_the_overbend_curvature_one_over_rho():
    n, length, rho, ei, tension, k_per_length = 60, 60.0, 100.0, 1e6, 2e5, 1e7
    chain = uniform_pipe(n, length, 150.0, 0.4, bending_stiffness=ei, drag_coefficient=0.0)
    ell = length / n
    stinger = Stinger(centre=(0.0, -rho), radius=rho, angle_low=np.deg2rad(30.0), angle_high=np.deg2rad(91.0),
                      stiffness=np.full(n + 1, k_per_length * ell))
    pull = np.deg2rad(-20.0)
    bnd = Boundary(top=(0.0, 0.0), tip="free", tip_force=(tension * np.cos(pull), tension * np.sin(pull)),
                   stinger=stinger)
    st = static_equilibrium(chain, bnd)
    assert st.success, st.message
    pos = np.concatenate([[[0.0, 0.0]], np.cumsum(ell * np.stack([np.cos(st.q), np.sin(st.q)], -1), axis=0)])
    r = np.hypot(pos[:, 0], pos[:, 1] + rho)
    contact = np.flatnonzero(r < rho)
    assert contact.size > 20  # the pipe wraps the arc down to about where its tangent meets the pull
    boundary = int(np.ceil(3 * np.sqrt(ei / tension) / ell))  # three boundary-layer lengths
    inner = contact[(contact > contact[0] + boundary) & (contact < contact[-1] - boundary)]
    assert inner.size > 10
    kappa = -np.diff(st.q)[inner - 1] / ell  # at joint j between links j-1 and j; overbend turns clockwise
    excess = ell**2 / (24 * rho**2) + tension / (rho * k_per_length) / rho
    assert np.max(np.abs(kappa * rho - 1.0)) < 5 * excess
    moment = spring_moments(chain, st.q, np.zeros(n))[0][inner - 1]
    assert np.max(np.abs(-moment * rho / ei - 1.0)) < 5 * excess  # M = EI / rho


def test_clamped_top_holds_the_j_lay_angle_under_a_pull_along_it():
    """A weightless pipe clamped at angle theta and pulled along theta stays straight at theta
    (no moment anywhere); pulled at an angle off it, the clamp's couple k (q_0 - theta) balances the
    pull's moment about the top: for one link, k (q0 - theta) = l |F| sin(alpha - q0) (derived)."""
    theta = np.deg2rad(-80.0)
    chain = uniform_pipe(1, 10.0, 100.0, 0.2, water_density=100.0 / (np.pi * 0.01), drag_coefficient=0.0)
    assert abs(chain.weight[0]) < 1e-9  # neutrally buoyant
    k = 1e6
    f, alpha = 1e4, np.deg2rad(-60.0)
    bnd = Boundary(top=(0.0, 0.0), tip="free", tip_force=(f * np.cos(alpha), f * np.sin(alpha)), top_angle=theta,
                   top_stiffness=k)
    st = static_equilibrium(chain, bnd, q_guess=[theta])
    assert st.success, st.message
    q0 = st.q[0]
    assert k * (q0 - theta) == pytest.approx(10.0 * f * np.sin(alpha - q0), rel=1e-8)
    res = simulate(chain, bnd, st.q, 2.0, 0.1)
    assert res.success and np.max(np.abs(res.q[:, 0] - q0)) < 1e-6  # it stays there


def _tensioned(n):
    chain = uniform_pipe(n, 540.0, 180.0, 0.4, bending_stiffness=1e5, seabed_z=-100.0,
                         seabed_stiffness_per_length=1e6)
    return chain, Boundary(top=(0.0, -15.0), tip="pinned", anchor=(525.0, -100.0), tensioner=((1.0, 0.0), 2.0e5))


@pytest.mark.slow
def test_tensioner_pays_out_to_the_touchdown_catenary_of_its_lay_tension():
    """A horizontal tensioner holding T lets the top slide until H = T: the suspended part is the
    catenary a = T / w with its vertex at touchdown (Faltinsen 1990 eq. 8.7-8.8, as in
    test_timedomain_static), so the top sits at x = x_anchor - [a arcosh(1 + h/a) + L - sqrt(h^2 + 2 h a)]
    (h down to the pipe resting at the soil's penetration). The link model's error in that
    position falls at (at least) second order in the link length (EI 1e5 N m^2 only keeps the
    links from folding on the frictionless seabed: bending length sqrt(EI/T) = 0.7 m)."""
    errors = []
    for n in (40, 80):
        chain, bnd = _tensioned(n)
        st = static_equilibrium(chain, bnd)
        assert st.success, st.message
        w = chain.weight.sum() / chain.total_length
        pen = w / 1e6
        h = -15.0 - (-100.0 - pen)
        a = 2.0e5 / w
        x_top = 525.0 - (a * np.arccosh(1 + h / a) + 540.0 - np.sqrt(h * h + 2 * h * a))
        errors.append(abs(st.payout - x_top))
        assert st.tip_force[0] == pytest.approx(2.0e5, rel=1e-9)  # the anchor holds H = T
    assert errors[1] < errors[0] / 3 and errors[1] < 0.01


def test_tensioner_holds_the_lay_tension_while_the_vessel_heaves():
    from dataclasses import replace

    from otecdyn.timedomain.simulation import TopMotion

    chain, bnd = _tensioned(40)
    st = static_equilibrium(chain, bnd)
    bnd = replace(bnd, motion=TopMotion(amplitude=(1.0, 2.0), period=10.0, ramp=10.0))
    res = simulate(chain, bnd, st.q, 10.0, 0.1, payout0=st.payout)
    assert res.success, res.message
    assert np.max(np.abs(res.top_force[:, 0] + 2.0e5)) < 1e-9 * 2.0e5  # -T e on the pipe, at every instant
    assert np.ptp(res.payout) > 0.1  # pipe is paid in and out
    # the tensioner's work (in the top work) closes the energy balance like a moving pin's (1e-3 of the work)
    assert np.max(np.abs(res.energy_residual)) < 1e-3 * np.max(np.abs(res.top_work))


def _s_lay_over_stinger():
    """A 612 m, 16 in pipe from a tensioner (210 kN) over a 120.2 m stinger to a pinned tip in 100
    m: (chain, stinger, boundary, static solution)."""
    rho, d = 120.2, 0.4064
    chain = uniform_pipe(30, 612.0, 179.0, d, bending_stiffness=9.04e7, seabed_z=-100.0, drag_coefficient=0.0)
    trib = 0.5 * (np.concatenate([[0.0], chain.length]) + np.concatenate([chain.length, [0.0]]))
    stinger = Stinger(centre=(0.0, 3.0 - rho), radius=rho, angle_low=np.deg2rad(55.0), angle_high=np.deg2rad(90.0),
                      stiffness=1e6 * trib)
    bnd = Boundary(top=(0.0, 3.0), tip="pinned", anchor=(590.0, -100.0), stinger=stinger,
                   tensioner=((1.0, 0.0), 2.1e5))
    st = static_equilibrium(chain, bnd)
    assert st.success, st.message
    return chain, stinger, bnd, st


def test_energy_balance_with_a_tensioner_paying_out_over_a_moving_stinger():
    """The vessel's work on the pipe: F_top . v_top at the top, which slides along the firing line
    at v_vessel + s' e, and the rollers' force . v_vessel on the stinger, which moves with the
    vessel but not with the pay-out. E - E0 = W_nc + W_top then closes to the trapezoidal sum's
    error over the output steps (the 1e-3 of the moving-pin test)."""
    from dataclasses import replace

    from otecdyn.timedomain.simulation import TopMotion

    chain, _, bnd, st = _s_lay_over_stinger()
    bnd = replace(bnd, motion=TopMotion(amplitude=(1.0, 1.0), period=8.0, ramp=8.0))
    res = simulate(chain, bnd, st.q, 12.0, 0.05, payout0=st.payout)
    assert res.success, res.message
    assert np.ptp(res.payout) > 0.1
    assert np.max(np.abs(res.energy_residual)) < 1e-3 * np.max(np.abs(res.top_work))


# ----------------------------------------------------------------------------- the stinger moves with the vessel

def _weightless_over_stinger():
    """The overbend pipe of the first test made neutrally buoyant (no weight: the problem is then
    invariant under a rigid motion of top, stinger and tip load together)."""
    n, length, rho, tension = 60, 60.0, 100.0, 2e5
    chain = uniform_pipe(n, length, 150.0, 0.4, bending_stiffness=1e6, drag_coefficient=0.0,
                         water_density=150.0 / (np.pi * 0.04))
    assert np.max(np.abs(chain.weight)) < 1e-9
    stinger = Stinger(centre=(0.0, -rho), radius=rho, angle_low=np.deg2rad(30.0), angle_high=np.deg2rad(91.0),
                      stiffness=np.full(n + 1, 1e7 * length / n))
    pull = np.deg2rad(-20.0)
    return chain, stinger, tension * np.array([np.cos(pull), np.sin(pull)])


class _Held:
    """The vessel held at a steady offset u [m] and pitch theta [rad] (the top-motion interface)."""

    def __init__(self, u, theta):
        self.u, self.theta = np.asarray(u, float), float(theta)

    def state(self, t):
        return self.u, np.zeros(2), np.zeros(2)

    def pitch(self, t):
        return self.theta, 0.0, 0.0

    def pose(self, t):
        return self.state(t) + (self.pitch(t),)


U_HELD, THETA_HELD = np.array([1.5, -0.8]), 0.03  # a steady surge and heave [m] and pitch [rad] (1.7 deg)


def test_a_steady_vessel_offset_moves_the_pipe_on_the_stinger_rigidly():
    """Rigid invariance: moving top, stinger and tip load by the rigid map p -> p_top + u + R (p - p_top)
    (stinger.placed) moves the static solution by it: every link angle turns by -theta, every joint
    (so every contact point) maps, and the overbend curvature stays 1/rho within the first test's
    derived bound (chord and roller-give excess, five times). The angles agree to the static solve's
    tolerance (residual 1e-6 N m, absolute without weight, on a stiffness ~ T l = 2e5 N m/rad:
    5e-12 rad; bound 1e-8 rad)."""
    from otecdyn.timedomain.stinger import placed, rotation

    chain, stinger, pull = _weightless_over_stinger()
    st0 = static_equilibrium(chain, Boundary(top=(0.0, 0.0), tip="free", tip_force=tuple(pull), stinger=stinger),
                             tol=1e-6)
    rot = rotation(THETA_HELD)
    moved = Boundary(top=tuple(U_HELD), tip="free", tip_force=tuple(rot @ pull),
                     stinger=placed(stinger, U_HELD, THETA_HELD, (0.0, 0.0)))
    st1 = static_equilibrium(chain, moved, tol=1e-6)
    assert st0.success and st1.success, (st0.message, st1.message)
    assert np.max(np.abs(st1.q - (st0.q - THETA_HELD))) < 1e-8
    ell = chain.length[0]

    def joints(q, top):
        return top + np.concatenate([[[0.0, 0.0]], np.cumsum(ell * np.stack([np.cos(q), np.sin(q)], -1), axis=0)])

    p0, p1 = joints(st0.q, np.zeros(2)), joints(st1.q, U_HELD)
    assert np.max(np.abs(p1 - (U_HELD + p0 @ rot.T))) < 1e-8 * chain.total_length
    c1 = np.asarray(moved.stinger.centre)
    contact = np.flatnonzero(np.hypot(*(p1 - c1).T) < moved.stinger.radius)
    assert contact.size > 20
    boundary = int(np.ceil(3 * np.sqrt(1e6 / 2e5) / ell))
    inner = contact[(contact > contact[0] + boundary) & (contact < contact[-1] - boundary)]
    kappa = -np.diff(st1.q)[inner - 1] / ell
    excess = ell**2 / (24 * 100.0**2) + 2e5 / (100.0 * 1e7) / 100.0
    assert inner.size > 10 and np.max(np.abs(kappa * 100.0 - 1.0)) < 5 * excess


def test_held_vessel_offset_keeps_the_static_solution_of_the_stinger_placed_there():
    """The dynamic model with the vessel held at (u, theta) (the stinger moved by loads(), in its own
    frame) starts at rest in the static solution of a fixed stinger placed there (stinger.placed,
    its own construction): it stays there to the integrator's tolerance (rtol 1e-6 on angles ~ 1 rad),
    and at an instant its roller forces are the placed stinger's on the same joints (round-off) and
    differ from the static ones by no more than the roller springs times the joints' drift."""
    from otecdyn.timedomain.simulation import loads
    from otecdyn.timedomain.stinger import placed, rotation, stinger_forces

    chain, stinger, pull = _weightless_over_stinger()
    rot = rotation(THETA_HELD)
    fixed = placed(stinger, U_HELD, THETA_HELD, (0.0, 0.0))
    st = static_equilibrium(chain, Boundary(top=tuple(U_HELD), tip="free", tip_force=tuple(rot @ pull), stinger=fixed),
                            tol=1e-6)
    assert st.success, st.message
    bnd = Boundary(top=(0.0, 0.0), tip="free", tip_force=tuple(rot @ pull), stinger=stinger,
                   motion=_Held(U_HELD, THETA_HELD))
    res = simulate(chain, bnd, st.q, 1.0, 0.1, method="BDF")
    assert res.success, res.message
    assert np.max(np.abs(res.q - st.q)) < 1e-6
    i = res.time.size - 1
    ld = loads(chain, bnd, res.time[i], res.q[i], res.qd[i], inertia=False)
    rollers = ld.joint_force.copy()
    rollers[-1] -= rot @ pull  # the free tip's load; no drag, weight or seabed here
    f_fixed = stinger_forces(fixed, ld.joint_pos)[0]
    assert np.max(np.abs(rollers - f_fixed)) < 1e-9 * np.max(np.abs(f_fixed))
    ld0 = loads(chain, replace_bnd(bnd, fixed, U_HELD), 0.0, st.q, np.zeros(chain.n), static=True, inertia=False)
    f_static = stinger_forces(fixed, ld0.joint_pos)[0]
    drift = np.hypot(*(ld.joint_pos - ld0.joint_pos).T)
    assert np.all(np.hypot(*(rollers - f_static).T) <= 1.01 * fixed.stiffness * drift + 1e-9 * np.max(np.abs(f_static)))


def replace_bnd(bnd, stinger, top):
    from dataclasses import replace

    return replace(bnd, stinger=stinger, top=tuple(top), motion=_Held((0.0, 0.0), 0.0))


def _pitching(theta_amp=0.02):
    """One-frequency vessel motion (8 s): top surge and heave 1 m, pitch theta_amp [rad]."""
    from otecdyn.timedomain.vessel import VesselMotion

    return VesselMotion(omega=np.array([2 * np.pi / 8.0]), coefficients=np.array([[1.0, 1.0j]]), ramp=8.0,
                        pitch_coefficients=np.array([theta_amp * np.exp(0.5j)]))


def test_rollers_of_a_pitching_vessel_are_those_of_the_stinger_placed_where_it_stands():
    """Under way (vessel surging, heaving and pitching): at any instant the rollers' forces on the
    pipe are those of a fixed stinger placed at the vessel's pose then (round-off), and the energy
    balance, with the rollers' power F . u' + theta' M (stinger.py), closes to the 1e-3 of the
    moving-pin test (trapezoidal sum over the output steps; without the theta' M term the residual
    is 4 times the top work)."""
    from otecdyn.timedomain.simulation import loads
    from otecdyn.timedomain.stinger import placed, stinger_forces

    chain, stinger, bnd, st = _s_lay_over_stinger()
    from dataclasses import replace

    bnd = replace(bnd, motion=_pitching())
    res = simulate(chain, bnd, st.q, 10.0, 0.05, payout0=st.payout)
    assert res.success, res.message
    i = int(np.argmax([abs(bnd.motion.pitch(t)[0]) if t > 8.0 else 0.0 for t in res.time]))  # after the ramp
    t = res.time[i]
    s_i = res.payout[i]
    ld = loads(chain, bnd, t, res.q[i], res.qd[i], inertia=False, payout=(s_i, 0.0))
    theta = bnd.motion.pitch(t)[0]
    assert abs(theta) > 0.01  # it does pitch
    f_fixed = stinger_forces(placed(stinger, bnd.motion.state(t)[0], theta, bnd.top), ld.joint_pos)[0]
    assert np.count_nonzero(np.any(f_fixed != 0, axis=1)) >= 3
    soil = np.zeros_like(f_fixed)
    soil[:, 1] = ld.seabed
    assert np.max(np.abs(ld.joint_force - soil - f_fixed)) < 1e-9 * np.max(np.abs(f_fixed))
    assert np.max(np.abs(res.energy_residual)) < 1e-3 * np.max(np.abs(res.top_work))


# ----------------------------------------------------------------------------- the tensioner's dead band

def _heaving_tensioned(n=20):
    """The tensioned lay of `_tensioned` at rest, and the vessel's 1 m surge, 2 m heave at 10 s (5 s ramp)."""
    from dataclasses import replace

    from otecdyn.timedomain.simulation import TopMotion

    chain, bnd = _tensioned(n)
    st = static_equilibrium(chain, bnd)
    assert st.success, st.message
    return chain, replace(bnd, motion=TopMotion(amplitude=(1.0, 2.0), period=10.0, ramp=5.0)), st


def test_dead_band_tensioner_holds_the_pipe_like_a_pin_within_its_band():
    """Within the band the tracks hold the pipe: the pay-out stays exactly where it was (rate zero), the
    tension wanders inside T0 +- b, and the pipe moves as with the top pinned to the vessel where the
    statics left it (an independent path: no tensioner), up to the tracks' give (T - T0)/k, so the
    angles' difference falls at first order in 1/k (ratio 10 per decade; 5 required)."""
    from dataclasses import replace

    chain, bnd, st = _heaving_tensioned()
    pinned = simulate(chain, replace(bnd, tensioner=None, top=(st.payout, -15.0)), st.q, 6.0, 0.1)
    errors = []
    for k in (1e7, 1e8):
        res = simulate(chain, replace(bnd, dead_band=(1e5, k)), st.q, 6.0, 0.1, payout0=st.payout)
        assert res.success, res.message
        assert np.all(res.payout == st.payout)  # no pay-in or out at all
        pull = -res.top_force[:, 0]  # e = +x: the tension is -e.F_top
        assert np.max(np.abs(pull - 2e5)) < 1e5 and np.ptp(pull) > 2e4  # it wanders, inside the band
        errors.append(np.max(np.abs(res.q - pinned.q)))
    assert errors[1] < errors[0] / 5 and errors[1] < 1e-4


def test_dead_band_tensioner_pays_out_at_the_band_edges():
    """A 5 kN band against the +-35 kN the held pipe's tension swings (previous test): the tension is
    held inside T0 +- b, reaches both edges (where the tracks slip, to round-off of 2e5 N), and the
    pipe is paid in and out; the energy balance closes as for the constant-tension tensioner (1e-3)."""
    from dataclasses import replace

    chain, bnd, st = _heaving_tensioned()
    res = simulate(chain, replace(bnd, dead_band=(5e3, 1e7)), st.q, 6.0, 0.1, payout0=st.payout)
    assert res.success, res.message
    pull = -res.top_force[:, 0]
    assert np.max(np.abs(pull - 2e5)) <= 5e3 * (1 + 1e-9)
    assert pull.max() > 2e5 + 5e3 * (1 - 1e-9) and pull.min() < 2e5 - 5e3 * (1 - 1e-9)
    assert np.ptp(res.payout) > 0.1
    assert np.max(np.abs(res.energy_residual)) < 1e-3 * np.max(np.abs(res.top_work))


def test_zero_dead_band_is_the_constant_tension_tensioner():
    """b = 0 through the dead band's own states (T0 + clip(k z, 0, 0) = T0, s_hold following s) gives the
    constant-tension tensioner's run to the integrator's tolerance (rtol 1e-6 on angles ~ 1 rad; the
    deck's band = 0 takes the constant-tension path itself, bitwise today's)."""
    from dataclasses import replace

    chain, bnd, st = _heaving_tensioned()
    ref = simulate(chain, bnd, st.q, 6.0, 0.1, payout0=st.payout)
    res = simulate(chain, replace(bnd, dead_band=(0.0, 1e7)), st.q, 6.0, 0.1, payout0=st.payout)
    assert ref.success and res.success
    assert np.max(np.abs(res.q - ref.q)) < 1e-6
    assert np.max(np.abs(res.payout - ref.payout)) < 1e-6 * 540.0
    assert np.max(np.abs(res.top_force[:, 0] + 2e5)) < 1e-9 * 2e5


@pytest.mark.parametrize("line, message", [
    ('band = "-5 kN"', 'simulate.tensioner.band = "-5 kN": must be >= 0'),
    ("band = nan", "simulate.tensioner.band = nan: expected a finite number"),
    ('band = "250 kN"', "simulate.tensioner: band = 250000 N must be less than tension = 210000 N"),
    ("hold_stiffness = 0", "simulate.tensioner.hold_stiffness = 0: must be > 0"),
])
def test_bad_dead_band_is_refused_naming_the_field(line, message):
    """A DeckError (the CLI's exit 2) naming the field, the value and what was expected."""
    from pathlib import Path

    from otecdyn.deck import parse_deck
    from otecdyn.errors import DeckError

    decks = Path(__file__).resolve().parents[1] / "decks"
    text = (decks / "pipelay_s_lay.toml").read_text().replace("direction_deg = 0.0\n", f"direction_deg = 0.0\n{line}\n")
    with pytest.raises(DeckError) as err:
        parse_deck(text, "lay.toml", decks)
    assert message in str(err.value) and "\n" not in str(err.value).strip()


# ----------------------------------------------------------------------------- departure-angle target (statics)

def test_departure_angle_target_gives_the_touchdown_catenarys_tension():
    """The statics solve the tension that holds the first link at theta*. Closed form (Faltinsen 1990
    eq. 8.7-8.8, as the pay-out test): with H = T, a = T / w, the suspended length from the top is
    sqrt(h^2 + 2 h a), and the first link's chord lies along the tangent at its midpoint, l/2 below
    the top, of slope (sqrt(h^2 + 2 h a) - l/2) / a = tan(-theta*). The link model's discretization
    error is O((l / a)^2), 2.9e-3 here (l = 27 m, a ~ 505 m at the solved tension), taken as the
    bound with a unit constant (measured 4.9e-4 at 20 links; 0.3-0.5 of the bound at 10 and 40)."""
    from dataclasses import replace

    from scipy.optimize import brentq

    chain, bnd = _tensioned(20)
    target = np.deg2rad(-30.0)
    st = static_equilibrium(chain, replace(bnd, departure=(0, target)))
    assert st.success, st.message
    assert st.q[0] == pytest.approx(target, abs=1e-9)
    w = chain.weight.sum() / chain.total_length
    h = -15.0 - (-100.0 - w / 1e6)
    ell = chain.length[0]
    t_cat = brentq(lambda t: (np.sqrt(h * h + 2 * h * t / w) - ell / 2) / (t / w) - np.tan(-target), 1e4, 1e7)
    assert abs(st.tension / t_cat - 1) < (ell * w / t_cat) ** 2
    assert st.tip_force[0] == pytest.approx(st.tension, rel=1e-9)  # the anchor holds H = T


def test_departure_angle_at_the_stinger_tip_inverts_the_lay_tension():
    """Inverse problem: the angle a lay tension of 210 kN gives the pipe beyond the stinger's tip
    (link k), taken as the target from a first guess of 150 kN, gives back 210 kN and the same pipe
    (to the static solve's tolerance: residual 1e-9 of the weight scale)."""
    from dataclasses import replace

    n, rho = 20, 120.2
    chain = uniform_pipe(n, 612.0, 179.0, 0.4064, bending_stiffness=9.04e7, seabed_z=-100.0, drag_coefficient=0.0)
    trib = 0.5 * (np.concatenate([[0.0], chain.length]) + np.concatenate([chain.length, [0.0]]))
    stinger = Stinger(centre=(0.0, 3.0 - rho), radius=rho, angle_low=np.deg2rad(55.0), angle_high=np.deg2rad(90.0),
                      stiffness=1e6 * trib)
    bnd = Boundary(top=(0.0, 3.0), tip="pinned", anchor=(590.0, -100.0), stinger=stinger, tensioner=((1.0, 0.0), 2.1e5))
    st = static_equilibrium(chain, bnd)
    k = int(np.ceil(rho * np.deg2rad(35.0) / chain.length[0]))  # the first link past the arc's length
    inv = static_equilibrium(chain, replace(bnd, tensioner=((1.0, 0.0), 1.5e5), departure=(k, st.q[k])))
    assert st.success and inv.success, (st.message, inv.message)
    assert inv.tension == pytest.approx(2.1e5, rel=1e-6)
    assert np.max(np.abs(inv.q - st.q)) < 1e-6 and inv.payout == pytest.approx(st.payout, abs=1e-4)


@pytest.mark.parametrize("line, message", [
    ("departure_angle_deg = -95.0", "simulate.tensioner.departure_angle_deg = -95.0: must be > -90"),
    ("departure_angle_deg = -20.0\ndeparture_arc_length = 700.0", "departure_arc_length"),
])
def test_bad_departure_angle_is_refused_naming_the_field(line, message):
    from pathlib import Path

    from otecdyn.deck import parse_deck
    from otecdyn.errors import DeckError

    decks = Path(__file__).resolve().parents[1] / "decks"
    text = (decks / "pipelay_s_lay.toml").read_text().replace("direction_deg = 0.0\n", f"direction_deg = 0.0\n{line}\n")
    with pytest.raises(DeckError, match=message):
        parse_deck(text, "lay.toml", decks)
