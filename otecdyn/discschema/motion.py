"""Disc-file variables of the `motion` stage (`<case>.motion.h5`); see docs/discfiles.md.

Transfer functions are complex per unit wave amplitude, x(t) = Re[X e^{i w t}], phase relative
to the incident crest at the global origin. Body RAOs are about the body's reference point in
global axes (surge, sway, heave [m/m]; roll, pitch, yaw [rad/m]). Member quantities are in the
member's local frame (MACOF eq. 2.14, 2.15): `component` x, y, z are forces [N/m] / displacements
[m/m] along the local axes, rx, ry, rz moments [N*m/m] / rotations [rad/m] about them. The
linearization report is in root attributes `linearization_*` (iterations, last relative change,
history, tolerance, relaxation, acceleration = anderson | none, sea = regular | random).
"""

from otecdyn.discschema import Variable

_B = "/bodies/{body}"
_M = "/members/{member}"
_WB = ("omega", "wave_direction")
_LOCAL = "N/m | N*m/m (force along | moment about local x, y, z, per metre of wave amplitude)"
_DISP = "m/m | rad/m (translation along | rotation about local x, y, z, per metre of wave amplitude)"

VARIABLES: tuple[Variable, ...] = (
    Variable("/axis", ("axis",), "1", "Cartesian axis name (x, y, z)", "str"),
    Variable("/component", ("component",), "1",
             "member local-frame component: x, y, z (translation/force), rx, ry, rz (rotation/moment)", "str",
             dof=True),
    Variable(_M + "/component_j", ("component_j",), "1",
             "column component of a 6x6 matrix over component (a copy of component)", "str", dof=True),
    Variable(_B + "/rao", _WB + ("dof",), "m/m | rad/m (translation | rotation, per metre of wave amplitude)",
             "response amplitude operator of the body about its reference point", "complex"),
    Variable(_B + "/reference_point", ("axis",), "m", "global coordinates of the point the RAO refers to"),
    Variable(_B + "/quadratic_damping_linearized", _WB + ("dof",), "N*s/m | N*m*s/rad (translation | rotation)",
             "equivalent linear damping of the body's quadratic damping per DOF at the converged motion "
             "(Paulling eq. 3-4; constant over omega and wave_direction in random seas)"),
    Variable(_B + "/ikeda_friction_damping", ("omega",), "N*m*s/rad",
             "Ikeda's skin-friction roll damping B_F (Kato's laminar law) at rest, added to the roll-roll damping "
             "(0 at speed: see ikeda_damping)"),
    Variable(_B + "/ikeda_eddy_quadratic_damping", (), "N*m*s^2/rad^2",
             "Ikeda's eddy-making roll damping as a quadratic coefficient b_q (barge or Lewis-section formula; 0 when "
             "taken at roll_amplitude_deg), part of the roll "
             "entry of quadratic_damping_linearized"),
    Variable(_B + "/ikeda_part", ("ikeda_part",), "1",
             "Ikeda roll-damping part: friction, eddy_making, lift, bilge_keel_normal, bilge_keel_pressure", "str"),
    Variable(_B + "/ikeda_damping", _WB + ("ikeda_part",), "N*m*s/rad",
             "Ikeda's roll damping parts taken as linear damping at the roll frequency (the encounter frequency at "
             "speed), added to the roll-roll damping; eddy_making is 0 here when it is linearized with the motion"),
    Variable(_B + "/drag/node", ("node",), "1", "drag node of the body's Morison members (the hydro file's order)", "int"),
    Variable(_B + "/drag/local_direction", ("local_direction",), "1",
             "component of the relative velocity at a drag node: axial, normal_1, normal_2", "str"),
    Variable(_B + "/drag/linear_drag", _WB + ("node", "local_direction"), "N*s/m",
             "equivalent linear drag coefficient C_L per node and direction (Paulling eq. 3-4; constant over "
             "omega and wave_direction in random seas)"),
    Variable(_B + "/drag/linear_drag_12", _WB + ("node",), "N*s/m",
             "normal_1 force per normal_2 velocity of the 3x3 linearized drag at a node (the 2-D normal "
             "drag |v_n| v_n linearized as a whole)"),
    Variable(_B + "/drag/linear_drag_21", _WB + ("node",), "N*s/m",
             "normal_2 force per normal_1 velocity of that matrix (equal to the 12 entry in a random sea)"),
    Variable(_B + "/drag_damping", _WB + ("dof", "dof_j"), "N*s/m | N*s | N*m*s (by DOF pair)",
             "linearized drag damping of the body's Morison members about the reference point"),
    Variable(_M + "/force", _WB + ("component",), _LOCAL,
             "force carried by the member, V = K d in its local frame (MACOF eq. 2.14, 2.15); for exact "
             "constraints the constraint force; for catenary lines the dynamic fairlead force on the body",
             "complex"),
    Variable(_M + "/relative_displacement", _WB + ("component",), _DISP,
             "d = T_2 eta_2 - T_1 eta_1: motion of the second end relative to the first (the earth for "
             "moorings) in the local frame; for catenary lines the fairlead motion in the line frame", "complex"),
    Variable(_M + "/stiffness_matrix", ("component", "component_j"), "N/m | N | N*m (by DOF pair)",
             "C_K used (local frame; for catenary lines the 6x6 about the body reference point, global axes)"),
    Variable(_M + "/damping_matrix", ("component", "component_j"), "N*s/m | N*s | N*m*s (by DOF pair)",
             "B_K used (local frame)"),
    Variable(_M + "/mass_matrix", ("component", "component_j"), "kg | kg*m | kg*m^2 (by DOF pair)",
             "A_K used (local frame)"),
    Variable(_M + "/linearized_stiffness", _WB, "N/m",
             "equivalent linear stiffness of a non-linear spring (MACOF App. C; constant over omega and "
             "wave_direction in random seas)"),
    Variable(_M + "/swing_amplitude", _WB, "m",
             "amplitude YA of the spring's swing the linearization used (regular: a |d|; random: sqrt(2) sigma)"),
    Variable(_M + "/mean_offset", _WB, "m", "mean offset Y0 of an asymmetric spring's swing (MACOF Fig. C-4)"),
    Variable(_M + "/mean_fairlead_force", ("axis",), "N",
             "mean (static) force of a catenary line on the body, at the mean position when it is solved"),
    # the mean position ([analysis] mean_position; root attributes mean_position, mean_position_newton_steps)
    Variable(_B + "/mean_offset", ("dof",), "m | rad (translation | rotation)",
             "mean (static) displacement of the body's reference point: current drag, mean_force and "
             "mean_moment, catenary lines, springs"),
    Variable(_B + "/mean_drag_force", ("dof",), "N | N*m (force | moment)",
             "mean drag of the body's Morison members in the current about the reference point: E[v|v|] over "
             "the sea state (random), the current's alone (regular waves)"),
    Variable(_M + "/mean_tension", (), "N", "tension at the fairlead of a catenary line at the mean position"),
    Variable(_M + "/static_offset", (), "m",
             "displacement of a non-linear spring at the mean position (its curve is linearized about it)"),
)
