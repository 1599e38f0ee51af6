"""The mean position in the motion stage, end to end on decks/semisub_moored_current.toml (a
catenary-moored Morison semisubmersible in a random head sea, a current and a wind force).

Checks against statics that hold whatever the solver: the written rows are in equilibrium
(hydrostatic restoring, the lines' fairlead forces at the mean, the mean drag and the wind sum to
zero on the body); the lines the dynamics used are linearized at the displaced fairleads
(otecdyn.structure.catenary's stiffness recomputed there); a deck without a current or mean
loads solves no mean position (today's results); the larger loop's non-convergence exits 1.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pytest

from conftest import run_cli

from otecdyn.deck import load_deck
from otecdyn.motion.static import rotation_matrix
from otecdyn.stages import motion_mean
from otecdyn.structure.catenary import CatenaryLine, body_stiffness

DECKS = Path(__file__).resolve().parents[1] / "decks"
DECK = DECKS / "semisub_moored_current.toml"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("semi")
    res = run_cli("run", "--no-plots", "--quiet", "-o", out, DECK)
    assert res.returncode == 0, res.stderr
    return out


def test_mean_position_is_in_equilibrium(run):
    deck = load_deck(DECK)
    with h5py.File(run / "semisub_moored_current.motion.h5") as f, \
            h5py.File(run / "semisub_moored_current.hydro.h5") as h:
        x = f["/bodies/semisub/mean_offset"][()]
        ref = h["/bodies/semisub/reference_point"][()]
        c = h["/bodies/semisub/hydrostatic_stiffness"][()]
        drag = f["/bodies/semisub/mean_drag_force"][()]
        total = -c @ x + drag + np.array(deck.bodies[0].mean_force + deck.bodies[0].mean_moment)
        fairleads = []
        for m in deck.members:
            fl = f[f"/members/{m.name}/mean_fairlead_force"][()]
            r = ref + x[:3] + rotation_matrix(x[3:]) @ (np.asarray(m.fairlead) - ref)
            fairleads.append(r)
            total[:3] += fl
            total[3:] += np.cross(r - (ref + x[:3]), fl)
            assert f[f"/members/{m.name}/mean_tension"][()] == pytest.approx(np.linalg.norm(fl), rel=1e-12)
            # the dynamics used the line's stiffness at the displaced fairlead
            k6 = body_stiffness(CatenaryLine(m.length, m.weight_per_length, m.ea), np.asarray(m.anchor), r, ref + x[:3])
            np.testing.assert_allclose(f[f"/members/{m.name}/stiffness_matrix"][()], k6, rtol=1e-9,
                                       atol=1e-9 * np.abs(k6).max())
        assert f.attrs["mean_position"] == "solved"
    assert x[0] < -1.0  # current, waves and wind all push toward -x
    # the residual: Newton's step tolerance 1e-8 m times the stiffest term (hydrostatic heave ~1e7
    # N/m) and the line tensions' round-off (1e-9 relative of ~1.5e6 N)
    scale = np.abs(c).max() * 1e-8 + 1e-9 * 4 * 1.5e6
    np.testing.assert_allclose(total[:3], 0.0, atol=10 * scale)
    np.testing.assert_allclose(total[3:], 0.0, atol=10 * scale * 100.0)  # lever arms up to ~100 m


def test_decks_without_current_or_mean_loads_solve_no_mean_position():
    for path in sorted(DECKS.glob("*.toml")):
        deck = load_deck(path)
        has = deck.environment.current is not None or any(any(b.mean_force) or any(b.mean_moment)
                                                           for b in deck.bodies)
        assert motion_mean.wanted(deck) == has, path.name


def test_the_mean_position_loop_not_converging_exits_1(tmp_path):
    text = DECK.read_text().replace('headings_deg = [180.0]\n', 'headings_deg = [180.0]\n\n[analysis.iteration]\n'
                                                               'mean_position_passes = 1\n')
    deck = tmp_path / "semi.toml"
    deck.write_text(text)
    res = run_cli("run", "--no-plots", "--quiet", "-o", tmp_path / "out", deck)
    assert res.returncode == 1, res.stderr
    assert "mean position" in res.stderr and "did not converge in 1 passes" in res.stderr
    assert "Traceback" not in res.stderr


def test_a_current_across_the_waves_offsets_the_moored_semisub_toward_it(tmp_path, run):
    """The current turned to +y (across the head sea): the Morison members take the 2-D normal drag
    (otecdyn.motion.drag_vector); the mean offset has a sway toward the current, the surge of the
    wind and the waves' mean drag alone (smaller than with the current along them)."""
    deck = tmp_path / "semi.toml"
    deck.write_text(DECK.read_text().replace("speed = 0.8\ndirection_deg = 180.0", "speed = 0.8\ndirection_deg = 90.0"))
    res = run_cli("run", "--no-plots", "--quiet", "-o", tmp_path / "out", deck)
    assert res.returncode == 0, res.stderr
    with h5py.File(tmp_path / "out" / "semisub_moored_current.motion.h5") as f:
        b = f["/bodies/semisub"]
        x = b["mean_offset"][()]
        assert "drag/linear_drag_12" in b
        drag = b["mean_drag_force"][()]
    assert x[1] > 0.1 and drag[1] > 0  # sway toward +y, pushed by the current's mean drag
    assert abs(drag[0]) < abs(drag[1])  # the current's share is across; along x only the waves'
    with h5py.File(run / "semisub_moored_current.motion.h5") as f:
        along = f["/bodies/semisub/mean_offset"][()]
    assert abs(x[0]) < abs(along[0])  # the surge, without the current's share: smaller


def test_members_in_a_current_along_the_waves_take_the_2d_drag(run):
    """The semisubmersible's members see the waves' vertical velocity in their normal plane, which
    the current along the waves does not share: the per-component form would linearize that
    component about zero flow, though J = |u| I + u u^T / |u| has |U| on its diagonal however small
    the waves. So every drag takes the 2-D form (checked here: its off-diagonal normal-plane rows
    are written; the closed forms are in tests/test_motion_body_drag.py)."""
    with h5py.File(run / "semisub_moored_current.motion.h5") as f:
        g = f["/bodies/semisub/drag"]
        assert "linear_drag_12" in g and "linear_drag_21" in g
        assert np.all(np.isfinite(g["linear_drag_12"][()]))
