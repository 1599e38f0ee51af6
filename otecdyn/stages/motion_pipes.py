"""The cold-water-pipe part of the `motion` stage: deck -> pipe components, solution -> `/pipes/<name>/`.

A `[[pipes]]` entry is a continuous tension-beam pipe (ROTEC, :class:`PipeComponent`) or, with
`model = "segmented"`, a chain of rigid segments (SEGPIP, :class:`SegmentedPipeComponent`); both hang
from the same :class:`PipeAttachment` and write the same rows, a segmented pipe also its segment and
joint rows (:func:`segmented_results`).

Called by :mod:`otecdyn.stages.motion`:

``components(deck, reference_points) -> list``
    the pipe and attachment components of every `[[pipes]]`, to be listed after the bodies
    (platform first, then the pipe nodes top to bottom keeps the system block-tridiagonal);
    `reference_points` maps a body name to its reference point [m] (the hydro file's
    `/bodies/<name>/reference_point`; missing bodies default to the origin).
``write(w, deck, comps, solution, omega, wave_direction, sea, bodies=())``
    every pipe result into the open disc writer `w` (schema: otecdyn/discschema/motion_pipes.py);
    `bodies` are the body components (for the coupled natural modes).
``sea_from_deck(deck, omega, wave_direction) -> Sea``
    re-exported from :mod:`otecdyn.stages.motion_sea`.
``plots(deck, ctx, path) -> list[Path]``
    the pipe figures (call after the disc file is written, when `ctx.plots`).
"""

from __future__ import annotations

import numpy as np

from otecdyn.deck.pipes import DEFAULTS, DOF_LABELS, diameters
from otecdyn.errors import InputError
from otecdyn.motion.pipe_component import (PipeAttachment, PipeComponent, attachment_springs, node_group_names,
                                           rigid_directions)
from otecdyn.motion.pipe_ends import BOTTOM_HELD, PipeStructuralDamping, PipeTangentialDrag, bottom_support
from otecdyn.motion.pipe_segmented import SegmentedPipeComponent
from otecdyn.motion.rigid import body_group
from otecdyn.stages.current import at as current_at
from otecdyn.stages.current import current_profile
from otecdyn.stages.motion_sea import sea_from_deck  # noqa: F401  (the pipes' callers import it from here)
from otecdyn.structure.pipe import (
    JOINT_TIED_DOFS, Joint, PipeModel, PipeProperties, assembled_matrices, build_pipe, dense, element_end_forces,
    element_stresses, end_section_loads, end_stresses, mesh, natural_modes, node_mass, section_loads,
    tie_transform,
)
from otecdyn.structure.segmented import SegmentedPipe, fluid_mesh, rigid_penalty

BENDING_AXES = np.array(["x", "y"])
STRESS_COMPONENTS = np.array(["axial", "bending_x_fibre", "bending_y_fibre", "combined_x_fibre"])


def _value(pipe, section, name):
    v = getattr(section, name, None) if section is not None else None
    if v is None:
        v = getattr(pipe, name, None)
    return DEFAULTS.get(name) if v is None else v


def element_properties(pipe, s: np.ndarray, is_joint: np.ndarray) -> PipeProperties:
    """The :class:`PipeProperties` of each beam element of a mesh (s, is_joint) of a deck pipe (SI)."""
    links = np.flatnonzero(~is_joint)
    mid = 0.5 * (s[links] + s[links + 1])
    names = ("youngs_modulus", "poisson_ratio", "density", "drag_coefficient", "added_mass_coefficient",
             "axial_added_mass_coefficient", "internal_water", "internal_water_axial")
    vals = {n: np.empty(mid.size) for n in names + ("do", "di")}
    for e, sm in enumerate(mid):
        sec = next((x for x in reversed(pipe.sections) if x.start <= sm <= x.stop), None)
        for n in names:
            vals[n][e] = _value(pipe, sec, n)
        d = diameters(sec) if sec is not None else None
        vals["do"][e], vals["di"][e] = d if d is not None else diameters(pipe)
    e_mod = vals["youngs_modulus"]
    return PipeProperties(vals["do"], vals["di"], e_mod, e_mod / (2 * (1 + vals["poisson_ratio"])), vals["density"],
                          vals["drag_coefficient"], vals["added_mass_coefficient"],
                          vals["axial_added_mass_coefficient"], vals["internal_water"], vals["internal_water_axial"])


def pipe_model(pipe, environment) -> PipeModel:
    """The discretized :class:`PipeModel` of one deck `[[pipes]]` entry (SI); for a segmented pipe, its fluid mesh."""
    breaks = sorted({b for s in pipe.sections for b in (s.start, s.stop)})
    if pipe.model == "segmented":
        seg = pipe.segmented
        s, is_joint = fluid_mesh(pipe.length, seg.count(pipe.length), seg.elements_per_segment, breaks)
        joints = tuple(Joint(float(v)) for v in s[np.flatnonzero(is_joint)])
    else:
        joints = tuple(Joint(j.at, j.rotational_stiffness, j.rotational_damping) for j in pipe.joints)
        s, is_joint = mesh(pipe.length, pipe.elements, breaks, joints)
    props = element_properties(pipe, s, is_joint)
    x, y, z = pipe.attachment.point
    try:
        return build_pipe(x, y, z, s, is_joint, props, joints, pipe.clump.mass, pipe.clump.submerged_weight,
                          pipe.clump.added_mass, environment.water_density, environment.gravity,
                          top_tension=getattr(pipe, "top_tension", None))
    except ValueError as exc:
        raise InputError(f"pipe {pipe.name!r}: {exc}") from exc


def segmented_model(pipe, environment, omega_max: float | None = None) -> SegmentedPipe:
    """The :class:`SegmentedPipe` of a deck pipe with `model = "segmented"` (joint penalties for
    `rigid`, scaled to the pipe at the highest frequency `omega_max`)."""
    seg = pipe.segmented
    fluid = pipe_model(pipe, environment)
    nj = len(fluid.joints)
    probe = SegmentedPipe(fluid, np.zeros((nj, 6)), np.zeros((nj, 6)))
    pen = rigid_penalty(probe, omega_max)
    k = np.array([pen[i] if d in seg.rigid else seg.stiffness()[i] for i, d in enumerate(DOF_LABELS)])
    b = np.asarray(seg.damping(), float)
    return SegmentedPipe(fluid, np.tile(k, (nj, 1)), np.tile(b, (nj, 1)), seg.flange_area, seg.flange_drag_coefficient)


def components(deck, reference_points: dict | None = None, omega_max: float | None = None) -> list:
    """Pipe and attachment components for every pipe of the deck (see the module docstring).

    Penalty springs (rigid attachment and segment-joint directions) are scaled to each pipe's
    stiffness and its mass at `omega_max` [rad/s], the highest analysis frequency (default: the
    deck's `[analysis]` grid's).
    """
    reference_points = reference_points or {}
    if omega_max is None:
        omega_max = float(np.max(deck.analysis.omega_grid()))
    out = []
    depth = deck.environment.depth_m
    profile = current_profile(deck.environment)
    for pipe in deck.pipes:
        if pipe.model == "segmented":
            sp = segmented_model(pipe, deck.environment, omega_max)
            model = sp.fluid
            comp = SegmentedPipeComponent(pipe.name, sp, depth, deck.environment.gravity, pipe.drag,
                                          current_at(profile, model.z))
            top_group, offset = comp.owns[0].name, (0.0, 0.0, 0.5 * float(sp.segment_length[0]))
        else:
            model = pipe_model(pipe, deck.environment)
            comp = PipeComponent(pipe.name, model, depth, deck.environment.gravity, pipe.drag,
                                 current_at(profile, model.z))
            top_group, offset = node_group_names(pipe.name, model.n_nodes)[0], (0.0, 0.0, 0.0)
        if np.isfinite(depth) and model.z[-1] < -depth:
            raise InputError(f"pipe {pipe.name!r}: its bottom (z = {model.z[-1]:.1f} m) is below the sea bed "
                             f"(depth {depth:.1f} m)")
        att = pipe.attachment
        overrides = [None, None, att.heave_stiffness if att.kind == "heave_compensated" else None] \
            + [att.gimbal_stiffness if att.kind != "rigid" else None] * 2 + [None]
        k1, b1 = attachment_springs(att.kind, model, stiffness=overrides,
                                    damping=[None, None, att.heave_damping] + [att.gimbal_damping] * 2 + [None],
                                    omega_max=omega_max)
        rigid = rigid_directions(att.kind, overrides)
        ref = np.asarray(reference_points.get(att.body, (0.0, 0.0, 0.0)), float)
        point = tuple(np.asarray(att.point, float) - ref)
        out.append(PipeAttachment(f"{pipe.name}:attachment", top_group,
                                  body_group(att.body) if att.body else None, point, k1, b1, rigid, node_offset=offset))
        out.append(comp)
        if pipe.model != "segmented":
            out += end_components(pipe, model, comp, depth, deck.environment.gravity, omega_max)
    return out


def end_components(pipe, model: PipeModel, comp: PipeComponent, depth: float, gravity: float,
                   omega_max: float | None) -> list:
    """The bottom support, structural damping and tangential drag of a continuous deck pipe (if any)."""
    groups = tuple(g.name for g in comp.owns)
    out = []
    support = bottom_support(f"{pipe.name}:bottom", groups[-1], pipe.bottom, model, omega_max)
    if support is not None:
        out.append(support)
    sd = pipe.structural_damping
    if sd is not None:
        out.append(PipeStructuralDamping(f"{pipe.name}:structural_damping", model, groups,
                                         alpha=getattr(sd, "alpha", 0.0), beta=getattr(sd, "beta", 0.0),
                                         loss_factor=getattr(sd, "loss_factor", 0.0)))
    if pipe.tangential_drag_coefficient:
        out.append(PipeTangentialDrag(f"{pipe.name}:tangential_drag", model, groups, pipe.tangential_drag_coefficient,
                                      depth, gravity))
    return out


def _platform_motion(att: PipeAttachment, x: dict, shape) -> np.ndarray | None:
    return None if att.platform is None else x[att.platform]


def write(w, deck, comps, solution, omega, wave_direction, sea, bodies=()) -> None:
    """Write every pipe's results under `/pipes/<name>/` (see the schema rows)."""
    omega = np.asarray(omega, float)
    by_name = {c.name: c for c in comps}
    for pipe in deck.pipes:
        comp: PipeComponent = by_name[pipe.name]
        att: PipeAttachment = by_name[f"{pipe.name}:attachment"]
        g = f"/pipes/{pipe.name}"
        if isinstance(comp, SegmentedPipeComponent):
            _write_segmented(w, g, pipe, comp, att, solution, omega, wave_direction, sea, bodies)
            continue
        model = comp.model
        x = comp.node_motion(solution.x)
        ends = element_end_forces(model, x, comp.inertia_fixed_end(omega, wave_direction))
        loads = section_loads(model, ends)
        stress = element_stresses(model, loads)
        top = att.force_on_top_node(omega, x[..., 0, :], None if att.platform is None else solution.x[att.platform])
        _write_node_rows(w, g, model, omega, wave_direction, x, loads, stress, top)
        end_loads = end_section_loads(model, ends)
        end_stress = end_stresses(model, end_loads)
        w.coord(f"{g}/element_end", np.array(["top", "bottom"]))
        w.write(f"{g}/element_end_distance", np.stack([model.s[model.element_link], model.s[model.element_link + 1]], -1))
        w.write(f"{g}/end_bending_moment", end_loads["bending_moment"])
        w.write(f"{g}/end_stress", end_stress)
        if model.joints:
            w.coord(f"{g}/joint", np.arange(len(model.joints)))
            jl = model.joint_links
            w.write(f"{g}/joint_distance", model.s[jl])
            w.write(f"{g}/hinge_rotation", x[..., jl + 1, 3:5] - x[..., jl, 3:5])
        state = solution.states.get(pipe.name)
        if state is not None:
            grid = (omega.size, len(wave_direction))
            if state.ndim == 5:  # a 2x2 drag damping per node (the 2-D drag)
                w.write(f"{g}/linear_drag", np.broadcast_to(np.diagonal(state, 0, -2, -1), grid + state.shape[2:4]))
                w.write(f"{g}/linear_drag_xy", np.broadcast_to(state[..., 0, 1], grid + state.shape[2:3]))
                w.write(f"{g}/linear_drag_yx", np.broadcast_to(state[..., 1, 0], grid + state.shape[2:3]))
            else:
                w.write(f"{g}/linear_drag", np.broadcast_to(state, grid + state.shape[2:]))
        bottom = by_name.get(f"{pipe.name}:bottom")
        if bottom is not None:
            w.write(f"{g}/bottom_force", bottom.force_on_top_node(omega, x[..., -1, :], None))
        tangential = solution.states.get(f"{pipe.name}:tangential_drag")
        if tangential is not None:
            w.write(f"{g}/linear_tangential_drag",
                    np.broadcast_to(tangential, (omega.size, len(wave_direction)) + tangential.shape[2:]))
        w.attrs(g, drag_iterations=int(solution.iterations), attachment=pipe.attachment.kind, bottom=pipe.bottom,
                n_nodes=int(model.n_nodes), n_elements=int(model.n_elements))
        if getattr(sea, "kind", "") == "random":
            _write_rms(w, g, sea, loads, x, stress, top)
            m = _rms(sea, end_loads["bending_moment"])
            w.write(f"{g}/rms_end_bending_moment", np.sqrt(np.sum(m**2, axis=-1)))
            w.write(f"{g}/rms_end_stress", _rms(sea, end_stress))
        # Natural modes: the pipe under a fixed platform, and coupled to its platform.
        if pipe.modes:
            _write_modes(w, g, comp, att, pipe.modes, bodies, omega, pipe.bottom)


def _write_node_rows(w, g, model, omega, wave_direction, x, loads, stress, top) -> None:
    """The rows every pipe has, continuous or segmented: the fluid nodes and elements, their
    motions, internal loads and stresses, and the platform's force on the top."""
    w.coord(f"{g}/node", np.arange(model.n_nodes))
    w.coord(f"{g}/element", np.arange(model.n_elements))
    w.coord(f"{g}/bending_axis", BENDING_AXES)
    w.coord(f"{g}/lateral", np.array(["x", "y"]))
    w.coord(f"{g}/stress_component", STRESS_COMPONENTS)
    w.coord(f"{g}/omega", omega)
    w.coord(f"{g}/wave_direction", np.asarray(wave_direction, float))
    w.coord(f"{g}/dof", np.array(list(DOF_LABELS)))
    w.write(f"{g}/z", model.z)
    w.write(f"{g}/distance", model.s)
    w.write(f"{g}/element_distance", model.element_s)
    w.write(f"{g}/tension", model.tension)
    w.write(f"{g}/node_rao", x)
    for name in ("bending_moment", "shear_force", "axial_force", "torsion"):
        w.write(f"{g}/{name}", loads[name])
    w.write(f"{g}/stress", stress)
    w.write(f"{g}/top_force", top)


def _rms(sea, tf: np.ndarray) -> np.ndarray:
    """RMS over the sea state of a transfer function [nw, nbeta, ...] (Paulling eq. 31-32)."""
    wts = np.asarray(sea.weights, float)
    ww = wts.reshape(wts.shape + (1,) * (tf.ndim - 2))
    return np.sqrt(np.sum(np.abs(tf) ** 2 * ww, axis=(0, 1)))


def _write_rms(w, g, sea, loads, x, stress, top=None) -> None:
    if top is not None:
        w.write(f"{g}/rms_top_force", _rms(sea, top))
    m = _rms(sea, loads["bending_moment"])
    w.write(f"{g}/rms_bending_moment", np.sqrt(np.sum(m**2, axis=-1)))
    d = _rms(sea, x[..., :2])
    w.write(f"{g}/rms_lateral_deflection", np.sqrt(np.sum(d**2, axis=-1)))
    w.write(f"{g}/rms_stress", _rms(sea, stress))


def segmented_results(comp: SegmentedPipeComponent, att: PipeAttachment, solution, omega, wave_direction) -> dict:
    """SEGPIP's outputs (Paulling p. 1648) from a solution: segment motions, joint forces and relative
    rotations, the platform's force on the top segment, and the internal loads at the fluid elements'
    mid-lengths (inside the rigid segments, from their equilibrium)."""
    from otecdyn.motion.pipe_segmented import internal_loads
    from otecdyn.structure.segmented import joint_forces, joint_relative_motion

    sp = comp.model
    xs = comp.segment_motion(solution.x)
    top = att.force_on_top_node(omega, xs[..., 0, :], None if att.platform is None else solution.x[att.platform])
    jf = joint_forces(sp, omega, xs)
    end_force = np.concatenate([top[..., None, :], jf], axis=-2)
    state = solution.states.get(comp.name)
    loads = internal_loads(comp, omega, wave_direction, xs, end_force, state, sp.fluid.element_s)
    return {"segment_rao": xs, "top_force": top, "joint_force": jf,
            "joint_rotation": joint_relative_motion(sp, xs)[..., 3:6], "node_rao": comp.fluid_node_motion(solution.x),
            "loads": loads, "stress": element_stresses(sp.fluid, loads), "state": state}


def _write_segmented(w, g, pipe, comp: SegmentedPipeComponent, att, solution, omega, wave_direction, sea,
                     bodies=()) -> None:
    sp = comp.model
    model = sp.fluid
    r = segmented_results(comp, att, solution, omega, wave_direction)
    loads, x = r["loads"], r["node_rao"]
    _write_node_rows(w, g, model, omega, wave_direction, x, loads, r["stress"], r["top_force"])
    w.coord(f"{g}/segment", np.arange(sp.n_segments))
    w.write(f"{g}/segment_distance", sp.centroid_distance)
    w.write(f"{g}/segment_length", sp.segment_length)
    w.write(f"{g}/segment_rao", r["segment_rao"])
    if sp.n_joints:
        w.coord(f"{g}/joint", np.arange(sp.n_joints))
        w.coord(f"{g}/rotation_axis", np.array(["x", "y", "z"]))
        w.write(f"{g}/joint_distance", sp.segment_bottom[:-1])
        w.write(f"{g}/joint_force", r["joint_force"])
        w.write(f"{g}/hinge_rotation", r["joint_rotation"][..., :2])
        w.write(f"{g}/joint_rotation", r["joint_rotation"])
    state = r["state"]
    if state is not None:
        grid = (omega.size, len(wave_direction)) + state.shape[2:3]
        if state.ndim == 5:  # a 3x3 drag per node (the 2-D lateral drag): its lateral block
            w.write(f"{g}/linear_drag", np.broadcast_to(np.diagonal(state, 0, -2, -1)[..., :2], grid + (2,)))
            w.write(f"{g}/linear_drag_xy", np.broadcast_to(state[..., 0, 1], grid))
            w.write(f"{g}/linear_drag_yx", np.broadcast_to(state[..., 1, 0], grid))
        else:
            w.write(f"{g}/linear_drag", np.broadcast_to(state[..., :2], grid + (2,)))
    w.attrs(g, drag_iterations=int(solution.iterations), attachment=pipe.attachment.kind, model="segmented",
            n_nodes=int(model.n_nodes), n_elements=int(model.n_elements), n_segments=int(sp.n_segments))
    if pipe.modes:
        wn, shapes, labels = segmented_modes(comp, att, pipe.modes, with_directions=True)
        w.coord(f"{g}/mode", np.arange(wn.size))
        w.write(f"{g}/mode_direction", labels)
        w.write(f"{g}/natural_period", 2 * np.pi / wn)
        nodes = np.einsum("nab,mnb->mna", sp.node_transforms(), shapes[:, sp.segment_of_node, :])
        w.write(f"{g}/mode_shape", nodes)
        body = next((b for b in bodies if getattr(b, "group", None) == att.platform), None)
        if body is not None:
            wn, shapes, labels = segmented_modes(comp, att, pipe.modes, body, omega, with_directions=True)
            w.coord(f"{g}/coupled_mode", np.arange(wn.size))
            w.write(f"{g}/coupled_mode_direction", labels)
            w.write(f"{g}/coupled_natural_period", 2 * np.pi / wn)
            nodes = np.einsum("nab,mnb->mna", sp.node_transforms(), shapes[:, 1:, :][:, sp.segment_of_node, :])
            w.write(f"{g}/coupled_mode_shape", nodes)
            w.write(f"{g}/coupled_platform_mode", shapes[:, 0, :])
    if getattr(sea, "kind", "") == "random":
        _write_rms(w, g, sea, loads, x, r["stress"], r["top_force"])
        if sp.n_joints:
            jm = _rms(sea, r["joint_force"][..., 3:5])
            w.write(f"{g}/rms_joint_moment", np.sqrt(np.sum(jm**2, axis=-1)))
            jr = _rms(sea, r["joint_rotation"][..., :2])
            w.write(f"{g}/rms_joint_rotation", np.sqrt(np.sum(jr**2, axis=-1)))


def segmented_modes(comp: SegmentedPipeComponent, att: PipeAttachment, count: int, body=None,
                    omega=None, with_directions: bool = False) -> tuple[np.ndarray, ...]:
    """Natural frequencies [rad/s] and mass-normalized shapes of a segmented pipe (and, with
    `with_directions`, each mode's direction, :func:`mode_directions`).

    Under a fixed platform: shapes [mode, segment, 6]; with `body` (the platform component, its
    added mass at the lowest of `omega`): coupled, shapes [mode, 1 + segment, 6], platform first.
    Joints and rigid attachment directions are their penalty springs (their cost in the lowest
    frequencies is ~1e-5 relative: tests/test_pipe_segmented.py).
    """
    from otecdyn.structure.segmented import chain_matrices

    kd, ko, md, _ = chain_matrices(comp.model)
    k, m = dense(kd, ko), dense(md, np.zeros_like(ko))
    if body is None:
        fixed = PipeAttachment(att.name, att.top_node, None, att.point, att.stiffness, att.damping, att.rigid,
                               node_offset=att.node_offset)
        k[:6, :6] += fixed.matrices()[0]
    else:
        blk = body.blocks(np.asarray(omega, float)[:1], np.zeros(1), None)
        mb = np.asarray(blk.mass)
        mb = mb[0] if mb.ndim == 3 else mb
        kb = np.asarray(blk.stiffness) if blk.stiffness is not None else np.zeros((6, 6))
        big_k, big_m = np.zeros((k.shape[0] + 6,) * 2), np.zeros((k.shape[0] + 6,) * 2)
        big_k[6:, 6:], big_m[6:, 6:] = k, m
        big_k[:6, :6] += np.real(kb)
        big_m[:6, :6] += np.real(mb)
        big_k[:12, :12] += att.matrices()[0]
        k, m = big_k, big_m
    m = 0.5 * (m + m.T)
    wn, shapes = natural_modes(0.5 * (k + k.T), m, count=count, min_omega=1e-3)
    shapes, labels = mode_directions(wn, shapes, m)
    return (wn, shapes.reshape(wn.size, -1, 6), labels) if with_directions else (wn, shapes.reshape(wn.size, -1, 6))


def _ties(comp: PipeComponent, offset: int, platform: tuple[np.ndarray, list[int]] | None) -> dict:
    """Exact ties replacing the penalties: joint pairs, and rigid attachment directions."""
    ties: dict[int, dict[int, float]] = {}
    for link in comp.model.joint_links:
        for d in JOINT_TIED_DOFS:
            ties[offset + 6 * (int(link) + 1) + d] = {offset + 6 * int(link) + d: 1.0}
    if platform is not None:
        dmat, rigid = platform
        for i in rigid:
            ties[offset + i] = {j: float(dmat[i, j]) for j in range(6) if dmat[i, j] != 0}
    return ties


def pipe_alone_matrices(comp: PipeComponent, att: PipeAttachment, bottom: str = "free"
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """K, M of the pipe hanging from a fixed platform, and T (x = T q) of its exact constraints.

    The penalty springs (joints, rigid attachment directions, a pinned or clamped bottom) are
    replaced by the constraints they stand for: a rigid direction holds the top node, a joint ties
    its two nodes, the bottom kind holds the bottom node's DOFs (`BOTTOM_HELD`).
    """
    kd, ko, _ = assembled_matrices(comp.model, joint_penalty=False)
    rigid = att.rigid
    kd = kd.copy()
    kd[0] += np.diag([0.0 if i in rigid else k for i, k in enumerate(att.stiffness)])
    k, m = dense(kd, ko), dense(node_mass(comp.model), np.zeros_like(ko))
    ties = _ties(comp, 0, None)
    t = tie_transform(k.shape[0], ties)
    keep = np.ones(t.shape[1], bool)
    free = np.setdiff1d(np.arange(k.shape[0]), sorted(ties))
    keep[[int(np.flatnonzero(free == i)[0]) for i in rigid]] = False  # held by the fixed platform
    last = 6 * (comp.model.n_nodes - 1)
    keep[[int(np.flatnonzero(free == last + i)[0]) for i in BOTTOM_HELD[bottom]]] = False  # held by the sea bed
    return k, m, t[:, keep]


def coupled_matrices(comp: PipeComponent, att: PipeAttachment, body, omega: np.ndarray, bottom: str = "free"):
    """K, M of platform + pipe and T (x = T q); the platform's added mass at the lowest frequency;
    a pinned or clamped bottom holds the bottom node's DOFs exactly."""
    kd, ko, _ = assembled_matrices(comp.model, joint_penalty=False)
    blk = body.blocks(omega[:1], np.zeros(1), None)
    mb = np.asarray(blk.mass)
    mb = mb[0] if mb.ndim == 3 else mb
    kb = np.asarray(blk.stiffness) if blk.stiffness is not None else np.zeros((6, 6))
    rigid = att.rigid
    soft = PipeAttachment(att.name, att.top_node, att.platform, att.point,
                          tuple(0.0 if i in rigid else k for i, k in enumerate(att.stiffness)), att.damping)
    ka, _ = soft.matrices()
    n = comp.model.n_nodes
    k = np.zeros((6 * (n + 1),) * 2)
    m = np.zeros_like(k)
    k[6:, 6:] = dense(kd, ko)
    m[6:, 6:] = dense(node_mass(comp.model), np.zeros_like(ko))
    k[:6, :6] += np.real(kb)
    m[:6, :6] += np.real(mb)
    k[:12, :12] += ka
    t = tie_transform(k.shape[0], _ties(comp, 6, (att.transform, list(rigid))))
    if BOTTOM_HELD[bottom]:
        rows = 6 * n + np.asarray(BOTTOM_HELD[bottom])  # the bottom node's DOFs are never tied: own columns
        t = t[:, ~np.any(t[rows] != 0, axis=0)]
    return 0.5 * (k + k.T), 0.5 * (m + m.T), t


def _modes(k, m, t, count):
    """Natural modes of K, M under x = T q (exact constraints), shapes back in x, and each
    mode's direction (:func:`mode_directions`)."""
    from scipy.sparse import csr_matrix

    ts = csr_matrix(t)  # T is the identity but for a few ties: sparse products, not (6n)^3 dense ones
    def reduce(a):  # T^t A T = ((T^t A) T)... as T^t (T^t A)^t transposed back
        return (ts.T @ (ts.T @ a).T).T

    w, q = natural_modes(reduce(k), reduce(m), count=count, min_omega=1e-3)
    # directions from the shapes in x (6 DOFs a node): q loses the held DOFs of a gimbal top or a
    # pinned bottom, so its entries no longer fall in groups of 6; phi^t M phi is the same in both
    shapes, labels = mode_directions(w, (ts @ q.T).T, m)
    return w, shapes, labels


MODE_DIRECTION_DOFS = {"x": (0, 4), "y": (1, 3), "z": (2,), "torsion": (5,)}
"""DOFs of each mode direction: "x" lateral in the x-z plane (surge and the rotation about y),
"y" lateral in the y-z plane (sway and the rotation about x), "z" axial (heave), "torsion" (yaw)."""


def mode_directions(wn: np.ndarray, shapes: np.ndarray, m: np.ndarray, rtol: float = 1e-6,
                    dominant: float = 0.99) -> tuple[np.ndarray, np.ndarray]:
    """(shapes, direction per mode): degenerate pairs turned into their x- and y-plane modes.

    shapes (n_modes, n_dof) with 6-DOF groups, mass-normalized in `m` (n_dof, n_dof). A pair of
    equal frequencies (within `rtol`, an axisymmetric pipe's lateral pair, which an eigensolver
    returns as any two orthogonal combinations) is rotated, keeping it M-orthonormal, to the
    principal axes of its x-plane share phi_x^T M phi_x (x first). Each mode's direction is the
    one of MODE_DIRECTION_DOFS holding at least `dominant` of phi^T M phi, else "mixed".
    """
    shapes = np.array(shapes, float, copy=True)
    n_dof = shapes.shape[1]
    masks = {d: np.isin(np.arange(n_dof) % 6, dofs) for d, dofs in MODE_DIRECTION_DOFS.items()}

    def share(a, b, mask):  # a^T M_mask b, M restricted to the mask's rows and columns
        return a[..., mask] @ m[np.ix_(mask, mask)] @ b[..., mask].T

    i = 0
    while i + 1 < wn.size:
        if abs(wn[i + 1] - wn[i]) <= rtol * abs(wn[i]):
            pair = shapes[i:i + 2]
            ex = share(pair, pair, masks["x"])
            _, rot = np.linalg.eigh(0.5 * (ex + ex.T))
            shapes[i:i + 2] = rot[:, ::-1].T @ pair  # the larger x share first
            i += 2
        else:
            i += 1
    labels = []
    for phi in shapes:
        total = float(phi @ m @ phi)
        fractions = {d: float(share(phi, phi, mk)) / total for d, mk in masks.items()}
        best = max(fractions, key=fractions.get)
        labels.append(best if fractions[best] >= dominant else "mixed")
    return shapes, np.array(labels)


def _write_modes(w, g, comp, att, count, bodies, omega, bottom="free"):
    wn, shapes, labels = _modes(*pipe_alone_matrices(comp, att, bottom), count)
    w.coord(f"{g}/mode", np.arange(wn.size))
    w.write(f"{g}/mode_direction", labels)
    w.write(f"{g}/natural_period", 2 * np.pi / wn)
    w.write(f"{g}/mode_shape", shapes.reshape(wn.size, -1, 6))
    body = next((b for b in bodies if getattr(b, "group", None) == att.platform), None)
    if body is None:
        return
    wn, shapes, labels = _modes(*coupled_matrices(comp, att, body, omega, bottom), count)
    w.coord(f"{g}/coupled_mode", np.arange(wn.size))
    w.write(f"{g}/coupled_mode_direction", labels)
    w.write(f"{g}/coupled_natural_period", 2 * np.pi / wn)
    w.write(f"{g}/coupled_mode_shape", shapes[:, 6:].reshape(wn.size, -1, 6))
    w.write(f"{g}/coupled_platform_mode", shapes[:, :6])


def plots(deck, ctx, path) -> None:
    """The pipe figures beside the disc files (RMS along the pipe, Paulling Fig. 7-8; mode shapes)."""
    ctx.draw("motion", "otecdyn.plots.pipes:plot_all", path, [p.name for p in deck.pipes], ctx.output)
