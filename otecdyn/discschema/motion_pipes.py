"""Disc-file variables of the `motion` stage for cold-water pipes (`/pipes/{pipe}/...`).

Transfer functions are complex per unit wave amplitude, x(t) = Re[X e^{i w t}]; node DOFs in
global axes (surge, sway, heave [m/m]; roll, pitch, yaw [rad/m]). Element loads are internal
loads at element mid-length (ROTEC, Paulling 1979: "stresses at the mid-length of each segment");
`end_bending_moment` and `end_stress` hold them at both ends of each element (continuous pipe).
For a segmented pipe (SEGPIP) `node` and `element` are those of its fluid-load mesh (the rigid motion
of the nodes; internal loads inside the rigid segments from their equilibrium); `segment` and `joint`
rows hold SEGPIP's own outputs.
"""

from otecdyn.discschema import Variable

_P = "/pipes/{pipe}"
_WB = ("omega", "wave_direction")

VARIABLES: tuple[Variable, ...] = (
    # coordinates
    Variable(_P + "/node", ("node",), "1", "pipe node index, 0 = top", "int"),
    Variable(_P + "/element", ("element",), "1", "tension-beam element index, 0 = top", "int"),
    Variable(_P + "/joint", ("joint",), "1", "flexible joint index, from the top", "int"),
    Variable(_P + "/mode", ("mode",), "1", "natural mode of the pipe under a fixed platform, lowest first", "int"),
    Variable(_P + "/coupled_mode", ("coupled_mode",), "1", "natural mode of platform + pipe, lowest first", "int"),
    Variable(_P + "/segment", ("segment",), "1", "rigid segment index of a segmented pipe, 0 = top", "int"),
    Variable(_P + "/rotation_axis", ("rotation_axis",), "1", "global axis (x, y, z) of a relative rotation", "str"),
    Variable(_P + "/bending_axis", ("bending_axis",), "1", "global axis a bending moment acts about (x, y)", "str"),
    Variable(_P + "/lateral", ("lateral",), "1", "horizontal direction (x, y) of a lateral quantity", "str"),
    Variable(_P + "/element_end", ("element_end",), "1", "end of an element: top, bottom", "str"),
    Variable(_P + "/stress_component", ("stress_component",), "1",
             "axial N/A, bending M c/I at the +x fibre (moment about y), at the +y fibre (about x), "
             "combined axial + bending at the +x fibre", "str"),
    # geometry and statics
    Variable(_P + "/z", ("node",), "m", "node height at the mean position (z up, 0 in the mean free surface)"),
    Variable(_P + "/distance", ("node",), "m", "node distance below the top of the pipe"),
    Variable(_P + "/element_distance", ("element",), "m", "element mid-length distance below the top"),
    Variable(_P + "/joint_distance", ("joint",), "m", "joint distance below the top"),
    Variable(_P + "/tension", ("element",), "N", "mean element tension (submerged weight below + clump)"),
    Variable(_P + "/segment_distance", ("segment",), "m",
             "distance below the top of each segment's reference point G (mid-length)"),
    Variable(_P + "/segment_length", ("segment",), "m", "length of each rigid segment"),
    # transfer functions
    Variable(_P + "/segment_rao", _WB + ("segment", "dof"), "m/m | rad/m",
             "motion of each rigid segment at its reference point G (SEGPIP) per unit wave amplitude", "complex"),
    Variable(_P + "/joint_force", _WB + ("joint", "dof"), "N/m | N*m/m",
             "dynamic force and moment of the upper segment on the lower one in each joint (Paulling eq. 16), "
             "global axes, per unit wave amplitude", "complex"),
    Variable(_P + "/joint_rotation", _WB + ("joint", "rotation_axis"), "rad/m",
             "relative rotation (lower minus upper segment) in each joint per unit wave amplitude", "complex"),
    Variable(_P + "/node_rao", _WB + ("node", "dof"), "m/m | rad/m", "node motion per unit wave amplitude", "complex"),
    Variable(_P + "/bending_moment", _WB + ("element", "bending_axis"), "N*m/m",
             "internal bending moment at element mid-length per unit wave amplitude", "complex"),
    Variable(_P + "/shear_force", _WB + ("element", "lateral"), "N/m",
             "internal shear force at element mid-length per unit wave amplitude", "complex"),
    Variable(_P + "/axial_force", _WB + ("element",), "N/m",
             "dynamic axial force (tension positive) per unit wave amplitude", "complex"),
    Variable(_P + "/torsion", _WB + ("element",), "N*m/m", "torsional moment per unit wave amplitude", "complex"),
    Variable(_P + "/stress", _WB + ("element", "stress_component"), "Pa/m",
             "dynamic stresses at element mid-length per unit wave amplitude", "complex"),
    Variable(_P + "/element_end_distance", ("element", "element_end"), "m",
             "distance of each element's top and bottom end below the pipe's top (continuous pipe)"),
    Variable(_P + "/end_bending_moment", _WB + ("element", "element_end", "bending_axis"), "N*m/m",
             "internal bending moment at both ends of each element per unit wave amplitude (continuous pipe)",
             "complex"),
    Variable(_P + "/end_stress", _WB + ("element", "element_end", "stress_component"), "Pa/m",
             "dynamic stresses at both ends of each element per unit wave amplitude (continuous pipe)", "complex"),
    Variable(_P + "/top_force", _WB + ("dof",), "N/m | N*m/m",
             "force and moment of the platform on the top node (Paulling eq. 23) per unit wave amplitude",
             "complex"),
    Variable(_P + "/hinge_rotation", _WB + ("joint", "bending_axis"), "rad/m",
             "relative rotation (lower minus upper) across each joint per unit wave amplitude", "complex"),
    Variable(_P + "/linear_drag", _WB + ("node", "lateral"), "N*s/m",
             "converged equivalent linear drag coefficient C_L at each node (Paulling eq. 3-4): the "
             "diagonal (xx, yy) of the 2x2 drag damping of the 2-D drag (per component with vector_drag off)"),
    Variable(_P + "/linear_drag_xy", _WB + ("node",), "N*s/m",
             "off-diagonal xy entry of the 2x2 linearized drag damping at each node (the 2-D drag "
             "k |u| u linearized as a whole): x force per y velocity"),
    Variable(_P + "/linear_drag_yx", _WB + ("node",), "N*s/m",
             "off-diagonal yx entry of that matrix: y force per x velocity (equal to xy in a random sea)"),
    Variable(_P + "/bottom_force", _WB + ("dof",), "N/m | N*m/m",
             "force and moment of the sea bed on the bottom node of a pinned or clamped pipe per unit wave "
             "amplitude (its penalty support)", "complex"),
    Variable(_P + "/linear_tangential_drag", _WB + ("node",), "N*s/m",
             "converged equivalent linear axial (tangential) drag coefficient at each node (Paulling eq. 3-4 "
             "on the relative axial velocity)"),
    # the mean position (decks with [environment.current] or a mean_position solve)
    Variable(_P + "/current", ("node", "lateral"), "m/s", "steady current velocity (x, y) at each fluid node"),
    Variable(_P + "/mean_drag", ("node", "lateral"), "N",
             "mean drag at each fluid node in the static solve: (1/2) rho C_D D l E[v|v|] over the sea state "
             "(random), the current's alone k U|U| (regular waves); in a current E[|u| u], k |U| U"),
    Variable(_P + "/mean_deflection", ("node", "dof"), "m | rad (translation | rotation)",
             "mean (static) displacement of each fluid node (small deflections about the vertical)"),
    Variable(_P + "/mean_bending_moment", ("element", "bending_axis"), "N*m",
             "mean internal bending moment at element mid-length (continuous pipe)"),
    Variable(_P + "/mean_stress", ("element", "stress_component"), "Pa",
             "mean stresses at element mid-length, the axial part with the mean tension (continuous pipe)"),
    Variable(_P + "/mean_top_force", ("dof",), "N | N*m (force | moment)",
             "mean force and moment of the platform on the top of the pipe"),
    # sea-state statistics (random seas only)
    Variable(_P + "/rms_bending_moment", ("element",), "N*m",
             "RMS resultant bending moment over the sea state (Paulling Fig. 7-8)"),
    Variable(_P + "/rms_lateral_deflection", ("node",), "m",
             "RMS resultant lateral deflection over the sea state (Paulling Fig. 7-8)"),
    Variable(_P + "/rms_stress", ("element", "stress_component"), "Pa", "RMS stresses over the sea state"),
    Variable(_P + "/rms_top_force", ("dof",), "N | N*m (force | moment)",
             "RMS over the sea state of the platform's force and moment on the top of the pipe"),
    Variable(_P + "/rms_end_bending_moment", ("element", "element_end"), "N*m",
             "RMS resultant bending moment at both ends of each element (continuous pipe)"),
    Variable(_P + "/rms_end_stress", ("element", "element_end", "stress_component"), "Pa",
             "RMS stresses at both ends of each element (continuous pipe)"),
    Variable(_P + "/rms_joint_moment", ("joint",), "N*m", "RMS resultant bending moment in each joint (SEGPIP)"),
    Variable(_P + "/rms_joint_rotation", ("joint",), "rad",
             "RMS resultant relative bending rotation in each joint (SEGPIP)"),
    # natural modes
    Variable(_P + "/natural_period", ("mode",), "s", "natural period of the pipe under a fixed platform"),
    Variable(_P + "/mode_direction", ("mode",), "1",
             "direction of a mode of the pipe under a fixed platform: x (lateral, x-z plane: surge and "
             "rotation about y), y (lateral, y-z plane), z (axial), torsion, or mixed (none holds 99 % of "
             "phi^T M phi); an axisymmetric pipe's lateral pair is two modes, x then y", "str"),
    Variable(_P + "/mode_shape", ("mode", "node", "dof"), "kg^-0.5 | kg^-0.5/m (translation | rotation, mass-normalized: phi^T M phi = 1)",
             "mode shape of the pipe under a fixed platform"),
    Variable(_P + "/coupled_natural_period", ("coupled_mode",), "s",
             "natural period of platform + pipe (platform added mass at the lowest analysis frequency)"),
    Variable(_P + "/coupled_mode_direction", ("coupled_mode",), "1",
             "direction of a coupled mode (as mode_direction, on the pipe and platform DOFs together)", "str"),
    Variable(_P + "/coupled_mode_shape", ("coupled_mode", "node", "dof"), "kg^-0.5 | kg^-0.5/m (translation | rotation, mass-normalized)",
             "pipe part of a coupled mode shape"),
    Variable(_P + "/coupled_platform_mode", ("coupled_mode", "dof"), "kg^-0.5 | kg^-0.5/m (translation | rotation, mass-normalized)",
             "platform part of a coupled mode shape"),
)
