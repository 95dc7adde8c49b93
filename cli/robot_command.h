#pragma once
// `finemotion robot MODEL_OR_URDF --q "..."`: a robot model's joint-space terms at one state
// (docs/control.md "finemotion robot"): A(q), b(q, q̇), g(q), J0 at a point of a link, and the
// task-space inertia Λ when J0 is not singular.

#include <ostream>
#include <string>

namespace finemotion::cli {

struct RobotOptions {
  std::string model;    // built-in name (free, free2d, planar3r, puma560, arm7) or a file
  std::string q;        // configuration: nq values; angles may carry units ("30 deg")
  std::string qd;       // velocity: nv plain numbers (rad/s, m/s); empty = zero
  std::string link;     // link of the Jacobian; empty = the last link
  std::string point;    // point in that link's frame, "x y z" (lengths); empty = its origin
  std::string gravity;  // gravity vector "gx gy gz" in m/s²; empty = the model's
  bool json = false;    // one JSON object (finemotion.robot/1) instead of text
};

// Throws io::InputError naming the option for bad input; returns the exit code.
int RunRobot(const RobotOptions& options, std::ostream& out);

}  // namespace finemotion::cli
