// Helpers shared by the test suites.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/gcode/reader.hpp"

namespace mmprint::testing {

struct Run {
  std::vector<gcode::Item> items;
  std::vector<gcode::Diagnostic> diagnostics;

  std::vector<Move> moves() const;
  std::vector<Action> actions(ActionKind kind) const;
  std::vector<Action> actions() const;  // all but the limits snapshots
  std::size_t warnings() const;
};

// The default configuration with the part's origin at the world's: the interpreter's suites
// read moves in the G-code's own machine frame.
Config machine_frame_config();

// Interprets G-code text completely; throws what the reader throws.
Run run(std::string_view text, const Config& config = machine_frame_config(),
        bool strict = false);

// The message of the InputError that `text` raises, as "LINE:COL: message"; "" if none.
std::string error_of(std::string_view text, const Config& config = machine_frame_config(),
                     bool strict = false);

// A readable trace of the items, one per line (moves in mm, for golden files).
std::string trace(const std::vector<gcode::Item>& items);

std::string read_file(const std::string& path);

// A path in the temporary directory that is this process's own ("mmprint_PID_NAME"): suites
// of two builds running at once never write each other's files.
std::string temp_path(const std::string& name);

// A command line run through the shell with `stdin_text` as its input: its exit status (-1
// when it did not exit) and what it wrote to each stream.
struct CommandResult {
  int code = -1;
  std::string out, err;
};
CommandResult run_command(const std::string& command_line, const std::string& stdin_text = "");

// A straight Move from a to b [m] at `feed` [m/s] with acceleration `accel` [m/s²].
Move straight_move(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double feed = 0.1,
                   double accel = 1.0);

}  // namespace mmprint::testing
