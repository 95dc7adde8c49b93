// Contact queries (issue target: analytic 3D query <= 1 µs median), with the FCL query on the
// same tessellated parts beside it as the baseline.

#include <benchmark/benchmark.h>

#include <numbers>
#include <random>
#include <vector>

#include "contact/analytic_contact.h"
#include "contact/fcl_contact.h"
#include "geometry/pose.h"
#include "io/task.h"

namespace {

using namespace finemotion;

io::Task CylinderTask() {
  io::Task task;
  task.kind = io::TaskKind::kPegInHole;
  task.dimension = 3;
  task.peg = {geometry::PegShape::kCylinder, 10e-3, 40e-3, 0.2};
  task.hole = geometry::Hole{geometry::HoleShape::kRound, 10.02e-3, 30e-3, 0, std::numbers::pi / 4};
  task.friction = {0.3, 0.3};
  return task;
}

// Near-contact poses: the peg tilted a little, partly in the hole, offset toward a wall.
std::vector<Eigen::Isometry3d> Poses() {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> tilt(-0.2, 0.2), depth(2e-3, 20e-3), angle(0, 6.28),
      off(0, 19e-6);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 64; ++i) {
    const double a = angle(rng), d = off(rng);
    poses.push_back(geometry::ToIsometry(geometry::PoseRpy{
        d * std::cos(a), d * std::sin(a), -depth(rng), tilt(rng) * std::numbers::pi / 180,
        tilt(rng) * std::numbers::pi / 180, 0}));
  }
  return poses;
}

void BM_AnalyticContact3d(benchmark::State& state) {
  const contact::AnalyticContact model(CylinderTask());
  const auto poses = Poses();
  std::size_t k = 0;
  for (auto _ : state) {
    auto contacts = model.FindContacts(poses[k++ % poses.size()], 5e-6);
    benchmark::DoNotOptimize(contacts.data());
  }
}
BENCHMARK(BM_AnalyticContact3d);

void BM_FclContact3d(benchmark::State& state) {
  const contact::FclContact model = contact::MakeFclContact(CylinderTask(), 256);
  const auto poses = Poses();
  std::size_t k = 0;
  for (auto _ : state) {
    auto contacts = model.FindContacts(poses[k++ % poses.size()], 5e-6);
    benchmark::DoNotOptimize(contacts.data());
  }
}
BENCHMARK(BM_FclContact3d);

}  // namespace
