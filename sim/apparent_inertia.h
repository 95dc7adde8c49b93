#pragma once
// The inertia a force or a moment at the peg meets, held by an arm and alone: what tells how
// far a plan made for the free object (the planner's model: the paper's ideal decoupling) is
// from the arm that runs it.
//
// Under the hybrid law (docs/control.md, eq. 14) a force set-point F*_a enters as a force, not
// as an acceleration, and the damping Ω̃ Λ0 F*_s scales with Λ0 too. A force along an axis u,
// with every other direction of O held (as position control holds them), meets the inertia
// uᵀ Λ0 u: a diagonal entry of Λ0. For the peg alone Λ0 is its spatial inertia at O; held by an
// arm it is the arm's operational-space inertia at O, which is never smaller (every joint
// velocity that gives the peg a twist also moves the links: ½ ẋᵀ Λ0 ẋ = min over q̇ with
// J0 q̇ = ẋ of ½ q̇ᵀ A q̇, the peg's own kinetic energy included), so the ratio of the two says
// how many times slower a force-controlled phase moves on the arm, and how much harder a
// landing hits. (Measured: the descent of the one-point plan for the cylinder task moves 22
// times slower held by arm7 than free; the ratio along z there is 21.6.)

#include <Eigen/Core>

#include "io/task.h"
#include "sim/arm_mount.h"

namespace finemotion::sim {

// Apparent inertia at the peg frame's origin P (the centre of the peg's bottom face), along
// and about the axes of the nominal hole frame N, with the peg upright at the mount's ready
// posture: the diagonal of Λ0 (kg along x, y, z; kg m² about x, y, z). Spatial tasks fill every
// entry; planar tasks only x, y (mass) and z (rotation), the other entries are 0.
struct ApparentInertia {
  Eigen::Vector3d arm_mass = Eigen::Vector3d::Zero();        // kg, along x, y, z
  Eigen::Vector3d arm_rotational = Eigen::Vector3d::Zero();  // kg m², about x, y, z
  Eigen::Vector3d peg_mass = Eigen::Vector3d::Zero();        // kg, the peg alone
  Eigen::Vector3d peg_rotational = Eigen::Vector3d::Zero();  // kg m², the peg alone
};

// For the arm of `mount` (sim::StandardMount of the task's robot) holding the task's peg at
// mount.q_seed, and for the peg as a free rigid body in the same pose. Throws
// std::invalid_argument when the task-space inertia does not exist there (a mass matrix that
// is not positive definite, or a singular posture: J0 A⁻¹ J0ᵀ not invertible).
ApparentInertia ApparentInertiaAtPeg(const ArmMount& mount, const io::Task& task);

}  // namespace finemotion::sim
