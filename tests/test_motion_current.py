"""A steady current in the motion stage: the deck's profile, the drag linearized about it on pipes and
body drag nodes, its mean load, and the decks it refuses.

Sources: the zero-current limit is today's linearization (Paulling 1979 eq. 3-4), reproduced to
1e-12 by the closed forms of otecdyn.motion.drag_current run with a current of zero (not by
skipping them); with no waves the mean drag on a pipe in a uniform current is the steady drag
(1/2) rho C_D D_o U^2 per unit length (Morison's drag term with a constant velocity), integrated
over the pipe; the power-law profile is U_s ((d_r + z)/d_r)^alpha (Orcina, OrcaFlex "Current
theory", power law method).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from test_motion_body_drag import drag_nodes, held_body
from test_pipe_stage import deck_text, stand_in_barge

from otecdyn.deck import parse_deck
from otecdyn.errors import DeckError, InputError
from otecdyn.motion import IrregularSea, IterationSettings, RegularSea, Response, solve_linearized
from otecdyn.motion.pipe_morison import drag_per_velocity
from otecdyn.stages import motion_pipes
from otecdyn.stages.current import crossing, current_profile

DECKS = Path(__file__).resolve().parents[1] / "decks"

ROUND_OFF = 1e-12
"""The zero-current limit: the closed forms at U = 0 differ from Paulling's factors by a few ulp
(erf(0) = 0 and exp(0) = 1 exactly; sqrt(2/pi) doubled against sqrt(8/pi)), and the loop's
passes may amplify that by its conditioning: 1e-12 relative is the project's round-off bound."""


def _pipe_solution(deck, zero_current: bool):
    omega = deck.analysis.omega_grid()
    beta = deck.analysis.headings_rad()
    body = stand_in_barge(deck, omega, beta)
    comps = motion_pipes.components(deck, {})
    if zero_current:
        comps = [dataclasses.replace(c, current=np.zeros((getattr(c.model, "fluid", c.model).n_nodes, 2)))
                 if hasattr(c, "current") else c for c in comps]
    sea = motion_pipes.sea_from_deck(deck, omega, beta)
    it = deck.analysis.iteration
    settings = IterationSettings(it.max_iterations, it.tolerance, it.relaxation, it.acceleration, it.history)
    return solve_linearized([body] + comps, omega, beta, sea, settings), comps, sea, omega, beta


REGULAR_FIG7 = {'kind = "spectrum"\nspectrum = "bretschneider"\nhs = 29.0                 # ft\n'
                'tp = 18.0                 # s\ndirection_deg = 180.0     # head sea':
                'kind = "regular"\nheights = [29.0]\nperiods = [18.0]'}


@pytest.mark.parametrize("name, replace", [("rotec_fig7", {}), ("rotec_fig7", REGULAR_FIG7), ("segpip_fig9", {})],
                         ids=["fig7-random", "fig7-regular", "segpip-random"])
def test_zero_current_reproduces_todays_pipe_linearization(name, replace):
    # one update of the coefficients from today's converged response, with a current of zero
    # through the closed forms, against today's (the loop itself is not compared pass by pass:
    # its Anderson least squares, rcond 1e-10, may magnify round-off up to 1e-6 before the
    # 1e-3 stopping test, and the fixed point is the same)
    deck = parse_deck(deck_text(name, **replace))
    ref, comps, sea, omega, beta = _pipe_solution(deck, False)
    resp = Response(ref.x, sea, omega, beta)
    for c in comps:
        if not hasattr(c, "current"):
            continue
        n = getattr(c.model, "fluid", c.model).n_nodes
        zero = dataclasses.replace(c, current=np.zeros((n, 2)))
        old = c.update_state(resp, ref.states[c.name])
        new = zero.update_state(resp, ref.states[c.name])
        np.testing.assert_allclose(new, old, rtol=ROUND_OFF, atol=0)
        assert np.all(zero.mean_drag_force(resp) == 0)
    # and a deck whose current is zero everywhere is today's deck
    still = parse_deck(deck_text(name, **{**replace, "[analysis]\n": '[environment.current]\nkind = "uniform"\n'
                                                                      'speed = 0.0\n\n[analysis]\n'}))
    assert current_profile(still.environment) is None


@pytest.mark.parametrize("sea", [RegularSea(np.array(1.5)), None], ids=["regular", "random"])
def test_zero_current_reproduces_todays_body_drag(sea):
    omega = np.linspace(0.3, 1.2, 10)
    beta = np.deg2rad([180.0, 120.0])
    if sea is None:
        sea = IrregularSea(np.full((omega.size, beta.size), 0.05))
    drag = drag_nodes()
    ref = solve_linearized([held_body(omega, beta), drag], omega, beta, sea)
    resp = Response(ref.x, sea, omega, beta)
    zero = dataclasses.replace(drag, current=np.zeros((2, 3)))
    np.testing.assert_allclose(zero.update_state(resp, None), drag.update_state(resp, None), rtol=ROUND_OFF, atol=0)
    assert np.all(zero.mean_force(resp) == 0)


def test_mean_drag_on_a_pipe_in_a_uniform_current_without_waves_is_the_steady_drag():
    text = deck_text("rotec_fig7", **{"[analysis]\n": '[environment.current]\nkind = "uniform"\nspeed = 2.0\n'
                                                      'direction_deg = 180.0\n\n[analysis]\n',
                                      "hs = 29.0": "hs = 1e-6"})
    deck = parse_deck(text)
    sol, comps, sea, omega, beta = _pipe_solution(deck, False)
    pipe = next(c for c in comps if c.name == "cwp")
    U = 2.0 * 0.3048  # ft/s in a US deck
    mean = pipe.mean_drag_force(Response(sol.x, sea, omega, beta))
    k = drag_per_velocity(pipe.model)
    # per node k U|U| along the current (toward -x), nothing across; the waves' RMS velocity,
    # ~1e-6 ft/s, changes E[v|v|] by sigma^2 relative, 1e-12
    np.testing.assert_allclose(mean[0, 0, :, 0], -k * U**2, rtol=1e-9)
    np.testing.assert_allclose(mean[0, 0, :, 1], 0.0, atol=1e-12 * (k * U**2).max())
    # the linear coefficient is the slope 2 k |U|: the current, not the (vanishing) waves, damps
    np.testing.assert_allclose(sol.states["cwp"][0, 0, :, 0, 0], 2 * k * U, rtol=1e-9)  # the 2-D form's x-x


def test_current_raises_the_drag_damping_of_the_flagship_pipe():
    deck = parse_deck(deck_text("rotec_fig7"))
    with_current = parse_deck(deck_text("rotec_fig7", **{"[analysis]\n": '[environment.current]\nkind = "uniform"\n'
                                                                        'speed = 3.0\ndirection_deg = 180.0\n\n'
                                                                        '[analysis]\n'}))
    ref, *_ = _pipe_solution(deck, False)
    new, *_ = _pipe_solution(with_current, False)
    # E|U + u| >= max(|U|, E|u|) (Jensen): the linear coefficient never drops, and where the
    # current dominates it tends to 2 k |U|
    assert np.all(new.states["cwp"][..., 0, 0] >= ref.states["cwp"][..., 0, 0] * (1 - 1e-9))  # in-line x-x


def test_power_law_and_table_profiles():
    deck = parse_deck(deck_text("rotec_fig7", **{"[analysis]\n": '[environment.current]\nkind = "power_law"\n'
                                                                "surface_speed = 3.0\nreference_depth = 1000.0\n\n"
                                                                "[analysis]\n"}))
    prof = current_profile(deck.environment)
    d = 1000.0 * 0.3048
    z = np.array([0.0, -0.5 * d, -d, -2 * d])
    np.testing.assert_allclose(prof.speed_at(z), 3.0 * 0.3048 * np.array([1.0, 0.5 ** (1 / 7), 0.0, 0.0]),
                               rtol=1e-14)
    deck = parse_deck(deck_text("rotec_fig7", **{"[analysis]\n": '[environment.current]\nkind = "table"\n'
                                                                "z = [-100.0, 0.0]\nspeed = [0.0, 2.0]\n"
                                                                "direction_deg = [90.0, 180.0]\n\n[analysis]\n"}))
    prof = current_profile(deck.environment)
    u = prof.velocity(np.array([-200.0, -50.0, 10.0]) * 0.3048)
    np.testing.assert_allclose(u[0], 0.0, atol=1e-15)
    np.testing.assert_allclose(u[1], 1.0 * 0.3048 * np.array([np.cos(np.deg2rad(135)), np.sin(np.deg2rad(135))]),
                               rtol=1e-12)
    np.testing.assert_allclose(u[2], [-2.0 * 0.3048, 0.0], atol=1e-15)


@pytest.mark.parametrize("block, field", [
    ('kind = "table"\nz = [0.0, -10.0]\nspeed = [1.0, 1.0]', r"environment.current.z = \[0.0, -10.0\]: levels must be strictly ascending"),
    ('kind = "table"\nz = [-10.0, 0.0]\nspeed = [1.0]', "environment.current: speed has 1 entries, z has 2"),
    ('kind = "power_law"\nsurface_speed = 1.0', "current.reference_depth: a power-law current in deep water"),
    ('kind = "uniform"\nspeed = -1.0', "environment.current.speed = -1.0: must be >= 0"),
    ('kind = "tidal"\nspeed = 1.0', "environment.current.kind.*uniform"),
])
def test_bad_current_tables_name_the_field(block, field):
    with pytest.raises(DeckError, match=field):
        parse_deck(deck_text("rotec_fig7", **{"[analysis]\n": f"[environment.current]\n{block}\n\n[analysis]\n"}))


def test_a_current_across_the_waves_is_found_naming_both_directions():
    deck = parse_deck(deck_text("rotec_fig7", **{"[analysis]\n": '[environment.current]\nkind = "uniform"\n'
                                                                'speed = 1.0\ndirection_deg = 90.0\n\n[analysis]\n'}))
    prof = current_profile(deck.environment)
    d, z, b = crossing(prof, np.array([-10.0, -100.0]), np.deg2rad([180.0]))
    assert (np.rad2deg(d), z, np.rad2deg(b)) == pytest.approx((90.0, -10.0, 180.0))
    # along or against the waves is not across; a heading without waves does not count
    assert crossing(prof, np.array([-10.0]), np.deg2rad([90.0, 270.0])) is None
    assert crossing(prof, np.array([-10.0]), np.deg2rad([90.0, 180.0]), weights=np.array([[1.0, 0.0]])) is None


def test_segmented_pipe_mean_drag_is_balanced_at_its_top():
    """Statics of the SEGPIP chain in a uniform current: the attachment's force on the top segment
    equals the sum of the nodes' mean drag (the joints' penalty springs leave round-off of ~1e-8)."""
    from otecdyn.motion.static import solve_static

    deck = parse_deck(deck_text("segpip_fig9", **{"[waves]": '[environment.current]\nkind = "uniform"\nspeed = 2.0\n'
                                                              'direction_deg = 180.0\n\n[waves]'}))
    omega, beta = deck.analysis.omega_grid(), deck.analysis.headings_rad()
    comps = [stand_in_barge(deck, omega, beta)] + motion_pipes.components(deck, {})
    pipe = next(c for c in comps if c.name == "cwp")
    att = next(c for c in comps if c.name == "cwp:attachment")
    loads = pipe.mean_loads(None)
    mean = solve_static(comps, omega, beta, loads)
    top = att.force_on_top_node(np.zeros(1), mean.x[pipe.owns[0].name][None, None],
                                mean.x[att.platform][None, None])[0, 0].real
    drag = sum(f[:2] for f in loads.values())
    assert drag[0] < 0
    np.testing.assert_allclose(top[:2], -drag, rtol=1e-6, atol=1e-6 * abs(drag[0]))
