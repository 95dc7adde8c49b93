#pragma once
// Friction cones at contacts (PHYSICS.md §6-7, docs/contact.md). A Coulomb cone of
// coefficient mu about the contact normal n has half-angle phi = atan(mu). A cone whose
// normal belongs to the peg (a hole edge against a peg face) is widened by the orientation
// uncertainty theta_u: the peg's face — and so the normal — is known only to within theta_u.

#include <Eigen/Core>
#include <vector>

#include "contact/contact_point.h"

namespace finemotion::contact {

struct FrictionCone {
  Eigen::Vector3d apex = Eigen::Vector3d::Zero();   // m, in H: the contact point
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();  // unit: the contact normal
  double half_angle = 0;                            // rad, in [0, pi/2)
};

// The cone at a contact: half-angle atan(mu), plus theta_u when the normal is the peg's.
// Demands mu >= 0, theta_u >= 0 and a half-angle below pi/2.
FrictionCone MakeFrictionCone(const ContactPoint& contact, double mu, double theta_u);

// Planar cones (axis in the x-y plane): the two edge directions e+ and e-, unit vectors, the
// axis turned by +half_angle (counter-clockwise) and -half_angle. These are the generators
// n ± mu t of PHYSICS.md §6, normalised.
std::vector<Eigen::Vector3d> PlanarConeEdges(const FrictionCone& cone);

// How a polyhedral cone of k edges approximates the circular one.
enum class ConeFit {
  kInscribed,      // edges on the circular cone: the polyhedral cone lies inside it
  kCircumscribed,  // faces tangent to it: the polyhedral cone contains it (conservative for
                   // "for every reaction in the cone" guarantees)
};

// k >= 3 unit edge directions of a polyhedral cone about the axis, in counter-clockwise
// order about it.
std::vector<Eigen::Vector3d> PolyhedralConeEdges(const FrictionCone& cone, int k, ConeFit fit);

// Whether the force f lies in the circular cone (|f_t| <= tan(half_angle) f_n), with a
// relative tolerance for rounding.
bool InCircularCone(const FrictionCone& cone, const Eigen::Vector3d& f, double rel_tol = 1e-12);

// A wrench generator (force; moment about O) of the contact wrench cone: the force g at the
// cone's apex P gives moment (P - O) x g about O.
struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N (or unit, for a generator)
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // N m, about the reference point
};
std::vector<Wrench> WrenchConeGenerators(const FrictionCone& cone,
                                         const std::vector<Eigen::Vector3d>& edges,
                                         const Eigen::Vector3d& p_HO);

}  // namespace finemotion::contact
