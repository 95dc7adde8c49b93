# The planar peg-in-hole task (data/tasks/planar_peg_in_hole.yaml) at 3.75 um of radial
# clearance, the zone map's tightest column, with the position uncertainty (23 um) of its
# lowest row: two contacts on each wall of the slot once the peg is in, their lever arms a
# micrometre apart. tests/sim/rollout_test.cc runs planar_3um75_one_point.json on it (that
# plan is `finemotion plan` of this file with --strategy one_point).

finemotion: 1          # task file format version
task: peg_in_hole
dimension: 2           # planar: the peg moves in x-y and turns about z

peg:
  shape: rectangle     # the planar peg; `radius` is its half-width
  radius: 10 mm
  length: 60 mm        # along the peg axis
  mass: 0.2 kg

hole:
  shape: slot          # the planar hole a rectangle goes into
  radius: 10.00375 mm  # 3.75 um radial clearance
  depth: 30 mm
  chamfer: 0 mm        # a sharp mouth edge

contact:
  friction: 0.3        # Coulomb coefficient, peg on hole

uncertainty:
  position: 0.023 mm   # |dx| of the peg axis relative to the slot centre line
  orientation: 0.5 deg # tilt of the peg axis relative to the slot axis

# How the task is run: robot, controller, limits, success. All four are optional; written
# out here with their default values (docs/task-file.md says why these).
# robot: free          # or planar3r; a spatial task takes free, puma560, arm7 or a .urdf
# controller: {rate: 1000 Hz, kp_position: 400 1/s^2, kv_position: 40 1/s, force_ki: 10 1/s}
# limits: {force: 20 N, moment: 1 N m, time: 10 s}
# success: {depth: 20 mm, tilt: 0.01 rad}  # depth defaults to 2/3 of hole.depth
