"""Morison wave forces on a vertical pipe and the equivalent linearization of its drag.

Paulling (1979) eq. (6)-(11): per unit length, normal to the pipe,

    dF = rho (1 + C_a) A_o a_n  +  C_L (u_n - dx/dt)

Froude-Krylov (rho A_o a_n) plus the fluid-acceleration (added-mass) term (rho C_a A_o a_n) —
Paulling combines them, "terms (1) and (3) are equal" for C_a = 1 — and the linearized drag on the
relative normal velocity. The reaction -rho C_a A_o d2x/dt2 of the added mass is in the pipe's
mass matrix (:func:`otecdyn.structure.pipe.node_mass`), -C_L dx/dt in its damping. The inertia
load is integrated over each element with the cubic (Hermite) shape functions, i.e. to
consistent nodal forces and moments (the FE form of Paulling's statically equivalent end forces,
eq. 9-11); the drag is lumped at the nodes on the tributary length, as Paulling's "equivalent
lumped drag forces at the nodes".

Equivalent linearization (Paulling eq. 3-4, after Oakley, Paulling & Wood 1974): the linear
coefficient dissipating the same energy as the quadratic drag (1/2) rho C_D D |v| v is

    regular, amplitude V:      C_L = (8 / (3 pi)) V (1/2) rho C_D D
    Gaussian, RMS sigma_v:      C_L = sqrt(8 / pi) sigma_v (1/2) rho C_D D

(energy balance over a cycle, resp. E[v F(v)] / E[v^2] = (1/2) rho C_D D E|v|^3 / sigma^2 with
E|v|^3 = 2 sqrt(2/pi) sigma^3): the 1-D forms below, each horizontal component of the relative
velocity on its own (a diagonal drag-damping matrix), exact in the plane of a unidirectional sea
along x or y. The pipes linearize the 2-D drag |u| u as a whole
(:mod:`otecdyn.motion.drag_vector`, a 2x2 matrix per node, about the current or zero flow;
:class:`otecdyn.motion.pipe_component.PipeComponent` `vector_drag`), which along the flow of such a
sea gives these forms.

Depends on: numpy, otecdyn.waves, otecdyn.structure.pipe.
"""

from __future__ import annotations

import numpy as np

from otecdyn.structure.pipe import PipeModel, element_local_transform
from otecdyn.waves.kinematics import elevation, velocity

REGULAR_FACTOR = 8.0 / (3.0 * np.pi)
"""Paulling eq. (3): C_L = (8 / 3 pi) w a C_D (w a the velocity amplitude)."""
RANDOM_FACTOR = float(np.sqrt(8.0 / np.pi))
"""Paulling eq. (4): C_L = sqrt(8 / pi) sigma_v C_D."""

_GAUSS_XI, _GAUSS_W = np.polynomial.legendre.leggauss(4)
_GAUSS_XI = 0.5 * (_GAUSS_XI + 1.0)
_GAUSS_W = 0.5 * _GAUSS_W


def hermite(xi: np.ndarray, length: np.ndarray) -> np.ndarray:
    """Cubic shape functions (N1, N2, N3, N4) at xi in [0, 1]: v = N1 v1 + N2 th1 + N3 v2 + N4 th2."""
    xi = np.asarray(xi)
    length = np.asarray(length)[..., None]
    one = np.ones_like(length)
    return np.stack([one * (1 - 3 * xi**2 + 2 * xi**3), length * (xi - 2 * xi**2 + xi**3),
                     one * (3 * xi**2 - 2 * xi**3), length * (-xi**2 + xi**3)], axis=-1)


def inertia_loads(model: PipeModel, omega: np.ndarray, wave_direction: np.ndarray, depth: float = np.inf,
                  g: float = 9.80665) -> tuple[np.ndarray, np.ndarray]:
    """Froude-Krylov + fluid-acceleration load per unit wave amplitude, as consistent nodal loads.

    q(s) = rho (1 + C_a) (pi D_o^2 / 4) a_h(s), a_h the horizontal incident acceleration at the
    pipe axis, integrated with 4-point Gauss-Legendre quadrature on each element.

    The pipe is vertical at (x, y), so a_h = i w H(w, z) (cos beta, sin beta) E(w, beta) with
    H = w Z_s'(z) the horizontal velocity amplitude (deep: w e^{kz}) and E = e^{-ik(x cos beta +
    y sin beta)} (:mod:`otecdyn.waves.kinematics`): the depth integrals depend on frequency only
    and are done once for all headings, in real arithmetic.

    Returns
    -------
    nodal, fixed_end
        Global nodal loads [nw, nbeta, n_nodes, 6] [N/m, N m/m], and each element's local
        consistent load vector [nw, nbeta, n_elements, 12] (for the element end forces).
    """
    omega = np.atleast_1d(np.asarray(omega, float))
    beta = np.atleast_1d(np.asarray(wave_direction, float))
    p = model.props
    l = model.element_length
    s1 = model.s[model.element_link]
    s_g = s1[:, None] + _GAUSS_XI[None, :] * l[:, None]          # (n_el, ng)
    z_g = model.z[0] + model.s[0] - s_g
    # horizontal velocity amplitude along the axis for a wave along +x at the origin: H(w, z), real
    h = velocity(omega, np.zeros(1), 0.0, 0.0, z_g, depth, g)[:, 0, ..., 0].real  # [nw, n_el, ng]
    coef = model.water_density * (1 + p.added_mass_coefficient) * np.pi / 4 * p.outer_diameter**2
    n = hermite(_GAUSS_XI, l)                                      # (n_el, ng, 4)
    wq = (coef[:, None] * _GAUSS_W[None, :] * l[:, None])[..., None] * n  # (n_el, ng, 4)
    shape_int = np.einsum("weg,egk->wek", h, wq)                  # [nw, n_el, 4] real
    # unit loads along global x and along global y, in element local axes:
    # x-y local plane: (v, theta_z) = global (y, roll); x-z local plane: (w, theta_y) = global (x,
    # pitch), theta_y = -dw/dx so the moments change sign.
    unit = np.zeros((2,) + shape_int.shape[:-1] + (12,))
    unit[0][..., [2, 8]] = shape_int[..., [0, 2]]
    unit[0][..., [4, 10]] = -shape_int[..., [1, 3]]
    unit[1][..., [1, 5, 7, 11]] = shape_int
    glob = unit @ element_local_transform()                        # T^t f for each row vector
    unit_nodal = np.zeros((2, omega.size, model.n_nodes, 6))
    unit_nodal[:, :, model.element_link, :] += glob[..., :6]
    # np.add.at is needed only if two elements share a top node (never: elements are consecutive).
    unit_nodal[:, :, model.element_link + 1, :] += glob[..., 6:]
    # a_h per unit H: i w (cos beta, sin beta) E, [nw, nbeta] each
    e = elevation(omega, beta, model.x, model.y, depth, g)
    ax = 1j * np.abs(omega)[:, None] * np.cos(beta)[None, :] * e
    ay = 1j * np.abs(omega)[:, None] * np.sin(beta)[None, :] * e

    def combine(u: np.ndarray) -> np.ndarray:
        """ax u_x + ay u_y with u [2, nw, m, c] -> [nw, nbeta, m, c] complex."""
        return ax[:, :, None, None] * u[0][:, None] + ay[:, :, None, None] * u[1][:, None]

    return combine(unit_nodal), combine(unit)


def node_fluid_velocity(model: PipeModel, omega: np.ndarray, wave_direction: np.ndarray, depth: float = np.inf,
                        g: float = 9.80665) -> np.ndarray:
    """Horizontal incident velocity at the nodes per unit amplitude, [nw, nbeta, n_nodes, 2] [(m/s)/m]."""
    return velocity(omega, wave_direction, model.x, model.y, model.z, depth, g)[..., :2]


def drag_per_velocity(model: PipeModel) -> np.ndarray:
    """(1/2) rho C_D D_o l_trib per node [kg/m]: multiply by factor x velocity level to get C_L [N s/m]."""
    p = model.props
    cdd = model.node_average(p.drag_coefficient * p.outer_diameter)
    return 0.5 * model.water_density * cdd * model.tributary_length()


def linear_drag(level: np.ndarray, quadratic: np.ndarray, kind: str, mean: np.ndarray | None = None) -> np.ndarray:
    """Equivalent linear drag coefficient C_L [N s/m] (Paulling eq. 3-4; about a current, the
    closed forms of :mod:`otecdyn.motion.drag_current`).

    Parameters
    ----------
    level
        Relative velocity amplitude (regular) or RMS (random) [m/s].
    quadratic
        (1/2) rho C_D D l [kg/m] (broadcast with `level`).
    kind
        "regular" or "random".
    mean
        Mean relative velocity (the current) [m/s], broadcast with `level`; None: no current
        (Paulling's factors exactly).
    """
    if mean is not None:
        from otecdyn.motion.drag_current import drag_about_current

        return drag_about_current(level, mean, kind)[0] * np.asarray(quadratic)
    if kind == "regular":
        factor = REGULAR_FACTOR
    elif kind == "random":
        factor = RANDOM_FACTOR
    else:
        raise ValueError(f"linear_drag: kind must be 'regular' or 'random', got {kind!r}")
    return factor * np.asarray(level) * np.asarray(quadratic)


def mean_drag(level: np.ndarray, quadratic: np.ndarray, kind: str, mean: np.ndarray) -> np.ndarray:
    """Mean drag force [N] of the quadratic drag about a current `mean` [m/s]: (1/2) rho C_D D l
    times E[v|v|] (random, `level` the RMS) or the cycle mean of v|v| (regular, `level` the
    amplitude), :mod:`otecdyn.motion.drag_current`."""
    from otecdyn.motion.drag_current import drag_about_current

    return drag_about_current(level, mean, kind)[1] * np.asarray(quadratic)


def nodal_mean_drag(component, n_nodes: int, response=None) -> np.ndarray | None:
    """Mean lateral drag of a pipe component at its fluid nodes as [n_nodes, 6] loads [N] (x, y;
    the rest zero) for the static solve: with `response` None the current's alone
    (`component.steady_drag()`), else over the random sea of `response`
    (`component.mean_drag_force(response)`); None without a current or drag."""
    if component.current is None or not component.drag:
        return None
    f = component.steady_drag() if response is None else component.mean_drag_force(response)[0, 0]
    out = np.zeros((n_nodes, 6))
    out[:, :2] = f
    return out
