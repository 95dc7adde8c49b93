#pragma once
// The pieces every strategy assembles a plan from (control/plan.h): the task's digest and
// its success, limits and controller sections copied into the plan, guards by kind, and the
// motions the shipped strategies share. All in SI, in the nominal hole frame W (y up in 2D,
// z up in 3D), the peg frame L = P (origin at the centre of the peg's bottom face).

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "control/plan.h"
#include "io/task.h"
#include "planner/section.h"

namespace finemotion::planner {

// The motion constants every strategy shares. They are the values the hand-written plans of
// data/plans/ were tuned with in the simulator on 0.2 kg pegs.
inline constexpr double kApproachClearance = 0.002;  // m: lowest point above the mouth
// m: an upright peg's bottom above the mouth before a position-controlled descent (more than
// kApproachClearance: a descent under position control needs room to reach its speed).
inline constexpr double kUprightApproachHeight = 0.005;
inline constexpr double kApproachTime = 1.0;       // s: to settle at the approach pose
inline constexpr double kUnexpectedContact = 1.0;  // N: a contact while approaching
inline constexpr double kTouch = 0.05;             // N: a contact recognised while pressing
inline constexpr double kTouchDwell = 0.002;       // s
inline constexpr double kPress = 0.5;              // N: the push while seeking contact
inline constexpr double kInsertPush = 1.0;         // N: the push while inserting
inline constexpr double kDescendTimeout = 3.0;     // s
inline constexpr double kInsertTimeout = 4.0;      // s
// m: a search's tip displaced this far along −up has dropped into the mouth (far more than
// the contact's compliance and the sensor's noise move it on the top surface).
inline constexpr double kDropDepth = 0.0005;

// A plan with the task's digest, success criteria, limits and controller settings, the
// strategy's name, and no phases yet.
control::Plan StartPlan(const io::Task& task, std::string_view strategy);

// The unit vector "up the hole" (y in 2D, z in 3D) and "across" (x).
Eigen::Vector3d Up(const io::Task& task);

// Guards (control::Guard). `next` is a phase name, "success" or "failure"; a failure guard
// takes its reason.
control::Guard ForceGuard(const Eigen::Vector3d& axis, double above, double dwell, std::string next,
                          control::FailureReason reason = control::FailureReason::kNone);
control::Guard DisplacementGuard(const Eigen::Vector3d& axis, double distance, std::string next,
                                 control::FailureReason reason = control::FailureReason::kNone);
control::Guard RotationGuard(const Eigen::Vector3d& axis, double angle, std::string next,
                             control::FailureReason reason = control::FailureReason::kNone);
control::Guard ZeroMomentGuard(double tolerance, double dwell, std::string next);
control::Guard ContactStateGuard(std::string_view state, double dwell, std::string next,
                                 control::FailureReason reason = control::FailureReason::kNone);
control::Guard TimeoutGuard(double after, std::string next,
                            control::FailureReason reason = control::FailureReason::kNone);

// A rotation about z by `angle` (rad): the planar tilt, counter-clockwise positive.
Eigen::Matrix3d RotationZ(double angle);

// The approach: the peg's bottom centre to (a, h) in section coordinates (planner/section.h)
// at tilt `tilt`, held for kApproachTime, then `next`; an unexpected contact on the way is a
// miss.
control::Phase ApproachPhase(const Section& s, const Eigen::Vector2d& bottom, double tilt,
                             const std::string& next);

// A phase that presses with `force` (N, in W) along the force-controlled directions of
// `sigma_f`, holding the rest of the pose where the phase began (PressGains).
control::Phase PressPhase(std::string name, const Eigen::Vector3d& sigma_f,
                          const Eigen::Vector3d& force, const control::Plan& plan);

// The compliant insertion: zero lateral force and zero moment about the bottom centre, a
// push of kInsertPush along −up, force and moment directions damped; success after
// `distance` along −up, jammed after `timeout`.
control::Phase CompliantInsertPhase(const Section& s, const control::Plan& plan, double distance,
                                    double timeout);

// Gains of a phase that presses with a force set-point: no integral action (the set-point is
// met through the contact's stiffness, and an integrator winds up against a stiff wall) and
// strong damping of the force-controlled directions (eq. 14's F*_s), which the contact's
// impacts need; the plan's other gains kept.
control::ControllerGains PressGains(const control::Plan& plan);

// PressGains with a stiff, critically damped hold of the position- and orientation-controlled
// directions (10⁴/s², 200/s: 2000 N/m on a 0.2 kg peg, so a contact force of 20 mN moves it by
// 10 µm): for a phase whose geometry must not yield to the contact it seeks or rides on.
control::ControllerGains StiffPressGains(const control::Plan& plan);

}  // namespace finemotion::planner
