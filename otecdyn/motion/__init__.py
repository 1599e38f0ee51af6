"""The motion core: one assembler, one solver, one linearization loop (DESIGN.md, "the one idea").

Every part of a floating system is a *component* that owns degrees of freedom and contributes,
at each frequency, blocks of one complex linear system (MACOF eq. 2.4; ROTEC eq. 30):

    Z(w) x = F(w, beta),    Z = -w^2 M(w) + i w B(w) + K(w) + Z_direct(w)

Component protocol (:mod:`otecdyn.motion.components`)
----------------------------------------------------
A component is any object with

``name: str``
    unique in the system;
``owns: tuple[DofGroup, ...]``
    the DOF groups it owns (``DofGroup(name, labels, multiplier=False)``; a body or pipe node
    owns one group of 6; a member owns none; an exact constraint owns a multiplier group);
``blocks(omega [nw], wave_direction [nbeta], state) -> Blocks | list[Blocks]``
    its contributions. ``Blocks(acts_on, mass, damping, stiffness, impedance, force)``: the
    matrices act on the concatenated DOFs of the groups named in ``acts_on`` (owned by anyone);
    each matrix is None, [n, n], [nw, n, n] or [nw, nbeta, n, n]; ``force`` is complex
    [nw, nbeta, n] per unit wave amplitude. ``state`` is None for a linear component.

An amplitude-dependent component (non-linear spring, quadratic drag) also has

``initial_state(omega, wave_direction, sea) -> ndarray``
    first guess of its linearized coefficients (any shape it likes);
``update_state(response, state) -> ndarray``
    a new estimate from the current solution ``response.x[group] [nw, nbeta, size]``; use
    ``response.sea.level(transfer)`` to get the response amplitude in regular waves
    (a |X|, per frequency and heading, shape [nw, nbeta, ...]) or the RMS over the sea state
    in random seas (shape [1, 1, ...]); ``response.sea.kind`` is "regular" or "random";
``state_blocks(omega, wave_direction, state) -> list[Blocks]`` (optional)
    the state-dependent contributions alone, ``blocks(.., None)`` being the rest: the loop then
    assembles the rest once (the pipe's drag damping and drag force are its state blocks).

Assembly and solution
---------------------
:func:`assemble` builds the block system for all frequencies and headings at once;
:func:`solve_system` solves it by a banded LU (LAPACK zgbsv on the renumbered scalar band,
frequencies stacked on one diagonal, 16 per call) or, for small systems, a batched dense LU;
the batched block LU (block-tridiagonal for chains, ROTEC eq. 30) on request; no inverse is
formed. :func:`solve_linearized` runs the linearization
loop (relaxation, tolerance, max iterations; :class:`otecdyn.errors.ConvergenceError` if it
fails) and is also the entry point for linear systems (one pass).

Ordering matters for the banded solver: list a chain's components in chain order (platform,
then pipe nodes top to bottom); Lagrange-multiplier groups go into the block of the latest
ordinary group their constraint touches.

Ready-made components: :class:`RigidBody`, :class:`HydroCoupling` (``otecdyn.motion.rigid``),
:class:`LinearMember`, :class:`Constraint` (``otecdyn.motion.connections``).
"""

from otecdyn.motion.assemble import System, assemble
from otecdyn.motion.components import (DOF_NAMES, Blocks, Component, DofGroup, IrregularSea, Linearized,
                                       RegularSea, Response)
from otecdyn.motion.connections import Constraint, End, LinearMember
from otecdyn.motion.linearize import IterationSettings, MotionSolution, solve_linearized
from otecdyn.motion.rigid import HydroCoupling, RigidBody, body_group
from otecdyn.motion.solve import solve_block_banded, solve_dense, solve_system

__all__ = ["DOF_NAMES", "Blocks", "Component", "Constraint", "DofGroup", "End", "HydroCoupling",
           "IrregularSea", "IterationSettings", "Linearized", "LinearMember", "MotionSolution",
           "RegularSea", "Response", "RigidBody", "System", "assemble", "body_group", "solve_block_banded",
           "solve_dense", "solve_linearized", "solve_system"]
