"""The deck's `[environment.current]` as a :class:`otecdyn.waves.current.CurrentProfile`, and where
it runs across the waves (:func:`crossing`, for the stage's message).

The drag of every pipe, segmented pipe and body Morison member is the 2-D drag k |u| u in the
plane normal to its axis, linearized as a whole about the current there
(:mod:`otecdyn.motion.drag_vector`); across the waves the cross-flow term couples the components.
"""

from __future__ import annotations

import numpy as np

from otecdyn.waves.current import CurrentProfile, power_law, table, uniform

ALIGNMENT_TOLERANCE = 1e-6
"""|sin(heading - current direction)| below which a current counts as along the waves [-]."""


def current_profile(environment) -> CurrentProfile | None:
    """The profile of `environment.current`, or None (no current, or zero speed everywhere)."""
    c = environment.current
    if c is None:
        return None
    if c.kind == "uniform":
        prof = uniform(c.speed, np.deg2rad(c.direction_deg))
    elif c.kind == "power_law":
        depth = c.reference_depth if c.reference_depth is not None else environment.depth_m
        prof = power_law(c.surface_speed, depth, c.exponent, np.deg2rad(c.direction_deg))
    else:
        prof = table(c.z, c.speed, np.deg2rad(np.asarray(c.direction_deg, float)))
    return None if prof.is_zero else prof


def at(profile: CurrentProfile | None, z) -> np.ndarray | None:
    """(u_x, u_y) [m/s] at levels z, shape z.shape + (2,); None where the profile is None or zero
    at every level (the structure then sees no current: today's linearization exactly)."""
    if profile is None:
        return None
    u = profile.velocity(np.asarray(z, float))
    return u if np.any(u != 0) else None


def crossing(profile: CurrentProfile | None, z, wave_direction, weights=None) -> tuple[float, float, float] | None:
    """The first (current direction [rad], level [m], heading [rad]) at which the current flows
    across a heading that carries waves (all of `wave_direction` [rad], or those with positive
    `weights` [nw, nbeta]) at the levels `z` [m], or None: the current is along or against every
    such heading wherever it flows (or there is none)."""
    if profile is None:
        return None
    z = np.asarray(z, float).ravel()
    flowing = profile.speed_at(z) > 0
    if not np.any(flowing):
        return None
    beta = np.asarray(wave_direction, float)
    if weights is not None:
        beta = beta[np.asarray(weights, float).sum(axis=0) > 0]
    dirs = profile.direction_at(z[flowing])
    off = np.abs(np.sin(beta[:, None] - dirs[None, :])) > ALIGNMENT_TOLERANCE
    if not np.any(off):
        return None
    i, j = np.argwhere(off)[0]
    return float(dirs[j]), float(z[flowing][j]), float(beta[i])
