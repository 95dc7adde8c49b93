#pragma once
// One contact between the peg and the hole part (or the base plate), in the hole frame H.
// Conventions (docs/contact.md): the normal points from the hole part into the peg — the
// direction of the force the hole part can push the peg with; the point is on the hole
// part's surface; the gap is the distance to the peg along the normal (negative: the peg
// penetrates by that much).

#include <Eigen/Core>
#include <string>

namespace finemotion::contact {

struct ContactPoint {
  Eigen::Vector3d p_HC = Eigen::Vector3d::Zero();     // m, on the hole part (planar: z = 0)
  Eigen::Vector3d nhat_H = Eigen::Vector3d::UnitY();  // unit, hole part -> peg, in H
  double gap = 0;              // m; the peg's witness point is p_HC + gap * nhat_H
  std::string peg_feature;     // e.g. "peg.corner.bottom_right", "peg.side.left",
                               // "peg.rim.bottom", "peg.side", "peg.face.bottom"
  std::string hole_feature;    // e.g. "hole.wall.right", "hole.edge.mouth.left",
                               // "hole.wall", "hole.edge.mouth", "hole.bottom", "base.top"
  bool normal_on_peg = false;  // the normal is the peg surface's (a hole edge or vertex
                               // against a peg face): its friction cone widens by theta_u
};

}  // namespace finemotion::contact
