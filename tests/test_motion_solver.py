"""The assembler and the batched solvers against a plain per-frequency dense solve.

Reference: numpy.linalg.solve of the full matrix built independently in the test, one frequency
and one heading at a time (the textbook approach the block solver must reproduce).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from otecdyn.errors import ComputationError, ConvergenceError
from otecdyn.motion import (Blocks, DofGroup, IrregularSea, IterationSettings, RegularSea, assemble,
                            solve_block_banded, solve_dense, solve_linearized, solve_system)

NW, NB = 7, 3


@dataclass(frozen=True, eq=False)
class Node:
    name: str
    Z: np.ndarray  # [nw, n, n] or [nw, nb, n, n]
    F: np.ndarray  # [nw, nb, n]

    @property
    def owns(self):
        return (DofGroup(self.name, tuple(f"d{i}" for i in range(self.F.shape[-1]))),)

    def blocks(self, omega, wave_direction, state=None):
        return Blocks((self.name,), impedance=self.Z, force=self.F)


@dataclass(frozen=True, eq=False)
class Coupler:
    name: str
    a: str
    b: str
    Z: np.ndarray  # [nw, na+nb, na+nb]
    owns: tuple = ()

    def blocks(self, omega, wave_direction, state=None):
        return Blocks((self.a, self.b), impedance=self.Z)


def random_chain(rng, sizes, links, heading_dependent=False):
    comps = []
    n = sum(sizes)
    offs = np.concatenate([[0], np.cumsum(sizes)])
    full = np.zeros((NW, NB, n, n), complex)
    for k, s in enumerate(sizes):
        shape = (NW, NB, s, s) if heading_dependent else (NW, s, s)
        Z = rng.normal(size=shape) + 1j * rng.normal(size=shape) + 8 * np.eye(s)
        F = rng.normal(size=(NW, NB, s)) + 1j * rng.normal(size=(NW, NB, s))
        comps.append(Node(f"n{k}", Z, F))
        full[:, :, offs[k]:offs[k + 1], offs[k]:offs[k + 1]] += Z if heading_dependent else Z[:, None]
    for (i, j) in links:
        m = sizes[i] + sizes[j]
        Z = 0.5 * (rng.normal(size=(NW, m, m)) + 1j * rng.normal(size=(NW, m, m)))
        comps.append(Coupler(f"c{i}{j}", f"n{i}", f"n{j}", Z))
        idx = np.r_[offs[i]:offs[i + 1], offs[j]:offs[j + 1]]
        full[:, :, idx[:, None], idx[None, :]] += Z[:, None]
    rhs = np.concatenate([c.F for c in comps if isinstance(c, Node)], axis=-1)
    return comps, full, rhs


def reference(full, rhs):
    x = np.empty(rhs.shape, complex)
    for w in range(NW):
        for b in range(NB):
            x[w, b] = np.linalg.solve(full[w, b], rhs[w, b])
    return x


@pytest.mark.parametrize("heading_dependent", [False, True])
def test_block_tridiagonal_chain_equals_dense_reference(heading_dependent):
    rng = np.random.default_rng(1)
    sizes = [6, 6, 9, 6, 6, 3]
    comps, full, rhs = random_chain(rng, sizes, [(k, k + 1) for k in range(5)], heading_dependent)
    system = assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))
    assert system.bandwidth == 1
    ref = reference(full, rhs)
    np.testing.assert_allclose(solve_block_banded(system), ref, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(solve_dense(system), ref, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("heading_dependent", [False, True])
def test_chain_of_equal_blocks_equals_dense_reference(heading_dependent):
    """Equal blocks in a chain (platform + pipe nodes): block Thomas (ROTEC eq. 30) and the default."""
    rng = np.random.default_rng(4)
    comps, full, rhs = random_chain(rng, [6] * 9, [(k, k + 1) for k in range(8)], heading_dependent)
    system = assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))
    ref = reference(full, rhs)
    np.testing.assert_allclose(solve_block_banded(system), ref, rtol=1e-10, atol=1e-12)
    x = solve_system(system)
    np.testing.assert_allclose(np.concatenate([x[f"n{k}"] for k in range(9)], axis=-1), ref, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("chunk", [16, 3])
@pytest.mark.parametrize("heading_dependent", [False, True])
def test_lapack_banded_solve_equals_dense_reference(heading_dependent, chunk, monkeypatch):
    """Random chain: renumbered band, zgbsv on chunks of frequencies (and headings) stacked
    along one diagonal; chunk 3 of 7 frequencies (x 3 headings) leaves a short last chunk."""
    from otecdyn.motion import solve as solve_module
    from otecdyn.motion.solve import band_layout, solve_banded

    monkeypatch.setattr(solve_module, "BANDED_CHUNK", chunk)

    rng = np.random.default_rng(8)
    comps, full, rhs = random_chain(rng, [6] * 12, [(k, k + 1) for k in range(11)], heading_dependent)
    system = assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))
    layout = band_layout(system)
    assert layout.kl == layout.ku == 11  # dense 6x6 blocks in a chain: the node-order band
    np.testing.assert_allclose(solve_banded(system, layout), reference(full, rhs), rtol=1e-10, atol=1e-12)
    x = solve_system(system, "banded")
    np.testing.assert_allclose(np.concatenate([x[f"n{k}"] for k in range(12)], axis=-1), reference(full, rhs),
                               rtol=1e-10, atol=1e-12)


def test_renumbering_separates_uncoupled_dof_sets():
    """Two interleaved chains (even and odd DOFs never coupled, blocks of 4): in node order the
    half-bandwidth is 6; each set alone is a chain of 2-DOF blocks, half-bandwidth 3 at most,
    and reverse Cuthill-McKee must find that (exact answer kept)."""
    from otecdyn.motion.solve import band_layout, solve_banded

    rng = np.random.default_rng(9)
    comps, full, rhs = random_chain(rng, [4] * 10, [(k, k + 1) for k in range(9)])
    mask = (np.add.outer(np.arange(4), np.arange(4)) % 2 == 0)
    for c in comps:  # keep only couplings between DOFs of equal parity, in every block
        m = np.tile(mask, (c.Z.shape[-1] // 4,) * 2)
        object.__setattr__(c, "Z", c.Z * m)
    full = full * np.tile(mask, (10, 10))
    system = assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))
    layout = band_layout(system)
    assert max(layout.kl, layout.ku) <= 3 < 7
    np.testing.assert_allclose(solve_banded(system, layout), reference(full, rhs), rtol=1e-10, atol=1e-12)


def test_banded_solve_reports_a_singular_frequency():
    from otecdyn.motion.solve import solve_banded

    rng = np.random.default_rng(10)
    comps, full, rhs = random_chain(rng, [6] * 5, [(k, k + 1) for k in range(4)])
    system = assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))
    for key in list(system.Z):  # zero the whole last block row and column at the third frequency
        if 4 in key:
            blk = system.Z[key].copy()
            blk[2] = 0.0
            system.Z[key] = blk
    with pytest.raises(ComputationError, match="singular at omega = 0.4"):
        solve_banded(system)


def test_block_banded_bandwidth_two():
    rng = np.random.default_rng(2)
    sizes = [6] * 7
    links = [(k, k + 1) for k in range(6)] + [(k, k + 2) for k in range(5)]
    comps, full, rhs = random_chain(rng, sizes, links)
    system = assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))
    assert system.bandwidth == 2
    np.testing.assert_allclose(solve_block_banded(system), reference(full, rhs), rtol=1e-10, atol=1e-12)


def test_solution_split_per_group():
    rng = np.random.default_rng(3)
    comps, full, rhs = random_chain(rng, [6, 6, 6], [(0, 1), (1, 2)])
    x = solve_system(assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB)))
    ref = reference(full, rhs)
    np.testing.assert_allclose(x["n1"], ref[..., 6:12], rtol=1e-10)


def test_unrestrained_group_is_reported():
    comps = [Node("n0", np.eye(2)[None].repeat(NW, 0), np.ones((NW, NB, 2))),
             Node("n1", np.zeros((NW, 2, 2)), np.ones((NW, NB, 2)))]
    with pytest.raises(ComputationError, match="n1"):
        solve_system(assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB)))


def test_unknown_group_is_reported():
    comps = [Node("n0", np.eye(2)[None].repeat(NW, 0), np.ones((NW, NB, 2))),
             Coupler("c", "n0", "nX", np.zeros((NW, 4, 4)))]
    with pytest.raises(ComputationError, match="nX"):
        assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))


@dataclass(frozen=True, eq=False)
class CubicSpringSDOF:
    """x'' m + k(A) x = f with k(A) = k1 + k3 A^2: fixed point A = f / |k(A) - m w^2| (test-only)."""

    name: str = "s"
    k1: float = 1.0
    k3: float = 0.5
    owns: tuple = (DofGroup("x", ("x",)),)

    def blocks(self, omega, wave_direction, state):
        nw, nb = len(omega), len(wave_direction)
        K = np.broadcast_to(state, (nw, nb))[..., None, None]
        return Blocks(("x",), mass=np.ones((1, 1)), stiffness=K, force=np.ones((nw, nb, 1)))

    def initial_state(self, omega, wave_direction, sea):
        return np.full((len(omega), len(wave_direction)), self.k1)

    def update_state(self, response, state):
        a = response.sea.level(response.x["x"])[..., 0]
        return self.k1 + self.k3 * a ** 2


def test_linearization_loop_reaches_the_fixed_point_per_frequency_and_amplitude():
    omega = np.array([0.3, 0.5, 2.0])
    amp = np.array([[0.5], [1.0], [0.2]])
    sol = solve_linearized([CubicSpringSDOF()], omega, np.zeros(1), RegularSea(amp),
                           IterationSettings(max_iterations=200, tolerance=1e-10, relaxation=0.5))
    A = np.abs(sol.x["x"][..., 0]) * amp
    k = sol.states["s"]
    np.testing.assert_allclose(k, 1.0 + 0.5 * A ** 2, rtol=1e-9)
    np.testing.assert_allclose(np.abs(sol.x["x"][..., 0]), 1 / np.abs(k - omega[:, None] ** 2), rtol=1e-9)
    assert 1 < sol.iterations < 200
    assert sol.history[-1] < 1e-10


def test_linearization_with_rms_uses_one_coefficient_for_the_sea_state():
    omega = np.linspace(0.2, 0.6, 5)
    weights = np.full((5, 1), 0.1)
    sol = solve_linearized([CubicSpringSDOF()], omega, np.zeros(1), IrregularSea(weights),
                           IterationSettings(max_iterations=200, tolerance=1e-10))
    sigma = np.sqrt(np.sum(np.abs(sol.x["x"][..., 0]) ** 2 * weights))
    np.testing.assert_allclose(sol.states["s"], 1.0 + 0.5 * sigma ** 2, rtol=1e-9)


def test_linearization_failure_raises_convergence_error():
    with pytest.raises(ConvergenceError, match="did not converge in 2 iterations"):
        solve_linearized([CubicSpringSDOF()], np.array([0.5]), np.zeros(1), RegularSea(np.array(1.0)),
                         IterationSettings(max_iterations=2, tolerance=1e-12))


def test_badly_ordered_chain_is_renumbered_and_solved_banded():
    # A chain listed in scrambled order has a large block bandwidth; reverse Cuthill-McKee
    # recovers bandwidth 1, and the answer is the dense reference.
    from otecdyn.motion.solve import choose_method, reorder

    rng = np.random.default_rng(4)
    sizes = [6] * 9
    order = [0, 8, 1, 7, 2, 6, 3, 5, 4]  # chain links between consecutive entries of `order`
    links = [(order[k], order[k + 1]) for k in range(8)]
    comps, full, rhs = random_chain(rng, sizes, links)
    system = assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))
    assert choose_method(system) == "dense"
    assert reorder(system).bandwidth == 1
    x = solve_system(system)
    ref = reference(full, rhs)
    np.testing.assert_allclose(np.concatenate([x[f"n{k}"] for k in range(9)], axis=-1), ref, rtol=1e-10, atol=1e-12)


def test_singular_pivot_block_falls_back_to_the_dense_lu():
    # block 0 alone is singular (rank 1) but the coupled system is regular: the block LU cannot
    # pivot across blocks, so solve_system must detect it and use the dense LU.
    from otecdyn.motion.solve import residual

    rng = np.random.default_rng(6)
    comps, full, rhs = random_chain(rng, [6, 6, 6, 6], [(0, 1), (1, 2), (2, 3)])
    system = assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))
    system.Z[(0, 0)] = np.ones((NW, 1, 6, 6), complex)  # the whole pivot block, couplings included
    full[:, :, :6, :6] = 1.0
    try:
        raw_bad = residual(system, solve_block_banded(system)) > 1e-8
    except ComputationError:
        raw_bad = True
    assert raw_bad
    x = solve_system(system)
    ref = reference(full, rhs)
    np.testing.assert_allclose(np.concatenate([x[f"n{k}"] for k in range(4)], axis=-1), ref, rtol=1e-8, atol=1e-10)


@dataclass(frozen=True, eq=False)
class NearlySingularPivot:
    """Turns group n0's diagonal block into ones + 1e-11 I (rank one plus round-off) and keeps
    it there: an 'amplitude-dependent' component whose state never changes (test-only)."""

    name: str
    Z00: np.ndarray  # the (n0, n0) block of the other components [nw, 6, 6]
    owns: tuple = ()

    def blocks(self, omega, wave_direction, state=None):
        return Blocks(("n0",), impedance=np.ones_like(self.Z00) + 1e-11 * np.eye(6) - self.Z00)

    def initial_state(self, omega, wave_direction, sea):
        return np.zeros((len(omega), len(wave_direction)))

    def update_state(self, response, state):
        return state


def test_linearization_redoes_the_loop_densely_when_the_converged_block_lu_fails():
    # The loop solves without the residual check and checks once on the converged solution; a
    # nearly singular pivot block (the coupled system is regular) must be caught there and the
    # loop redone with the dense LU, giving the dense reference.
    rng = np.random.default_rng(7)
    comps, full, rhs = random_chain(rng, [6, 6, 6, 6], [(0, 1), (1, 2), (2, 3)])
    z00 = comps[0].Z + next(c for c in comps if c.name == "c01").Z[:, :6, :6]  # the whole pivot block
    comps.append(NearlySingularPivot("pivot", z00))
    full[:, :, :6, :6] += (np.ones((6, 6)) + 1e-11 * np.eye(6) - z00)[:, None]
    from otecdyn.motion.solve import solution_ok

    omega, beta = np.linspace(0.1, 1, NW), np.zeros(NB)
    system = assemble(comps, omega, beta, {"pivot": np.zeros((NW, NB))})
    x_block = solve_system(system, "block", check=False)
    assert not solution_ok(system, x_block, "block"), "the block LU alone must fail here"
    sol = solve_linearized(comps, omega, beta, RegularSea(np.ones((NW, NB))), method="block")
    x = np.concatenate([sol.x[f"n{k}"] for k in range(4)], axis=-1)
    np.testing.assert_allclose(x, reference(full, rhs), rtol=1e-8, atol=1e-10)


def test_cached_band_layout_is_rebuilt_when_the_pattern_grows():
    """A linearization loop reuses the band layout of its structure; an entry that becomes
    non-zero outside the cached pattern must force a new layout (the answer stays exact)."""
    from otecdyn.motion.solve import cached_band_layout

    rng = np.random.default_rng(11)
    comps, full, rhs = random_chain(rng, [4] * 10, [(k, k + 1) for k in range(9)])
    mask = (np.add.outer(np.arange(4), np.arange(4)) % 2 == 0)
    for c in comps:
        object.__setattr__(c, "Z", c.Z * np.tile(mask, (c.Z.shape[-1] // 4,) * 2))
    system = assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))
    first = cached_band_layout(system)
    assert cached_band_layout(system) is first
    blk = system.Z[(3, 3)].copy()
    blk[:, :, 0, 1] = 0.5  # couples the two DOF sets
    system.Z[(3, 3)] = blk
    from otecdyn.motion.solve import solve_banded

    solve_banded(system, first)  # notices the new coupling and replaces the cached layout
    second = cached_band_layout(system)
    assert second is not first and second.kl > first.kl
    full_now = full * np.tile(mask, (10, 10))
    full_now[:, :, 12, 13] += 0.5
    x = solve_system(system)
    np.testing.assert_allclose(np.concatenate([x[f"n{k}"] for k in range(10)], axis=-1), reference(full_now, rhs),
                               rtol=1e-10, atol=1e-12)


def test_round_off_couplings_do_not_merge_uncoupled_dof_sets():
    """Couplings of 1e-22 of the diagonal between two otherwise separate DOF sets (a strip-theory
    hull's sway-heave terms) stay out of the band (ROUND_OFF), and the answer is still the dense
    one with them in."""
    from otecdyn.motion.solve import band_layout, solve_banded

    rng = np.random.default_rng(12)
    comps, _, _ = random_chain(rng, [4] * 10, [(k, k + 1) for k in range(9)])
    mask = (np.add.outer(np.arange(4), np.arange(4)) % 2 == 0)
    for c in comps:
        m = np.tile(mask, (c.Z.shape[-1] // 4,) * 2)
        object.__setattr__(c, "Z", c.Z * m + 1e-22 * (~m) * np.abs(c.Z).max())
    system = assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))
    full, rhs = system.dense()  # the reference keeps the tiny couplings
    layout = band_layout(system)
    assert max(layout.kl, layout.ku) <= 3
    np.testing.assert_allclose(solve_banded(system, layout), reference(np.broadcast_to(full, (NW, NB) + full.shape[2:]),
                                                                       rhs), rtol=1e-10, atol=1e-12)


def test_cached_layout_is_not_reused_with_the_bounds_of_a_larger_system(monkeypatch):
    """Two systems of one structure: the first (diagonals ~1e10) makes the cached layout and its
    round-off bounds; in the second (diagonals ~1) couplings of 1e-6 are real and must be kept."""
    from otecdyn.motion import solve as solve_module
    from otecdyn.motion.solve import cached_band_layout

    monkeypatch.setattr(solve_module, "_LAYOUTS", {})
    mask = (np.add.outer(np.arange(4), np.arange(4)) % 2 == 0)

    def system(scale, coupling):
        comps, _, _ = random_chain(np.random.default_rng(13), [4] * 10, [(k, k + 1) for k in range(9)])
        for c in comps:
            m = np.tile(mask, (c.Z.shape[-1] // 4,) * 2)
            object.__setattr__(c, "Z", scale * (c.Z * m + coupling * (~m)))
        return assemble(comps, np.linspace(0.1, 1, NW), np.zeros(NB))

    big = system(1e10, 0.0)
    first = cached_band_layout(big)
    small = system(1.0, 1e-6)
    full, rhs = small.dense()
    x = solve_system(small)
    np.testing.assert_allclose(np.concatenate([x[f"n{k}"] for k in range(10)], axis=-1),
                               reference(np.broadcast_to(full, (NW, NB) + full.shape[2:]), rhs), rtol=1e-10, atol=1e-14)
    assert first.diagonal[0].min() > 1e9 and cached_band_layout(small) is not first


@pytest.mark.parametrize("damping", [0.0, 1e-12])
def test_coupling_that_matters_only_at_a_resonance_is_kept(damping, monkeypatch):
    """A chain of undamped (or barely damped) one-DOF nodes z = 1 - w^2 with couplings 5e-13:
    tiny against the diagonal at most frequencies, but the whole story at w = 1 where the
    diagonal vanishes. The round-off rule is per frequency, so the banded solve must agree with
    the dense one there (found by an independent review of the banded solver)."""
    from otecdyn.motion import solve as solve_module

    monkeypatch.setattr(solve_module, "_LAYOUTS", {})
    omega = np.array([0.5, 1.0, 3.0, 10.0])
    n = 30
    comps = [Node(f"n{k}", (1 - omega**2 + 1j * damping * omega)[:, None, None].astype(complex),
                  np.ones((omega.size, 1, 1), complex)) for k in range(n)]
    link = np.zeros((omega.size, 2, 2), complex)
    link[:, 0, 1] = link[:, 1, 0] = 5e-13
    comps += [Coupler(f"c{k}", f"n{k}", f"n{k + 1}", link) for k in range(n - 1)]
    system = assemble(comps, omega, np.zeros(1))
    x = solve_system(system)
    full, rhs = system.dense()
    ref = np.stack([np.linalg.solve(full[w, 0], rhs[w, 0]) for w in range(omega.size)])[:, None]
    got = np.concatenate([x[f"n{k}"] for k in range(n)], axis=-1)
    np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())
