#pragma once
// `finemotion zones TASK.yaml`: the entry analysis and zone map of a peg-in-hole task.

#include <ostream>
#include <string>

namespace finemotion::cli {

struct ZonesOptions {
  std::string task_path;
  bool json = false;            // JSON on stdout (or -o) instead of text
  std::string output_path;      // -o: the report goes to this file instead of stdout
  std::string csv_path;         // --csv: the map's cells
  std::string svg_path;         // --svg: the map as a figure
  std::string theta_unc;        // --theta-unc: comma-separated angles; empty = default list
  int grid = 120;               // --grid: cells per axis
  std::string depth;            // --depth: Whitney checks depth (a length); empty = hole depth
  std::string max_clearance;    // --max-clearance (a length); empty = 3 c_r
  std::string max_uncertainty;  // --max-uncertainty (a length); empty = automatic
};

// Runs the command. Reads and validates everything before writing anything, and writes all
// output files in one atomic step, so bad input leaves every existing file untouched.
// Throws io::InputError / std::invalid_argument for bad input and io::OutputError when a
// file cannot be written; the caller maps them to exit codes. Returns the exit code.
int RunZones(const ZonesOptions& options, std::ostream& out);

}  // namespace finemotion::cli
