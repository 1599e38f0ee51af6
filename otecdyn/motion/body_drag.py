"""Linearized Morison drag on the slender members of a rigid body (Paulling eq. 3-4, 6).

The hydro stage leaves, per body, drag nodes (strips of its Morison members) with position r_n
(from the reference point), axis e_n, lateral drag area a_n = C_D,n D dl and axial drag area t_n.
The drag force at a node is (1/2) rho a |v_n| v_n normal to the axis and (1/2) rho t |v_t| v_t
along it, v = u_fluid - dx/dt the relative velocity. The normal drag is linearized as one 2-D
drag, the axial on its own (regular: (8 / 3 pi) times the amplitude; random: sqrt(8 / pi) times
the RMS; below), giving per node a damping matrix D_n in global axes. On the body's 6 DOF (P_n = the first three
rows of T_p(r_n)):

    B_drag = sum_n P_n^t D_n P_n,      F_drag = sum_n P_n^t D_n u_fluid(r_n)

The state is c [nw, nbeta, node, 3] in regular waves or [1, 1, node, 3] in a sea state.

The two normals are linearized together, the 2-D drag |v_n| v_n (`vector_drag`,
:mod:`otecdyn.motion.drag_vector`): a 3x3 state per node, the normal block coupled, the axial
component on its own (:mod:`otecdyn.motion.drag_current`). With a steady current U (global, at
each node) the linearization is about it (R_n U in local axes), and the drag has a mean part, the
force sum_n P_n^t R_n^t (q_n m_n) on the body (:meth:`BodyDrag.mean_force`). `vector_drag=False`
linearizes each local component on its own (the state [.., node, 3]).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from otecdyn.motion.components import Blocks, DofGroup
from otecdyn.motion.drag_vector import plane_and_axis, steady_plane_and_axis
from otecdyn.motion.pipe_morison import linear_drag, mean_drag
from otecdyn.motion.rigid import body_group
from otecdyn.structure.transforms import frame_from_axis, translation
from otecdyn.waves.kinematics import velocity


@dataclass(frozen=True, eq=False)
class BodyDrag:
    """Drag nodes of one body; positions [node, 3] m from `reference_point` (global axes)."""

    name: str
    body: str
    reference_point: np.ndarray
    position: np.ndarray
    direction: np.ndarray
    lateral_area: np.ndarray
    axial_area: np.ndarray
    water_density: float = 1025.0
    depth: float = np.inf
    gravity: float = 9.80665
    owns: tuple[DofGroup, ...] = ()
    current: np.ndarray | None = None
    """Steady current at the nodes [node, 3] [m/s] (global), or None."""
    vector_drag: bool = True
    """True (the default): the normal drag is the 2-D (1/2) rho a |v_n| v_n in the plane (n1, n2),
    linearized as a whole about the current or about zero flow
    (:func:`otecdyn.motion.drag_vector.plane_and_axis`; the state is a 3x3 matrix per node in local
    axes), the same for any choice of the two normals; False: each local component on its own (for
    the orbital velocity of deep-water waves normal to a horizontal member, 0.85 of the 2-D damping:
    sqrt(8/pi) sigma against (3/2) sqrt(pi/2) sigma per direction)."""

    # The geometry and the wave kinematics do not change between the passes of the linearization:
    # computed on first use and kept (the instance is frozen; the caches sit in its __dict__).

    @functools.cached_property
    def _frames(self) -> np.ndarray:
        return np.stack([frame_from_axis(e) for e in np.asarray(self.direction, float)])

    def frames(self) -> np.ndarray:
        """[node, 3, 3]: rows = the axis, then two normals."""
        return self._frames

    @functools.cached_property
    def _point_map(self) -> np.ndarray:
        return translation(np.asarray(self.position, float))[:, :3, :]  # [node, 3, 6]

    def _P(self) -> np.ndarray:
        return self._point_map

    @functools.cached_property
    def _quadratic(self) -> np.ndarray:
        a = np.asarray(self.lateral_area, float)
        t = np.asarray(self.axial_area, float)
        return 0.5 * self.water_density * np.stack([t, a, a], axis=-1)

    def quadratic(self) -> np.ndarray:
        """(1/2) rho area [node, 3] per local direction (axis, normal, normal) [kg/m]."""
        return self._quadratic

    def fluid_velocity(self, omega, wave_direction) -> np.ndarray:
        """u_fluid per unit wave amplitude at the nodes [nw, nbeta, node, 3] (kept for the grid
        last asked: every pass of the linearization asks for the same one)."""
        key = (np.asarray(omega, float).tobytes(), np.asarray(wave_direction, float).tobytes())
        cached = self.__dict__.get("_velocity")
        if cached is None or cached[0] != key:
            p = np.asarray(self.reference_point, float) + np.asarray(self.position, float)
            u = velocity(omega, wave_direction, p[:, 0], p[:, 1], p[:, 2], self.depth, self.gravity)
            u.flags.writeable = False  # shared by the passes: nobody may change it
            cached = self.__dict__["_velocity"] = (key, u)
        return cached[1]

    def relative_velocity(self, omega, wave_direction, x) -> np.ndarray:
        """Local components (axis, n1, n2) of u_fluid - dx/dt at the nodes [nw, nbeta, node, 3]."""
        u = self.fluid_velocity(omega, wave_direction)
        if x is not None:
            motion = np.einsum("nij,wbj->wbni", self._P(), x[body_group(self.body)])
            u = u - 1j * np.asarray(omega)[:, None, None, None] * motion
        return np.einsum("nij,wbnj->wbni", self.frames(), u)

    def local_current(self) -> np.ndarray | None:
        """The current in each node's local axes (axis, n1, n2) [node, 3] [m/s], or None."""
        if self.current is None:
            return None
        return np.einsum("nij,nj->ni", self.frames(), np.asarray(self.current, float))

    def _coefficients(self, omega, wave_direction, sea, x) -> np.ndarray:
        v = self.relative_velocity(omega, wave_direction, x)
        if self.vector_drag:
            return plane_and_axis(v, sea, self.local_current(), self.quadratic(), (1, 2), 0)[0]
        return linear_drag(sea.level(v), self.quadratic(), sea.kind, self.local_current())

    def mean_force(self, response) -> np.ndarray:
        """Mean drag force and moment on the body about its reference point [1 | nw, 1 | nbeta, 6]
        [N, N m] (zero without a current)."""
        if self.current is None or not np.any(self.current):  # E[|v| v] = 0 about U = 0
            return np.zeros((1, 1, 6))
        v = self.relative_velocity(response.omega, response.wave_direction, response.x)
        if self.vector_drag:
            local = plane_and_axis(v, response.sea, self.local_current(), self.quadratic(), (1, 2), 0)[1]
        else:
            local = mean_drag(response.sea.level(v), self.quadratic(), response.sea.kind, self.local_current())
        glob = np.einsum("nja,wbnj->wbna", self.frames(), local)
        return np.einsum("nai,wbna->wbi", self._P(), glob)

    def initial_state(self, omega, wave_direction, sea) -> np.ndarray:
        return self._coefficients(omega, wave_direction, sea, None)

    def update_state(self, response, state) -> np.ndarray:
        return self._coefficients(response.omega, response.wave_direction, response.sea, response.x)

    def blocks(self, omega, wave_direction, state) -> Blocks:
        if state is None:  # no linearized coefficients yet (the static solve): nothing
            return Blocks((body_group(self.body),))
        R = self.frames()
        c = np.asarray(state, float)
        if c.ndim == 5:  # a 3x3 matrix per node in local axes (vector_drag)
            D = np.einsum("nja,wbnjk,nkc->wbnac", R, c, R)
        else:
            D = np.einsum("nja,wbnj,njc->wbnac", R, c, R)  # [.., node, 3, 3] global
        P = self._P()
        B = np.einsum("nai,wbnac,ncj->wbij", P, D, P)
        U = self.fluid_velocity(omega, wave_direction)
        F = np.einsum("nai,wbnac,wbnc->wbi", P, np.broadcast_to(D, U.shape[:2] + D.shape[2:]), U)
        return Blocks((body_group(self.body),), damping=B, force=F)

    def mean_loads(self, response=None) -> dict[str, np.ndarray]:
        """Mean drag on the body [6] [N, N m] for the static solve: `response` None the current
        alone (q U|U| per local component), else the sea state's mean (:meth:`mean_force`)."""
        if self.current is None:
            return {}
        if response is None:
            u = self.local_current()
            f = steady_plane_and_axis(u, self.quadratic(), (1, 2), 0) if self.vector_drag else \
                self.quadratic() * u * np.abs(u)
            glob = np.einsum("nja,nj->na", self.frames(), f)
            return {body_group(self.body): np.einsum("nai,na->i", self._P(), glob)}
        return {body_group(self.body): self.mean_force(response)[0, 0]}

    def results(self, omega, wave_direction, state) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
        """(coordinates, datasets) of the body's drag rows (`/bodies/<body>/...`): the converged
        C_L per node and direction, and the drag damping about the reference point."""
        shape = (np.size(omega), np.size(wave_direction))
        state = np.asarray(state, float)
        coords = {"drag/node": np.arange(state.shape[2]),
                  "drag/local_direction": np.array(["axial", "normal_1", "normal_2"])}
        blk = self.blocks(omega, wave_direction, state)
        data = {"drag_damping": np.broadcast_to(blk.damping, shape + (6, 6))}
        if state.ndim == 5:  # the 3x3 local matrix: its diagonal, and the coupling of the two normals
            data["drag/linear_drag"] = np.broadcast_to(np.diagonal(state, 0, -2, -1), shape + state.shape[2:4])
            data["drag/linear_drag_12"] = np.broadcast_to(state[..., 1, 2], shape + state.shape[2:3])
            data["drag/linear_drag_21"] = np.broadcast_to(state[..., 2, 1], shape + state.shape[2:3])
        else:
            data["drag/linear_drag"] = np.broadcast_to(state, shape + state.shape[2:])
        return coords, data

    def force(self, omega, wave_direction, x, state) -> np.ndarray:
        """Linearized drag force per node in local axes [nw, nbeta, node, 3] (axis, n1, n2)."""
        c = np.asarray(state)
        v = self.relative_velocity(omega, wave_direction, x)
        return np.einsum("...ab,...b->...a", c, v) if c.ndim == v.ndim + 1 else c * v
