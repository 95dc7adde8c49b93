# Planar peg-in-hole: a rectangular peg, 20 mm wide, into a slot 20.04 mm wide, i.e.
# 20 um radial clearance (clearance ratio c = 0.002), the task of Shekhar & Khatib's
# section 4.2 in the x-y plane.
#
# What `finemotion zones data/tasks/planar_peg_in_hole.yaml` should roughly conclude:
# the position uncertainty (0.1 mm) is five times the no-contact window (about 20 um), so
# the peg cannot simply drop in; it is inside the one-point entry zone (about 0.17 mm for
# mu = 0.3 and 0.5 deg orientation uncertainty, commanded tilt about 16 deg), so the
# classification is one_point. Tilted by the full 0.5 deg, the peg would meet two-point
# contact about 4.6 mm deep, shallower than mu D (about 6 mm): expect a wedging warning.
#
# Plain numbers are SI (m, kg, rad); strings carry units. See docs/task-file.md.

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
  radius: 10.02 mm     # half-width of the slot: 20 um radial clearance
  depth: 30 mm
  chamfer: 0 mm        # a sharp mouth edge

contact:
  friction: 0.3        # Coulomb coefficient, peg on hole

uncertainty:
  position: 0.1 mm     # |dx| of the peg axis relative to the slot centre line
  orientation: 0.5 deg # tilt of the peg axis relative to the slot axis

# How the task is run: robot, controller, limits, success. All four are optional; written
# out here with their default values (docs/task-file.md says why these).
# robot: free          # or planar3r; a spatial task takes free, puma560, arm7 or a .urdf
# controller: {rate: 1000 Hz, kp_position: 400 1/s^2, kv_position: 40 1/s, force_ki: 10 1/s}
# limits: {force: 20 N, moment: 1 N m, time: 10 s}
# success: {depth: 20 mm, tilt: 0.01 rad}  # depth defaults to 2/3 of hole.depth
