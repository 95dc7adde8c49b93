#include "tests/physics/physics_scenarios.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace finemotion::sim::physics {

io::Task StackingTask(int dimension) {
  io::Task task;
  task.kind = io::TaskKind::kStacking;
  task.dimension = dimension;
  task.peg = {dimension == 2 ? geometry::PegShape::kRectangle : geometry::PegShape::kBox, 15e-3,
              60e-3, 0.2};
  task.base = geometry::Plate{40e-3, 10e-3};
  task.friction = {0.4, 0.4};
  return task;
}

Scenario Incline(int dimension, double alpha, double mu, int steps) {
  Scenario s;
  s.name = "incline" + std::to_string(dimension) + "d";
  s.task = StackingTask(dimension);
  s.options.mu = mu;
  s.options.gravity_H = dimension == 2
                            ? Eigen::Vector3d(-std::sin(alpha), -std::cos(alpha), 0) * kGravity
                            : Eigen::Vector3d(-std::sin(alpha), 0, -std::cos(alpha)) * kGravity;
  s.steps = steps;
  return s;
}

Scenario TwoPointSlot(double mu, double push, int steps) {
  constexpr double r = 10e-3, R = 10.5e-3, theta = 5 * std::numbers::pi / 180;
  Scenario s;
  s.name = "two_point_slot";
  s.task.kind = io::TaskKind::kPegInHole;
  s.task.dimension = 2;
  s.task.peg = {geometry::PegShape::kRectangle, r, 60e-3, 0.2};
  s.task.hole = geometry::Hole{geometry::HoleShape::kSlot, R, 40e-3, 0, std::numbers::pi / 4};
  s.task.friction = {mu, mu};
  s.options.mu = mu;
  // Tilted counter-clockwise by theta: the bottom-right corner b + r u on the right wall
  // (x = R) and the left side b - r u + s a through the left mouth edge (-R, 0), with
  // u = (cos, sin), a = (-sin, cos): s sin(theta) = 2R - 2r cos(theta) (D = d cos + s sin).
  const double side = (2 * R - 2 * r * std::cos(theta)) / std::sin(theta);
  const Eigen::Vector3d b(R - r * std::cos(theta), r * std::sin(theta) - side * std::cos(theta), 0);
  s.start.p_HP = b;
  s.start.q_HP = Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  // At P's origin (the bottom centre), with a counter-clockwise moment 2 r push that presses
  // both contacts (see wedging_test.cc).
  s.wrench.f_H = Eigen::Vector3d(0, -push, 0);
  s.wrench.m_O_H = Eigen::Vector3d(0, 0, 2 * r * push);
  s.steps = steps;
  return s;
}

Scenario TightCylinder(int steps) {
  Scenario s;
  s.name = "tight_cylinder";
  s.task.kind = io::TaskKind::kPegInHole;
  s.task.dimension = 3;
  s.task.peg = {geometry::PegShape::kCylinder, 10e-3, 40e-3, 0.2};
  s.task.hole =
      geometry::Hole{geometry::HoleShape::kRound, 10.001e-3, 30e-3, 0, std::numbers::pi / 4};
  s.task.friction = {0.3, 0.3};
  s.options.mu = 0.3;
  // 8 mm deep, pushed at its bottom centre: no moment about the tip, so Whitney's jamming
  // diagram (lambda = l / (mu d) = 1.33 > mu (1 + lambda) |F_x / F_z| = 0.31) lets it slide
  // down the wall instead of jamming (a push at the top would jam it at once, as it should).
  s.start.p_HP = Eigen::Vector3d(0, 0, -8e-3);
  s.wrench.f_H = Eigen::Vector3d(2, 1, -5);  // N: into the wall and down
  s.steps = steps;
  return s;
}

Scenario Drop(int dimension, int steps) {
  Scenario s;
  s.name = "drop" + std::to_string(dimension) + "d";
  s.task = StackingTask(dimension);
  s.options.mu = 0.4;
  if (dimension == 2) {
    s.start.p_HP = Eigen::Vector3d(-5e-3, 4e-3, 0);
    s.start.q_HP = Eigen::Quaterniond(Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()));
    s.start.v_HCm_H = Eigen::Vector3d(0.3, -0.2, 0);
    s.start.w_HP_H = Eigen::Vector3d(0, 0, -2);
  } else {
    s.start.p_HP = Eigen::Vector3d(-5e-3, 2e-3, 4e-3);
    s.start.q_HP =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.15, Eigen::Vector3d(1, 2, 0).normalized()));
    s.start.v_HCm_H = Eigen::Vector3d(0.3, 0.1, -0.2);
    s.start.w_HP_H = Eigen::Vector3d(0.5, -1, 2);
  }
  s.steps = steps;
  return s;
}

RunRecord RunScenario(const Scenario& scenario) {
  const auto model = std::make_shared<contact::AnalyticContact>(scenario.task);
  const FreeBody plant(MakePegBody(scenario.task.peg, scenario.task.dimension), model,
                       scenario.options);
  RunRecord record;
  record.min_gap = std::numeric_limits<double>::infinity();
  FreeBodyState state = scenario.start;
  record.states.push_back(state);
  record.energy.push_back(plant.KineticEnergy(state) + plant.PotentialEnergy(state));
  for (int i = 0; i < scenario.steps; ++i) {
    const FreeBodyStepResult step = plant.Step(state, scenario.wrench, kStep);
    state = step.state;
    record.states.push_back(state);
    record.energy.push_back(plant.KineticEnergy(state) + plant.PotentialEnergy(state));
    record.max_energy_increase =
        std::max(record.max_energy_increase, record.energy.back() - record.energy[i]);
    if (step.status != ContactSolveStatus::kOk) ++record.failed_steps;
    record.rejected_contacts += step.rejected_contacts;
    record.max_contacts = std::max(record.max_contacts, static_cast<int>(step.contacts.size()));
    std::vector<ContactImpulse> impulses;
    for (const AppliedContact& c : step.contacts) {
      const double n = c.impulse.normal;
      const double limit = scenario.options.mu * n;
      const double t = c.impulse.tangential_H.norm();
      record.max_cone_violation =
          std::max({record.max_cone_violation, t - limit * (1 + kConeRelTol), -n});
      if (limit > 0) {
        record.max_relative_cone_violation =
            std::max(record.max_relative_cone_violation, (t - limit) / limit);
      }
      impulses.push_back(c.impulse);
    }
    record.impulses.push_back(std::move(impulses));
    if (scenario.record_gaps) {
      // The exact feature gaps at the new pose, independent of what the step used. The plates'
      // libccd backstop (`peg.body`) is left out: it reports centimetres for a corner touching
      // within 1e-12 m (docs/simulator.md, known limits).
      for (const contact::ContactPoint& c : model->FindContacts(state.X_HP(), 0)) {
        if (c.peg_feature != "peg.body") record.min_gap = std::min(record.min_gap, c.gap);
      }
    }
  }
  return record;
}

}  // namespace finemotion::sim::physics
