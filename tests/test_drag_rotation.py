"""The linearized drag does not depend on the choice of the horizontal axes.

The same tensioned riser (decks/riser_tensioned_pinned.toml: a vertical pipe with a fixed,
heave-compensated top, axisymmetric) in a long-crested sea travelling along x and along 45 deg
is one physical problem turned about the vertical: its response along the waves must be the same
and nothing may move across them. The 2-D Morison drag |u| u that the pipes linearize as a whole
(otecdyn.motion.drag_vector) is invariant under that rotation; the per-component form
k (v_x |v_x|, v_y |v_y|) is not (a sea at 45 deg splits the flow equally between x and y, and
each half is damped as if it were alone), which the last check shows, so that this test can fail.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import h5py
import numpy as np
import pytest

from otecdyn.deck import parse_deck
from otecdyn.stages import StageContext, needed_stages, run_stage

DECKS = Path(__file__).resolve().parents[1] / "decks"
TOLERANCE = 1e-10
"""Of the drag linearization: two solves of one fixed point agree to ~ tolerance / (1 - contraction)."""


def _riser(out: Path, direction_deg: float, regular: bool = False) -> Path:
    text = (DECKS / "riser_tensioned_pinned.toml").read_text()
    if regular:  # the harmonic balance's path
        i, j = text.index("[waves]"), text.index("[analysis]")
        text = (text[:i] + f'[waves]\nkind = "regular"\nheights = [6.0]\nperiods = [12.0]\n'
                f'directions_deg = [{direction_deg}]\n\n' + text[j:])
    text = text.replace("direction_deg = 0.0", f"direction_deg = {direction_deg}")
    text = text.replace("headings_deg = [0.0]", f"headings_deg = [{direction_deg}]")
    text = re.sub(r"count = \d+", "count = 12", text)
    text = text.replace("[[pipes]]", f"[analysis.iteration]\ntolerance = {TOLERANCE}\nmax_iterations = 300\n\n[[pipes]]",
                        1)
    deck = parse_deck(text, "riser.toml", DECKS)
    ctx = StageContext(deck, out, quiet=True, plots=False)
    return [run_stage(ctx, s) for s in needed_stages(deck) if s == "motion"][-1]


def _along_and_across(path: Path, direction_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """Node translations along and across the waves [nw, node] (complex, per unit amplitude)."""
    with h5py.File(path) as f:
        x = f["/pipes/riser/node_rao"][:, 0, :, :2]
    c, s = np.cos(np.deg2rad(direction_deg)), np.sin(np.deg2rad(direction_deg))
    return c * x[..., 0] + s * x[..., 1], -s * x[..., 0] + c * x[..., 1]


@pytest.mark.parametrize("regular", [False, True], ids=["sea state", "regular waves"])
def test_the_riser_answers_a_sea_at_45_deg_as_one_along_x(tmp_path, regular):
    along_0, across_0 = _along_and_across(_riser(tmp_path / "x", 0.0, regular), 0.0)
    along_45, across_45 = _along_and_across(_riser(tmp_path / "d", 45.0, regular), 45.0)
    scale = np.abs(along_0).max()
    assert np.abs(across_0).max() <= 1e-12 * scale
    assert np.abs(across_45).max() <= 1e-9 * scale  # rounding of cos 45 deg, sin 45 deg, through the solve
    # 100 x TOLERANCE / (1 - contraction): both solves stop near one fixed point
    np.testing.assert_allclose(along_45, along_0, rtol=0, atol=1e-8 * scale)


def test_the_per_component_form_is_not_rotation_invariant(tmp_path, monkeypatch):
    """The same comparison with every drag linearized per component: the answers differ by more than
    a percent (this coarse riser about 18 % in RMS; the sample deck's 7.5 % more in its largest RMS
    deflection), so the check above is not vacuous."""
    import otecdyn.stages.motion as motion

    real = motion._check_current

    def per_component(deck, ctx, comps, pipe_comps, sea, beta):
        comps, pipe_comps = real(deck, ctx, comps, pipe_comps, sea, beta)
        swap = {c.name: dataclasses.replace(c, vector_drag=False) for c in comps if hasattr(c, "vector_drag")}
        return [swap.get(c.name, c) for c in comps], [swap.get(c.name, c) for c in pipe_comps]

    monkeypatch.setattr(motion, "_check_current", per_component)
    along_0, _ = _along_and_across(_riser(tmp_path / "x", 0.0), 0.0)
    along_45, _ = _along_and_across(_riser(tmp_path / "d", 45.0), 45.0)
    rms_0, rms_45 = np.sqrt(np.sum(np.abs(along_0) ** 2)), np.sqrt(np.sum(np.abs(along_45) ** 2))
    assert abs(rms_45 / rms_0 - 1.0) > 0.01
    assert rms_45 == pytest.approx(rms_0, rel=0.5)  # the same problem, roughly
