// mmprint's exit statuses (README, "Exit status"): every command returns one, and so does
// mmprint-plot, which `mmprint plot` hands over to.
#pragma once

namespace mmprint {

enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 1,   // bad command line, or a bad --config file
  kExitInput = 2,   // the G-code (or the file being checked, or the CSV being drawn) is bad
  kExitDevice = 3,  // the robot's link failed: the port, the bridge, the line
  kExitFault = 4,   // a print fault: its tolerance missed, a following error, a motor's fault
  kExitInterrupted = 130,
  kExitInternal = 70,  // a bug: please report it
};

}  // namespace mmprint
