#pragma once
// `finemotion contact TASK.yaml --pose "..."`: the contacts, contact state, friction cones
// and rotation zones of the peg at one pose.

#include <ostream>
#include <string>

namespace finemotion::cli {

struct ContactOptions {
  std::string task_path;
  std::string pose;           // "x y theta" (2D) or "x y z roll pitch yaw" (3D), with units
  std::string margin;         // a length; empty = 1 nm
  std::string applied_force;  // "fx fy" (N, planar): adds the force-balance zones
  std::string axis;           // "ax ay az" (3D): moment axis of the zones
  bool json = false;
  std::string output_path;  // -o
  std::string svg_path;     // --svg: the figure (3D tasks: a section through the hole axis)
};

// Reads and validates everything before writing anything; throws io::InputError /
// std::invalid_argument for bad input and io::OutputError when a file cannot be written.
int RunContact(const ContactOptions& options, std::ostream& out);

}  // namespace finemotion::cli
