# planar3r: a planar 3R arm in the x-y plane (joint axes along z), the robot of the planar
# peg-in-hole tasks (paper: m0 = n = 3). Standard DH; each link is a uniform rod of length a
# along its link frame's x axis, whose frame sits at the rod's far end, so the centre of mass
# is at (-a/2, 0, 0) and the inertia about it is m a^2 / 12 about y and z (a thin rod: 0
# about its own axis). The dimensions are a documented choice for tests and examples, not a
# particular product. Planar: gravity defaults to -9.81 m/s^2 along -y.
finemotion_robot: 1
name: planar3r
source: "finemotion test arm: uniform rods 0.4 m / 2 kg, 0.3 m / 1.5 kg, 0.1 m / 0.5 kg"
convention: standard
links:
  - {name: link1, joint: revolute, a: 0.4 m, mass: 2 kg, com: [-0.2, 0, 0],
     inertia: {xx: 0, yy: 0.026666666666666667, zz: 0.026666666666666667}}
  - {name: link2, joint: revolute, a: 0.3 m, mass: 1.5 kg, com: [-0.15, 0, 0],
     inertia: {xx: 0, yy: 0.01125, zz: 0.01125}}
  - {name: link3, joint: revolute, a: 0.1 m, mass: 0.5 kg, com: [-0.05, 0, 0],
     inertia: {xx: 0, yy: 0.00041666666666666666, zz: 0.00041666666666666666}}
