"""Batched solvers for the assembled block system (no inverse, no loop over DOFs or frequencies).

* :func:`solve_block_banded`: block Gaussian elimination (block LU without pivoting between
  blocks, LAPACK partial pivoting inside each diagonal block) for a block-banded system of
  bandwidth p; p = 1 is the block-tridiagonal (Thomas) algorithm of ROTEC eq. 30. The loop runs
  over block rows; every operation is batched over frequency (and heading) with numpy.
  Cost ~ n_blocks p^2 b^3 per frequency instead of (n_blocks b)^3.
* :func:`solve_dense`: the whole matrix, batched LU (`numpy.linalg.solve`) over frequency.

The right-hand sides of all headings are solved together with one factorization when Z does
not depend on heading.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from otecdyn.errors import ComputationError
from otecdyn.motion.assemble import System


def _rhs(system: System, F: np.ndarray) -> tuple[np.ndarray, bool]:
    """Right-hand side as [nw, nz, N, ncol]: headings as columns if Z is heading independent."""
    nz = next(iter(system.Z.values())).shape[1]
    if nz == 1:
        return np.swapaxes(F, 1, 2)[:, None], True
    return F[..., None], False


def _unrhs(x: np.ndarray, columns: bool) -> np.ndarray:
    return np.swapaxes(x[:, 0], 1, 2) if columns else x[..., 0]


def solve_dense(system: System) -> np.ndarray:
    """x [nw, nbeta, N] by a batched dense LU of the whole matrix."""
    Z, F = system.dense()
    R, columns = _rhs(system, F)
    try:
        x = np.linalg.solve(Z, R)
    except np.linalg.LinAlgError as exc:
        raise ComputationError(f"the system of motion is singular at some frequency ({exc}); "
                               "is a body free in a direction with no stiffness at w -> 0?") from exc
    return _unrhs(x, columns)


def _uniform_tridiagonal(system: System) -> bool:
    """True for a block-tridiagonal system of equal blocks (platform + pipe nodes, a chain of bodies)."""
    sizes = system.block_sizes
    return system.bandwidth == 1 and len(sizes) >= 2 and all(s == sizes[0] for s in sizes)


def solve_block_tridiagonal(system: System) -> np.ndarray:
    """x [nw, nbeta, N] by the block Thomas algorithm (ROTEC eq. 30) on stacked equal blocks.

    With D_k, L_k = Z_k,k-1, U_k = Z_k,k+1 and G_k = [V_k | y_k] = S_k^-1 [U_k | r_k - L_k y_k-1],
    S_k = D_k - L_k V_k-1, and back substitution x_k = y_k - V_k x_k+1. The blocks are stacked
    into [n_blocks, nw, nz, b, b] arrays once, so each block row costs one product L_k G_k-1 and
    one batched LAPACK solve (no per-row concatenation). Same arithmetic as
    :func:`solve_block_banded` with p = 1.
    """
    nblk = len(system.F)
    b = system.block_sizes[0]
    Z = system.Z
    nw, nz = Z[(0, 0)].shape[:2]
    nbeta = system.F[0].shape[1]
    columns = nz == 1  # headings as right-hand-side columns of one factorization
    ncol = nbeta if columns else 1
    zero = np.zeros((nw, nz, b, b), complex)
    # G[k] starts as [U_k | r_k] and is overwritten by S_k^-1 (...) row by row
    G = np.empty((nblk, nw, nz, b, b + ncol), complex)
    for k in range(nblk):
        G[k, ..., :b] = Z.get((k, k + 1), zero)
        G[k, ..., b:] = np.swapaxes(system.F[k], 1, 2)[:, None] if columns else system.F[k][..., None]
    for k in range(nblk):
        S = Z[(k, k)]
        if k:
            LG = Z[(k, k - 1)] @ G[k - 1] if (k, k - 1) in Z else None
            if LG is not None:
                S = S - LG[..., :b]
                G[k, ..., b:] -= LG[..., b:]
        try:
            G[k] = np.linalg.solve(S, G[k])
        except np.linalg.LinAlgError as exc:
            raise ComputationError(f"singular pivot block {system.block_groups[k]} in the block LU ({exc})") from exc
    out = np.empty((nw, nbeta, nblk, b), complex)
    xk = G[-1, ..., b:]
    for k in range(nblk - 1, -1, -1):
        if k < nblk - 1:
            xk = G[k, ..., b:] - G[k, ..., :b] @ xk
        out[:, :, k] = np.swapaxes(xk[:, 0], 1, 2) if columns else xk[..., 0]
    out = out.reshape(nw, nbeta, nblk * b)
    if not np.all(np.isfinite(out)):
        raise ComputationError("the block LU produced non-finite values (a singular or badly scaled system)")
    return out


def solve_block_banded(system: System) -> np.ndarray:
    """x [nw, nbeta, N] by batched block LU of a block-banded system (bandwidth = system.bandwidth).

    Block row k: solve D_k [U_k,k+1 .. U_k,k+p | y_k] = [A_k,k+1 .. A_k,k+p | r_k] (one
    factorization of the diagonal block), then update the rows below within the band:
    A_ij -= A_ik U_kj, r_i -= A_ik y_k. Back substitution: x_k = y_k - sum_j U_kj x_j.
    """
    nblk = len(system.F)
    p = system.bandwidth
    A = {k: v for k, v in system.Z.items()}
    F = np.concatenate(system.F, axis=-1)
    R, columns = _rhs(system, F)
    sizes = system.block_sizes
    offs = np.concatenate([[0], np.cumsum(sizes)])
    r = [R[..., offs[k]:offs[k + 1], :] for k in range(nblk)]
    U: list[dict[int, np.ndarray]] = []
    y: list[np.ndarray] = []
    for k in range(nblk):
        right = [j for j in range(k + 1, min(nblk, k + p + 1)) if (k, j) in A]
        stack = np.concatenate([np.broadcast_to(A[(k, j)], A[(k, k)].shape[:2] + A[(k, j)].shape[2:])
                                for j in right] + [np.broadcast_to(r[k], A[(k, k)].shape[:2] + r[k].shape[2:])],
                               axis=-1)
        try:
            sol = np.linalg.solve(A[(k, k)], stack)
        except np.linalg.LinAlgError as exc:
            raise ComputationError(f"singular pivot block {system.block_groups[k]} in the block LU ({exc})") from exc
        cols = np.cumsum([0] + [sizes[j] for j in right])
        Uk = {j: sol[..., cols[n]:cols[n + 1]] for n, j in enumerate(right)}
        yk = sol[..., cols[-1]:]
        U.append(Uk)
        y.append(yk)
        for i in range(k + 1, min(nblk, k + p + 1)):
            L = A.get((i, k))
            if L is None:
                continue
            for j, Ukj in Uk.items():
                upd = L @ Ukj
                A[(i, j)] = A[(i, j)] - upd if (i, j) in A else -upd
            r[i] = r[i] - L @ yk
    x: list[np.ndarray] = [None] * nblk  # type: ignore[list-item]
    for k in range(nblk - 1, -1, -1):
        xk = y[k]
        for j, Ukj in U[k].items():
            xk = xk - Ukj @ x[j]
        x[k] = xk
    out = np.concatenate(x, axis=-2)
    if not np.all(np.isfinite(out)):
        raise ComputationError("the block LU produced non-finite values (a singular or badly scaled system)")
    return _unrhs(out, columns)


Method = Literal["auto", "banded", "dense"]


def choose_method(system: System) -> str:
    """'banded' when the block bandwidth is small compared with the number of blocks."""
    nblk = len(system.F)
    return "banded" if nblk >= 3 and 2 * system.bandwidth + 1 < nblk else "dense"


def residual(system: System, x: np.ndarray) -> float:
    """max |Z x - F| / (|Z| |x| + |F|) over frequencies, headings and blocks (block products only)."""
    offs = np.concatenate([[0], np.cumsum(system.block_sizes)])
    xs = [x[..., offs[k]:offs[k + 1]] for k in range(len(system.F))]
    r = [-f.astype(complex) for f in system.F]
    zmax = 0.0
    for (i, j), blk in system.Z.items():
        r[i] = r[i] + _apply(blk, xs[j])
        zmax = max(zmax, float(np.abs(blk).max()))
    num = max(float(np.abs(ri).max()) for ri in r)
    den = zmax * float(np.abs(x).max()) + max(float(np.abs(f).max()) for f in system.F)
    return num / den if den > 0 else 0.0


def _apply(blk: np.ndarray, xj: np.ndarray) -> np.ndarray:
    """blk [nw, nz, a, b] times xj [nw, nbeta, b] -> [nw, nbeta, a] (nz = 1 or nbeta)."""
    if blk.shape[1] == 1:  # heading-independent block: one matrix product for all headings
        return np.matmul(xj, np.swapaxes(blk[:, 0], 1, 2))
    return np.matmul(blk, xj[..., None])[..., 0]


def reorder(system: System) -> System:
    """The same system with its blocks renumbered by reverse Cuthill-McKee (smaller bandwidth)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    n = len(system.F)
    rows, cols = zip(*system.Z) if system.Z else ((), ())
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n)).tocsr()
    perm = np.asarray(reverse_cuthill_mckee(graph, symmetric_mode=False))
    new_of = np.empty(n, int)
    new_of[perm] = np.arange(n)
    Z = {(int(new_of[i]), int(new_of[j])): v for (i, j), v in system.Z.items()}
    place = {g: (int(new_of[k]), sl) for g, (k, sl) in system.place.items()}
    return System(system.omega, system.wave_direction, system.groups, [system.block_groups[k] for k in perm],
                  place, Z, [system.F[k] for k in perm])


RESIDUAL_LIMIT = 1e-8
"""Largest relative residual (:func:`residual`) accepted from the block LU before the dense fallback."""


def _plan(system: System, method: Method) -> tuple[System, str]:
    """The system as it will be solved (maybe renumbered) and the method ("banded" or "dense")."""
    chosen = choose_method(system) if method == "auto" else method
    if method == "auto" and chosen == "dense" and len(system.F) >= 3:
        renumbered = reorder(system)
        if choose_method(renumbered) == "banded":
            return renumbered, "banded"
    return system, chosen


def solve_system(system: System, method: Method = "auto", check: bool = True) -> dict[str, np.ndarray]:
    """Solve and split the solution per DOF group: name -> [nw, nbeta, size] complex.

    "auto": the block-banded LU if the blocks as ordered are banded, else after a reverse
    Cuthill-McKee renumbering if that makes them banded, else the dense LU.
    `check=False` skips the residual check of a block-LU solution (the dense fallback is then
    taken only if the block LU fails outright): an iteration that solves many systems checks
    only its last one with :func:`solution_ok`.
    """
    system, chosen = _plan(system, method)
    if chosen == "banded":
        # the block LU pivots only inside blocks: a singular or near-singular pivot block (possible
        # in a system that is itself regular) falls back to the dense LU
        try:
            x = solve_block_tridiagonal(system) if _uniform_tridiagonal(system) else solve_block_banded(system)
            bad = check and residual(system, x) > RESIDUAL_LIMIT
        except ComputationError:
            bad = True
        if bad:
            x = solve_dense(system)
    else:
        x = solve_dense(system)
    offs = np.concatenate([[0], np.cumsum(system.block_sizes)])
    out = {}
    for name, (k, sl) in system.place.items():
        out[name] = x[..., offs[k] + sl.start: offs[k] + sl.stop]
    return out


def solution_ok(system: System, x: dict[str, np.ndarray], method: Method = "auto") -> bool:
    """False if `x` (from ``solve_system(system, method, check=False)``) fails the block-LU residual check.

    A system solved by the dense LU always passes (it is the fallback).
    """
    plan, chosen = _plan(system, method)
    if chosen != "banded":
        return True
    offs = np.concatenate([[0], np.cumsum(plan.block_sizes)])
    first = next(iter(x.values()))
    flat = np.zeros(first.shape[:-1] + (int(offs[-1]),), complex)
    for name, (k, sl) in plan.place.items():
        flat[..., offs[k] + sl.start: offs[k] + sl.stop] = x[name]
    return residual(plan, flat) <= RESIDUAL_LIMIT
