"""The segmented pipe (SEGPIP, Paulling 1979 eq. 12-21): rigid segments joined by spring-damper joints.

References nobody here wrote, and closed forms derived here:
* the linearized n-link pendulum (a hinged chain of rigid links, top pinned), written in the
  link angles theta_k instead of the segment centroid DOFs of the model: link k's centroid
  moves by x_k = sum_{j<k} l theta_j + (l/2) theta_k, so the kinetic energy gives
  M = m l A^T A + diag(m l^3/12 + rho_wall I l) + m_clump l^2 1 1^T (A[k, j] = l for j < k,
  l/2 for j = k), and the potential energy of the submerged weight w per length and of the clump W
  (heights to second order, z = -sum l cos theta) gives K = diag(l T_bottom,k + w l^2/2),
  T_bottom,k = W + w l (n - 1 - k): omega^2 are the eigenvalues of K theta = omega^2 M theta;
* the continuous hanging chain (D. Bernoulli 1732, Euler 1781; see tests/test_pipe_structure.py):
  omega_n = (j_0,n / 2) sqrt(w / (m L)), the limit of the n-link chain as n grows;
* the Euler-Bernoulli beam as the limit of rigid links joined by rotational springs EI / l
  (the finite-difference beam), i.e. the continuous pipe (ROTEC, tension-beam elements).
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pytest
import scipy.linalg as sl
from scipy.special import jn_zeros

from otecdyn.deck import parse_deck
from otecdyn.discfile import write_disc
from otecdyn.motion import IterationSettings, solve_linearized
from otecdyn.motion.assemble import assemble
from otecdyn.motion.pipe_component import PipeAttachment
from otecdyn.motion.pipe_segmented import internal_loads
from otecdyn.motion.solve import solve_block_banded, solve_dense
from otecdyn.stages import motion_pipes
from otecdyn.structure import pipe as pipe_module
from otecdyn.structure import segmented
from otecdyn.structure.pipe import PipeProperties, dense, natural_modes
from otecdyn.structure.segmented import (build_segmented, chain_matrices, end_tensions, rigid_penalty,
                                         segment_mass)

DECKS = Path(__file__).resolve().parents[1] / "decks"
RHO_W, G = 1025.0, 9.80665


def props(d_o=1.0, d_i=0.9, e=2.0e11, rho=7850.0):
    a = lambda v: np.array([float(v)])  # noqa: E731
    return PipeProperties(a(d_o), a(d_i), a(e), a(e / 2.6), a(rho), a(1.0), a(1.0), a(0.0), a(1.0), a(0.0))


def hinged_chain(n, length=100.0, clump_weight=0.0, clump_mass=0.0, eps=2):
    p = props()
    probe = build_segmented(0, 0, -5, length, n, p, np.zeros(6), np.zeros(6), eps, clump_mass=clump_mass,
                            clump_submerged_weight=clump_weight, water_density=RHO_W, gravity=G)
    pen = rigid_penalty(probe)
    k = np.array([pen[0]] * 3 + [0.0, 0.0, 0.0])  # pins: translations rigid, rotations free (and torsion)
    return build_segmented(0, 0, -5, length, n, p, k, np.zeros(6), eps, clump_mass=clump_mass,
                           clump_submerged_weight=clump_weight, water_density=RHO_W, gravity=G)


def pinned_chain_matrices(sp):
    """Dense K, M of the chain pinned at its top end (penalty translations, model DOFs)."""
    kd, ko, md, _ = chain_matrices(sp)
    pen = rigid_penalty(sp)
    att = PipeAttachment("a", "top", None, (0.0, 0.0, -5.0), tuple(pen[:3]) + (0.0, 0.0, 0.0), (0.0,) * 6,
                         node_offset=(0.0, 0.0, 0.5 * sp.segment_length[0]))
    kd = kd.copy()
    kd[0] += att.matrices()[0]
    return dense(kd, ko), dense(md, np.zeros_like(ko))


def eigen_roundoff(k, m):
    """Round-off of the computed w^2 [rad^2/s^2]: eps lam_max (LAPACK Users' Guide, sec. 4.7 and 4.10).

    The penalty pins (1e4 x EA/l) put lam_max ~ 1e4 EA / (l^2 m) many orders above the pendulum
    modes, so the relative error eps lam_max / (2 w_i^2) of w_i is far from eps: about 6e-6, 3e-5,
    1e-4 on w_1 for 5, 10, 20 links, and its sign changes with the BLAS kernel.
    """
    live = np.diag(m) > 0
    return np.finfo(float).eps * sl.eigvalsh(k[np.ix_(live, live)], m[np.ix_(live, live)])[-1]


def distinct(values, rtol):
    """Sorted values with the members of each cluster closer than rtol (relative) kept once."""
    v = np.sort(values)
    return v[np.concatenate([[True], np.diff(v) > rtol * v[1:]])]


def model_frequencies(sp, count=6):
    """Lowest distinct lateral natural frequencies of the chain pinned at its top end (model DOFs),
    and the round-off bound of each (absolute, rad/s)."""
    k, m = pinned_chain_matrices(sp)
    w, _ = natural_modes(k, m, count=2 * count + 4, min_omega=1e-4)
    w2_err = eigen_roundoff(k, m)
    # surge and sway pairs: equal to round-off; the pendulum modes are 10 % or more apart
    w = distinct(w, 0.01)[:count]
    return w, 2 * w2_err / (2 * w)  # twice the error estimate: the guide's bound is approximate


def pendulum_frequencies(sp):
    """The n-link pendulum in link angles (module docstring), from the pipe's per-length data."""
    f, n = sp.fluid, sp.n_segments
    p, l, rho_w = f.props, float(sp.segment_length[0]), f.water_density
    m = float((p.density * p.wall_area + rho_w * np.pi / 4 * (p.inner_diameter**2 + p.outer_diameter**2))[0])
    w = float(((p.density - rho_w) * f.gravity * p.wall_area)[0])
    j = float((p.density * p.second_moment)[0])
    a = np.tril(np.full((n, n), l), -1) + np.eye(n) * l / 2
    mass = m * l * a.T @ a + np.diag(np.full(n, m * l**3 / 12 + j * l))
    mass += (f.clump_mass + f.clump_added_mass) * l**2 * np.ones((n, n))
    t_bottom = end_tensions(sp)[1][-1] + w * l * (n - 1 - np.arange(n))
    stiff = np.diag(l * t_bottom + w * l**2 / 2)
    return np.sqrt(sl.eigh(stiff, mass, eigvals_only=True)), m, w


@pytest.mark.parametrize("n, clump", [(1, 0.0), (3, 0.0), (10, 0.0), (5, 1.0e5)])
def test_hinged_chain_frequencies_equal_the_n_link_pendulum(n, clump):
    sp = hinged_chain(n, clump_weight=clump, clump_mass=clump / G * 1.2)
    wm, bound = model_frequencies(sp, count=min(n, 4))
    wp, _, _ = pendulum_frequencies(sp)
    # the elastic give of the penalty pins changes w by ~ M_total w^2 / (2 k_pin) < 1e-8
    # here; what is left is the eigensolver's round-off, bounded by eigen_roundoff (model_frequencies)
    assert np.all(np.abs(wm - wp[:wm.size]) < bound + 1e-8 * wp[:wm.size])


def test_hinged_chain_tends_to_the_bessel_zeros():
    errors, bounds = [], []
    for n in (5, 10, 20):
        sp = hinged_chain(n)
        wm, bound = model_frequencies(sp, count=3)
        _, m, w = pendulum_frequencies(sp)
        bessel = jn_zeros(0, 3) / 2 * np.sqrt(w / (m * 100.0))
        errors.append(np.abs(wm / bessel - 1))
        bounds.append(bound / wm)
    errors, bounds = np.array(errors), np.array(bounds)
    # The n-link pendulum's errors on the fundamental are 1.17e-3, 2.93e-4, 6.7e-5 (5, 10, 20
    # links); the model's round-off bounds (model_frequencies) 1.3e-5, 5.4e-5, 2.1e-4 on it, and
    # below 4e-5 on modes 2 and 3 (errors of 2e-3 and more). At 20 links the fundamental's error
    # is round-off, so its convergence is judged on 5 and 10 links.
    assert bounds[1, 0] < 0.25 * errors[1, 0] and np.all(bounds[:, 1:] < 0.05 * errors[:, 1:])
    assert np.all(np.diff(errors[:, 1:], axis=0) < 0) and errors[1, 0] < errors[0, 0]  # monotonic
    # 20 links: the fundamental within 3e-4 (6.7e-5 and the round-off), the first three within 1 %
    assert errors[-1, 0] < 3e-4 and errors[-1, 2] < 1e-2
    # second-order convergence of the fundamental (error ~ 1/n^2; first order would halve it):
    # 4.0 for the pendulum, 3.3 at worst with the round-off bounds; halving the link more than
    # thirds the error
    assert errors[0, 0] / errors[1, 0] > 3.0


def test_segment_mass_is_the_rigid_body_inertia_of_a_uniform_tube():
    sp = hinged_chain(4, eps=3)
    p = sp.fluid.props
    l = 25.0
    m = float((p.density * p.wall_area + RHO_W * np.pi / 4 * (p.inner_diameter**2 + p.outer_diameter**2))[0])
    m_ax = float((p.density * p.wall_area)[0])
    ms = segment_mass(sp)[1]
    assert np.diag(ms)[:3] == pytest.approx([m * l, m * l, m_ax * l], rel=1e-12)
    assert ms[4, 4] == pytest.approx(m * l**3 / 12 + float(p.density[0] * p.second_moment[0]) * l, rel=1e-12)
    assert np.abs(ms[0, 4]) < 1e-6 * m * l  # G at the centroid: no static moment


# -- the stage: deck -> components -> solution ------------------------------------------------------

PIPE_ALONE = """
[case]
name = "seg"
units = "SI"
[environment]
water_density = 1025.0
depth = "deep"
[waves]
kind = "regular"
heights = [{h}]
periods = [12.0]
directions_deg = [180.0]
[analysis]
omega = {{ start = 0.3, stop = 1.2, count = {nw} }}
headings_deg = [180.0]
[[pipes]]
name = "cwp"
length = 600.0
elements = {elements}
outer_diameter = 10.0
wall_thickness = 0.3
youngs_modulus = 3.0e10
density = 2400.0
drag = {drag}
modes = 0
{model}
[pipes.clump]
mass = 2.0e5
submerged_weight = 1.0e6
[pipes.attachment]
point = [0.0, 0.0, -10.0]
kind = "{kind}"
"""


def pipe_deck(model="", drag="false", elements=60, kind="gimbal", h=4.0, nw=10):
    text = PIPE_ALONE.format(model=model, drag=drag, elements=elements, kind=kind, h=h, nw=nw)
    return parse_deck(text, "seg.toml", DECKS)


def solve(deck):
    omega = deck.analysis.omega_grid()
    beta = deck.analysis.headings_rad()
    comps = motion_pipes.components(deck, {})
    sea = motion_pipes.sea_from_deck(deck, omega, beta)
    sol = solve_linearized(comps, omega, beta, sea, IterationSettings(50, 1e-6, 0.5))
    return comps, sol, omega, beta, sea


def segmented_text(n, ei_over_l=True, extra=""):
    ei = 3.0e10 * np.pi / 64 * (10.0**4 - 9.4**4)
    k = ei / (600.0 / n) if ei_over_l else 0.0
    return (f'model = "segmented"\n[pipes.segmented]\nsegments = {n}\nrotational_stiffness = [{k}, {k}, 0.0]\n'
            f"elements_per_segment = 2\n{extra}")


def lateral_pairs(w, rtol):
    """One value of each x-/y-plane pair of an axisymmetric pipe's lateral frequencies.

    The two bending planes are uncoupled and identical, so sorted frequencies come in equal
    pairs; rounding to a fixed number of digits would split a pair straddling a rounding edge.
    """
    w = np.sort(np.asarray(w))
    n = w.size // 2 * 2
    assert np.allclose(w[0:n:2], w[1:n:2], rtol=rtol, atol=0.0)
    return w[0:n:2]


def continuous_frequencies(elements, count=4):
    """Lowest lateral natural frequencies [rad/s] of the continuous gimballed pipe (ROTEC elements)."""
    att, cont = motion_pipes.components(pipe_deck(elements=elements, kind="gimbal"), {})
    w = motion_pipes._modes(*motion_pipes.pipe_alone_matrices(cont, att), 2 * count + 2)[0]
    return lateral_pairs(w, 1e-9)[:count]


def test_natural_frequencies_with_joint_springs_ei_over_l_converge_to_the_continuous_pipe():
    # gimballed top (pinned): the finite-difference beam of rigid links and springs EI/l -> ROTEC.
    # Reference: the continuous pipe, Richardson-extrapolated from 120 and 240 elements (second
    # order, observed ratio 4.0 from 30 to 240 elements); its error estimate is the correction.
    w120, w240 = continuous_frequencies(120), continuous_frequencies(240)
    ref = w240 + (w240 - w120) / 3
    ref_error = np.abs(w240 - w120) / 3 / ref
    eps = np.finfo(float).eps
    errors, roundoff = [], []
    for n in (6, 12, 24):
        att, seg = motion_pipes.components(pipe_deck(model=segmented_text(n), kind="gimbal"), {})
        kd, ko, md, _ = chain_matrices(seg.model)
        kd = kd.copy()
        kd[0] += att.matrices()[0]
        k, m = dense(kd, ko), dense(md, np.zeros_like(ko))
        w, _ = natural_modes(k, m, count=12, min_omega=1e-4)
        lam_max = sl.eigh(k, m, eigvals_only=True, subset_by_index=[k.shape[0] - 1, k.shape[0] - 1])[0]
        # A backward-stable symmetric-definite solver errs by about eps * lambda_max in every
        # eigenvalue; the rigid-joint penalty makes lambda_max ~1e9 against lambda_1 ~2e-3, so
        # mode 1's frequency is known to only ~eps lambda_max / (2 lambda_1) = 1e-4 at n = 24.
        # A factor 10 covers the dimension-dependent constant of the bound.
        w = lateral_pairs(w, 20 * eps * lam_max / np.min(w) ** 2)[:4]
        roundoff.append(10 * eps * lam_max / (2 * w**2))
        errors.append(np.abs(w / ref - 1))
    errors, roundoff = np.array(errors), np.array(roundoff)
    uncertainty = roundoff + ref_error  # what a measured error can be off by
    # The convergence order is judged only where the error stands clear of both (by 4.7-6.5x
    # on modes 2-4 at 24 segments).
    resolved = errors[2] > 3 * uncertainty[2]
    assert resolved.sum() >= 3  # the bending modes 2-4; mode 1 (pendulum-like) is at round-off
    low, high = (errors - uncertainty)[:, resolved], (errors + uncertainty)[:, resolved]
    assert np.all(low[0] > high[1]) and np.all(low[1] > high[2])
    # first-order convergence at least: halving the segments divides the error by more than 1.5
    # (4.0, 3.8 and 2.7 measured on modes 2-4: second order; 2.0-3.3 with the uncertainties)
    assert np.all(low[1] / high[2] > 1.5)
    assert np.all(errors[2] < 1e-3 + uncertainty[2])


def converge_to_continuous(kind):
    """Max relative errors of segment surge RAO and joint moment against ROTEC, n = 6, 12, 24 segments."""
    text = PIPE_ALONE.replace("start = 0.3, stop = 1.2", "start = 0.1, stop = 0.25")

    def run(**kw):
        d = parse_deck(text.format(**{**dict(model="", drag="true", elements=120, kind=kind, h=4.0, nw=4), **kw}),
                       "seg.toml", DECKS)
        omega, beta = d.analysis.omega_grid(), d.analysis.headings_rad()
        comps = motion_pipes.components(d, {})
        sol = solve_linearized(comps, omega, beta, motion_pipes.sea_from_deck(d, omega, beta),
                               IterationSettings(80, 1e-5, 0.5))
        return comps, sol, omega, beta

    (att, cont), sol, omega, beta = run()
    from otecdyn.structure.pipe import element_end_forces, section_loads
    xc = cont.node_motion(sol.x)[:, 0, :, 0]
    ends = element_end_forces(cont.model, cont.node_motion(sol.x), cont.inertia_fixed_end(omega, beta))
    mc = section_loads(cont.model, ends)["bending_moment"][:, 0, :, 1]

    def interp(s, s_ref, v):
        return np.stack([np.interp(s, s_ref, r.real) + 1j * np.interp(s, s_ref, r.imag) for r in v])

    ex, em = [], []
    for n in (6, 12, 24):
        (att_s, seg), sol_s, *_ = run(model=segmented_text(n))
        r = motion_pipes.segmented_results(seg, att_s, sol_s, omega, beta)
        xs = r["segment_rao"][:, 0, :, 0]
        ref = interp(seg.model.centroid_distance, cont.model.s, xc)
        ex.append(np.max(np.abs(xs - ref)) / np.max(np.abs(ref)))
        s_j = seg.model.segment_bottom[:-1]
        mref = interp(s_j, cont.model.element_s, mc)
        jm = r["joint_force"][:, 0, :, 4]
        em.append(np.max(np.abs(np.abs(jm) - np.abs(mref))) / np.max(np.abs(mref)))
    return np.array(ex), np.array(em)


def test_raos_and_joint_moments_converge_to_the_continuous_pipe():
    # drag on (damped), the lowest wave frequencies 0.1-0.25 rad/s, gimballed top. (A rigid top
    # clamps the whole top segment to the platform, an O(l) change of the boundary: it converges
    # too, but only at first order.)
    ex, em = converge_to_continuous("gimbal")
    assert ex[0] > ex[1] > ex[2] and em[0] > em[1] > em[2]
    assert ex[1] / ex[2] > 3.0 and em[1] / em[2] > 3.0  # second order in the segment length
    assert ex[2] < 0.01 and em[2] < 0.01


def test_every_segment_is_in_equilibrium_under_its_joint_and_fluid_forces():
    # joints with springs and dampers, drag on, a rigid top: cut each segment at its bottom end; the
    # lower part's load on it must be minus the joint force the solution gives (eq. 16-19)
    extra = "translational_damping = [0.0, 0.0, 0.0]\nrotational_damping = [1.0e9, 1.0e9, 0.0]\n"
    deck = pipe_deck(model=segmented_text(5, extra=extra), drag="true", kind="rigid")
    comps, sol, omega, beta, _ = solve(deck)
    att, seg = comps
    r = motion_pipes.segmented_results(seg, att, sol, omega, beta)
    sp = seg.model
    end_force = np.concatenate([r["top_force"][..., None, :], r["joint_force"]], axis=-2)
    loads = internal_loads(seg, omega, beta, r["segment_rao"], end_force, sol.states["cwp"], sp.segment_bottom[:-1])
    jf = r["joint_force"]
    scale = np.max(np.abs(jf[..., :2]))
    assert np.max(np.abs(loads["shear_force"] + jf[..., :2])) < 1e-6 * scale
    mscale = np.max(np.abs(jf[..., 3:5]))
    assert np.max(np.abs(loads["bending_moment"] + jf[..., 3:5])) < 1e-6 * mscale
    assert mscale > 0 and scale > 0
    # axially (the axial wave force and the heave inertia): tension = the joint's pull on the upper part
    ascale = np.max(np.abs(jf[..., 2]))
    assert ascale > 0 and np.max(np.abs(loads["axial_force"] - jf[..., 2])) < 1e-6 * ascale


def test_block_tridiagonal_solve_equals_dense():
    deck = pipe_deck(model=segmented_text(8), drag="true", kind="rigid")
    comps, sol, omega, beta, _ = solve(deck)
    system = assemble(comps, omega, beta, sol.states)
    assert system.bandwidth == 1
    xb, xd = solve_block_banded(system), solve_dense(system)
    # the penalty joints (1e4 x EA/l) make the system stiff: agreement to its conditioning
    np.testing.assert_allclose(xb, xd, rtol=1e-6, atol=1e-7 * np.abs(xd).max())


def test_free_joints_carry_no_moment_and_rigid_joints_make_one_rigid_pipe(monkeypatch):
    deck = pipe_deck(model=segmented_text(4, ei_over_l=False), kind="rigid")
    comps, sol, omega, beta, _ = solve(deck)
    att, seg = comps
    r = motion_pipes.segmented_results(seg, att, sol, omega, beta)
    assert np.max(np.abs(r["joint_force"][..., 3:5])) == 0.0
    assert np.max(np.abs(r["joint_rotation"][..., 1])) > 1e-4  # hinges do rotate
    # all six joint directions rigid: the segments rotate together (one rigid pipe)
    text = ('model = "segmented"\n[pipes.segmented]\nsegments = 4\n'
            'rigid = ["surge", "sway", "heave", "roll", "pitch", "yaw"]\nelements_per_segment = 2\n')
    # 'rigid' is a penalty spring (rigid_penalty: PENALTY x 4EI/l in pitch), so the segments'
    # pitch differences are its elastic give, which vanishes as 1/PENALTY: 9.56e-4 of the pitch
    # at PENALTY = 1e4 (a fixed bound of 1e-3 sat 4 % above it), half that at twice the penalty
    # (measured ratio 2.0000), so the rigid limit (P -> inf) is one rigid pipe.
    give = []
    for factor in (1.0, 2.0):
        monkeypatch.setattr(segmented, "PENALTY", factor * pipe_module.PENALTY)
        comps, sol, omega, beta, _ = solve(pipe_deck(model=text, kind="gimbal"))
        pitch = comps[1].segment_motion(sol.x)[..., 4]
        give.append(np.max(np.abs(pitch - pitch[..., :1])) / np.max(np.abs(pitch)))
    assert give[0] / give[1] == pytest.approx(2.0, rel=1e-2)
    assert give[0] < 1e-2


def test_segmented_deck_choices_and_errors():
    assert pipe_deck().pipes[0].model == "continuous"
    assert parse_deck((DECKS / "rotec_fig7.toml").read_text(), "rotec_fig7.toml", DECKS).pipes[0].model == "continuous"
    from otecdyn.errors import DeckError
    with pytest.raises(DeckError, match="segment_length, segments"):
        pipe_deck(model='model = "segmented"\n[pipes.segmented]\nelements_per_segment = 2\n')
    with pytest.raises(DeckError, match="whole segments"):
        pipe_deck(model='model = "segmented"\n[pipes.segmented]\nsegment_length = 70.0\n')
    with pytest.raises(DeckError, match="needs a"):
        pipe_deck(model='model = "segmented"\n')
    with pytest.raises(DeckError, match="rigid and given"):
        pipe_deck(model='model = "segmented"\n[pipes.segmented]\nsegments = 3\nrotational_stiffness = [1.0, 0, 0]\n'
                        'rigid = ["roll"]\n')


def test_fig9_deck_writes_segpip_outputs_and_hinges_lower_the_stress(tmp_path):
    """Paulling Fig. 9: hinges every 300 ft lower the RMS bending stress of the 30 ft pipe."""
    from test_pipe_stage import stand_in_barge  # the box-barge stand-in platform of the continuous pipe's tests
    text = (DECKS / "segpip_fig9.toml").read_text()
    results = {}
    head = text.replace('model = "segmented"', 'model = "continuous"\nelements = 60').split("[pipes.segmented]")[0]
    continuous = head + "[pipes.attachment]" + text.split("[pipes.attachment]")[1]
    for label, t in (("segmented", text), ("continuous", continuous)):
        deck = parse_deck(t, "segpip_fig9.toml", DECKS)
        omega, beta = deck.analysis.omega_grid(), deck.analysis.headings_rad()
        body = stand_in_barge(deck, omega, beta)
        comps = motion_pipes.components(deck, {})
        sea = motion_pipes.sea_from_deck(deck, omega, beta)
        sol = solve_linearized([body] + comps, omega, beta, sea, IterationSettings(50, 1e-3, 0.5))
        path = tmp_path / f"{label}.motion.h5"
        with write_disc(path, "motion", "0" * 64, {}) as w:
            motion_pipes.write(w, deck, comps, sol, omega, beta, sea, bodies=[body])
        with h5py.File(path) as h5:
            g = h5["/pipes/cwp"]
            results[label] = float(np.max(g["rms_stress"][:, 1]))
            if label == "segmented":
                n = g.attrs["n_segments"]
                assert n == 10
                assert g["segment_rao"].shape == (omega.size, 1, n, 6)
                assert g["joint_force"].shape == (omega.size, 1, n - 1, 6)
                assert g["joint_rotation"].shape == (omega.size, 1, n - 1, 3)
                assert g["rms_joint_rotation"].shape == (n - 1,)
                assert np.max(np.abs(g["joint_force"][..., 3:5])) == 0.0  # hinges
                assert np.all(g["rms_joint_rotation"][()] > 0)
                # gimballed hinged chain: the pipe-alone modes are the n-link pendulum's
                wp = pendulum_frequencies(comps[1].model)[0]
                periods = np.unique(np.round(g["natural_period"][()], 8))[::-1]
                assert periods == pytest.approx(2 * np.pi / wp[:periods.size], rel=1e-4)
                assert g["coupled_natural_period"].shape == (4,) and g["coupled_platform_mode"].shape == (4, 6)
    assert results["segmented"] < results["continuous"]


def test_flange_axial_drag_is_the_equivalent_linearization_of_the_incident_vertical_velocity():
    # every joint and the attachment rigid, a fixed top: the pipe does not move (to the penalty's
    # accuracy), so the flanges see the incident vertical velocity w; regular waves of height H:
    # C_L = (8 / 3 pi) |w| (1/2) rho C_D A_f (Paulling eq. 3)
    text = ('model = "segmented"\n[pipes.segmented]\nsegments = 3\nelements_per_segment = 2\n'
            'rigid = ["surge", "sway", "heave", "roll", "pitch", "yaw"]\nflange_area = 20.0\n'
            'flange_drag_coefficient = 1.5\n')
    deck = pipe_deck(model=text, drag="true", kind="rigid", h=6.0, nw=3)
    comps, sol, omega, beta, sea = solve(deck)
    seg = comps[1]
    f = seg.model.fluid
    tops = np.concatenate([[0], f.joint_links + 1])
    from otecdyn.waves.kinematics import velocity
    w = velocity(omega, beta, f.x, f.y, f.z[tops], np.inf, G)[..., 2]
    expected = 8 / (3 * np.pi) * 3.0 * np.abs(w) * 0.5 * RHO_W * 1.5 * 20.0
    axial = sol.states["cwp"][..., 2, 2]  # the 3x3 state per node of the 2-D lateral drag: its axial entry
    got = np.broadcast_to(axial, expected.shape[:2] + axial.shape[2:])[..., tops]
    assert got == pytest.approx(expected, rel=2e-3, abs=1e-3 * expected.max())  # the penalty joints move a little
    others = np.delete(axial, tops, axis=-1)
    assert np.all(others == 0.0)


def test_stiffening_joints_converge_to_the_rigid_pendulum_pipe_closed_form():
    # joint bending stiffness alpha EI/l, alpha -> infinity, under a gimbal: one rigid pipe swinging
    # about its top, phi = x / s (s below the pivot): (K - w^2 J) phi = int q(s) s ds with
    # J = int m s^2 ds + rho_wall I L + (m_c + m_a) L^2, K = int w_sub s ds + W_c L = w L^2/2 + W_c L,
    # q = rho (1 + C_a) (pi D_o^2 / 4) a_x(s) (Paulling eq. 6-7), integrated here by Gauss-Legendre
    from otecdyn.waves.kinematics import acceleration

    d_o, d_i, rho_p, length, z_top = 10.0, 9.4, 2400.0, 600.0, -10.0
    a_o, a_i, a_w = np.pi / 4 * d_o**2, np.pi / 4 * d_i**2, np.pi / 4 * (d_o**2 - d_i**2)
    m = rho_p * a_w + RHO_W * a_i + RHO_W * a_o
    w_sub = (rho_p - RHO_W) * G * a_w
    i_wall = np.pi / 64 * (d_o**4 - d_i**4)
    j = m * length**3 / 3 + rho_p * i_wall * length + 2.0e5 * length**2
    k = w_sub * length**2 / 2 + 1.0e6 * length
    xi, wi = np.polynomial.legendre.leggauss(200)
    s = 0.5 * length * (xi + 1)
    errors = []
    for alpha in (1e4, 1e5, 1e6):
        kr = alpha * 3.0e10 * i_wall / (length / 4)
        text = ('model = "segmented"\n[pipes.segmented]\nsegments = 4\nelements_per_segment = 15\n'
                f'rotational_stiffness = [{kr}, {kr}, 0.0]\n')
        comps, sol, omega, beta, _ = solve(pipe_deck(model=text, kind="gimbal", nw=6))
        theta = comps[1].segment_motion(sol.x)[:, 0, :, 4]
        acc = acceleration(omega, beta, 0.0, 0.0, z_top - s, np.inf, G)[:, 0, :, 0]
        moment = (RHO_W * 2 * a_o * acc * s) @ (0.5 * length * wi)
        phi = moment / (k - omega**2 * j)
        # pitch theta_y moves a point s below the pivot by x = -s theta_y; every segment alike
        errors.append(np.max(np.abs(-theta - phi[:, None]) / np.abs(phi[:, None])))
    assert errors[0] > 8 * errors[1] and errors[1] > 8 * errors[2]   # error ~ 1 / alpha
    assert errors[2] < 1e-3
