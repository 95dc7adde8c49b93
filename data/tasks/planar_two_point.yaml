# Planar peg-in-hole beyond the one-point zone: a 20 mm peg into a 20.1 mm slot (50 um radial
# clearance) whose mouth has a 1 mm chamfer, with 0.5 mm of position uncertainty — more than
# three times the one-point entry zone (about 0.13 mm for mu = 0.15 and 0.5 deg orientation
# uncertainty). The chamfer brings the tip into the bore; what remains is two-point contact
# (the paper's Fig. 4). Tilted by at most 0.5 deg, the peg meets it at least 11 mm deep,
# past mu D (at most 4 mm), so a reference point O inside the two-point zone can turn the
# peg upright for every contact reaction.
#
# What `finemotion plan data/tasks/planar_two_point.yaml` should conclude: strategy
# two_point, O on the peg a few millimetres up its axis, with a positive worst-case moment
# margin over the orientation uncertainty and the friction range, larger than the margin of
# the O that is best for the nominal contact alone.
#
# Plain numbers are SI (m, kg, rad); strings carry units. See docs/task-file.md.

finemotion: 1
task: peg_in_hole
dimension: 2

peg:
  shape: rectangle
  radius: 10 mm        # half-width
  length: 60 mm
  mass: 0.2 kg

hole:
  shape: slot
  radius: 10.05 mm     # half-width: 50 um radial clearance
  depth: 30 mm
  chamfer: 1 mm        # horizontal width of each chamfer face at the mouth
  chamfer_angle: 45 deg

contact:
  friction: [0.15, 0.2]  # a range: the plan must hold for any value in it

uncertainty:
  position: 0.5 mm
  orientation: 0.5 deg
