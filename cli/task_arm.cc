#include "cli/task_arm.h"

#include <stdexcept>

#include "control/robot_loader.h"
#include "io/input_error.h"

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

std::string RobotName(const io::Task& task) {
  return task.robot.IsUrdf() ? task.robot.urdf_path : task.robot.model;
}

}  // namespace finemotion::cli
