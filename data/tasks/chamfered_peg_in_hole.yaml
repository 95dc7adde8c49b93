# Spatial peg-in-hole with a chamfered hole: the cylinder of cylinder_peg_in_hole.yaml
# (radius 10 mm, 20 um radial clearance), the hole's mouth chamfered 1 mm wide at 45 deg,
# and a much coarser position estimate (0.8 mm) - the case chamfers are made for.
#
# What `finemotion zones data/tasks/chamfered_peg_in_hole.yaml` should roughly conclude:
# at the sharp bore edge 0.8 mm is far outside the one-point entry zone (about 0.17 mm), so
# the bore alone classifies two_point; but the chamfer captures the peg (capture window =
# chamfer width + radial clearance, about 1.02 mm >= 0.8 mm) and the peg slides down the
# chamfer face (tan 45 deg = 1 > mu = 0.3). The report lists the chamfer apart from the
# zones, which are those of the sharp bore edge.

finemotion: 1
task: peg_in_hole
dimension: 3

peg:
  shape: cylinder
  radius: 10 mm
  length: 60 mm
  mass: 0.2 kg

hole:
  shape: round
  radius: 10.02 mm     # the bore below the chamfer
  depth: 30 mm         # from the top surface to the bottom, chamfer included
  chamfer: 1 mm        # horizontal width of the chamfer at the mouth
  chamfer_angle: 45 deg  # chamfer face from the top surface (45 deg is also the default)

contact:
  friction: 0.3

uncertainty:
  position: 0.8 mm
  orientation: 0.5 deg
