#pragma once
// A pose typed on the command line ("x y theta" in the plane, "x y z roll pitch yaw" in
// space; lengths and angles may carry units), shared by the commands that take one
// (contact --pose, simulate --offset) so that they accept and reject the same things.

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

namespace finemotion::cli {

// The values in SI (m, rad), 3 for dimension 2 and 6 for 3. Throws io::InputError naming
// `option` for a wrong count, a bad unit or a non-finite number.
std::vector<double> ParsePoseOption(const std::string& text, int dimension,
                                    std::string_view option);

// X as docs/notation.md defines a pose: planar (x, y, θ about z), spatial
// R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d PoseToIsometry(const std::vector<double>& pose);

}  // namespace finemotion::cli
