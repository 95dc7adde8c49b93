#include "cli/task_arm.h"

#include <sstream>
#include <stdexcept>

#include "control/robot_loader.h"
#include "io/input_error.h"
#include "sim/apparent_inertia.h"

namespace finemotion::cli {

std::optional<sim::ArmMount> TaskArm(const io::Task& task, const std::string& task_path) {
  if (task.robot.model == "free") return std::nullopt;
  // LoadRobot's own errors (io::InputError) name the URDF file and element.
  const control::RobotModel robot =
      control::LoadRobot(task.robot.IsUrdf() ? task.robot.urdf_path : task.robot.model);
  try {
    return sim::StandardMount(robot, task);
  } catch (const std::invalid_argument& e) {
    io::InputLocation where;
    where.file = task_path;
    where.field = "robot";
    throw io::InputError(where, e.what());
  }
}

std::vector<std::string> ArmWarnings(const io::Task& task, const std::string& task_path) {
  std::optional<sim::ArmMount> mount;
  try {
    mount = TaskArm(task, task_path);
  } catch (const io::InputError& e) {
    std::string why = "the plan is made for the peg as a free object, and the task's robot ";
    why += RobotName(task);
    why += " cannot run it in simulate or verify: ";
    why += e.what();
    return {why};
  }
  if (!mount) return {};
  sim::ApparentInertia a;
  try {
    a = sim::ApparentInertiaAtPeg(*mount, task);
  } catch (const std::invalid_argument& e) {  // a singular ready posture
    std::string why = "the plan is made for the peg as a free object, and ";
    why += e.what();
    return {why};
  }
  // The insertion axis, and the tilt axis with the larger ratio (the one a pivot turns about
  // least willingly).
  const bool planar = task.dimension == 2;
  const int up = planar ? 1 : 2;
  int tilt = 2;
  if (!planar) {
    tilt =
        a.arm_rotational.x() / a.peg_rotational.x() >= a.arm_rotational.y() / a.peg_rotational.y()
            ? 0
            : 1;
  }
  const char* axis = "xyz";
  std::ostringstream s;
  s.precision(3);
  // Ratios as plain numbers ("1098 times", not "1.1e+03 times").
  auto times = [](double ratio) {
    std::ostringstream r;
    r.setf(std::ios::fixed);
    r.precision(ratio < 10 ? 1 : 0);
    r << ratio << " times";
    return r.str();
  };
  const double mass_ratio = a.arm_mass(up) / a.peg_mass(up);
  const double rot_ratio = a.arm_rotational(tilt) / a.peg_rotational(tilt);
  s << "the plan is made for the peg as a free object (the planner's model), but "
    << RobotName(task)
    << " holds it: at the centre of the peg's bottom face, in the ready posture, a force along "
    << axis[up] << " meets " << a.arm_mass(up) << " kg (the peg alone " << a.peg_mass(up) << " kg, "
    << times(mass_ratio) << ") and a moment about " << axis[tilt] << " " << a.arm_rotational(tilt)
    << " kg m^2 (the peg alone " << a.peg_rotational(tilt) << " kg m^2, " << times(rot_ratio)
    << "). Its force- and moment-controlled phases move about that many times slower on the "
       "arm, and land that much harder; expect it to fail there (docs/simulator.md, \"Arms\").";
  return {s.str()};
}

std::string RobotName(const io::Task& task) {
  return task.robot.IsUrdf() ? task.robot.urdf_path : task.robot.model;
}

}  // namespace finemotion::cli
