#include "cli/export_mjcf_command.h"

#include <stdexcept>
#include <vector>

#include "cli/exit_codes.h"
#include "cli/option_field.h"
#include "cli/pose_option.h"
#include "cli/quantity_option.h"
#include "cli/task_arm.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/task_loader.h"
#include "io/units.h"
#include "sim/mjcf_export.h"
#include "sim/mujoco_plant.h"

namespace finemotion::cli {

int RunExportMjcf(const ExportMjcfOptions& options, std::ostream& out) {
  const io::Task task = io::LoadTask(options.task_path);
  sim::MjcfOptions mjcf;
  if (!options.offset.empty()) {
    mjcf.X_NT = PoseToIsometry(ParsePoseOption(options.offset, task.dimension, "--offset"));
  }
  if (!options.mu.empty()) mjcf.mu = ParseMuOption(options.mu);
  if (options.ring_segments < 8 || options.ring_segments > 1024) {
    throw io::InputError(OptionField("--ring"), std::to_string(options.ring_segments) +
                                                    " must be between 8 and 1024 boxes");
  }
  mjcf.ring_segments = options.ring_segments;
  if (options.robot) {
    if (task.robot.model == "free") {
      throw io::InputError(OptionField("--robot"),
                           "the task's robot is free (the peg alone, no arm to export); name an "
                           "arm in its robot: (" +
                               std::string(task.dimension == 2 ? "planar3r"
                                                               : "puma560, arm7 or a "
                                                                 "URDF file") +
                               ")");
    }
    mjcf.arm = TaskArm(task, options.task_path);
  }
  std::string xml;
  try {
    xml = sim::ExportMjcf(task, mjcf);
  } catch (const std::invalid_argument& e) {
    io::InputLocation where;
    where.file = options.task_path;
    throw io::InputError(where, e.what());
  }
  if (options.check) {
    const std::string said = sim::CheckMjcf(xml);  // throws without MuJoCo
    if (!said.empty()) throw std::runtime_error("MuJoCo does not load the export: " + said);
  }
  if (options.output_path.empty()) {
    out << xml << std::flush;
  } else {
    io::WriteFileAtomically(options.output_path, xml);
  }
  return kExitOk;
}

}  // namespace finemotion::cli
