#pragma once
// The physics validation suite's scenarios (docs/simulator.md, PHYSICS.md §8-9): each a task,
// a start state, a constant applied wrench and a step count, run by RunScenario, which checks
// on every step what every run must satisfy (a solved LCP, impulses in the friction cone) and
// records the trajectory, the smallest exact gap and the energy.

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "contact/analytic_contact.h"
#include "io/task.h"
#include "sim/free_body.h"

namespace finemotion::sim::physics {

inline constexpr double kStep = 1e-3;     // s, the controller period the simulator runs at
inline constexpr double kGravity = 9.81;  // m/s^2
// Rounding allowed on |t| <= mu n: a few eps relative (the impulses come out of one solve).
inline constexpr double kConeRelTol = 1e-12;

struct Scenario {
  std::string name;
  io::Task task;
  FreeBodyOptions options;
  FreeBodyState start;
  AppliedWrench wrench;  // constant over the run
  int steps = 0;
  bool record_gaps = true;  // query the exact model with margin 0 after every step
};

struct RunRecord {
  std::vector<FreeBodyState> states;  // start, then after every step
  std::vector<double> energy;         // J, kinetic + potential per state
  // Per run, over every step and contact:
  double min_gap = 0;             // m, smallest exact feature gap after any step
  double max_cone_violation = 0;  // N s, max(|t| - mu n (1 + kConeRelTol), -n), every impulse
  double max_relative_cone_violation = 0;  // the same over mu n (where n > 0)
  int failed_steps = 0;                    // steps whose contact solve was not kOk
  int rejected_contacts = 0;               // contact-model answers the step dropped
  int max_contacts = 0;                    // most contacts in one step's LCP
  double max_energy_increase = 0;          // J, largest rise of kinetic + potential over one step
  std::vector<std::vector<ContactImpulse>> impulses;  // per step, for bit comparison
};

RunRecord RunScenario(const Scenario& scenario);

// Tasks built in code (docs/task-file.md's shapes). Stacking: a rectangle (2D) or box (3D) of
// half-width 15 mm and length 60 mm on a plate of radius 40 mm, 10 mm thick, mu 0.4 (the
// sizes of data/tasks/stacking.yaml).
io::Task StackingTask(int dimension);
// The incline: the block resting flush on the plate, gravity tilted by alpha toward -x.
Scenario Incline(int dimension, double alpha, double mu, int steps);
// Planar two-point contact in a slot of half-width 10.5 mm, a peg of half-width 10 mm tilted
// by 5 degrees (see wedging_test.cc for the numbers), pushed down at its bottom centre with a
// moment that presses both contacts.
Scenario TwoPointSlot(double mu, double push, int steps);
// A cylinder of radius 10 mm in a round hole of radius 10.001 mm, 8 mm deep, pushed down and
// sideways at its bottom centre.
Scenario TightCylinder(int steps);
// A block dropped tilted onto the plate with a sideways velocity: impacts, then sliding.
Scenario Drop(int dimension, int steps);

}  // namespace finemotion::sim::physics
