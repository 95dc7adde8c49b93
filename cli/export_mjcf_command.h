#pragma once
// `finemotion export-mjcf TASK.yaml [-o scene.xml] [--robot]`: the task's scene as an MJCF model
// for MuJoCo (sim/mjcf_export.h): the hole part as convex pieces, the peg (with --robot held by
// the task's arm on the standard mount, with a motor per joint), the contact, timestep and
// solver settings the MuJoCo engine runs with, each explained in a comment of the file.

#include <ostream>
#include <string>

namespace finemotion::cli {

struct ExportMjcfOptions {
  std::string task_path;
  std::string output_path;  // -o: written atomically; empty: stdout
  std::string offset;       // --offset: the true hole in the nominal one, as simulate takes it
  std::string mu;           // --mu: friction of every contact; empty: the middle of the range
  int ring_segments = 64;   // --ring: boxes of a round hole
  bool robot = false;       // --robot: the task's arm holds the peg (sim/arm_mount.h)
  bool check = false;       // --check: load the result in MuJoCo first (error and warnings)
};

// Throws io::InputError (exit 2) for a bad task or option, before anything is written.
int RunExportMjcf(const ExportMjcfOptions& options, std::ostream& out);

}  // namespace finemotion::cli
