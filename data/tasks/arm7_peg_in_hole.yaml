# The cylinder task (cylinder_peg_in_hole.yaml) with the peg held by arm7, the 7-DOF arm with
# Panda-like kinematics (data/robots/arm7.yaml), instead of moving as a free object:
# `simulate` and `verify` run the arm's joint-space dynamics under the hybrid controller (on
# either engine), and `export-mjcf --robot` writes the arm for MuJoCo. The arm stands on the standard mount
# (docs/simulator.md, "Arms"): its base level, its ready posture pointing the flange straight
# down, the peg's top face on the flange.
#
# What to expect today: the planner's plans are made for the free object, and their gains
# do not fit the arm, and `finemotion plan` says so with the figures. `finemotion verify
# data/tasks/arm7_peg_in_hole.yaml --trials 4` gives 0 of 4, all missed without a contact
# (MuJoCo agrees, `--engine both`): the descent's force set-point pushes against the arm's
# operational-space inertia at O, 4.33 kg along z (22 times the peg's 0.2 kg), under the same
# damping, and the peg does not reach the mouth within the phase's timeout (docs/simulator.md,
# "Known limits"). The task is here for that finding, and for `export-mjcf --robot`.

finemotion: 1
task: peg_in_hole
dimension: 3

peg:
  shape: cylinder
  radius: 10 mm        # diameter 20 mm
  length: 60 mm
  mass: 0.2 kg

hole:
  shape: round
  radius: 10.02 mm
  depth: 30 mm

contact:
  friction: 0.3

uncertainty:
  position: 0.1 mm
  orientation: 0.5 deg

robot: arm7
