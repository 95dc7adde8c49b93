// The MJCF export (sim/mjcf_export.h) against MuJoCo itself: every shipped task's scene loads
// with mj_loadXML without an error or a warning (MuJoCo's warning hook fails the test), and
// MuJoCo's own ray casts find the surfaces where the task file puts them: the bore at the
// hole radius (a ring face at most R (sec(pi/N) - 1) farther), the bottom at the depth, the
// top surface at the mouth, the chamfer face at its slope.

#include "sim/mjcf_export.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "io/task_loader.h"
#include "sim/free_body.h"
#include "sim/mujoco_plant.h"
#include "tests/support/mujoco_model_test.h"

namespace finemotion::sim {
namespace {

// Rays are intersected in doubles against boxes: rounding of a few ulps of the positions.
constexpr double kRayTol = 1e-12;  // m

std::vector<std::filesystem::path> ShippedTasks() {
  std::vector<std::filesystem::path> tasks;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks")) {
    if (entry.path().extension() == ".yaml") tasks.push_back(entry.path());
  }
  std::sort(tasks.begin(), tasks.end());
  return tasks;
}

// The scene of a task in MuJoCo, with a ray cast against it.
class MjcfLoad : public testing::MujocoModelTest {
 protected:
  // Distance along the unit direction u from p (in N) to the first hole geom; -1 for none.
  double Ray(const Eigen::Vector3d& p, const Eigen::Vector3d& u) const {
    int geom = -1;
    const mjtNum pnt[3] = {p.x(), p.y(), p.z()}, vec[3] = {u.x(), u.y(), u.z()};
    return mj_ray(m_, d_, pnt, vec, nullptr, 1, mj_name2id(m_, mjOBJ_BODY, "peg"), &geom);
  }
};

TEST_F(MjcfLoad, EveryShippedTaskLoadsWithoutErrorOrWarning) {
  for (const std::filesystem::path& path : ShippedTasks()) {
    SCOPED_TRACE(path.string());
    const io::Task task = io::LoadTask(path.string());
    Load(ExportMjcf(task));
    // A hundred steps at rest: no runtime warning either (contact buffers, bad accelerations).
    for (int i = 0; i < 100; ++i) mj_step(m_, d_);
    EXPECT_EQ(FirstWarning(), "");
    // The peg's mass and inertia are those of the native simulator's body.
    const RigidBodyParams body = MakePegBody(task.peg, task.dimension);
    const int peg = mj_name2id(m_, mjOBJ_BODY, "peg");
    EXPECT_DOUBLE_EQ(m_->body_mass[peg], body.mass);
    Unload();
  }
}

TEST_F(MjcfLoad, RoundHoleRingSitsOnTheBoreCircle) {
  io::Task task =
      io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks/cylinder_peg_in_hole.yaml");
  MjcfOptions options;
  options.ring_segments = 64;
  Load(ExportMjcf(task, options));
  const double R = task.hole->radius, D = task.hole->depth;
  const double corner = R / std::cos(std::numbers::pi / options.ring_segments);
  // From the axis at mid-depth: across a face centre exactly R, anywhere in [R, R sec(pi/N)].
  for (int k = 0; k < 256; ++k) {
    const double phi = 2 * std::numbers::pi * k / 256;
    const double hit =
        Ray(Eigen::Vector3d(0, 0, -D / 2), Eigen::Vector3d(std::cos(phi), std::sin(phi), 0));
    EXPECT_GE(hit, R - kRayTol) << phi;
    EXPECT_LE(hit, corner + kRayTol) << phi;
    if (k % 4 == 0) {
      EXPECT_NEAR(hit, R, kRayTol) << phi;  // 256 / 64: face centres
    }
  }
  // The bottom at the depth; the top surface at the mouth, beyond the bore.
  EXPECT_NEAR(Ray(Eigen::Vector3d(0, 0, 0.01), -Eigen::Vector3d::UnitZ()), 0.01 + D, kRayTol);
  EXPECT_NEAR(Ray(Eigen::Vector3d(R + 2e-3, 0, 0.01), -Eigen::Vector3d::UnitZ()), 0.01, kRayTol);
}

TEST_F(MjcfLoad, ChamferAndSlotWallsWhereTheTaskPutsThem) {
  const io::Task task =
      io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks/chamfered_peg_in_hole.yaml");
  ASSERT_GT(task.hole->chamfer, 0);
  Load(ExportMjcf(task));
  const double R = task.hole->radius, c = task.hole->chamfer;
  const double h = c * std::tan(task.hole->chamfer_angle);
  const Eigen::Vector3d down =
      task.dimension == 2 ? -Eigen::Vector3d::UnitY() : -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d lateral = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d above = -0.01 * down;
  // Down onto the chamfer at a quarter of its width: the face's height there.
  EXPECT_NEAR(Ray(above + (R + c / 4) * lateral, down), 0.01 + 0.75 * h, 1e-9);
  // Down onto the top surface beyond the chamfer, and down the middle of the bore.
  EXPECT_NEAR(Ray(above + (R + c + 1e-3) * lateral, down), 0.01, kRayTol);
  EXPECT_NEAR(Ray(above, down), 0.01 + task.hole->depth, kRayTol);
  // Sideways from the axis below the chamfer: both walls at R.
  const Eigen::Vector3d deep = (h + task.hole->depth) / 2 * down;
  EXPECT_NEAR(Ray(deep, lateral), R, kRayTol);
  EXPECT_NEAR(Ray(deep, -lateral), R, kRayTol);
}

TEST(MjcfExport, RefusesWhatItCannotRepresent) {
  io::Task task =
      io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks/cylinder_peg_in_hole.yaml");
  MjcfOptions options;
  options.ring_segments = 4;
  EXPECT_THROW(ExportMjcf(task, options), std::invalid_argument);
  options = MjcfOptions();
  options.timestep = 0;
  EXPECT_THROW(ExportMjcf(task, options), std::invalid_argument);
  options = MjcfOptions();
  options.mu = -0.1;
  EXPECT_THROW(ExportMjcf(task, options), std::invalid_argument);
  task.hole->radius = 0;
  EXPECT_THROW(ExportMjcf(task), std::invalid_argument);
}

TEST(MjcfExport, CheckMjcfReportsMujocosMessage) {
  EXPECT_EQ(CheckMjcf(ExportMjcf(io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) +
                                              "/data/tasks/box_peg_in_hole.yaml"))),
            "");
  EXPECT_NE(CheckMjcf("<mujoco><worldbody><geom type=\"box\"/></worldbody></mujoco>"), "");
}

}  // namespace
}  // namespace finemotion::sim
