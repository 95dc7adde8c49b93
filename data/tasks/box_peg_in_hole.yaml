# Spatial peg-in-hole with square sections: a box peg of half-width 10 mm (20 mm square)
# into a square hole of half-width 10.05 mm (50 um clearance per side).
#
# What `finemotion zones data/tasks/box_peg_in_hole.yaml` should roughly conclude: the
# no-contact window is about 15 um (a box must also fit under a rotation about its axis),
# the one-point entry zone about 0.19 mm for mu = 0.2 and 0.2 deg, so 0.1 mm classifies
# one_point. The box fits the hole for rotations about its axis up to about 0.29 deg, more
# than the 0.2 deg uncertainty, so no yaw warning; a peg tilted by 0.2 deg meets two-point
# contact far deeper than mu D (about 4 mm), so no wedging warning either.

finemotion: 1
task: peg_in_hole
dimension: 3

peg:
  shape: box           # square section; `radius` is the half-width of a side
  radius: 10 mm
  length: 60 mm
  mass: 0.2 kg

hole:
  shape: square
  radius: 10.05 mm     # half-width of the square hole
  depth: 30 mm

contact:
  friction: 0.2

uncertainty:
  position: 0.1 mm
  orientation: 0.2 deg # bounds the tilt and also the rotation about the peg axis
