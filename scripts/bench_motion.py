"""Benchmark of the motion solver: a chain of 10 pin-jointed barges, 200 frequencies, 8 headings.

Times (best of 5) of
  * assembly (all frequencies and headings at once),
  * the banded LU (the default: RCM-renumbered scalar band, LAPACK zgbsv on 16 frequencies a call,
    partial pivoting; the pin multipliers have zero diagonals),
  * the batched block-tridiagonal LU (exact pin constraints by Lagrange multipliers, merged into the
    later body's block: 10 blocks of 6-9 DOFs),
  * the batched dense LU of the same assembled matrix (numpy.linalg.solve over the frequency axis),
  * a plain loop over frequencies with one dense numpy.linalg.solve each (all headings as columns),
and checks that all give the same answer. Run: /work/venv/bin/python scripts/bench_motion.py
"""

from __future__ import annotations

import time

import numpy as np

from otecdyn.motion import Constraint, End, RigidBody, assemble, solve_block_banded, solve_dense
from otecdyn.motion.solve import band_layout, solve_banded
from otecdyn.structure.members import PIN
from otecdyn.structure.transforms import transform

RHO, G = 1025.0, 9.80665


def barge(name, omega, beta, xc, L=20.0, B=8.0, T=2.0):
    m = RHO * L * B * T
    M = np.diag([m, m, m, m * (B ** 2 + T ** 2) / 12, m * (L ** 2 + T ** 2) / 12, m * (L ** 2 + B ** 2) / 12])
    C = np.zeros((6, 6))
    C[2, 2] = RHO * G * L * B
    C[3, 3] = RHO * G * L * B ** 3 / 12 - m * G * T / 4
    C[4, 4] = RHO * G * B * L ** 3 / 12
    A = np.broadcast_to(0.3 * M, (omega.size, 6, 6)).copy()
    Bd = 0.05 * A * omega[:, None, None]
    k = omega ** 2 / G
    kc = k[:, None] * np.cos(beta)
    F = np.zeros((omega.size, beta.size, 6), complex)
    F[..., 2] = RHO * G * L * B * np.exp(-k * T)[:, None] * np.sinc(kc * L / 2 / np.pi) * np.exp(-1j * kc * xc)
    F[..., 1] = 0.3 * F[..., 2] * np.sin(beta)
    return RigidBody(name, M, A, Bd, C, F)


def chain(n, omega, beta, L=20.0, gap=1.0):
    comps = [barge(f"b{i}", omega, beta, i * (L + gap)) for i in range(n)]
    for i in range(n - 1):
        half = (L + gap) / 2
        comps.append(Constraint(f"j{i}", End(f"b{i}", transform([half, 0, 0])),
                                End(f"b{i + 1}", transform([-half, 0, 0])), PIN, scale=1e6))
    return comps


def best(fn, repeat=5):
    times = []
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def run(nbody: int, repeat: int) -> None:
    omega = np.linspace(0.2, 2.0, 200)
    beta = np.deg2rad(np.arange(8) * 45.0)
    comps = chain(nbody, omega, beta)
    t_asm, system = best(lambda: assemble(comps, omega, beta), repeat)
    t_band, x_band = best(lambda: solve_block_banded(system), repeat)
    layout = band_layout(system)
    t_lapack, x_lapack = best(lambda: solve_banded(system, layout), repeat)
    t_dense, x_dense = best(lambda: solve_dense(system), repeat)
    Z, F = system.dense()

    def loop():
        x = np.empty(F.shape, complex)
        for w in range(omega.size):
            x[w] = np.linalg.solve(Z[w, 0], F[w].T).T
        return x

    t_loop, x_loop = best(loop, repeat)
    err = max(np.abs(x_band - x_loop).max(), np.abs(x_dense - x_loop).max(),
              np.abs(x_lapack - x_loop).max()) / np.abs(x_loop).max()
    n = Z.shape[-1]
    print(f"chain of {nbody} pin-jointed bodies: {n} unknowns ({6 * nbody} DOFs + {3 * (nbody - 1)} multipliers), "
          f"{omega.size} frequencies x {beta.size} headings, block bandwidth {system.bandwidth}")
    print(f"  assembly                         {t_asm * 1e3:8.2f} ms")
    print(f"  banded LU (zgbsv, kl={layout.kl}, ku={layout.ku})   {t_lapack * 1e3:8.2f} ms")
    print(f"  batched block-tridiagonal LU     {t_band * 1e3:8.2f} ms")
    print(f"  batched dense LU                 {t_dense * 1e3:8.2f} ms")
    print(f"  per-frequency dense numpy loop   {t_loop * 1e3:8.2f} ms")
    print(f"  ratio loop / block LU            {t_loop / t_band:8.2f}")
    print(f"  ratio batched dense / block LU   {t_dense / t_band:8.2f}")
    print(f"  ratio block LU / banded LU       {t_band / t_lapack:8.2f}")
    print(f"  max relative difference          {err:8.1e}")


def main() -> None:
    run(10, 5)  # the case of the issue
    run(30, 2)  # the block LU grows linearly with the chain, the dense solve cubically


if __name__ == "__main__":
    main()
