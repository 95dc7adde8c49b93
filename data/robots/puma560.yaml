# Unimation PUMA 560, modified (Craig) DH, with the kinematic and inertial parameters of
#   B. Armstrong, O. Khatib, J. Burdick, "The explicit dynamic model and inertial parameters
#   of the PUMA 560 arm", Proc. IEEE ICRA 1986, pp. 510-518,
# as tabulated in Peter Corke's Robotics Toolbox (mdl_puma560akb / puma560akb). Link masses,
# centres of mass (in each link frame) and inertias about the centre of mass (link-frame
# axes). Motor (armature) inertia, gear ratios and friction are left out: this is the rigid
# arm. Link 1's mass does not appear in the paper (it cannot act: its centre of mass is on
# axis 1), only its inertia about axis 1, Izz = 0.35 kg m^2. Its Ixx and Iyy never act either
# (link 1 only ever turns about its own z); they are set here to Izz / 2, a flat disc, so that
# the inertia is one a body can have (the loader rejects Ixx = Iyy = 0 < Izz).
# Modified DH rows give alpha and a of the previous axis (alpha_{i-1}, a_{i-1}), then d_i
# and the joint offset theta_i (docs/control.md).
finemotion_robot: 1
name: puma560
source: "Armstrong, Khatib & Burdick 1986, via Corke's Robotics Toolbox mdl_puma560akb"
convention: modified
links:
  - {name: link1, joint: revolute, alpha: 0 deg, a: 0 m, d: 0 m, mass: 0 kg,
     com: [0, 0, 0], inertia: {xx: 0.175, yy: 0.175, zz: 0.35}}
  - {name: link2, joint: revolute, alpha: -90 deg, a: 0 m, d: 0.2435 m, mass: 17.4 kg,
     com: [0.068, 0.006, -0.016], inertia: {xx: 0.13, yy: 0.524, zz: 0.539}}
  - {name: link3, joint: revolute, alpha: 0 deg, a: 0.4318 m, d: -0.0934 m, mass: 4.8 kg,
     com: [0, -0.070, 0.014], inertia: {xx: 0.066, yy: 0.0125, zz: 0.066}}
  - {name: link4, joint: revolute, alpha: 90 deg, a: -0.0203 m, d: 0.4331 m, mass: 0.82 kg,
     com: [0, 0, -0.019], inertia: {xx: 1.8e-3, yy: 1.8e-3, zz: 1.3e-3}}
  - {name: link5, joint: revolute, alpha: -90 deg, a: 0 m, d: 0 m, mass: 0.34 kg,
     com: [0, 0, 0], inertia: {xx: 0.3e-3, yy: 0.3e-3, zz: 0.4e-3}}
  - {name: link6, joint: revolute, alpha: 90 deg, a: 0 m, d: 0 m, mass: 0.09 kg,
     com: [0, 0, 0.032], inertia: {xx: 0.15e-3, yy: 0.15e-3, zz: 0.04e-3}}
