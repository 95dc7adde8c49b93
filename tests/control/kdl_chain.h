#pragma once
// Test and bench support: the same robot as a KDL chain, built from our RobotModel's
// constants (joint frames, inertias), so that KDL computes everything else independently.

#include <kdl/chain.hpp>

#include "control/robot_model.h"

namespace finemotion::test_support {

// One KDL segment per joint (after a fixed segment for the first joint frame). Segment i
// turns about z at its root, which is our joint frame J_i; its tip is the next joint frame
// (the last one's is the tip link frame), and its inertia is expressed in that tip frame, as
// KDL wants. Throws std::invalid_argument for a model that is not a serial chain.
KDL::Chain MakeKdlChain(const control::RobotModel& model);

}  // namespace finemotion::test_support
