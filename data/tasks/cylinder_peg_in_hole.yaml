# Spatial peg-in-hole: a cylindrical peg, diameter 20 mm, into a round hole of radius
# 10.02 mm (20 um radial clearance), with a sharp mouth edge.
#
# What `finemotion zones data/tasks/cylinder_peg_in_hole.yaml` should roughly conclude:
# the same numbers as the planar task in its plane of tilt (a cylinder's diametral section
# is the planar peg): no-contact window about 20 um, one-point entry zone about 0.17 mm, so
# a 0.1 mm position uncertainty classifies one_point, with a wedging warning for a peg
# tilted by the full 0.5 deg. In 3D the one-point window is noted as approximate
# (optimistic off the plane of tilt); the verifier measures the true zone.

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
  # no chamfer: the mouth edge is sharp (chamfer defaults to 0 m)

contact:
  friction: 0.3

uncertainty:
  position: 0.1 mm     # length of the lateral offset (dx, dy) of the peg axis
  orientation: 0.5 deg # angle between the peg axis and the hole axis, any direction

# How the task is run: robot, controller, limits, success. All four are optional; written
# out here with their default values (docs/task-file.md says why these).
# robot: free          # or puma560, arm7, or a URDF file relative to this one: arms/ur5.urdf
# controller: {rate: 1 kHz, kp_orientation: 400 1/s^2, kv_orientation: 40 1/s, moment_ki: 10 1/s}
# limits: {force: 20 N, moment: 1 N m, time: 10 s}
# success: {depth: 20 mm, tilt: 0.01 rad}  # depth defaults to 2/3 of hole.depth
