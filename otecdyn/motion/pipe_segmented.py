"""The segmented cold-water pipe (SEGPIP, Paulling 1979 eq. 12-21) as a component of the motion system.

:class:`SegmentedPipeComponent` owns one 6-DOF group per rigid segment
("pipe:<name>:segment:<k>", top first, so the chain stays block-tridiagonal, eq. 20 and 30) and
contributes the joint springs and dampers (eq. 20-21), each segment's mass with added and
internal water, the geometric stiffness of the mean tension, and the fluid loads of the
continuous pipe (:mod:`otecdyn.motion.pipe_morison`) on a fine fluid mesh moved to the segment
reference points by [L_n]^T (virtual work), with the same drag-linearization hook
(Paulling eq. 3-4, steps 1-5). The axial term Paulling adds for the segments (flanges): an axial
wave force rho (A_wall + f_ax A_i + C_a,ax A_o) a_z per length (Froude-Krylov on what moves
axially plus the axial added mass's fluid-acceleration force) and a linearized axial drag
(1/2) rho C_D,f A_f |w| w of the flanges at the top of each segment.

The platform attachment is :class:`otecdyn.motion.pipe_component.PipeAttachment` with
``node_offset`` = (0, 0, l/2): the springs act at the top end of the top segment.

Depends on: numpy, otecdyn.motion.components, otecdyn.motion.pipe_morison, otecdyn.structure.segmented,
otecdyn.waves.kinematics.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from otecdyn.motion.components import Blocks, DofGroup, Response, Sea
from otecdyn.motion.drag_vector import plane_and_axis, steady_plane_and_axis
from otecdyn.motion.pipe_morison import drag_per_velocity, inertia_loads, linear_drag, mean_drag, nodal_mean_drag
from otecdyn.structure.segmented import SegmentedPipe, chain_matrices, joint_matrices
from otecdyn.waves.kinematics import acceleration, velocity


_GX, _GW = np.polynomial.legendre.leggauss(4)
_GX = 0.5 * (_GX + 1.0)
_GW = 0.5 * _GW


def segment_group_names(pipe: str, n_segments: int) -> tuple[str, ...]:
    return tuple(f"pipe:{pipe}:segment:{k}" for k in range(n_segments))


@dataclass(frozen=True)
class SegmentedPipeComponent:
    """A hanging chain of rigid pipe segments (see the module docstring).

    Parameters
    ----------
    name
        Pipe name.
    model
        The :class:`SegmentedPipe`.
    depth, gravity
        Water depth [m] (np.inf deep) and g [m/s^2] for the wave kinematics.
    drag
        False: no drag (a linear pipe).
    current
        The steady current (u_x, u_y) at the fluid nodes [n_nodes, 2] [m/s], or None (the lateral
        drag is linearized about it; the flanges' axial drag sees none).
    vector_drag
        True (the default): the lateral drag is the 2-D k |u| u linearized as a whole, about the
        current or about zero flow (:func:`otecdyn.motion.drag_vector.plane_and_axis`, a 3x3 C_L
        per node, lateral block coupled, axial apart), the same for any choice of the x and y
        axes; False: per component (Paulling's form; see
        :class:`otecdyn.motion.pipe_component.PipeComponent`).
    """

    name: str
    model: SegmentedPipe
    depth: float = np.inf
    gravity: float = 9.80665
    drag: bool = True
    current: np.ndarray | None = None
    vector_drag: bool = True
    owns: tuple[DofGroup, ...] = field(init=False)

    def __post_init__(self):
        object.__setattr__(self, "owns", tuple(DofGroup(n) for n in
                                               segment_group_names(self.name, self.model.n_segments)))
        k_diag, _, m, _ = chain_matrices(self.model)
        kj, bj = joint_matrices(self.model)
        geo = k_diag.copy()
        geo[:-1] -= kj[:, :6, :6]
        geo[1:] -= kj[:, 6:, 6:]
        sp = self.model
        lt = sp.node_transforms()[:, :3, :]                       # (n_nodes, 3, 6): node translation rows
        # Quadratic drag per unit velocity at each fluid node: lateral (x, y) on the tributary length,
        # axial (z) of the flanges at the top node of each segment.
        quad = np.zeros((sp.fluid.n_nodes, 3))
        quad[:, :2] = drag_per_velocity(sp.fluid)[:, None]
        tops = np.concatenate([[0], sp.fluid.joint_links + 1])
        quad[tops, 2] = 0.5 * sp.fluid.water_density * sp.flange_drag_coefficient * sp.flange_area
        self.__dict__["_fixed"] = (kj, bj, geo, m, lt, quad)

    # -- fluid kinematics, computed once per grid -------------------------------------------
    def _cache(self, omega, wave_direction):
        key = (omega.tobytes(), wave_direction.tobytes())
        cache = self.__dict__.setdefault("_kin", {})
        if key not in cache:
            f = self.model.fluid
            nodal, _ = inertia_loads(f, omega, wave_direction, self.depth, self.gravity)
            u = velocity(omega, wave_direction, f.x, f.y, f.z, self.depth, self.gravity)  # [nw, nb, n, 3]
            p, rho = f.props, f.water_density
            axial = rho * (p.wall_area + p.internal_water_axial * np.pi / 4 * p.inner_diameter**2
                           + p.axial_added_mass_coefficient * np.pi / 4 * p.outer_diameter**2)
            # axial load q_z = axial a_z, consistent nodal loads with the linear shape functions
            # (1 - xi, xi), 4-point Gauss on each element
            l_e = f.element_length
            s_g = f.s[f.element_link][:, None] + _GX[None, :] * l_e[:, None]
            a_z = acceleration(omega, wave_direction, f.x, f.y, f.z[0] + f.s[0] - s_g, self.depth,
                               self.gravity)[..., 2]                       # [nw, nb, n_el, 4]
            q = a_z * (axial[:, None] * _GW[None, :] * l_e[:, None])
            nodal = nodal.copy()
            nodal[..., f.element_link, 2] += q @ (1 - _GX)
            nodal[..., f.element_link + 1, 2] += q @ _GX
            lfull = self.model.node_transforms()
            force = np.add.reduceat(np.einsum("nai,...na->...ni", lfull, nodal), self.segment_starts,
                                    axis=-2)                                 # [L_n]^T f_n summed per segment
            cache.clear()
            cache[key] = (force, u)
        return cache[key]

    def wave_force(self, omega, wave_direction) -> np.ndarray:
        """Wave (inertia) force on each segment about its G per unit amplitude, [nw, nbeta, n_segments, 6]."""
        return self._cache(np.asarray(omega, float), np.asarray(wave_direction, float))[0]

    def drag_matrices(self, state: np.ndarray | None, u: np.ndarray) -> tuple[np.ndarray | None, np.ndarray | None]:
        """Drag damping [.., n_segments, 6, 6] and drag wave force [.., n_segments, 6] from C_L [.., n_nodes, 3]."""
        if state is None:
            return None, None
        lt = self.__dict__["_fixed"][4]
        c = np.asarray(state, float)
        starts = self.segment_starts
        # per node, then summed over each segment's (contiguous) nodes
        if c.ndim == u.ndim + 1:  # a 3x3 C_L per node (vector_drag)
            damp = np.add.reduceat(np.einsum("nai,...nab,nbk->...nik", lt, c, lt, optimize=True), starts, axis=-3)
            force = np.add.reduceat(np.einsum("nai,...nab,...nb->...ni", lt, c, u, optimize=True), starts, axis=-2)
            return damp, force
        damp = np.add.reduceat(np.einsum("nai,...na,nak->...nik", lt, c, lt, optimize=True), starts, axis=-3)
        force = np.add.reduceat(np.einsum("nai,...na->...ni", lt, c * u), starts, axis=-2)
        return damp, force

    @property
    def segment_starts(self) -> np.ndarray:
        """Index of the first fluid node of every segment (the nodes of a segment are contiguous)."""
        return np.concatenate([[0], self.model.fluid.joint_links + 1])

    def blocks(self, omega, wave_direction, state) -> list[Blocks]:
        omega = np.asarray(omega, float)
        beta = np.asarray(wave_direction, float)
        force, u = self._cache(omega, beta)
        kj, bj, geo, m, _, _ = self.__dict__["_fixed"]
        names = [g.name for g in self.owns]
        out: list[Blocks] = []
        for j in range(self.model.n_joints):
            out.append(Blocks((names[j], names[j + 1]), stiffness=kj[j], damping=bj[j] if np.any(bj[j]) else None))
        damp, f_drag = self.drag_matrices(state, u)
        total = force if f_drag is None else force + f_drag
        for k, nm in enumerate(names):
            dk = None
            if damp is not None:
                dk = damp[..., k, :, :]
                dk = dk[0, 0] if dk.shape[:2] == (1, 1) else dk
            out.append(Blocks((nm,), mass=m[k], damping=dk, stiffness=geo[k], force=total[..., k, :]))
        return out

    # -- the drag linearization hook (Paulling eq. 3-4, steps 1-5) ------------------------
    def initial_state(self, omega, wave_direction, sea: Sea) -> np.ndarray | None:
        """Step 1: the relative velocity of a pipe at rest, i.e. the incident velocity."""
        if not self.drag:  # a linear pipe: zero drag coefficients, fixed
            return np.zeros((1, 1, self.model.fluid.n_nodes, 3))
        _, u = self._cache(np.asarray(omega, float), np.asarray(wave_direction, float))
        return self._coefficients(u, sea)

    def update_state(self, response: Response, state: np.ndarray) -> np.ndarray:
        """Steps 2 and 4: C_L from the relative velocity at each fluid node of the current solution."""
        if not self.drag:
            return state
        omega = np.asarray(response.omega, float)
        beta = getattr(response, "wave_direction", None)
        if beta is not None:
            _, u = self._cache(omega, np.asarray(beta, float))
        else:
            _, u = next(iter(self.__dict__["_kin"].values()))
        xn = self.fluid_node_motion(response.x)
        v_rel = u - 1j * omega[:, None, None, None] * xn[..., :3]
        return self._coefficients(v_rel, response.sea)

    def _coefficients(self, v_rel: np.ndarray, sea: Sea) -> np.ndarray:
        quad = self.__dict__["_fixed"][5]
        if self.vector_drag:
            return plane_and_axis(v_rel, sea, self._current3(), quad, (0, 1), 2)[0]
        return linear_drag(sea.level(v_rel), quad, sea.kind, self._current3())

    def _current3(self) -> np.ndarray | None:
        """The current at the fluid nodes as (u_x, u_y, 0) [n_nodes, 3], or None."""
        if self.current is None:
            return None
        u = np.zeros((self.model.fluid.n_nodes, 3))
        u[:, :2] = self.current
        return u

    def mean_drag_force(self, response: Response) -> np.ndarray:
        """Mean drag at the fluid nodes [1 | nw, 1 | nbeta, n_nodes, 2] [N] (zero without a current)."""
        n = self.model.fluid.n_nodes
        if self.current is None or not self.drag or not np.any(self.current):  # E[|v| v] = 0 about U = 0
            return np.zeros((1, 1, n, 2))
        omega = np.asarray(response.omega, float)
        _, u = self._cache(omega, np.asarray(response.wave_direction, float))
        v_rel = u - 1j * omega[:, None, None, None] * self.fluid_node_motion(response.x)[..., :3]
        quad = self.__dict__["_fixed"][5]
        if self.vector_drag:
            return plane_and_axis(v_rel, response.sea, self._current3(), quad, (0, 1), 2)[1][..., :2]
        return mean_drag(response.sea.level(v_rel), quad, response.sea.kind, self._current3())[..., :2]

    def mean_loads(self, response: Response | None = None) -> dict[str, np.ndarray]:
        """Mean drag on each segment about its G [6] [N, N m] for the static solve (`response` None:
        the current alone, k U|U|; else E[v|v|] over the random sea of `response`)."""
        nodal = nodal_mean_drag(self, self.model.fluid.n_nodes, response)
        if nodal is None:
            return {}
        seg = np.add.reduceat(np.einsum("nai,na->ni", self.model.node_transforms(), nodal), self.segment_starts, axis=0)
        return {g.name: seg[k] for k, g in enumerate(self.owns)}

    def steady_drag(self) -> np.ndarray:
        """The current's lateral drag alone at the fluid nodes [n_nodes, 2] [N]: k |U| U
        (vector_drag), else k U_i |U_i| per component."""
        quad = self.__dict__["_fixed"][5]
        if self.vector_drag:
            return steady_plane_and_axis(self._current3(), quad, (0, 1), 2)[:, :2]
        u = np.asarray(self.current, float)
        return quad[:, :2] * u * np.abs(u)

    def segment_motion(self, x: dict) -> np.ndarray:
        """Stack the solution of the segment groups: [nw, nbeta, n_segments, 6]."""
        return np.stack([x[g.name] for g in self.owns], axis=-2)

    def fluid_node_motion(self, x: dict) -> np.ndarray:
        """Rigid-body motion of every fluid-mesh node, [nw, nbeta, n_nodes, 6] (x_n = [L_n] x_G)."""
        xs = self.segment_motion(x)
        return np.einsum("nab,...nb->...na", self.model.node_transforms(), xs[..., self.model.segment_of_node, :])


def internal_loads(comp: SegmentedPipeComponent, omega, wave_direction, x_seg: np.ndarray, top_end_force: np.ndarray,
                   state: np.ndarray | None, s_cut: np.ndarray) -> dict[str, np.ndarray]:
    """Internal loads in the rigid segments at distances `s_cut` below the pipe top, from equilibrium.

    The part of the segment above the cut (from its top end 1 to the cut) is a free body loaded by
    the force at end 1 (`top_end_force`: the attachment's or the upper joint's, Paulling eq. 16-17),
    the wave inertia load rho (1 + C_a) A_o a_h and the axial one, the d'Alembert forces
    w^2 m x(s) and w^2 rho I theta of its mass in the rigid motion x(s) = [L(s)] x_G, the lumped
    linearized drag of the fluid nodes above the cut, and the first-order moments of the mean
    forces (top tension T_1 and submerged weight, vertical) in the displaced position. The lower
    part exerts on it the internal load Q = -sum F, M = -sum (moments about the cut point).

    Parameters
    ----------
    x_seg
        Segment motions [nw, nbeta, n_segments, 6].
    top_end_force
        Force and moment on each segment at its top end [nw, nbeta, n_segments, 6].
    state
        Linear drag coefficients C_L [.., n_fluid_nodes, 3] or None.
    s_cut
        Cut distances [m] (n_cut,), each inside a segment (top end < s_cut <= bottom end).

    Returns
    -------
    dict
        axial_force (tension positive) [.., n_cut], shear_force [.., n_cut, 2] (x, y),
        torsion [.., n_cut], bending_moment [.., n_cut, 2] (about x, y): the lower part on the upper.
    """
    sp, f = comp.model, comp.model.fluid
    omega = np.asarray(omega, float)
    beta = np.asarray(wave_direction, float)
    s_cut = np.atleast_1d(np.asarray(s_cut, float))
    top, bot = sp.segment_top, sp.segment_bottom
    seg_c = np.searchsorted(top, s_cut, side="left") - 1
    if np.any(seg_c < 0) or np.any(s_cut > bot[np.clip(seg_c, 0, None)] * (1 + 1e-12) + 1e-9):
        raise ValueError("internal_loads: every cut must lie inside a segment")
    # pieces: (cut, element) with the element's upper part above the cut
    link = f.element_link
    s1, s2 = f.s[link], f.s[link + 1]
    seg_e = sp.segment_of_node[link]
    pc, pe = np.nonzero((seg_e[None, :] == seg_c[:, None]) & (s1[None, :] < s_cut[:, None] - 1e-12))
    a = s1[pe]
    b = np.minimum(s2[pe], s_cut[pc])
    s_g = a[:, None] + _GX[None, :] * (b - a)[:, None]                     # (P, 4)
    w_g = _GW[None, :] * (b - a)[:, None]
    z0 = f.z[0] + f.s[0]
    p, rho = f.props, f.water_density
    a_out, a_in = np.pi / 4 * p.outer_diameter**2, np.pi / 4 * p.inner_diameter**2
    m_wall = p.density * p.wall_area
    lat = (m_wall + p.internal_water * rho * a_in + p.added_mass_coefficient * rho * a_out)[pe]
    ax = (m_wall + p.internal_water_axial * rho * a_in + p.axial_added_mass_coefficient * rho * a_out)[pe]
    c_lat = (rho * (1 + p.added_mass_coefficient) * a_out)[pe]
    c_ax = (rho * (p.wall_area + p.internal_water_axial * a_in + p.axial_added_mass_coefficient * a_out))[pe]
    rot = np.stack([p.density * p.second_moment, p.density * p.second_moment, p.density * p.polar_moment], -1)[pe]
    w_sub = ((p.density - rho) * f.gravity * p.wall_area)[pe]
    acc = acceleration(omega, beta, f.x, f.y, z0 - s_g, comp.depth, comp.gravity)  # [nw, nb, P, 4, 3]
    # rigid motion of the Gauss points and of the cut point (lateral part of [L] x_G)
    xg = x_seg[..., seg_c[pc], :]                                           # [nw, nb, P, 6]
    d_g = (sp.centroid_distance[seg_c[pc]][:, None] - s_g)                  # height above G (P, 4)

    def lateral(x6, height):  # translation u + theta x r of the point r = (0, 0, height)
        return np.stack(np.broadcast_arrays(x6[..., 0] + x6[..., 4] * height, x6[..., 1] - x6[..., 3] * height,
                                            x6[..., 2]), -1)

    x_pts = lateral(xg[..., None, :], d_g)                                  # [nw, nb, P, 4, 3]
    x_cut = lateral(x_seg[..., seg_c, :], sp.centroid_distance[seg_c] - s_cut)  # [nw, nb, n_cut, 3]
    w2 = (omega**2)[:, None, None, None, None]
    load = acc.copy()
    load[..., :2] *= c_lat[:, None, None]
    load[..., 2] *= c_ax[:, None]
    load[..., :2] += w2 * lat[:, None, None] * x_pts[..., :2]
    load[..., 2] += w2[..., 0] * ax[:, None] * x_pts[..., 2]
    lever = s_cut[pc][:, None] - s_g                                        # height of the point above the cut
    rel = x_pts - x_cut[..., pc, None, :]
    mom = np.stack([-lever * load[..., 1] - w_sub[:, None] * rel[..., 1],
                    lever * load[..., 0] + w_sub[:, None] * rel[..., 0], np.zeros_like(load[..., 0])], -1)
    mom = mom + w2 * rot[:, None, :] * xg[..., None, 3:6]
    per_piece = np.concatenate([load, mom], -1) * w_g[..., None]           # [nw, nb, P, 4, 6]
    total = np.zeros(per_piece.shape[:2] + (s_cut.size, 6), complex)
    np.add.at(total, (slice(None), slice(None), pc), per_piece.sum(axis=-2))
    # the force at the top end of the segment, and the mean top tension in the displaced position
    ft = top_end_force[..., seg_c, :]
    h = s_cut - top[seg_c]
    total[..., :3] += ft[..., :3]
    total[..., 3] += ft[..., 3] - h * ft[..., 1]
    total[..., 4] += ft[..., 4] + h * ft[..., 0]
    total[..., 5] += ft[..., 5]
    from otecdyn.structure.segmented import end_tensions
    t1 = end_tensions(sp)[0][seg_c]
    x_top = lateral(x_seg[..., seg_c, :], 0.5 * sp.segment_length[seg_c])
    r1 = x_top - x_cut
    total[..., 3] += t1 * r1[..., 1]
    total[..., 4] -= t1 * r1[..., 0]
    # lumped drag of the fluid nodes above the cut (same segment)
    if state is not None:
        _, u = comp._cache(omega, beta)
        xn = np.einsum("nab,...nb->...na", sp.node_transforms(), x_seg[..., sp.segment_of_node, :])[..., :3]
        c = np.asarray(state, float)
        v = u - 1j * omega[:, None, None, None] * xn
        drag = np.einsum("...ab,...b->...a", c, v) if c.ndim == v.ndim + 1 else c * v  # [nw, nb, n_nodes, 3]
        # nodes above a cut: a contiguous run from its segment's first node; prefix sums give
        # sum F_n and sum s_n F_n over it (moment about the cut: s_c sum F - sum s F)
        pad = np.zeros(drag.shape[:-2] + (1, 3), complex)
        c0 = np.concatenate([pad, np.cumsum(drag, axis=-2)], axis=-2)
        c1 = np.concatenate([pad, np.cumsum(f.s[:, None] * drag, axis=-2)], axis=-2)
        first = comp.segment_starts[seg_c]
        last = np.searchsorted(f.s, s_cut + 1e-9, side="right")            # one past the last node above
        last = np.minimum(last, np.append(comp.segment_starts[1:], f.n_nodes)[seg_c])
        f_sum = c0[..., last, :] - c0[..., first, :]
        sf_sum = c1[..., last, :] - c1[..., first, :]
        lever_f = s_cut[:, None] * f_sum - sf_sum
        total[..., :3] += f_sum
        total[..., 3] -= lever_f[..., 1]
        total[..., 4] += lever_f[..., 0]
    q = -total
    return {"axial_force": -q[..., 2], "shear_force": q[..., :2], "torsion": q[..., 5],
            "bending_moment": q[..., 3:5]}
