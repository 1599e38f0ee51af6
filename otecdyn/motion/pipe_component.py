"""The cold-water pipe and its platform attachment as components of the one motion system.

:class:`PipeComponent` owns one 6-DOF group per node ("pipe:<name>:node:<k>") and contributes
the tension-beam element stiffness, the joints, the lumped mass with added mass, the Morison wave
load and the linearized drag (its amplitude-dependent state, iterated by
:func:`otecdyn.motion.linearize.solve_linearized`: Paulling's steps 1-5).
:class:`PipeAttachment` ties the top node to a point of a platform (Paulling eq. 23-28):

    F_p = -[k1] (x_1 - [D] x_B) - [b1] (dx_1/dt - [D] dx_B/dt),    F_B = -[D]^t F_p

with [D] the rigid-body transform of the platform motion to the attachment point r (eq. 24-25),
x_1B = u + theta x r = [[I, -[r]x], [0, I]] x_B. The contribution on (platform, top node) is

    [[D^t k1 D, -D^t k1], [-k1 D, k1]]   (and the same with b1),

which, with the platform ordered first, keeps the block-tridiagonal form of eq. (30).

Depends on: numpy, otecdyn.motion.components, otecdyn.motion.pipe_morison, otecdyn.structure.pipe.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from otecdyn.motion.components import Blocks, DofGroup, Response, Sea
from otecdyn.motion.drag_vector import sea_drag as vector_drag
from otecdyn.motion.pipe_morison import (drag_per_velocity, inertia_loads, linear_drag, mean_drag, nodal_mean_drag,
                                         node_fluid_velocity)
from otecdyn.structure.pipe import (PipeModel, assembled_matrices, element_stiffness, joint_matrices, node_mass,
                                   penalty_scale)

ATTACHMENT_PENALTY = 1e4
"""'Rigid' attachment directions: this multiple of the pipe's :func:`otecdyn.structure.pipe.penalty_scale`
(the stiffest diagonal of its stiffness, elastic and geometric, and of omega_max^2 times its mass)."""


def node_group_names(pipe: str, n_nodes: int) -> tuple[str, ...]:
    return tuple(f"pipe:{pipe}:node:{k}" for k in range(n_nodes))


def skew(r) -> np.ndarray:
    """[r]x, the matrix of the cross product r x (.)."""
    rx, ry, rz = (float(v) for v in r)
    return np.array([[0.0, -rz, ry], [rz, 0.0, -rx], [-ry, rx, 0.0]])


def rigid_transform(r) -> np.ndarray:
    """Paulling eq. (25): [D] mapping platform motions (about its reference point) to point r."""
    d = np.eye(6)
    d[:3, 3:] = -skew(r)
    return d


@dataclass(frozen=True)
class PipeComponent:
    """A hanging tension-beam pipe (see the module docstring).

    Parameters
    ----------
    name
        Pipe name.
    model
        The discretized pipe.
    depth, gravity
        Water depth [m] (np.inf deep) and g [m/s^2] for the wave kinematics.
    drag
        False: no drag (a linear pipe, e.g. for checks).
    current
        The steady current (u_x, u_y) at the nodes [n_nodes, 2] [m/s], or None: the drag is then
        linearized about it (:mod:`otecdyn.motion.drag_vector`; per component,
        :mod:`otecdyn.motion.drag_current`) and has a mean part (:meth:`mean_drag_force`).
    vector_drag
        True (the default): the drag is the 2-D Morison drag k |u| u in the horizontal plane,
        linearized as a whole about the current, or about zero flow without one
        (:mod:`otecdyn.motion.drag_vector`; the state is a 2x2 matrix per node, C_L
        [.., n_nodes, 2, 2], and the current's steady drag k |U| U): the same for any choice of
        the x and y axes. False: each horizontal component on its own (Paulling's per-component
        form, k v_x |v_x| and k v_y |v_y|), which agrees with it only where every velocity of the
        normal plane lies along x or along y, and otherwise depends on the axes (a riser in waves
        at 45 deg gave a 7.5 % larger RMS deflection than in waves along x).
    """

    name: str
    model: PipeModel
    depth: float = np.inf
    gravity: float = 9.80665
    drag: bool = True
    current: np.ndarray | None = None
    vector_drag: bool = True
    owns: tuple[DofGroup, ...] = field(init=False)

    def __post_init__(self):
        object.__setattr__(self, "owns", tuple(DofGroup(n) for n in node_group_names(self.name, self.model.n_nodes)))
        # Frequency-independent matrices, computed once (blocks() runs every iteration).
        self.__dict__["_fixed"] = (element_stiffness(self.model), *joint_matrices(self.model), node_mass(self.model))

    # -- linear parts ---------------------------------------------------------------------
    def _cache(self, omega, wave_direction):
        key = (omega.tobytes(), wave_direction.tobytes())
        cache = self.__dict__.setdefault("_kin", {})
        if key not in cache:
            nodal, fixed = inertia_loads(self.model, omega, wave_direction, self.depth, self.gravity)
            u = node_fluid_velocity(self.model, omega, wave_direction, self.depth, self.gravity)
            cache.clear()
            cache[key] = (nodal, fixed, u)
        return cache[key]

    def inertia_fixed_end(self, omega, wave_direction) -> np.ndarray:
        """Local consistent inertia loads of every element [nw, nbeta, n_elements, 12]."""
        return self._cache(np.asarray(omega, float), np.asarray(wave_direction, float))[1]

    def blocks(self, omega, wave_direction, state) -> list[Blocks]:
        omega = np.asarray(omega, float)
        beta = np.asarray(wave_direction, float)
        nodal, _, u = self._cache(omega, beta)
        names = [g.name for g in self.owns]
        out: list[Blocks] = []
        ke, kj, bj, m = self.__dict__["_fixed"]
        for e, link in enumerate(self.model.element_link):
            out.append(Blocks((names[link], names[link + 1]), stiffness=ke[e]))
        for j, link in enumerate(self.model.joint_links):
            out.append(Blocks((names[link], names[link + 1]), stiffness=kj[j],
                              damping=bj[j] if np.any(bj[j]) else None))
        for k, nm in enumerate(names):
            out.append(Blocks((nm,), mass=m[k], force=nodal[..., k, :]))
        return out + self.state_blocks(omega, beta, state)

    def state_blocks(self, omega, wave_direction, state) -> list[Blocks]:
        """The drag part alone: C_L on the horizontal DOFs of each node and C_L u its force (eq. 6).

        ``blocks(.., None)`` is everything else, so the linearization loop sums that once.
        """
        stack = self.state_stack(omega, wave_direction, state)
        return [] if stack is None else stack.split()

    def state_stack(self, omega, wave_direction, state) -> BlockStack | None:
        """:meth:`state_blocks` as one :class:`BlockStack` over the nodes (written straight into the
        band storage by the linearization loop)."""
        from otecdyn.motion.components import BlockStack

        if state is None:
            return None
        omega = np.asarray(omega, float)
        _, _, u = self._cache(omega, np.asarray(wave_direction, float))
        c_l = np.asarray(state, float)  # [1 | nw, 1 | nbeta, n_nodes, 2] (or [.., 2, 2]: vector_drag)
        force = np.zeros(u.shape[:-1] + (6,), complex)
        if c_l.ndim == u.ndim + 1:  # a 2x2 matrix per node: C_L u by components (einsum's broadcasting is 7x slower)
            force[..., 0] = c_l[..., 0, 0] * u[..., 0] + c_l[..., 0, 1] * u[..., 1]
            force[..., 1] = c_l[..., 1, 0] * u[..., 0] + c_l[..., 1, 1] * u[..., 1]
            damp = np.zeros(c_l.shape[:-2] + (6, 6))
            damp[..., :2, :2] = c_l
        else:
            force[..., :2] = c_l * u
            damp = np.zeros(c_l.shape[:-1] + (6, 6))
            damp[..., 0, 0] = c_l[..., 0]
            damp[..., 1, 1] = c_l[..., 1]
        return BlockStack(tuple(g.name for g in self.owns), damping=damp, force=force)

    # -- the drag linearization hook (Paulling eq. 3-4, steps 1-5) ------------------------
    def initial_state(self, omega, wave_direction, sea: Sea) -> np.ndarray | None:
        """Step 1: the relative velocity of a pipe at rest, i.e. the incident velocity."""
        if not self.drag:  # a linear pipe: zero drag coefficients, fixed
            return np.zeros((1, 1, self.model.n_nodes, 2))
        _, _, u = self._cache(np.asarray(omega, float), np.asarray(wave_direction, float))
        return self._coefficients(u, sea)

    def update_state(self, response: Response, state: np.ndarray) -> np.ndarray:
        """Steps 2 and 4: C_L from the relative velocity of the current solution at each node."""
        if not self.drag:
            return state
        x = self.node_motion(response.x)
        omega = np.asarray(response.omega, float)
        beta = getattr(response, "wave_direction", None)
        if beta is not None:
            _, _, u = self._cache(omega, np.asarray(beta, float))
        else:  # an older Response without headings: blocks() ran before this solve
            _, _, u = next(iter(self.__dict__["_kin"].values()))
        v_rel = u - 1j * omega[:, None, None, None] * x[..., :2]
        return self._coefficients(v_rel, response.sea)

    def _coefficients(self, v_rel: np.ndarray, sea: Sea) -> np.ndarray:
        if self.vector_drag:
            d, _ = vector_drag(v_rel, sea, self.current)
            return drag_per_velocity(self.model)[:, None, None] * d
        level = sea.level(v_rel)
        return linear_drag(level, drag_per_velocity(self.model)[:, None], sea.kind, self.current)

    def relative_velocity(self, response: Response) -> np.ndarray:
        """Wave part of the relative velocity u - dx/dt at the nodes [nw, nbeta, n_nodes, 2] (transfer functions)."""
        omega = np.asarray(response.omega, float)
        _, _, u = self._cache(omega, np.asarray(response.wave_direction, float))
        return u - 1j * omega[:, None, None, None] * self.node_motion(response.x)[..., :2]

    def mean_drag_force(self, response: Response) -> np.ndarray:
        """Mean drag at the nodes [1 | nw, 1 | nbeta, n_nodes, 2] [N] (global x, y): zero without a
        current; about one, E[v|v|] (random) or the cycle mean (regular) of the relative velocity."""
        if self.current is None or not self.drag or not np.any(self.current):  # E[|v| v] = 0 about U = 0
            return np.zeros((1, 1, self.model.n_nodes, 2))
        if self.vector_drag:
            _, m = vector_drag(self.relative_velocity(response), response.sea, self.current)
            return drag_per_velocity(self.model)[:, None] * m
        level = response.sea.level(self.relative_velocity(response))
        return mean_drag(level, drag_per_velocity(self.model)[:, None], response.sea.kind, self.current)

    def mean_loads(self, response: Response | None = None) -> dict[str, np.ndarray]:
        """Mean drag on each node group [6] [N] for the static solve: with `response` None the
        current alone (k U|U|), else E[v|v|] over the sea state of `response` (a random sea)."""
        out = nodal_mean_drag(self, self.model.n_nodes, response)
        return {} if out is None else {g.name: out[k] for k, g in enumerate(self.owns)}

    def steady_drag(self) -> np.ndarray:
        """The current's drag alone at the nodes [n_nodes, 2] [N]: k |U| U (vector_drag), else
        k U_i |U_i| per component."""
        u = np.asarray(self.current, float)
        speed = np.linalg.norm(u, axis=-1, keepdims=True) if self.vector_drag else np.abs(u)
        return drag_per_velocity(self.model)[:, None] * u * speed

    def node_motion(self, x: dict) -> np.ndarray:
        """Stack the solution of the node groups: [nw, nbeta, n_nodes, 6]."""
        return np.stack([x[g.name] for g in self.owns], axis=-2)

    # -- pipe-alone matrices (eigen-analysis) ----------------------------------------------
    def stiffness_mass(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(k_diag, k_off, m_diag, b) block matrices of the pipe alone (no attachment)."""
        k_diag, k_off, b = assembled_matrices(self.model)
        return k_diag, k_off, node_mass(self.model), b


@dataclass(frozen=True)
class PipeAttachment:
    """Springs [k1] and dampers [b1] (diagonal, in global axes) between a platform point and the top node.

    Parameters
    ----------
    name
        Component name.
    top_node
        DOF group of the pipe's top node.
    platform
        DOF group of the platform (6 DOF about its reference point), or None for an attachment
        to the earth (the pipe alone under a fixed platform).
    point
        Attachment point r relative to the platform reference point [m] (global axes).
    stiffness, damping
        Diagonals of [k1] [N/m, N m/rad] and [b1] [N s/m, N m s/rad], 6 each.
    rigid
        The directions whose spring is a penalty standing for a rigid connection (the natural
        modes replace them by the exact constraint).
    node_offset
        Where the springs act relative to the top group's reference point [m]: (0, 0, 0) for a
        pipe node, (0, 0, l/2) for the top end of a rigid segment (SEGPIP, Paulling eq. 12-13):
        the top group moves the point by [L] = [[I, -[r]x], [0, I]].
    """

    name: str
    top_node: str
    platform: str | None
    point: tuple[float, float, float]
    stiffness: tuple[float, ...]
    damping: tuple[float, ...]
    rigid: tuple[int, ...] = ()
    owns: tuple[DofGroup, ...] = ()
    node_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def transform(self) -> np.ndarray:
        return rigid_transform(self.point)

    @property
    def node_transform(self) -> np.ndarray:
        """[L] of the top group to the attachment point (identity for a pipe node)."""
        return rigid_transform(self.node_offset)

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """(K, B) on (platform, top node), 12x12 each, or on the top node alone (6x6)."""
        k1, b1 = np.diag(self.stiffness), np.diag(self.damping)
        lt = self.node_transform
        if self.platform is None:
            return lt.T @ k1 @ lt, lt.T @ b1 @ lt
        d = self.transform

        def pair(c):
            return np.block([[d.T @ c @ d, -d.T @ c @ lt], [-lt.T @ c @ d, lt.T @ c @ lt]])

        return pair(k1), pair(b1)

    def blocks(self, omega, wave_direction, state) -> Blocks:
        k, b = self.matrices()
        acts = (self.top_node,) if self.platform is None else (self.platform, self.top_node)
        return Blocks(acts, stiffness=k, damping=b if np.any(b) else None)

    def force_on_top_node(self, omega, x_top: np.ndarray, x_platform: np.ndarray | None) -> np.ndarray:
        """Paulling eq. (23): the force of the platform on the top node [nw, nbeta, 6] (complex).

        At the attachment point (the top end of a top segment), global axes.
        """
        x_top = x_top @ self.node_transform.T
        rel = x_top if x_platform is None else x_top - x_platform @ self.transform.T
        omega = np.asarray(omega, float)[:, None, None]
        return -(rel * np.asarray(self.stiffness) + 1j * omega * rel * np.asarray(self.damping))


FREE_DIRECTIONS = {"rigid": (), "gimbal": (3, 4), "heave_compensated": (2, 3, 4)}
"""Directions of each attachment kind that are not rigid (0-based surge ... yaw)."""


def rigid_directions(kind: str, stiffness=None) -> tuple[int, ...]:
    """Directions that :func:`attachment_springs` makes penalty springs for this kind."""
    return tuple(i for i in range(6) if i not in FREE_DIRECTIONS[kind]
                 and not (stiffness is not None and stiffness[i] is not None))


def attachment_springs(kind: str, model: PipeModel, stiffness=None, damping=None,
                       omega_max: float | None = None) -> tuple[tuple, tuple]:
    """Diagonal [k1], [b1] of an attachment kind (penalty springs for the 'rigid' directions).

    The penalty is ATTACHMENT_PENALTY x :func:`otecdyn.structure.pipe.penalty_scale` at
    `omega_max` (the highest analysis frequency): the top slips about 1e-4 of its motion (see
    there), also for E = 0, where the top element's EA/l used before made the penalty 0.

    kind
        "rigid": all six directions stiff; "gimbal": translations and yaw stiff, roll and pitch
        through `stiffness`/`damping` (default 0, a free gimbal); "heave_compensated": as gimbal,
        and heave through the given spring and damper (its suspension).
    stiffness, damping
        Optional 6-vectors; entries given (not None) replace the defaults of the kind.
    """
    trans, rot = penalty_scale(model, omega_max)
    stiff = [ATTACHMENT_PENALTY * trans] * 3 + [ATTACHMENT_PENALTY * rot] * 3
    free = FREE_DIRECTIONS
    if kind not in free:
        raise ValueError(f"attachment kind must be rigid, gimbal or heave_compensated, got {kind!r}")
    k = [0.0 if i in free[kind] else stiff[i] for i in range(6)]
    b = [0.0] * 6
    for i in range(6):
        if stiffness is not None and stiffness[i] is not None:
            k[i] = float(stiffness[i])
        if damping is not None and damping[i] is not None:
            b[i] = float(damping[i])
    return tuple(k), tuple(b)
