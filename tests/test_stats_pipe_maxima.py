"""The stats tables report the largest bending moment and stress along each pipe, over the
element mid-lengths and both element ends (issue: mid-length values under-read a clamped top)."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import h5py
import numpy as np
import pytest
from click.testing import CliRunner

from otecdyn.cli import main

FLAGSHIP = Path(__file__).resolve().parents[1] / "decks" / "rotec_fig7.toml"


@pytest.fixture(scope="module")
def flagship(tmp_path_factory):
    """The flagship deck run once: (its output folder, the CLI result)."""
    tmp_path = tmp_path_factory.mktemp("flagship")
    deck = tmp_path / "deck.toml"
    deck.write_text(FLAGSHIP.read_text())
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["run", "--no-plots", "-o", str(out), str(deck)])
    assert result.exit_code == 0, result.output
    return out, result


def test_pipe_maxima_table_gives_the_largest_of_mid_lengths_and_ends_and_where(flagship):
    out, result = flagship
    rows = list(csv.DictReader(io.StringIO((out / "rotec_fig7.stats.pipe_maxima.csv").read_text())))
    with h5py.File(out / "rotec_fig7.stats.h5") as h5:
        g = h5["pipes/cwp"]
        mid, end = g["bending_moment_rms"][0], g["end_bending_moment_rms"][0]  # heading set 0
        x_mid, x_end = g["element_distance"][()] if "element_distance" in g else None, g["end_distance"][()]
    # the y bending plane (head seas: bending about y): the largest of both sets of points
    (row,) = [r for r in rows if r["quantity"] == "bending_moment" and r["statistic"] == "rms"]
    assert row["component"] == "y" and row["units"] == "N*m"
    k = 1
    best = max(mid[:, k].max(), end[:, k].max())
    assert float(row["value"]) == float(f"{best:.6g}")
    at = x_end[np.argmax(end[:, k])] if end[:, k].max() >= mid[:, k].max() else x_mid[np.argmax(mid[:, k])]
    assert abs(float(row["distance_m"]) - at) <= 1e-4 * max(abs(at), 1.0)
    # the plane no head sea bends (x) is round-off, left out like a negligible response
    assert not [r for r in rows if r["quantity"] == "bending_moment" and r["component"] == "x"]
    assert "largest rms bending_moment (y)" in result.stderr


def test_the_pipe_top_force_is_a_response_with_statistics(flagship):
    """The platform's force on the pipe top (motion file /pipes/cwp/top_force, Paulling 1979
    eq. 23) gets the statistics of any response: its transfer function is the motion file's, and
    its RMS is sqrt(m0), m0 = int |T(omega, beta)|^2 S(omega) d omega (Paulling eq. 31-32), here
    integrated in the test by the trapezoid rule over the stats file's own wave spectrum."""
    out, _ = flagship
    with h5py.File(out / "rotec_fig7.motion.h5") as motion, h5py.File(out / "rotec_fig7.stats.h5") as stats:
        top = motion["pipes/cwp/top_force"][()]
        omega, s_wave = stats["omega"][()], stats["sea/spectrum"][()]
        weight = stats["sea/direction_weight"][()]  # [heading set, wave_direction]
        for k, dof in enumerate(("x", "y", "z", "rx", "ry", "rz")):
            g = stats[f"responses/cwp_top_force_{dof}"]
            assert g.attrs["units"] == ("N" if k < 3 else "N*m")
            np.testing.assert_array_equal(g["transfer_function"][()], top[..., k])
            m0 = np.trapezoid(np.abs(top[..., k]) ** 2 @ weight.T * s_wave[:, None], omega, axis=0)
            # one quadrature, summed in another order: round-off only
            np.testing.assert_allclose(g["rms"][()], np.sqrt(m0), rtol=1e-12, atol=1e-12 * np.sqrt(m0.max()))
        # head seas load the top along x: not a response that is round-off of zero
        assert stats["responses/cwp_top_force_x/rms"][0] > 0
