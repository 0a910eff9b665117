// The vision section of the configuration: the stereo cameras on the platform and the map of
// targets they see. The structs carry their defaults (the thesis' pair, a room of targets
// around the start); the tables their keys' units, ranges and sources.
#pragma once

#include <array>
#include <numbers>
#include <string>
#include <vector>

#include "mmprint/core/config_schema.hpp"

namespace mmprint {

// One camera of the platform's stereo pair: where it is, where it looks, its calibration.
// Platform frame: x forward, y left, z up, origin at the wheel axis' centre on the floor.
struct CameraConfig {
  // What cv::VideoCapture opens: a device index ("0"), a file or a URL; "" for the simulator's
  // own stream (print --sim) — a real robot names its cameras here.
  std::string source;
  double position[3] = {0, 0, 0.2};                   // [m] optical centre in the platform frame
  double direction[2] = {std::numbers::pi / 2, 0.0};  // [rad] optical axis: yaw (from x towards
                                                      // y), pitch (downwards positive)
  double roll = 0.0;  // [rad] about the optical axis (> 0: the picture turns clockwise)
  double intrinsics[4] = {554.26, 554.26, 319.5, 239.5};  // [px] fx, fy, cx, cy
  double distortion[5] = {-0.12, 0.05, 0.0, 0.0, 0.0};    // [1] k1, k2, p1, p2, k3 (OpenCV's)
  double resolution[2] = {640, 480};                      // [px] width, height
};

// The default map: a room around the start, a target every 10 cm at the cameras' height,
// facing in — the wall 0.6 m to the left (x from −0.6 to 2.4 m), the one behind (x = −1.0 m),
// the one to the right (y = −1.4 m) and the one ahead (x = 3.0 m): whichever way the platform
// turns, some are in view.
inline std::vector<std::array<double, 4>> default_targets() {
  constexpr double kQuarter = std::numbers::pi / 2;
  std::vector<std::array<double, 4>> t;
  for (int i = 0; i <= 30; ++i) t.push_back({(-600 + 100 * i) / 1000.0, 0.6, 0.2, -kQuarter});
  for (int i = 0; i <= 18; ++i) t.push_back({-1.0, (-1200 + 100 * i) / 1000.0, 0.2, 0.0});
  for (int i = 0; i <= 38; ++i) t.push_back({(-800 + 100 * i) / 1000.0, -1.4, 0.2, kQuarter});
  for (int i = 0; i <= 18; ++i) t.push_back({3.0, (-1200 + 100 * i) / 1000.0, 0.2, 2 * kQuarter});
  return t;
}

// The stereo cameras and the targets they see (vision/). The default pair: the thesis', level,
// looking to the platform's left (away from the arm), 12 cm apart along the platform.
struct VisionConfig {
  int enabled = 1;                // [1] 0: odometry alone (as --no-vision)
  double latency = 0.04;          // [s] a frame's age when it arrives (exposure to host)
  double pixel_noise = 0.025;     // [px] standard deviation of a target's centroid
  double match_gate = 20.0;       // [px] farthest a target may be seen from where it is expected
  double target_diameter = 0.03;  // [m] of the black discs
  CameraConfig left{.source = "", .position = {-0.06, 0.10, 0.2}};
  CameraConfig right{.source = "", .position = {0.06, 0.10, 0.2}};
  // The map: one row per target, [x, y, z, yaw] — the disc's centre in the world [m] and the
  // heading its face looks towards [rad].
  std::vector<std::array<double, 4>> targets = default_targets();
};

}  // namespace mmprint

namespace mmprint::vision {

// vision.cameras.left and .right: each camera of the pair.
inline const std::vector<ConfigKey<CameraConfig>>& camera_keys() {
  static const std::vector<ConfigKey<CameraConfig>> keys = {
      {.name = "source",
       .unit = "text",
       .min = 0,
       .max = 4096,
       .source = "what cv::VideoCapture opens: a device index (0), a file or a URL; empty: the "
                 "simulator's stream",
       .text = [](CameraConfig& s) { return &s.source; }},
      {.name = "position",
       .count = 3,
       .unit = "m",
       .min = -10.0,
       .max = 10.0,
       .source = "its optical centre in the platform frame (x forward, y left, z up from the "
                 "wheel axis' centre on the floor)",
       .number = [](CameraConfig& s) { return &s.position[0]; }},
      {.name = "direction",
       .count = 2,
       .unit = "rad",
       .min = -6.3,
       .max = 6.3,
       .source = "its optical axis in the platform frame: yaw from x towards y, pitch downwards",
       .number = [](CameraConfig& s) { return &s.direction[0]; }},
      {.name = "roll",
       .unit = "rad",
       .min = -3.2,
       .max = 3.2,
       .source = "its turn about the optical axis (> 0: the picture turns clockwise); 0: the "
                 "image's rows level",
       .number = [](CameraConfig& s) { return &s.roll; }},
      {.name = "intrinsics",
       .count = 4,
       .unit = "px",
       .min = 0.0,
       .max = 1e5,
       .source = "fx, fy, cx, cy (mmprint calibrate-cameras writes them); default: 60 deg "
                 "across 640 px",
       .number = [](CameraConfig& s) { return &s.intrinsics[0]; }},
      {.name = "distortion",
       .count = 5,
       .unit = "1",
       .min = -100.0,
       .max = 100.0,
       .source = "k1, k2, p1, p2, k3 of OpenCV's lens model; default: a mild barrel",
       .number = [](CameraConfig& s) { return &s.distortion[0]; }},
      {.name = "resolution",
       .count = 2,
       .whole = true,
       .unit = "px",
       .min = 16,
       .max = 4096,
       .source = "width and height of its images; at most 4096 (the simulator renders and the "
                 "host reads every frame: larger ones take minutes and gigabytes a second of "
                 "print)",
       .number = [](CameraConfig& s) { return &s.resolution[0]; }},
  };
  return keys;
}

// vision: the pose from the cameras (each camera: camera_keys).
inline const std::vector<ConfigKey<VisionConfig>>& vision_keys() {
  static const std::vector<ConfigKey<VisionConfig>> keys = {
      {.name = "enabled",
       .unit = "1",
       .min = 0,
       .max = 1,
       .source = "1: the cameras correct the platform's pose (fused with the wheels' odometry); "
                 "0: odometry alone, as print --no-vision",
       .integer = [](VisionConfig& s) { return &s.enabled; }},
      {.name = "latency",
       .unit = "s",
       .min = 0.0,
       .max = 1.0,
       .source =
           "a frame's age when it arrives: the filter applies it at the instant it was "
           "exposed and replays the odometry since (measure it: film a clock beside the host's)",
       .number = [](VisionConfig& s) { return &s.latency; }},
      {.name = "pixel_noise",
       .unit = "px",
       .min = 1e-3,
       .max = 100.0,
       .source =
           "standard deviation of a target's sub-pixel centroid (the measurement's "
           "covariance follows from it through the triangulation); 0.025 px: what a 30-mm disc at "
           "half a metre gives, measured on the simulator's frames (blur 0.7 px, noise 2 levels)",
       .number = [](VisionConfig& s) { return &s.pixel_noise; }},
      {.name = "match_gate",
       .unit = "px",
       .min = 0.1,
       .max = 1000.0,
       .source = "farthest a target's centroid may lie from where the predicted pose projects "
                 "it: the search's gate when the last pair gave no pose (acquisition, a bump); "
                 "otherwise it follows the prediction's error (docs/vision.md)",
       .number = [](VisionConfig& s) { return &s.match_gate; }},
      {.name = "target_diameter",
       .unit = "m",
       .min = 0.005,
       .max = 1.0,
       .source = "diameter of the black discs on their white cards (docs/vision.md)",
       .number = [](VisionConfig& s) { return &s.target_diameter; }},
      {.name = "targets",
       .count = 4,
       .unit = "m, m, m, rad",
       .min = -1e6,
       .max = 1e6,
       .source = "the map: one [x, y, z, yaw] row per target, its disc's centre in the world and "
                 "the heading its face looks towards; default: the four walls of a room around the "
                 "start, "
                 "every 10 cm at the cameras' height (docs/vision.md)",
       .rows = [](VisionConfig& s) { return &s.targets; },
       .max_rows = 100000},
  };
  return keys;
}

}  // namespace mmprint::vision
