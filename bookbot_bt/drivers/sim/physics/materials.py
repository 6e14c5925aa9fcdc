"""What the physics world is made of: friction pairs, densities, servo and solver constants.

MuJoCo takes a contact's friction from the geom of higher ``priority`` (the mean when
equal), so each surface gets a priority that makes the pair's coefficient the right one:
books (priority 0, paper) against books give paper on paper; boards and panels
(priority 1, wood) against a book give paper on wood; the finger pads (priority 2) against
a cover give the configured pad friction (``sim.friction``). The coefficients are the
``sim`` settings' (``paper_friction``, ``board_friction``), which the geometric world's
rules use too; the defaults here are static values from the tribology of paper: paper on
paper 0.2 to 0.4 (coated covers lower, uncoated board higher), paper on varnished wood
0.4 to 0.5.
"""

from __future__ import annotations

#: The integration step, s. Books are 0.1 to 0.4 kg; contacts are stiff at 2 ms.
TIMESTEP_S = 0.002

#: Static friction of book cover on book cover (paper on paper).
PAPER_ON_PAPER = 0.35
#: Static friction of book cover on a varnished wooden board or panel.
PAPER_ON_WOOD = 0.45
#: Torsional and rolling friction (MuJoCo's 2nd and 3rd coefficients), m.
TORSIONAL_M = 0.002
ROLLING_M = 0.0001

#: Contact priorities (see the module docstring).
PRIORITY_PAPER = 0
PRIORITY_WOOD = 1
PRIORITY_PAD = 2

#: Collision groups: the robot's geoms touch the world and its books, not each other...
GROUP_WORLD = 1
GROUP_ROBOT = 2
#: ... and the books' rounded spines touch only the robot (cheap contacts between books).
GROUP_SPINE = 4

#: Before a kinematic step the robot's geoms look for anything this near (MuJoCo's collision
#: with this margin): while nothing is, nothing can touch the robot within the step
#: (`CLEAR_STEP_S` at up to 1.5 m/s), m.
CLEARANCE_M = 0.015
CLEAR_STEP_S = 0.01

#: Thickness of the side panels, the back and the top of a shelf, m.
PANEL_M = 0.018
#: Density of the arm's links (hollow aluminium and servos), kg/m^3.
LINK_DENSITY_KGPM3 = 1200.0
#: Density of the finger plates (aluminium), kg/m^3.
FINGER_DENSITY_KGPM3 = 2700.0

#: Time constant of every contact (MuJoCo's solref; its default 20 ms lets a book thrown at
#: 3 m/s sink through an 18 mm panel), s: twice the step, the stiffest MuJoCo advises.
CONTACT_TIMECONST_S = 2 * TIMESTEP_S
#: Frictional to normal impedance ratio of the elliptic cones: MuJoCo's soft contacts let
#: loaded books creep (a leaning row slides mm/s at 1); at 20 they stand still.
IMPRATIO = 20.0
#: MuJoCo's sleep tolerance: trees slower than this (scaled velocity) fall asleep.
SLEEP_TOLERANCE = 3e-4

#: Servo stiffness: the torque of each arm joint saturates at this position error, rad.
SATURATION_ERROR_RAD = 0.02
#: Reflected rotor inertia of the arm's servos (shoulder and elbow, then wrist), kg m^2.
ARMATURE_LARGE_KGM2 = 0.05
ARMATURE_SMALL_KGM2 = 0.01
#: Damping ratio of the joint position loops.
DAMPING_RATIO = 1.0

#: The finger slides: position gain (N/m), reflected inertia of the drive (kg), damping ratio.
FINGER_KP_NPM = 2000.0
FINGER_ARMATURE_KG = 0.05
#: The gripper's continuous force limit per finger, N (the URDF's finger effort).
FINGER_FORCE_N = 20.0
