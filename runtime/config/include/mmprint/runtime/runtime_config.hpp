// The runtime's section of the configuration (print:): what a print must meet, and when the
// executive stops one that cannot — the tolerance its summary judges against, the following
// error that pauses it, and how a pause leaves the part.
#pragma once

#include <vector>

#include "mmprint/core/config_schema.hpp"

namespace mmprint {

struct PrintConfig {
  // [m] the true nozzle against the G-code's path while extruding (under --sim): a print
  // outside either is reported as a print fault (exit status 4).
  double tolerance_rms = 0.3e-3;
  double tolerance_max = 1.0e-3;
  // [m, s] the estimated nozzle this far from the plan for this long pauses the print.
  double max_following_error = 2.0e-3;
  double following_error_time = 0.2;
  // [s] the cameras refused by the fusion this long, disagreeing with each other too: the
  // estimate is no longer to be trusted, and the print pauses.
  double max_untrusted = 5.0;
  double pause_lift = 5e-3;     // [m] the nozzle rises this much (within z_q's stroke) …
  double pause_retract = 1e-3;  // [m] … and the filament is pulled back this much
  // [m] the farthest the platform is driven to a plan's start (runtime/start_move.hpp)
  double max_start_drive = 1.0;
};

}  // namespace mmprint

namespace mmprint::runtime {

inline const std::vector<ConfigKey<PrintConfig>>& print_keys() {
  static const std::vector<ConfigKey<PrintConfig>> keys = {
      {.name = "tolerance.rms",
       .unit = "m",
       .min = 0.0,
       .max = 1.0,
       .min_open = true,
       .source = "RMS of the true nozzle from the G-code's path while extruding that a simulated "
                 "print must meet, else it ends as a print fault (exit 4); 0.3 mm: three "
                 "quarters of a 0.4-mm nozzle's width, so that on average a line still overlaps "
                 "the one it is laid against (a perimeter's neighbour 0.45 mm away)",
       .number = [](PrintConfig& s) { return &s.tolerance_rms; }},
      {.name = "tolerance.max",
       .unit = "m",
       .min = 0.0,
       .max = 1.0,
       .min_open = true,
       .source = "the largest distance of the true nozzle from the path while extruding, as "
                 "tolerance.rms; 1 mm: two line widths, past which a line lands on the "
                 "neighbour of its neighbour (a visible flaw, not a rough surface)",
       .number = [](PrintConfig& s) { return &s.tolerance_max; }},
      {.name = "max_following_error",
       .unit = "m",
       .min = 0.0,
       .max = 1.0,
       .min_open = true,
       .source = "the estimated nozzle this far from the plan for following_error_time pauses "
                 "the print (a servo drive's following-error alarm); 2 mm: twice "
                 "tolerance.max, so the estimate's own error never trips a print that meets "
                 "its tolerance, and before the head ploughs through a wall five lines away",
       .number = [](PrintConfig& s) { return &s.max_following_error; }},
      {.name = "following_error_time",
       .unit = "s",
       .min = 0.0,
       .max = 60.0,
       .source = "how long the following error must last to pause the print; 0.2 s: twenty "
                 "control periods, longer than one camera correction's step, short enough that "
                 "a stalled motor pauses within half a second",
       .number = [](PrintConfig& s) { return &s.following_error_time; }},
      {.name = "max_untrusted",
       .unit = "s",
       .min = 0.0,
       .max = 3600.0,
       .min_open = true,
       .source = "camera poses refused by the fusion this long while disagreeing with each "
                 "other too: the estimate can no longer be trusted and the print pauses; 5 s, "
                 "five times control.odometry.relocalise_after (poses that agree re-localise "
                 "the estimate after that)",
       .number = [](PrintConfig& s) { return &s.max_untrusted; }},
      {.name = "pause_lift",
       .unit = "m",
       .min = 0.0,
       .max = 0.15,
       .source = "a paused print lifts the nozzle this much, within the vertical stroke, at "
                 "the leadscrew's speed; 5 mm: clear of a 0.2-mm layer's blobs and of a "
                 "curled edge; assumed",
       .number = [](PrintConfig& s) { return &s.pause_lift; }},
      {.name = "pause_retract",
       .unit = "m",
       .min = 0.0,
       .max = 0.05,
       .source = "filament pulled back when a print pauses, and pushed again before it "
                 "resumes; 1 mm: a little more than the slicers' own retraction for a direct-drive "
                 "head (0.8 mm in PrusaSlicer's MK3S profile), as the pause lasts longer; assumed",
       .number = [](PrintConfig& s) { return &s.pause_retract; }},
      {.name = "max_start_drive",
       .unit = "m",
       .min = 0.0,
       .max = 100.0,
       .source = "the robot is brought to where a plan starts before it prints (nozzle lifted, "
                 "platform turned, driven and turned, arm set, nozzle lowered, at half speed); "
                 "a start further than this from where the robot stands is refused — 1 m: a "
                 "robot driven blind, on odometry, across more than a table's width is more "
                 "likely placed wrong than meant to go there",
       .number = [](PrintConfig& s) { return &s.max_start_drive; }},
  };
  return keys;
}

}  // namespace mmprint::runtime
