"""The linearization pass written straight into band storage (otecdyn.motion.band_pass) against the
block assembly it replaces.

The band pass adds the same numbers in the same order as the block path (the fixed part, then
the state contributions in component order), so each entry of its band matrix must equal the
block path's to a few ulps of the entry (4 eps |z|: a difference in the order of two additions
would already show as one ulp), and the right-hand side likewise. The solutions are compared
against the forward-error bound of LU with partial pivoting (Higham 2002, Thm 9.4; see
tests/error_bounds.py), both being such solves of the same matrix: |x1 - x2| <= 2 gamma_3N
|Z^-1||Z||x|, with gamma_3N ~ 3N eps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from otecdyn.deck import parse_deck
from otecdyn.motion import RegularSea
from otecdyn.motion.assemble import PassAssembler
from otecdyn.motion.band_pass import BandedSystem
from otecdyn.motion.components import Blocks
from otecdyn.motion.solve import BANDED_CHUNK, _gather, solve_system
from otecdyn.stages import motion_pipes

from error_bounds import EPS, linear_solve_bound
from test_pipe_stage import DECKS, deck_text, stand_in_barge


def case(name):
    """(components, omega, beta, first states) of a platform + pipe test case."""
    if name == "regular":  # regular waves at two headings: Z depends on heading (nz = nbeta)
        deck = parse_deck(deck_text(**{"headings_deg = [180.0]": "headings_deg = [180.0, 150.0]"}),
                          "rotec_fig7.toml", DECKS)
    else:
        deck = parse_deck(deck_text(name), f"{name}.toml", DECKS)
    omega, beta = deck.analysis.omega_grid(), deck.analysis.headings_rad()
    comps = list(motion_pipes.components(deck, {}))
    if deck.bodies:
        comps = [stand_in_barge(deck, omega, beta)] + comps
    sea = motion_pipes.sea_from_deck(deck, omega, beta)
    if name == "regular":
        sea = RegularSea(np.full((omega.size, beta.size), 4.0))
    states = {c.name: np.asarray(c.initial_state(omega, beta, sea)) for c in comps if hasattr(c, "update_state")}
    return comps, omega, beta, states


def band_of(system: BandedSystem) -> np.ndarray:
    """The band pass's band storage of every system [nsys, n, ldab]."""
    band = system.band
    nsys = band.base.shape[0] * system.nz
    return np.concatenate([band.chunk(system, c0, min(nsys, c0 + BANDED_CHUNK))
                           for c0 in range(0, nsys, BANDED_CHUNK)])


def block_band(system, layout) -> np.ndarray:
    """The block path's band storage, as solve_banded fills it from the gathered blocks."""
    vals = _gather(layout, system)
    assert vals is not None  # the block path uses the same layout
    nw, nz = vals.shape[:2]
    kl, ku = layout.kl, layout.ku
    ab = np.zeros((nw * nz, layout.size, 2 * kl + ku + 1), complex)
    ab[:, layout.col, kl + ku + layout.row - layout.col] = vals.reshape(nw * nz, -1)
    return ab


@pytest.mark.parametrize("name", ["rotec_fig7", "regular", "riser_tensioned_pinned"])
def test_band_pass_equals_the_block_assembly(name):
    """Band matrix and right-hand side entry by entry, and the solution to the LU error bound,
    on a random sea (drag as a BlockStack), regular waves at two headings (heading-dependent Z)
    and a riser whose tangential drag comes as per-node Blocks (the generic path)."""
    comps, omega, beta, states0 = case(name)
    fast = PassAssembler(comps, omega, beta, states0)
    slow = PassAssembler(comps, omega, beta, states0, method="block")  # the block assembly
    assert fast._band is not None
    for states in (states0, {k: 1.7 * v for k, v in states0.items()}):
        new, old = fast(states), slow(states)
        assert isinstance(new, BandedSystem) and not isinstance(old, BandedSystem)
        ab_new, ab_old = band_of(new), block_band(old, fast._band.layout)
        assert np.all(np.abs(ab_new - ab_old) <= 4 * EPS * np.abs(ab_old))
        assert np.any(ab_new != 0) and np.any(new.band_updates[0][1] != 0)
        f_old = np.concatenate(old.F, axis=-1)
        assert np.all(np.abs(new.F_full - f_old) <= 4 * EPS * np.abs(f_old))
        x_new, x_old = solve_system(new), solve_system(old)
        z, _ = old.dense()
        x_flat_new = np.concatenate([x_new[n] for n in old.place], axis=-1)
        x_flat_old = np.concatenate([x_old[n] for n in old.place], axis=-1)
        n_dof = z.shape[-1]
        for w in (0, omega.size // 2, omega.size - 1):
            for b in range(beta.size):
                zz = z[w, b if z.shape[1] > 1 else 0]
                bound = linear_solve_bound(zz, x_flat_old[w, b])
                diff = np.abs(x_flat_new[w, b] - x_flat_old[w, b])
                assert np.all(diff <= 2 * 3 * n_dof * bound + 1e-300)


@dataclass(frozen=True)
class LateCoupling:
    """A linearized damper between the platform and the pipe's bottom node that is zero in the
    first pass: its later passes put a block outside the first pass's band layout."""

    name: str
    a: str
    b: str
    owns: tuple = ()

    def blocks(self, omega, wave_direction, state):
        c = float(np.asarray(state).ravel()[0])
        d = np.zeros((12, 12))
        d[0, 0] = d[6, 6] = c
        d[0, 6] = d[6, 0] = -c
        return Blocks((self.a, self.b), damping=d)

    def initial_state(self, omega, wave_direction, sea):
        return np.zeros(1)

    def update_state(self, response, state):
        return np.ones(1)


def test_band_pass_falls_back_to_the_block_path_when_the_layout_does_not_fit():
    comps, omega, beta, states0 = case("rotec_fig7")
    pipe = next(c for c in comps if hasattr(c, "state_stack"))
    late = LateCoupling("late", comps[0].owns[0].name, pipe.owns[-1].name)
    comps = comps + [late]
    states0 = {**states0, "late": np.zeros(1)}
    fast = PassAssembler(comps, omega, beta, states0)
    assert isinstance(fast(states0), BandedSystem)
    states1 = {**states0, "late": np.full(1, 1e7)}
    new = fast(states1)
    assert not isinstance(new, BandedSystem) and fast._band is None  # the block path from now on
    old = PassAssembler(comps, omega, beta, states0, method="block")(states1)
    x_new, x_old = solve_system(new), solve_system(old)
    for g in x_old:
        np.testing.assert_array_equal(x_new[g], x_old[g])  # the very same computation
    assert np.max(np.abs(x_new[pipe.owns[-1].name][..., 0])) > 0


def test_band_pass_falls_back_when_a_diagonal_shrinks_below_half_of_the_layouts():
    """solve._gather refuses a cached layout once a diagonal is below half of the one it was made
    with (its round-off test would no longer hold); the band pass does the same."""
    from otecdyn.motion import solve

    comps, omega, beta, states0 = case("rotec_fig7")
    big = {k: 1e10 * v for k, v in states0.items()}  # drag damping dominates the node diagonals
    solve._LAYOUTS.clear()  # a layout made with these diagonals, not one cached by another test
    fast = PassAssembler(comps, omega, beta, big)
    assert fast._band is not None and fast._band.check_diagonal
    first = fast(big)
    assert isinstance(first, BandedSystem) and first.solve() is not None
    fast._band = first.band  # (solve() above does not leave the band path)
    new = fast(states0)
    assert isinstance(new, BandedSystem)
    x_new = solve_system(new)  # the band check fails: solved by the block path
    assert fast._band is None
    old = PassAssembler(comps, omega, beta, big, method="block")
    old(big)
    x_old = solve_system(old(states0))
    for g in x_old:
        np.testing.assert_array_equal(x_new[g], x_old[g])


def test_a_dropped_entry_above_round_off_sends_the_pass_to_the_block_path():
    """The 2-D drag of a pipe in a head sea couples x and y by round-off only (~1e-17 of its
    diagonal): those entries lie outside the band layout, which keeps the two planes apart, and
    the band pass drops them after checking them per chunk, as the block path's gather does.
    A coupling above the bound (1e-6 of the diagonal here) fails that check: the pass is solved by
    the block path, with its own layout, and gives the block path's answer."""
    comps, omega, beta, states0 = case("rotec_fig7")
    fast = PassAssembler(comps, omega, beta, states0)
    first = fast(states0)
    assert isinstance(first, BandedSystem) and first.dropped  # the round-off couplings, dropped
    pipe = next(k for k, v in states0.items() if np.ndim(v) == 5)
    coupled = states0[pipe].copy()
    coupled[..., 0, 1] = coupled[..., 1, 0] = 1e-6 * coupled[..., 0, 0]
    states1 = {**states0, pipe: coupled}
    x_new = solve_system(fast(states1))
    assert fast._band is None  # the block path from now on
    x_old = solve_system(PassAssembler(comps, omega, beta, states0, method="block")(states1))
    for g in x_old:
        np.testing.assert_allclose(x_new[g], x_old[g], rtol=0, atol=1e-12 * np.abs(x_old[g]).max())
