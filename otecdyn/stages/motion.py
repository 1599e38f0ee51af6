"""The `motion` stage (MACOF-M, ROTEC): deck + hydro (+ interact) disc files -> `<case>.motion.h5`.

Builds one component per body (from `<case>.hydro.h5`), per hydrodynamic pair (from
`<case>.interact.h5`), per member (`[[members]]`) and, through :mod:`otecdyn.stages.motion_pipes`,
the pipes; solves them together with the linearization loop; writes RAOs, member forces and
relative displacements, the linearized coefficients and the iteration report.

Pipe hooks (implemented in :mod:`otecdyn.stages.motion_pipes`, called only for decks with pipes):

``components(deck, reference_points) -> list``
    pipe and attachment components, listed after the bodies;
``write(w, deck, comps, solution, omega, wave_direction, sea, bodies=())``
    the `/pipes/<name>/` results.

The sea of the linearization comes from :mod:`otecdyn.stages.motion_sea`, the mean position
(static solve, dynamics about it) from :mod:`otecdyn.stages.motion_mean`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from otecdyn.errors import ComputationError, InputError
from otecdyn.motion import (DOF_NAMES, Constraint, End, HydroCoupling, IterationSettings, LinearMember, RigidBody,
                            solve_linearized)
from otecdyn.motion.body_drag import BodyDrag
from otecdyn.motion.catenary_member import CatenaryMember
from otecdyn.motion.rigid import QuadraticBodyDamping, critical_damping
from otecdyn.motion.connections import NonlinearSpringMember
from otecdyn.stages.current import at as current_at
from otecdyn.stages.motion_sea import linearization_sea
from otecdyn.stages.current import crossing, current_profile
from otecdyn.structure.members import PIN, RIGID, SPUD, axial_link_matrix
from otecdyn.structure.springs import SpringCurve
from otecdyn.structure.transforms import euler_rotation, frame_from_axis, transform
from otecdyn.stages.motion_ikeda import PARTS as IKEDA_PARTS
from otecdyn.stages.motion_ikeda import IkedaParts, ikeda_parts

if TYPE_CHECKING:
    from otecdyn.structure.catenary import CatenaryLine


def _cat():
    """otecdyn.structure.catenary, imported on first use: it imports scipy.optimize (~0.15 s of start-up)."""
    from otecdyn.structure import catenary

    return catenary


COMPONENTS = ("x", "y", "z", "rx", "ry", "rz")


def needed(deck) -> bool:
    return bool(deck.bodies or deck.pipes)


def upstream(deck) -> tuple[str, ...]:
    return (("hydro",) if deck.bodies else ()) + (("interact",) if deck.interactions else ())


def reads(deck) -> tuple[str, ...]:
    """The deck sections the motion stage reads; [waves] only where the sea enters the
    linearization (drag on pipes or bodies, non-linear springs, quadratic damping) or the pipe
    statistics of the motion file."""
    return (("environment", "analysis", "bodies", "members", "pipes", "interactions")
            + (("waves",) if reads_the_sea(deck) else ()))


def reads_the_sea(deck) -> bool:
    return bool(deck.pipes or any(m.kind == "nonlinear_spring" for m in deck.members)
                or any(b.kind == "morison" or b.damping.linearized() for b in deck.bodies))


@dataclass(frozen=True)
class BodyData:
    component: RigidBody
    reference_point: np.ndarray
    omega: np.ndarray
    wave_direction: np.ndarray
    drag: BodyDrag | None = None
    quadratic: QuadraticBodyDamping | None = None
    ikeda: IkedaParts | None = None


_ROLL = np.diag([0.0, 0.0, 0.0, 1.0, 0.0, 0.0])


def read_bodies(h5, deck) -> dict[str, BodyData]:
    """Rigid bodies from the hydro disc file (contract of docs/discfiles.md, `/bodies/<name>/`)."""
    out = {}
    for body in deck.bodies:
        g = f"/bodies/{body.name}"
        if g not in h5:
            raise InputError(f"{h5.filename}: no group {g}; rerun `otecdyn hydro`")
        grp = h5[g]
        try:
            if "added_mass_at_speed" in grp:  # a body at speed (STF, heading-dependent, at the encounter frequency)
                comp = RigidBody(body.name, grp["mass_matrix"][()], grp["added_mass_at_speed"][()],
                                 grp["radiation_damping_at_speed"][()], grp["hydrostatic_stiffness"][()],
                                 grp["excitation_force"][()], encounter_frequency=grp["encounter_frequency"][()])
            else:
                comp = RigidBody(body.name, grp["mass_matrix"][()], grp["added_mass"][()],
                                 grp["radiation_damping"][()], grp["hydrostatic_stiffness"][()],
                                 grp["excitation_force"][()])
            omega = _coord(grp, "omega")
            beta = _coord(grp, "wave_direction")
            ref = grp["reference_point"][()] if "reference_point" in grp else np.zeros(3)
            extra = _external_damping(body, grp, omega)
            ik = ikeda_parts(body, grp, omega, deck.environment.water_density, np.size(beta))
        except KeyError as exc:
            raise InputError(f"{h5.filename}: {g} lacks {exc}; rerun `otecdyn hydro`") from None
        if ik is not None:  # Ikeda's linear parts: a roll damping B(w) (at speed B(w_e) per heading)
            b44 = ik.roll_damping()
            extra = np.zeros((6, 6)) if extra is None else np.asarray(extra)
            if body.speed:
                extra = (extra[:, None] if extra.ndim == 3 else extra) + np.einsum("wb,ij->wbij", b44, _ROLL)
            else:
                extra = extra + np.einsum("w,ij->wij", b44[:, 0], _ROLL)
        if extra is not None:
            comp = dataclasses.replace(comp, extra_damping=extra)
        drag = None
        if "drag" in grp and "position" in grp["drag"] and grp["drag/position"].shape[0] > 0:
            d = grp["drag"]
            env = deck.environment
            position = d["position"][()]
            u = current_at(current_profile(env), np.asarray(ref, float)[2] + position[:, 2])
            drag = BodyDrag(f"{body.name}:drag", body.name, np.asarray(ref, float), position,
                            d["direction"][()], d["lateral_drag_area"][()], d["axial_drag_area"][()],
                            env.water_density, env.depth_m, env.gravity,
                            current=None if u is None else np.concatenate([u, np.zeros_like(u[:, :1])], axis=1))
        bq = np.array(body.damping.quadratic.values(), float)
        if ik is not None:  # Ikeda's eddy making: a quadratic roll damping
            bq[3] += ik.eddy_quadratic
        quadratic = QuadraticBodyDamping(f"{body.name}:quadratic_damping", body.name, bq) if np.any(bq) else None
        out[body.name] = BodyData(comp, np.asarray(ref, float), omega, beta, drag, quadratic, ik)
    return out


def _external_damping(body, grp, omega) -> np.ndarray | None:
    """The body's `[bodies.damping]` as a [6, 6] matrix about its reference point, or None."""
    d = body.damping
    diag = np.array(d.linear.translation + d.linear.rotation, float)
    for i, zeta in enumerate(d.fraction_of_critical.values()):
        if zeta > 0:
            try:
                c, _ = critical_damping(grp["mass_matrix"][()], grp["added_mass"][()], omega,
                                        grp["hydrostatic_stiffness"][()], i)
            except ValueError:
                raise InputError(f"bodies ({body.name}): damping.fraction_of_critical.{DOF_NAMES[i]} = {zeta}: the body "
                                 f"has no hydrostatic restoring in {DOF_NAMES[i]}, so no critical damping; give "
                                 f"damping.linear instead") from None
            diag[i] += zeta * c
    return np.diag(diag) if np.any(diag) else None


def _coord(grp, name):
    while grp is not None:
        if name in grp:
            return np.asarray(grp[name][()], float)
        grp = grp.parent if grp.name != "/" else None
    raise KeyError(name)


def read_couplings(h5, deck, bodies: dict[str, BodyData]) -> list[HydroCoupling]:
    """Hydrodynamic pairs `/pairs/<a>__<b>/` of the interact disc file (D'_lm, P_lA of eq. 2.4).

    The file holds the coupled totals and the interaction terms alone (`interaction_*`); the
    single-body terms already come from the hydro file, so only the interaction terms are added
    (or, if a file lacks them, the totals minus the single-body blocks).
    """
    out = []
    for inter in deck.interactions:
        a, b = inter.bodies
        g = f"/pairs/{a}__{b}"
        if g not in h5:
            raise InputError(f"{h5.filename}: no group {g}; rerun `otecdyn interact`")
        grp = h5[g]
        single = {}
        for key in ("added_mass", "radiation_damping"):
            if "interaction_" + key in grp:
                single[key] = grp["interaction_" + key][()]
            else:
                total = grp[key][()]
                diag = np.zeros_like(total)
                diag[:, :6, :6] = getattr(bodies[a].component, key)
                diag[:, 6:, 6:] = getattr(bodies[b].component, key)
                single[key] = total - diag
        if "interaction_excitation_force" in grp:
            force = grp["interaction_excitation_force"][()]
        elif "excitation_force" in grp:
            force = grp["excitation_force"][()] - np.concatenate(
                [bodies[a].component.excitation_force, bodies[b].component.excitation_force], axis=-1)
        else:
            force = None
        nw = bodies[a].omega.size
        if single["added_mass"].shape != (nw, 12, 12) or (force is not None and force.shape[:2] != (nw, bodies[a].wave_direction.size)):
            raise InputError(f"{h5.filename}: {g} is on another frequency/heading grid than the hydro file; "
                             "rerun `otecdyn interact`")
        out.append(HydroCoupling(f"{a}__{b}", a, b, single["added_mass"], single["radiation_damping"], force))
    return out


def _lam(euler_deg) -> np.ndarray:
    return euler_rotation(*np.deg2rad(np.asarray(euler_deg, float)))


def _end(body_name, point, ref_points, lam) -> End:
    return End(body_name, transform(np.asarray(point) - ref_points[body_name], lam))


def member_components(deck, bodies: dict[str, BodyData]) -> list:
    """One component per `[[members]]` entry (see otecdyn/deck/members.py)."""
    refs = {n: b.reference_point for n, b in bodies.items()}
    scale = max((float(np.max(np.abs(np.diag(b.component.hydrostatic_stiffness)))) for b in bodies.values()),
                default=1.0) or 1.0
    out = []
    for m in deck.members:
        if m.kind == "spring":
            lam = _lam(m.euler_deg)
            first, second = _ends(m.bodies, m.point, m.point, refs, lam)
            out.append(LinearMember(m.name, first, second,
                                    mass=np.diag(m.mass.translation + m.mass.rotation),
                                    damping=np.diag(m.damping.translation + m.damping.rotation),
                                    stiffness=np.diag(m.stiffness.translation + m.stiffness.rotation)))
        elif m.kind == "axial_link":
            p1, p2 = np.asarray(m.points[0]), np.asarray(m.points[1])
            lam = frame_from_axis(p2 - p1)
            C, B = axial_link_matrix(m.stiffness, m.damping)
            first, second = _ends(m.bodies, p1, p2, refs, lam)
            out.append(LinearMember(m.name, first, second, damping=B, stiffness=C))
        elif m.kind in ("spud", "pin", "rigid"):
            lam = _lam(m.euler_deg)
            point = m.point if m.pin_z is None else (m.point[0], m.point[1], m.pin_z)
            first, second = _ends(m.bodies, point, point, refs, lam)
            restrained = {"spud": SPUD if m.pin_z is None else (0, 1), "rigid": RIGID}.get(m.kind, PIN)
            if m.kind == "pin":
                restrained = PIN + tuple(3 + "xyz".index(a) for a in m.restrain_rotations)
            if m.model == "constraint":
                out.append(Constraint(m.name, first, second, tuple(sorted(restrained)), scale))
            else:
                k = np.zeros(6)
                for i in restrained:
                    k[i] = m.stiffness if i < 3 else m.rotational_stiffness
                out.append(LinearMember(m.name, first, second, stiffness=np.diag(k)))
        elif m.kind == "catenary":
            body = m.bodies[0]
            line = _cat().CatenaryLine(m.length, m.weight_per_length, m.ea)
            try:
                out.append(CatenaryMember.build(m.name, body, line, m.anchor, m.fairlead, refs[body]))
            except ValueError as exc:
                raise InputError(f"members.{m.name}: {exc}") from None
        elif m.kind == "nonlinear_spring":
            lam = _lam(m.euler_deg)
            first, second = _ends(m.bodies, m.point, m.point, refs, lam)
            if m.curve is not None:
                table = np.loadtxt(m.curve, delimiter=",", comments="#", ndmin=2)
                y, f = table[:, 0], table[:, 1]
            else:
                y, f = np.asarray(m.displacement), np.asarray(m.force)
            try:
                curve = SpringCurve(y, f)
            except ValueError as exc:
                raise InputError(f"members.{m.name}.curve: {exc}") from None
            out.append(NonlinearSpringMember(m.name, first, second, curve, m.method))
        else:  # pragma: no cover - the deck's Literal forbids other kinds
            raise InputError(f"members.{m.name}: unknown kind {m.kind!r}")
    return out


def _ends(names, p1, p2, refs, lam) -> tuple[End, End]:
    """(first, second) ends: one body -> the earth is first (MACOF eq. 2.14)."""
    if len(names) == 1:
        return End(None), _end(names[0], p2, refs, lam)
    return _end(names[0], p1, refs, lam), _end(names[1], p2, refs, lam)


def run(deck, ctx) -> Path:
    from otecdyn.stages import motion_mean, motion_pipes

    pipes = motion_pipes if deck.pipes else None
    bodies: dict[str, BodyData] = {}
    if deck.bodies:
        bodies = read_bodies(ctx.open_upstream("hydro"), deck)
    grids = [(b.omega, b.wave_direction) for b in bodies.values()]
    if grids:
        omega, beta = grids[0]
        for name, (w, b) in zip(bodies, grids):
            if w.shape != omega.shape or not np.allclose(w, omega) or b.shape != beta.shape or not np.allclose(b, beta):
                raise InputError(f"body {name!r}: its hydro frequencies/headings differ from those of the first body")
    else:
        omega, beta = deck.analysis.omega_grid(), deck.analysis.headings_rad()
    comps: list = [b.component for b in bodies.values()]
    comps += [b.drag for b in bodies.values() if b.drag is not None]
    comps += [b.quadratic for b in bodies.values() if b.quadratic is not None]
    if deck.interactions:
        comps += read_couplings(ctx.open_upstream("interact"), deck, bodies)
    members = member_components(deck, bodies)
    comps += members
    pipe_comps = []
    if pipes is not None:
        pipe_comps = list(pipes.components(deck, {n: b.reference_point for n, b in bodies.items()},
                                           float(np.max(omega))))
        comps += pipe_comps
    # nothing linearized: unit waves, and [waves] is not read (nor declared)
    sea = linearization_sea(deck, omega, beta, reads_the_sea(deck))
    comps, pipe_comps = _check_current(deck, ctx, comps, pipe_comps, sea, beta)
    it = deck.analysis.iteration
    settings = IterationSettings(it.max_iterations, it.tolerance, it.relaxation, it.acceleration, it.history)
    ctx.say(f"motion: {len(comps)} components, {omega.size} frequencies x {beta.size} headings")
    def dynamics(components):
        return solve_linearized(components, omega, beta, sea, settings,
                                on_pass=lambda it, change: ctx.say(f"motion: linearization pass {it}: "
                                                                   f"relative change {change:.2g}"))

    mean = None
    if motion_mean.wanted(deck):
        solution, comps, mean = motion_mean.solve(deck, ctx, comps, omega, beta, sea, settings, dynamics,
                                                  deck.analysis.iteration.mean_position_passes)
        by_name = {c.name: c for c in comps}
        members = [by_name[m.name] for m in members]  # the lines and springs about the mean position
    else:
        solution = dynamics(comps)
    for name, x in solution.x.items():
        if not np.all(np.isfinite(x)):
            raise ComputationError(f"motion: non-finite response of {name}")
    if solution.iterations > 1 or solution.history:
        ctx.say(f"motion: linearization converged in {solution.iterations} iterations "
                f"(last relative change {solution.history[-1]:.2g})")
    with ctx.writer("motion") as w:
        write_results(w, omega, beta, bodies, members, solution, sea, settings)
        if pipes is not None:
            pipes.write(w, deck, pipe_comps, solution, omega, beta, sea, bodies=[b.component for b in bodies.values()])
        if mean is not None:
            motion_mean.write(w, deck, comps, solution, mean, omega, beta, sea)
    path = ctx.path("motion")
    if ctx.plots and bodies:
        ctx.draw("motion", "otecdyn.plots.motion:plot_raos", path, ctx.output("motion"))
        if pipes is not None:
            pipes.plots(deck, ctx, path)
        pairs = [(*i.bodies, *i.compare_bodies) for i in deck.interactions if i.compare_bodies]
        if pairs:
            ctx.draw("motion", "otecdyn.plots.interact:plot_motions", path, pairs, ctx.output)
    return path


def _current_levels(comps) -> np.ndarray:
    """z [m] of every drag point that sees the current (pipe nodes, body drag nodes)."""
    levels = [np.zeros(0)]
    for c in comps:
        if getattr(c, "current", None) is None:
            continue
        if isinstance(c, BodyDrag):
            levels.append(np.asarray(c.reference_point)[2] + np.asarray(c.position)[:, 2])
        else:
            model = getattr(c.model, "fluid", c.model)
            levels.append(np.asarray(model.z, float))
    return np.concatenate(levels)


def _check_current(deck, ctx, comps, pipe_comps, sea, beta) -> tuple[list, list]:
    """(comps, pipe_comps), unchanged; a current that no drag sees is a warning, and one across the
    waves is said. Every drag (pipes, segmented pipes, body Morison members) is the 2-D drag normal
    to its axis (`vector_drag`, :mod:`otecdyn.motion.drag_vector`), linearized about the current
    there."""
    profile = current_profile(deck.environment)
    if profile is None:
        return comps, pipe_comps
    levels = _current_levels(comps)
    if levels.size == 0:
        ctx.warn("motion", "environment.current: no pipe or drag member of the deck is in the current; "
                           "it changes nothing")
        return comps, pipe_comps
    weights = getattr(sea, "weights", None)
    for c in comps:
        if getattr(c, "current", None) is None or not hasattr(c, "vector_drag"):
            continue
        hit = crossing(profile, _current_levels([c]), beta, weights)
        if hit is not None:
            ctx.say(f"motion: {c.name}: the current ({np.rad2deg(hit[0]) % 360:g} deg at z = {hit[1]:g} m) is "
                    f"across the waves ({np.rad2deg(hit[2]) % 360:g} deg)")
    return comps, pipe_comps


def write_results(w, omega, beta, bodies, members, solution, sea, settings) -> None:
    """Bodies' RAOs, members' forces, displacements and coefficients, the iteration report."""
    w.coord("/omega", omega)
    w.coord("/wave_direction", beta)
    w.coord("/dof", np.array(DOF_NAMES))
    w.coord("/axis", np.array(["x", "y", "z"]))
    w.coord("/component", np.array(COMPONENTS))
    for name, b in bodies.items():
        w.write(f"/bodies/{name}/rao", solution.x[b.component.group])
        w.write(f"/bodies/{name}/reference_point", b.reference_point)
        for part in (b.quadratic, b.drag):  # each linearized part names its own rows
            if part is not None:
                coords, data = part.results(omega, beta, solution.states[part.name])
                for key, value in coords.items():
                    w.coord(f"/bodies/{name}/{key}", value)
                for key, value in data.items():
                    w.write(f"/bodies/{name}/{key}", value)
        if b.ikeda is not None:
            w.write(f"/bodies/{name}/ikeda_friction_damping", b.ikeda.friction)
            w.write(f"/bodies/{name}/ikeda_eddy_quadratic_damping", b.ikeda.eddy_quadratic)
            w.coord(f"/bodies/{name}/ikeda_part", np.array(IKEDA_PARTS))
            w.write(f"/bodies/{name}/ikeda_damping", b.ikeda.linear)
    for m in members:  # each member names its own rows
        data, attrs = m.results(omega, beta, solution.x, sea, solution.states.get(m.name))
        for key, value in data.items():
            w.write(f"/members/{m.name}/{key}", value)
        w.attrs(f"/members/{m.name}", **attrs)
    hist = np.asarray(solution.history if solution.history else [0.0])
    w.attrs("/", linearization_iterations=int(solution.iterations), linearization_converged=True,
            linearization_last_change=float(hist[-1]), linearization_history=hist,
            linearization_tolerance=settings.tolerance, linearization_relaxation=settings.relaxation,
            linearization_acceleration=settings.acceleration,
            linearization_sea=sea.kind)
