"""The 2-D drag k |u| u linearized about a current across the waves (otecdyn.motion.drag_vector).

Against independent computations of the defining expectations and integrals:

- random sea, u = U + v, v ~ N(0, C): E[|u| u] and E[|u| I + u u^T / |u|] by scipy's adaptive
  cubature (scipy.integrate.cubature, Genz-Malik, atol 1e-10) of the Gaussian integral, and by Monte
  Carlo (2e5 samples, within 5 standard errors estimated from the samples);
- regular wave, v = Re(a e^{i theta}): the cycle mean and the first harmonic F_1 = D a by
  scipy.integrate.quad (adaptive, epsabs 1e-12);
- the limits: U and v on one line give the closed forms of otecdyn.motion.drag_current (Paulling
  eq. 3-4 at U = 0), across the line E|u| (random) resp. the sin^2 rule; U = 0 the isotropic
  Rayleigh forms; |U| >> sigma the steady |U| I + U U^T / |U| and |U| U;
- the stage: a pipe with the current at 90 deg to the waves (decks/rotec_fig7_cross_current.toml)
  runs, deflects toward the current and is damped more in the wave direction than without the
  current; with the current along the waves, the 2-D form gives today's in-line response.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import h5py
import numpy as np
import pytest
from scipy.integrate import quad

try:  # scipy >= 1.15; on the oldest supported scipy (1.13) the Monte Carlo and quad checks remain
    from scipy.integrate import cubature
except ImportError:
    cubature = None

from otecdyn.deck import parse_deck
from otecdyn.motion.drag_current import gaussian_drag, harmonic_drag
from otecdyn.motion.drag_vector import gaussian_drag_2d, harmonic_drag_2d
from otecdyn.stages import StageContext, needed_stages, run_stage

DECKS = Path(__file__).resolve().parents[1] / "decks"
RNG = np.random.default_rng(20261224)
GAUSS_CASES = [(RNG.normal(size=2) * s, (lambda L: L @ L.T)(RNG.normal(size=(2, 2))) * c)
               for s, c in ((1.0, 1.0), (0.2, 2.0), (2.0, 0.3))] + [
    (np.array([0.05, 0.0]), np.diag([0.0, 1.0])),     # a weak current across a unidirectional sea
    (np.array([0.7, -0.2]), np.diag([0.5, 1e-6]))]    # nearly singular C
CUBATURE_TOL = 1e-10
"""cubature's absolute tolerance; its error estimate of the kinked integrand has been seen to be
~3x optimistic, so values are compared at 10x it (on values of order (|U| + sigma)^2 ~ 1-10)."""


def _five(d, m):
    return np.array([m[0], m[1], d[0, 0], d[0, 1], d[1, 1]])


def _integrand(U, C):
    w, Q = np.linalg.eigh(C)
    L = Q * np.sqrt(np.maximum(w, 0.0))

    def f(z):
        u = U + z @ L.T
        r = np.hypot(u[:, 0], u[:, 1])
        rs = np.where(r > 0, 1.0 / np.where(r > 0, r, 1.0), 0.0)
        return np.stack([r * u[:, 0], r * u[:, 1], r + u[:, 0] ** 2 * rs, u[:, 0] * u[:, 1] * rs,
                         r + u[:, 1] ** 2 * rs], 1)

    return f, L


@pytest.mark.parametrize("U, C", GAUSS_CASES)
@pytest.mark.skipif(cubature is None, reason="scipy.integrate.cubature needs scipy >= 1.15")
def test_gaussian_expectations_match_adaptive_cubature(U, C):
    f, _ = _integrand(U, C)
    res = cubature(lambda z: f(z) * (np.exp(-0.5 * (z**2).sum(1)) / (2 * np.pi))[:, None], [-9, -9], [9, 9],
                   rtol=0, atol=CUBATURE_TOL, max_subdivisions=100000)  # tails beyond 9 sigma: < 1e-17
    assert res.status == "converged"
    d, m, err = gaussian_drag_2d(U, C)
    np.testing.assert_allclose(_five(d, m), res.estimate, rtol=0, atol=10 * CUBATURE_TOL)
    assert err < 1e-10  # the module's own estimate (the 96- and 192-point rules agree)
    np.testing.assert_allclose(d, d.T, atol=1e-14 * np.abs(d).max())  # an expected Jacobian of a gradient


@pytest.mark.parametrize("U, C", GAUSS_CASES[:3])
def test_gaussian_expectations_match_monte_carlo_within_five_standard_errors(U, C):
    f, L = _integrand(U, C)
    samples = f(np.random.default_rng(7).standard_normal((200_000, 2)))
    se = samples.std(axis=0, ddof=1) / np.sqrt(samples.shape[0])
    d, m, _ = gaussian_drag_2d(U, C)
    assert np.all(np.abs(samples.mean(axis=0) - _five(d, m)) < 5 * se)


@pytest.mark.parametrize("angle", [0.0, np.deg2rad(30.0), np.deg2rad(200.0)])
@pytest.mark.parametrize("U, s", [(0.0, 1.0), (0.3, 1.0), (-2.5, 0.7), (1.2, 0.01)])
def test_random_flow_on_one_line_gives_the_1d_closed_forms(angle, U, s):
    e = np.array([np.cos(angle), np.sin(angle)])
    n = np.array([-e[1], e[0]])
    d, m, _ = gaussian_drag_2d(U * e, s**2 * np.outer(e, e))
    c, mean = gaussian_drag(U, s)
    scale = abs(U) + s
    assert abs(e @ d @ e - c) < 1e-10 * scale
    assert abs(e @ m - mean) < 1e-10 * scale**2 and abs(n @ m) < 1e-10 * scale**2
    assert abs(n @ d @ n - c / 2) < 1e-10 * scale  # across: E|u| (the |u| I term alone), = c / 2
    assert abs(n @ d @ e) < 1e-10 * scale


def test_zero_current_gives_the_zero_mean_isotropic_and_paulling_forms():
    s = 0.8
    d, m, _ = gaussian_drag_2d(np.zeros(2), s**2 * np.eye(2))
    # Rayleigh: E|v| = s sqrt(pi/2); E[v v^T / |v|] = E|v| I / 2
    np.testing.assert_allclose(d, 1.5 * s * np.sqrt(np.pi / 2) * np.eye(2), rtol=1e-11)
    assert np.all(m == 0.0)
    d, m, _ = gaussian_drag_2d(np.zeros(2), np.diag([s**2, 0.0]))
    np.testing.assert_allclose(np.diag(d), [np.sqrt(8 / np.pi) * s, np.sqrt(2 / np.pi) * s], rtol=1e-11)
    d, m = harmonic_drag_2d(np.zeros(2), np.array([0.0, 1.3j]))
    np.testing.assert_allclose(np.diag(d), [4 * 1.3 / (3 * np.pi), 8 * 1.3 / (3 * np.pi)], rtol=1e-11)
    assert np.abs(m).max() < 1e-14


def test_a_huge_current_gives_the_steady_jacobian_free_of_the_waves():
    """Taylor to second order: E[f(U + v)] - f(U) = E[v^T H v] / 2 + O(sigma^4 / |U|^3), and the
    second derivatives of |u| u (resp. of J) are at most 3 (resp. 3 / |U|) in size: the
    corrections are below (3/2) tr C (relative |U|^2, resp. |U|); checked with a margin of 4/3."""
    U = np.array([300.0, -400.0])  # |U| = 500
    steady = 500.0 * np.eye(2) + np.outer(U, U) / 500.0
    for C in (np.eye(2), np.diag([2.0, 0.0]), np.array([[1.0, 0.5], [0.5, 0.4]])):
        d, m, _ = gaussian_drag_2d(U, C)
        t = np.trace(C)
        np.testing.assert_allclose(d, steady, rtol=0, atol=2 * t / 500.0)
        np.testing.assert_allclose(m, 500.0 * U, rtol=0, atol=2 * t / 500.0**2 * 500.0**2)
        assert np.abs(m - 500.0 * U).max() > 0.1 * t  # the wave part is seen, not rounded away
    a = np.array([0.6 + 0.2j, -0.1 + 1.0j])
    t = 0.5 * np.sum(np.abs(a) ** 2)  # the cycle's mean square velocity: tr C's analogue
    d, m = harmonic_drag_2d(U, a)
    np.testing.assert_allclose(d, steady, rtol=0, atol=2 * t / 500.0)
    np.testing.assert_allclose(m, 500.0 * U, rtol=0, atol=2 * t)


def _harmonic_reference(U, a):
    def f(t, k):
        u = U + (a * np.exp(1j * t)).real
        return np.hypot(*u) * u[k]

    kw = dict(limit=500, epsabs=1e-12, epsrel=0)
    m = np.array([quad(f, 0, 2 * np.pi, args=(k,), **kw)[0] / (2 * np.pi) for k in range(2)])
    f1 = np.array([(quad(lambda t: f(t, k) * np.cos(t), 0, 2 * np.pi, **kw)[0]
                    - 1j * quad(lambda t: f(t, k) * np.sin(t), 0, 2 * np.pi, **kw)[0]) / np.pi for k in range(2)])
    return m, f1


@pytest.mark.parametrize("U, a", [(np.array([0.4, -0.3]), np.array([1.0 + 0.5j, -0.2 + 0.8j])),
                                  (np.array([0.02, 0.0]), np.array([0.0, 1.0 + 0.0j])),
                                  (np.array([-1.5, 0.5]), np.array([0.3j, 0.9 - 0.1j]))])
def test_regular_mean_and_first_harmonic_match_adaptive_quadrature(U, a):
    d, m = harmonic_drag_2d(U, a)
    m_ref, f1 = _harmonic_reference(U, a)
    np.testing.assert_allclose(m, m_ref, rtol=0, atol=1e-10)
    np.testing.assert_allclose(d @ a, f1, rtol=0, atol=1e-10)


@pytest.mark.parametrize("U", [0.0, 0.3, -0.5, 1.0, 1.5, -4.0])
def test_regular_flow_on_one_line_gives_the_1d_harmonic_closed_forms(U):
    e = np.array([np.cos(0.4), np.sin(0.4)])
    A = 1.0
    d, m = harmonic_drag_2d(U * e, A * e * np.exp(0.7j))  # any phase
    c, mean = harmonic_drag(U, A)
    scale = abs(U) + A
    assert abs(e @ d @ e - c) < 1e-10 * scale and abs(e @ m - mean) < 1e-10 * scale**2
    # across (the rule of a linearly polarized wave): (1/pi) int |u| sin^2 theta, by quad
    n = np.array([-e[1], e[0]])
    # split at the kinks, where the flow reverses (cos t = -U / A): quad is then exact to ~1e-14
    kinks = [np.arccos(-U / A), 2 * np.pi - np.arccos(-U / A)] if abs(U) < A else []
    across = quad(lambda t: abs(U + A * np.cos(t)) * np.sin(t) ** 2, 0, 2 * np.pi, points=kinks or None, limit=200,
                  epsabs=1e-13)[0] / np.pi
    assert abs(n @ d @ n - across) < 1e-10 * scale and abs(n @ d @ e) < 1e-10 * scale


def test_the_linear_polarization_rule_is_the_limit_of_the_elliptic_one():
    U = np.array([0.3, 0.4])
    d0, _ = harmonic_drag_2d(U, np.array([1.0, 0.0j]))
    diff = {}
    for b in (1e-2, 1e-3):
        d, _ = harmonic_drag_2d(U, np.array([1.0, 1j * b]))
        diff[b] = np.abs(d - d0).max()
        assert diff[b] < 2 * b  # first order in B / A at most
    # here |u| >= 0.4 keeps the cycle smooth and b -> -b is time reversal (D even in b): second order
    assert 0.5 < diff[1e-2] / (100 * diff[1e-3]) < 2


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")  # quad asked for 1e-14 near a kink
def test_regular_waves_about_zero_flow_take_the_still_path_with_the_general_values():
    """U = 0 (every drag without a current) has its own path (D diagonal in the orbit's axes, by
    complete elliptic integrals): the general harmonic balance at U = 1e-200 m/s gives the same D
    (to 1e-10 on these random orbits; it loses eps A / B near a straight one), the mean is exactly
    zero; a circular orbit gives A I (|u| u = A u is linear), a straight one 8 A / (3 pi) along and
    4 A / (3 pi) across (Paulling eq. 4 and the sin^2-weighted Jacobian); against scipy.quad of
    (1/pi) int r cos^2 and (1/pi) int r sin^2 over ellipses from nearly straight to circular."""
    rng = np.random.default_rng(7)
    a = rng.normal(size=(64, 2)) + 1j * rng.normal(size=(64, 2))
    a[0], a[1], a[2] = [2.0, 0.0], [1.5, 1.5j], [1.0, 1e-5j]
    d, m = harmonic_drag_2d(np.zeros(2), a)
    d_general, _ = harmonic_drag_2d(np.full(2, 1e-200), a)
    assert np.all(m == 0.0)
    np.testing.assert_allclose(d, d_general, rtol=0, atol=1e-10 * np.abs(d_general).max())
    np.testing.assert_allclose(d[0], [[16 / (3 * np.pi), 0.0], [0.0, 8 / (3 * np.pi)]], rtol=1e-12)
    np.testing.assert_allclose(d[1], 1.5 * np.eye(2), rtol=1e-10)
    # the elliptic-integral form and (m <= 0.05) its series, across the orbit's shapes
    for ratio in (1e-6, 1e-3, 0.1, 0.3, 0.7, 0.97, 0.98, 0.999, 1.0):
        A, B = 1.3, 1.3 * ratio
        d_e, _ = harmonic_drag_2d(np.zeros(2), np.array([A, 1j * B]))
        r = lambda t: np.sqrt(A**2 * np.cos(t) ** 2 + B**2 * np.sin(t) ** 2)  # noqa: E731
        # quad split towards the near-kink at pi/2, where |u| ~ A |cos| changes over B / A
        cuts = [0.0, *(np.pi / 2 - np.array([1e-3, 1e-5, 1e-7])), np.pi / 2]
        d11, d22 = (4 / np.pi * sum(quad(lambda t: r(t) * f(t) ** 2, lo, hi, epsabs=1e-17, epsrel=1e-14, limit=500)[0]
                                    for lo, hi in zip(cuts[:-1], cuts[1:])) for f in (np.cos, np.sin))
        np.testing.assert_allclose(np.diag(d_e), [d11, d22], rtol=1e-11, err_msg=f"B/A = {ratio}")
        assert abs(d_e[0, 1]) <= 1e-14 * A


# --- the stage ------------------------------------------------------------------------------------
def _coarse(text: str) -> str:
    return re.sub(r"(omega\s*=\s*\{[^}]*count\s*=\s*)\d+", r"\g<1>16", text)


def _motion_of(text: str, name: str, out: Path) -> Path:
    """The motion disc file of a deck text (16 frequencies), run through hydro and motion."""
    deck = parse_deck(_coarse(text), name, DECKS)
    ctx = StageContext(deck, out, quiet=True, plots=False)
    return [run_stage(ctx, s) for s in needed_stages(deck) if s in ("hydro", "motion")][-1]


def _motion(name, out, tight=False):
    text = (DECKS / f"{name}.toml").read_text()
    if tight:  # converge the linearization to round-off, so two paths to one fixed point agree
        text = re.sub(r"tolerance = 1e-3", "tolerance = 1e-9\nmax_iterations = 200", text)
    return _motion_of(text, f"{name}.toml", out)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("cross")
    return _motion("rotec_fig7_cross_current", out / "cross"), _motion("rotec_fig7", out / "none")


def test_a_current_across_the_waves_deflects_the_pipe_toward_it_and_damps_the_waves_response(runs):
    cross, none = runs
    with h5py.File(cross) as f, h5py.File(none) as g:
        p, q = f["/pipes/cwp"], g["/pipes/cwp"]
        mean = p["mean_deflection"][()]
        assert mean[-1, 1] > 1.0  # metres toward +y, the current's direction
        assert np.abs(mean[:, 0]).max() < 1e-9 * mean[:, 1].max()  # nothing in the waves' direction (x)
        drag = p["mean_drag"][()]
        assert np.all(drag[:, 1] > 0) and np.abs(drag[:, 0]).max() < 1e-12 * drag[:, 1].max()
        # |u| + u_x^2 / |u| >= 2 |u_x|: more in-line damping at every wetted node than without a current
        c_cross, c_none = p["linear_drag"][0, 0, :, 0], q["linear_drag"][0, 0, :, 0]
        wet = c_none > 0
        assert np.all(c_cross[wet] > c_none[wet])
        # the bottom's in-line (x) response: smaller; nothing in y (the waves are a head sea)
        x_cross, x_none = p["node_rao"][:, 0, -1, 0], q["node_rao"][:, 0, -1, 0]
        assert np.sum(np.abs(x_cross) ** 2) < np.sum(np.abs(x_none) ** 2)
        assert np.abs(p["node_rao"][:, 0, :, 1]).max() < 1e-9 * np.abs(p["node_rao"][:, 0, :, 0]).max()
        # the 2-D form in either file; the waves along x and the current along y couple nothing
        for r in (p, q):
            assert np.abs(r["linear_drag_xy"][()]).max() <= 1e-9 * r["linear_drag"][()].max()


def _per_component(deck, ctx, comps, pipe_comps, sea, beta):
    """The motion stage's components with every drag linearized per component (`vector_drag=False`)."""
    swap = {c.name: dataclasses.replace(c, vector_drag=False) for c in comps if hasattr(c, "vector_drag")}
    return [swap.get(c.name, c) for c in comps], [swap.get(c.name, c) for c in pipe_comps]


def test_with_current_and_waves_along_x_the_2d_form_is_the_per_component_one(tmp_path, monkeypatch):
    """decks/rotec_fig7_current.toml (a vertical pipe, current along the head sea): the stage's 2-D
    form against the per-component form it replaced (forced here), which is exact when the current
    and every wave velocity lie along x. The in-line damping is the 1-D closed form to the
    s-quadrature's 1e-10 and, across, where the waves force nothing, the response stays zero; so,
    both linearizations converged to 1e-9, the in-line response agrees to 1e-7 (100 times the
    tolerance: the iteration stops within ~ tolerance / (1 - contraction) of the fixed point)."""
    import otecdyn.stages.motion as motion

    vector = _motion("rotec_fig7_current", tmp_path / "vector", tight=True)
    monkeypatch.setattr(motion, "_check_current", _per_component)
    per_component = _motion("rotec_fig7_current", tmp_path / "per_component", tight=True)
    with h5py.File(per_component) as f, h5py.File(vector) as g:
        a, b = f["/pipes/cwp"], g["/pipes/cwp"]
        assert "linear_drag_xy" in b and "linear_drag_xy" not in a
        for key in ("node_rao", "mean_deflection", "mean_drag"):
            x, y = a[key][()], b[key][()]
            np.testing.assert_allclose(y, x, rtol=0, atol=1e-7 * np.abs(x).max(), err_msg=key)
        np.testing.assert_allclose(b["linear_drag"][..., 0], a["linear_drag"][..., 0],
                                   rtol=0, atol=1e-7 * a["linear_drag"][()].max())


def test_regular_waves_across_the_current_run_with_a_matrix_per_frequency(tmp_path):
    """Regular waves: the 2x2 drag per frequency (harmonic balance), the mean position the
    current's alone, k |U| U along the current (docs/motion.md)."""
    text = (DECKS / "rotec_fig7_cross_current.toml").read_text()
    i, j = text.index("[waves]"), text.index("[analysis]")
    text = text[:i] + '[waves]\nkind = "regular"\nheights = [29.0]\nperiods = [18.0]\ndirections_deg = [180.0]\n\n' + text[j:]
    path = _motion_of(text, "cross_regular.toml", tmp_path)
    with h5py.File(path) as f:
        p = f["/pipes/cwp"]
        c = p["linear_drag"][()]
        assert c.shape[0] == 16 and np.ptp(c[:, 0, 10, 0]) > 0  # one linearization per frequency
        u = p["current"][()]
        speed = np.linalg.norm(u, axis=-1)
        drag = p["mean_drag"][()]
        ratio = drag[:, 1][speed > 0] / (speed * u[:, 1])[speed > 0]  # k l per node: positive, finite
        assert np.all(np.isfinite(ratio) & (ratio > 0)) and np.abs(drag[:, 0]).max() < 1e-12 * drag[:, 1].max()
        assert p["mean_deflection"][-1, 1] > 1.0


def test_a_segmented_pipe_in_a_current_across_the_waves_deflects_toward_it(tmp_path):
    text = (DECKS / "segpip_fig9.toml").read_text().replace(
        "[analysis]\n", '[environment.current]\nkind = "uniform"\nspeed = 1.0\ndirection_deg = 90.0\n\n[analysis]\n', 1)
    path = _motion_of(text, "segpip_cross.toml", tmp_path)
    with h5py.File(path) as f:
        p = f["/pipes/cwp"]
        mean = p["mean_deflection"][()]
        assert mean[-1, 1] > 0.1 and np.abs(mean[:, 0]).max() < 1e-9 * mean[:, 1].max()
        assert "linear_drag_xy" in p
        drag = p["mean_drag"][()]
        assert np.all(drag[:, 1] > 0)
