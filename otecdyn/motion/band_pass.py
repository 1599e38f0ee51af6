"""A linearization pass written straight into LAPACK band storage.

The state-independent part of Z (every component's ``blocks(.., None)``) is summed once, by
:class:`otecdyn.motion.assemble.PassAssembler`, and gathered once into the band storage of
:func:`otecdyn.motion.solve.solve_banded` (``A[i, j]`` at ``ab[kl + ku + i - j, j]`` after the
reverse Cuthill-McKee renumbering), one band per frequency. Each pass then copies that band,
adds the state-dependent contributions at precomputed band positions (a :class:`BlockStack`,
e.g. the drag of all pipe nodes, in one vectorized step; other contributions block by block)
and calls zgbsv, 16 frequencies at a time, as :func:`solve_banded` does: no dictionary of
blocks, no per-block gather.

Every number added is the one the block assembly adds, in the same order (base + the state
contributions in component order), so Z's band and the right-hand side are the very same as
the block path's, and so is the solution. Where the block path would not use the same band
layout (an entry outside the pattern above its round-off bound, a diagonal below half of the
layout's, a different set of blocks), the pass falls back to the block path, and the assembler
stays on it.

Entries of a block stack outside the pattern (the round-off couplings of a 2-D drag between DOF
sets the layout keeps apart) are left out of the band, as the block path's gather leaves them
out, after the same check per chunk; one difference: the check is on the stack's value and the
fixed part's value at such an entry each (the block path checks their sum), so an entry that the
two share may pass up to twice the bound here. Both are below 1e-14 of the diagonals; for the
drags the fixed part at those entries is zero.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from otecdyn.errors import ComputationError
from otecdyn.motion.assemble import System, impedance
from otecdyn.motion.components import Blocks, BlockStack
from otecdyn.motion.solve import BANDED_CHUNK, ROUND_OFF, BandLayout, zgbsv_chunk


def _stack_batch(m: np.ndarray | None, name: str) -> np.ndarray | None:
    """A stack matrix as [1 | nw, 1 | nz, nstack, s, s]."""
    if m is None:
        return None
    m = np.asarray(m)
    if m.ndim == 3:
        return m[None, None]
    if m.ndim == 4:
        return m[:, None]
    if m.ndim == 5:
        return m
    raise ComputationError(f"component {name!r}: a block stack matrix has {m.ndim} dimensions, expected 3, 4 or 5")


class BandPass:
    """The band part of a :class:`PassAssembler` (see the module docstring).

    Parameters
    ----------
    assembler
        The pass assembler (its layout, fixed blocks and right-hand side).
    first
        The system of its first pass, assembled by blocks (its band layout is the loop's).
    layout
        That system's band layout, checked to fit it.
    parts
        The state contributions of the first pass.
    """

    def __init__(self, assembler: Any, first: System, layout: BandLayout, parts: list):
        lay = assembler.layout
        self.assembler = assembler
        self.layout = layout
        self.keys = frozenset(first.Z)
        self.fixed_keys = frozenset(assembler.Z)
        sizes = lay.sizes
        self.offs = np.concatenate([[0], np.cumsum(sizes)]).astype(int)
        n, kl, ku = layout.size, layout.kl, layout.ku
        self.ldab = 2 * kl + ku + 1
        new_of = np.empty(n, int)
        new_of[layout.perm] = np.arange(n)
        self.new_of = new_of
        # the pattern, as flat positions in one system's band [n, ldab]
        self.pattern = np.zeros(n * self.ldab, bool)
        self.pattern[layout.col * self.ldab + kl + ku + layout.row - layout.col] = True
        nw = assembler.omega.size
        fixed = assembler.Z
        nz_fixed = max((v.shape[1] for v in fixed.values()), default=1)
        if nz_fixed != 1:
            raise ValueError("heading-dependent fixed blocks")
        # the fixed part's band, every frequency (the block path's values at the pattern)
        # (layout.row, layout.col are the entries' renumbered rows and columns, in entries order)
        vals = np.concatenate([fixed[key][:, 0, r, c] if key in fixed else np.zeros((nw, r.size), complex)
                               for key, r, c in layout.entries], axis=-1)
        self.base = np.zeros((nw, n * self.ldab), complex)
        self.base[:, layout.col * self.ldab + kl + ku + layout.row - layout.col] = vals
        del vals
        self.base = self.base.reshape(nw, n, self.ldab)
        self.F = np.concatenate(assembler.F, axis=-1)  # [nw, nbeta, N], the fixed part
        # the checks of solve._gather on the blocks a pass changes
        self.check_diagonal = bool(layout.outside)
        self.diagonal = np.concatenate(layout.diagonal, axis=-1)[..., layout.perm] if layout.outside else None
        # the fixed part's entries outside the pattern in the blocks the state changes (the first
        # pass's; a pass that changes others goes to the block path): checked as solve._gather does
        self.checked: frozenset | None = None
        self.outside = []  # (block key, fixed values [nw, 1, k], renumbered rows, renumbered columns)
        got = self.updates(parts)
        touched = got[3] if got is not None else set()
        for key in touched:
            blk = fixed.get(key)
            if blk is None or key not in layout.outside:
                continue
            ro, co = layout.outside[key]
            vals = blk[:, :, ro, co]
            keep = np.any(vals != 0, axis=(0, 1))
            if np.any(keep):
                self.outside.append((key, vals[..., keep], new_of[self.offs[key[0]] + ro[keep]],
                                     new_of[self.offs[key[1]] + co[keep]]))
        self.checked = frozenset(touched)

    # -- one pass --------------------------------------------------------------------------
    def updates(self, parts: list[tuple[str, Blocks | BlockStack]]) -> tuple[list, list, int, set, list] | None:
        """The state contributions as band updates (positions, values [1 | nw, 1 | nz, k]) and force
        updates (DOF indices, values [nw, nbeta, k]), Z's heading axis, the blocks they touch and
        the entries left out (renumbered rows, columns, values [1 | nw, 1 | nz, k]: a block stack's
        entries outside the pattern, which :meth:`chunk` checks to be round-off as the block path's
        gather does); None where the block path would take another layout."""
        omega = self.assembler.omega
        lay = self.assembler.layout
        F: list = []
        out = []
        touched: set = set()
        dropped: list = []
        nz = 1
        for name, part in parts:
            if isinstance(part, BlockStack):
                got = self._stack(name, part, omega, F, touched, dropped)
            else:
                got = self._blocks(name, part, omega, F, touched, lay)
            if got is None:
                return None
            if got[1] is not None:
                out.append(got)
                nz = max(nz, got[1].shape[1])
        if self.keys != self.fixed_keys | touched or (self.checked is not None and not touched <= self.checked):
            return None
        return out, F, nz, touched, dropped

    def _stack(self, name, part: BlockStack, omega, F, touched, dropped):
        lay = self.assembler.layout
        place = [lay.place[g] for g in part.acts_on]
        blocks = np.array([p[0] for p in place])
        start = np.array([self.offs[k] + sl.start for k, sl in place])
        mats = [(_stack_batch(m, name), f) for m, f in ((part.mass, "mass"), (part.damping, "damping"),
                                                          (part.stiffness, "stiffness"), (part.impedance, "impedance"))]
        w = omega[:, None, None, None]
        nonzero = None
        for m, _ in mats:
            if m is not None:
                nz_m = np.any(m != 0, axis=(0, 1, 2))
                nonzero = nz_m if nonzero is None else nonzero | nz_m
        if part.force is not None:
            if part.force.shape[:2] != self.F.shape[:2]:
                raise ComputationError(f"component {name!r}: force has shape {part.force.shape}, expected "
                                       f"{self.F.shape[:2] + part.force.shape[2:]}")
            s = part.force.shape[-1]
            idx = (start[:, None] + np.arange(s)).ravel()
            if np.all(np.diff(idx) == 1):  # consecutive groups (the nodes of a pipe): a slice, no gather
                idx = slice(int(idx[0]), int(idx[-1]) + 1)
            F.append((idx, part.force.reshape(part.force.shape[:2] + (-1,))))
        if nonzero is None or not np.any(nonzero):
            return name, None
        a, b = np.nonzero(nonzero)
        total = None
        for (m, kind) in mats:
            if m is None:
                continue
            factor = {"mass": -w ** 2, "damping": 1j * w, "stiffness": 1.0, "impedance": 1.0}[kind]
            term = factor * m[..., a, b]
            total = term if total is None else total + term
        # the block path skips an all-zero sub-block: its key is then not made
        item_nonzero = np.any(total != 0, axis=(0, 1, 3))
        touched.update((int(k), int(k)) for k in blocks[item_nonzero])
        rows = (start[:, None] + a).ravel()
        cols = (start[:, None] + b).ravel()
        vals = total.reshape(total.shape[:2] + (-1,))
        pos, inside = self._pattern_pos(rows, cols)
        if not np.all(inside):
            # entries the layout left out as round-off (a 2-D drag's coupling of a flow along one
            # axis, 1e-17 of its diagonal, between DOF sets the band keeps apart): the block path
            # drops them after its check (solve._gather), and so does this one (chunk)
            dropped.append((self.new_of[rows[~inside]], self.new_of[cols[~inside]], vals[..., ~inside]))
            return pos[inside], vals[..., inside]
        return pos, vals

    def _pattern_pos(self, rows: np.ndarray, cols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Flat band positions of original DOF indices (rows, cols) (0 outside the band) and
        whether each is in the pattern."""
        i, j = self.new_of[rows], self.new_of[cols]
        lay = self.layout
        d = lay.kl + lay.ku + i - j
        in_band = (d >= lay.kl) & (d < self.ldab)
        pos = np.where(in_band, j * self.ldab + d, 0)
        return pos, in_band & self.pattern[pos]

    def _blocks(self, name, blk: Blocks, omega, F, touched, lay):
        n_each = [lay.by_name[g].size for g in blk.acts_on]
        n = int(sum(n_each))
        idx = np.concatenate([self.offs[lay.place[g][0]] + np.arange(lay.place[g][1].start, lay.place[g][1].stop)
                              for g in blk.acts_on])
        if blk.force is not None:
            f = np.asarray(blk.force)
            if f.shape != self.F.shape[:2] + (n,):
                raise ComputationError(f"component {name!r}: force has shape {f.shape}, expected "
                                       f"{self.F.shape[:2] + (n,)}")
            F.append((idx, f))
        z = impedance(blk, omega, name, n, broadcast=False)
        if z is None:
            return name, None
        offs = np.concatenate([[0], np.cumsum(n_each)])
        blocks = [lay.place[g][0] for g in blk.acts_on]
        for p in range(len(blocks)):
            for q in range(len(blocks)):
                if np.any(z[:, :, offs[p]:offs[p + 1], offs[q]:offs[q + 1]]):
                    touched.add((blocks[p], blocks[q]))
        rows, cols = np.nonzero(np.any(z != 0, axis=(0, 1)))
        pos, inside = self._pattern_pos(idx[rows], idx[cols])
        if not np.all(inside):
            return None
        return pos, z[:, :, rows, cols]

    def chunk(self, system: "BandedSystem", c0: int, c1: int) -> np.ndarray | None:
        """Band storage [c1 - c0, n, ldab] of systems c0 .. c1 - 1 (frequency-major, heading-minor),
        or None if a check of :func:`otecdyn.motion.solve._gather` fails for them."""
        lay = self.layout
        nz = system.nz
        s = np.arange(c0, c1)
        wi, zi = s // nz, s % nz
        ab = self.base[c0:c1].copy() if nz == 1 else self.base[wi]
        flat = ab.reshape(c1 - c0, -1)
        for pos, vals in system.band_updates:  # the state contributions, in component order
            flat[:, pos] += vals[wi if vals.shape[0] > 1 else 0, zi if vals.shape[1] > 1 else 0]
        if system.dropped:
            d_now = np.abs(ab[:, :, lay.kl + lay.ku])
            for r, c, vals in system.dropped:
                v = vals[wi if vals.shape[0] > 1 else 0, zi if vals.shape[1] > 1 else 0]
                if np.any(np.abs(v) > ROUND_OFF * np.sqrt(d_now[:, r] * d_now[:, c])):
                    return None
        if self.check_diagonal:
            if self.diagonal.shape[1] != nz:
                return None
            d_now = np.abs(ab[:, :, lay.kl + lay.ku])
            if np.any(d_now < 0.5 * self.diagonal[wi, zi if nz > 1 else 0]):
                return None
            for key, vals, r, c in self.outside:
                bound = ROUND_OFF * np.sqrt(d_now[:, r] * d_now[:, c])
                if key in system.touched and np.any(np.abs(vals[wi, 0]) > bound):
                    return None
        return ab

    def solve(self, system: "BandedSystem") -> np.ndarray | None:
        """x [nw, nbeta, N] of the pass, or None if a check of :func:`solve._gather` fails."""
        nz = system.nz
        lay = self.layout
        n, kl, ku = lay.size, lay.kl, lay.ku
        nw = self.base.shape[0]
        nsys = nw * nz
        nbeta = self.F.shape[1]
        ncol = nbeta // nz
        F = self.F.reshape(nsys, ncol, n)
        forces = [(idx, f.reshape(nsys, ncol, -1)) for idx, f in system.forces]
        out = np.empty((nsys, ncol, n), complex)
        for c0 in range(0, nsys, BANDED_CHUNK):
            c1 = min(nsys, c0 + BANDED_CHUNK)
            m = c1 - c0
            ab = self.chunk(system, c0, c1)
            if ab is None:
                return None
            f_c = F[c0:c1].copy()  # the right-hand side, chunk by chunk as the band
            for idx, f in forces:
                f_c[:, :, idx] += f[c0:c1]
            rhs = np.take(np.swapaxes(f_c, 0, 1), lay.perm, axis=-1)
            x = zgbsv_chunk(kl, ku, ab, rhs, c0, nz, self.assembler.omega)
            # back to the original numbering: a gather by the inverse permutation (3x faster than
            # the scatter by `perm`, the same values)
            out[c0:c1] = np.swapaxes(np.take(x, self.new_of, axis=-1), 0, 1)
        out = out.reshape(nw, nbeta, n)
        if not np.all(np.isfinite(out)):
            raise ComputationError("the banded LU produced non-finite values (a singular or badly scaled system)")
        return out


class BandedSystem(System):
    """The system of one band pass: Z in band storage; the block dictionary `Z` is assembled only
    if asked for (checks, other solvers), by the block path, from the same contributions."""

    def __init__(self, band: BandPass, states, updates, forces: list, nz: int, touched: set,
                 dropped: list | tuple = ()):
        a = band.assembler
        lay = a.layout
        self.band = band
        self.states = states
        self.band_updates = updates
        self.dropped = dropped
        self.forces = forces
        self.nz = nz
        self.touched = touched
        self.omega = a.omega
        self.wave_direction = a.wave_direction
        self.groups = lay.groups
        self.block_groups = lay.block_groups
        self.place = lay.place
        self._blocks: System | None = None

    def blocks(self) -> System:
        """The same pass assembled by blocks."""
        if self._blocks is None:
            self._blocks = self.band.assembler.by_blocks(self.states)
        return self._blocks

    @property
    def Z(self):  # type: ignore[override]
        return self.blocks().Z

    @property
    def F_full(self) -> np.ndarray:
        """The right-hand side [nw, nbeta, N]: the fixed part plus the state forces, in order."""
        F = self.band.F.copy()
        for idx, f in self.forces:
            F[:, :, idx] += f
        return F

    @property
    def F(self):  # type: ignore[override]
        return np.split(self.F_full, self.band.offs[1:-1], axis=-1)

    @property
    def block_sizes(self) -> list[int]:
        return list(self.band.assembler.layout.sizes)

    def solve(self) -> np.ndarray | None:
        x = self.band.solve(self)
        if x is None:
            self.band.assembler.leave_band()
        return x
