#include "mmprint/core/config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "mmprint/core/error.hpp"

namespace mmprint {

MotionLimits Config::default_motion_limits() {
  // Assumed until the robot model bounds them by its joints: a nozzle speed a differential
  // drive platform with EMG30 wheels keeps with margin (170 rpm on 50 mm wheels is 0.9 m/s),
  // a leadscrew-limited Z, and Marlin's defaults for the extruder and the junction deviation.
  MotionLimits m;
  m.max_velocity_xy = 0.15;
  m.max_velocity_z = 0.008;
  m.max_velocity_e = 0.12;
  m.max_accel_xy = 1.5;
  m.max_accel_z = 0.2;
  m.max_accel_e = 5.0;
  m.accel_print = 1.0;
  m.accel_travel = 1.25;
  m.accel_retract = 5.0;
  m.junction_deviation = 0.013e-3;
  m.min_feed_print = 0.0;
  m.min_feed_travel = 0.0;
  return m;
}

Config default_config() {
  Config c;
  // The thesis' stereo pair, level, looking to the platform's left (away from the arm) with a
  // 12-cm baseline along the platform. The targets: a room around the start, every 10 cm at
  // the cameras' height, facing in — the wall 0.6 m to the left (x from −0.6 to 2.4 m), the
  // one behind (x = −1.0 m), the one to the right (y = −1.4 m) and the one ahead (x = 3.0 m):
  // whichever way the platform turns, some are in view.
  c.vision.left.position[0] = -0.06;
  c.vision.right.position[0] = 0.06;
  c.vision.left.position[1] = c.vision.right.position[1] = 0.10;
  constexpr double kHalfTurn = 3.141592653589793;
  for (int i = 0; i <= 30; ++i)  // left
    c.vision.targets.push_back({(-600 + 100 * i) / 1000.0, 0.6, 0.2, -kHalfTurn / 2});
  for (int i = 0; i <= 18; ++i)  // behind
    c.vision.targets.push_back({-1.0, (-1200 + 100 * i) / 1000.0, 0.2, 0.0});
  for (int i = 0; i <= 38; ++i)  // right
    c.vision.targets.push_back({(-800 + 100 * i) / 1000.0, -1.4, 0.2, kHalfTurn / 2});
  for (int i = 0; i <= 18; ++i)  // ahead
    c.vision.targets.push_back({3.0, (-1200 + 100 * i) / 1000.0, 0.2, kHalfTurn});
  return c;
}

namespace {

// One key of the configuration: where it lives in Config, its unit, its range, its meaning.
struct Field {
  const char* key;  // dotted path, e.g. "gcode.arc_tolerance"
  int count;        // 1 = scalar, 2 = [a, b], 3 = [x, y, z]
  bool integer;
  double lo, hi;  // allowed range of every element
  bool lo_open;   // lo itself is not allowed (strictly positive values)
  const char* unit;
  const char* doc;
  double* (*at)(Config&);                      // a double field (null for an integer field)
  int* (*at_int)(Config&) = nullptr;           // an integer field
  std::string* (*at_text)(Config&) = nullptr;  // a text field (lo, hi: its length)
  // A list of rows of `count` numbers (the target map), any length from lo_rows to hi_rows.
  std::vector<std::array<double, 4>>* (*at_rows)(Config&) = nullptr;
  int lo_rows = 0, hi_rows = 0;
};

#define MM_AT(expr) [](Config& c) -> double* { return &(expr); }
#define MM_CAMERA(side, what)                                                                   \
  {"vision.cameras." #side ".source",                                                           \
   1,                                                                                           \
   false,                                                                                       \
   0,                                                                                           \
   4096,                                                                                        \
   false,                                                                                       \
   "text",                                                                                      \
   what                                                                                         \
   ": what cv::VideoCapture opens, a device index (0), a file or a URL; empty: the "            \
   "simulator's stream",                                                                        \
   nullptr,                                                                                     \
   nullptr,                                                                                     \
   [](Config& c) { return &c.vision.side.source; }},                                            \
      {"vision.cameras." #side ".position",                                                     \
       3,                                                                                       \
       false,                                                                                   \
       -10.0,                                                                                   \
       10.0,                                                                                    \
       false,                                                                                   \
       "m",                                                                                     \
       "its optical centre in the platform frame (x forward, y left, z up from the wheel "      \
       "axis' centre on the floor)",                                                            \
       MM_AT(c.vision.side.position[0])},                                                       \
      {"vision.cameras." #side ".direction",                                                    \
       2,                                                                                       \
       false,                                                                                   \
       -6.3,                                                                                    \
       6.3,                                                                                     \
       false,                                                                                   \
       "rad",                                                                                   \
       "its optical axis in the platform frame: yaw from x towards y, pitch downwards",         \
       MM_AT(c.vision.side.direction[0])},                                                      \
      {"vision.cameras." #side ".roll",                                                         \
       1,                                                                                       \
       false,                                                                                   \
       -3.2,                                                                                    \
       3.2,                                                                                     \
       false,                                                                                   \
       "rad",                                                                                   \
       "its turn about the optical axis (> 0: the picture turns clockwise); 0: the image's "   \
       "rows level",                                                                            \
       MM_AT(c.vision.side.roll)},                                                              \
      {"vision.cameras." #side ".intrinsics",                                                   \
       4,                                                                                       \
       false,                                                                                   \
       0.0,                                                                                     \
       1e5,                                                                                     \
       false,                                                                                   \
       "px",                                                                                    \
       "fx, fy, cx, cy (mmprint calibrate-cameras writes them); default: 60 deg across 640 px", \
       MM_AT(c.vision.side.intrinsics[0])},                                                     \
      {"vision.cameras." #side ".distortion",                                                   \
       5,                                                                                       \
       false,                                                                                   \
       -100.0,                                                                                  \
       100.0,                                                                                   \
       false,                                                                                   \
       "1",                                                                                     \
       "k1, k2, p1, p2, k3 of OpenCV's lens model; default: a mild barrel",                     \
       MM_AT(c.vision.side.distortion[0])},                                                     \
  {                                                                                             \
    "vision.cameras." #side ".resolution", 2, true, 16, 16384, false, "px",                     \
        "width and height of its images", MM_AT(c.vision.side.resolution[0])                    \
  }

const std::vector<Field>& schema() {
  static const std::vector<Field> fields = {
      // --- the robot (thesis section 2 and its hardware) ---
      {"geometry.hplat", 1, false, 0.0, 2.0, false, "m",
       "height of the arm's base above the wheel-axis frame (Table 1 row 5); assumed: the "
       "thesis gives no figure, chosen so that the nozzle reaches the floor at z_q = 0",
       MM_AT(c.geometry.hplat)},
      {"geometry.dbase", 1, false, 0.0, 2.0, false, "m",
       "wheel-axis centre to arm base (Table 1 row 7); assumed: no figure in the thesis, the "
       "base at the platform's side",
       MM_AT(c.geometry.dbase)},
      {"geometry.alpha", 1, false, -3.2, 3.2, false, "rad",
       "angle of the base offset (Table 1 rows 6, 8); assumed: 0, the base beside the wheel axis",
       MM_AT(c.geometry.alpha)},
      {"geometry.ee", 1, false, -2.0, 2.0, false, "m",
       "nozzle offset along the last frame's z, which points down (Table 1 row 12; ERRATA: it "
       "lowers the nozzle); assumed equal to hplat",
       MM_AT(c.geometry.ee)},
      {"platform.wheel_radius", 1, false, 0.0, 1.0, true, "m",
       "wheel radius; datasheet: the 100 mm wheels of the EMG30/MD25 drive kit",
       MM_AT(c.platform.wheel_radius)},
      {"platform.track_width", 1, false, 0.0, 5.0, true, "m",
       "distance between the wheels' contact lines; assumed for the Rasteirinho platform",
       MM_AT(c.platform.track_width)},
      {"platform.initial_pose", 3, false, -1e6, 1e6, false, "m, m, rad",
       "x_q, y_q, theta_q of the wheel-axis centre at the start (world frame)",
       MM_AT(c.platform.initial_pose[0])},
      {"platform.initial_arm", 3, false, -6.3, 6.3, false, "rad, m, m",
       "rot_q, z_q, r_q of the arm at the start (inside their strokes); assumed: the preferred "
       "posture, the nozzle 5 mm above the floor",
       MM_AT(c.platform.initial_arm[0])},
      {"limits.rot_q", 2, false, -6.3, 6.3, false, "rad",
       "stroke of the revolute joint; assumed: a half turn, the arm on the platform's side",
       MM_AT(c.limits.rot_q[0])},
      {"limits.z_q", 2, false, -2.0, 2.0, false, "m",
       "stroke of the vertical leadscrew; assumed: 15 cm of build height", MM_AT(c.limits.z_q[0])},
      {"limits.r_q", 2, false, -2.0, 2.0, false, "m",
       "stroke of the horizontal leadscrew; assumed: 5 to 30 cm from the revolute axis (r_q = 0 "
       "is a singularity)",
       MM_AT(c.limits.r_q[0])},
      {"limits.velocity.v", 1, false, 0.0, 10.0, true, "m/s",
       "platform speed; assumed: a third of the EMG30's rated 0.89 m/s on these wheels",
       MM_AT(c.limits.velocity.v)},
      {"limits.velocity.omega", 1, false, 0.0, 100.0, true, "rad/s", "platform turn rate; assumed",
       MM_AT(c.limits.velocity.omega)},
      {"limits.velocity.rot_dot", 1, false, 0.0, 100.0, true, "rad/s",
       "revolute joint; from the EMG30's rated 170 rpm through the worm gear",
       MM_AT(c.limits.velocity.rot_dot)},
      {"limits.velocity.z_dot", 1, false, 0.0, 10.0, true, "m/s",
       "vertical leadscrew; from 170 rpm and the lead", MM_AT(c.limits.velocity.z_dot)},
      {"limits.velocity.r_dot", 1, false, 0.0, 10.0, true, "m/s",
       "horizontal leadscrew; from 170 rpm and the lead", MM_AT(c.limits.velocity.r_dot)},
      {"limits.acceleration.v", 1, false, 0.0, 100.0, true, "m/s^2",
       "platform; assumed: no wheel slip on a smooth floor", MM_AT(c.limits.acceleration.v)},
      {"limits.acceleration.omega", 1, false, 0.0, 1000.0, true, "rad/s^2", "platform; assumed",
       MM_AT(c.limits.acceleration.omega)},
      {"limits.acceleration.rot_dot", 1, false, 0.0, 1000.0, true, "rad/s^2",
       "revolute joint; assumed", MM_AT(c.limits.acceleration.rot_dot)},
      {"limits.acceleration.z_dot", 1, false, 0.0, 100.0, true, "m/s^2",
       "vertical leadscrew; assumed", MM_AT(c.limits.acceleration.z_dot)},
      {"limits.acceleration.r_dot", 1, false, 0.0, 100.0, true, "m/s^2",
       "horizontal leadscrew; assumed", MM_AT(c.limits.acceleration.r_dot)},
      {"drive.worm_ratio", 1, false, 0.0, 1e4, true, "1",
       "motor turns per turn of the revolute joint (thesis: a worm-and-wheel set); assumed 30:1",
       MM_AT(c.drive.worm_ratio)},
      {"drive.lead_z", 1, false, 0.0, 0.1, true, "m/rev",
       "travel per turn of the vertical leadscrew; assumed: a T8 screw of 8 mm lead",
       MM_AT(c.drive.lead_z)},
      {"drive.lead_r", 1, false, 0.0, 0.1, true, "m/rev",
       "travel per turn of the horizontal leadscrew; assumed: as lead_z", MM_AT(c.drive.lead_r)},
      {"drive.backlash", 3, false, 0.0, 0.1, false, "rad, m, m",
       "backlash of the revolute drive and the two leadscrews as measured on the robot: the "
       "host estimates each joint through this gap (0 = not compensated); the simulator's own "
       "gap is sim.joints.backlash",
       MM_AT(c.drive.backlash[0])},
      {"motor.voltage", 1, false, 0.0, 100.0, true, "V", "EMG30 rated voltage (datasheet)",
       MM_AT(c.motor.voltage)},
      {"motor.rated_speed", 1, false, 0.0, 1000.0, true, "rad/s",
       "EMG30 rated output speed, 170 rpm (datasheet)", MM_AT(c.motor.rated_speed)},
      {"motor.no_load_speed", 1, false, 0.0, 1000.0, true, "rad/s",
       "EMG30 no-load output speed, 216 rpm (datasheet)", MM_AT(c.motor.no_load_speed)},
      {"motor.rated_torque", 1, false, 0.0, 100.0, true, "N*m",
       "EMG30 rated torque, 1.5 kg*cm (datasheet)", MM_AT(c.motor.rated_torque)},
      {"motor.stall_current", 1, false, 0.0, 100.0, true, "A", "EMG30 stall current (datasheet)",
       MM_AT(c.motor.stall_current)},
      {"motor.encoder_counts", 1, false, 0.0, 1e6, true, "1/rev",
       "EMG30 encoder counts per output revolution (datasheet)", MM_AT(c.motor.encoder_counts)},
      {"dynamics.rot_mass", 1, false, 0.0, 100.0, false, "kg",
       "what the revolute joint turns besides the carriages; assumed", MM_AT(c.dynamics.rot_mass)},
      {"dynamics.rot_inertia", 1, false, 0.0, 100.0, false, "kg*m^2",
       "of the column about the revolute axis; assumed", MM_AT(c.dynamics.rot_inertia)},
      {"dynamics.z_mass", 1, false, 0.0, 100.0, false, "kg", "vertical carriage; assumed",
       MM_AT(c.dynamics.z_mass)},
      {"dynamics.r_mass", 1, false, 0.0, 100.0, false, "kg",
       "horizontal arm with the print head; assumed", MM_AT(c.dynamics.r_mass)},
      {"dynamics.r_inertia", 1, false, 0.0, 100.0, false, "kg*m^2",
       "of the horizontal arm about its centre of mass (vertical axis); assumed",
       MM_AT(c.dynamics.r_inertia)},
      {"dynamics.r_com", 1, false, -2.0, 2.0, false, "m",
       "the horizontal arm's centre of mass, from the nozzle axis towards the column; assumed",
       MM_AT(c.dynamics.r_com)},
      {"control.rate_hz", 1, false, 1.0, 10000.0, false, "Hz",
       "control and trajectory sampling rate (the thesis ran the loop at 100 Hz)",
       MM_AT(c.control.rate_hz)},
      {"control.ik.yaw_task", 1, true, 0, 1, false, "1",
       "0: the nozzle's position is the task (its yaw is free: a round nozzle), 1: position and "
       "yaw",
       nullptr, [](Config& c) -> int* { return &c.control.ik.yaw_task; }},
      {"control.ik.kp_period", 1, false, 0.0, 0.99, true, "1",
       "K_P*T of the closed-loop IK (eq. 12): the error shrinks by (1 - K_P*T) per period",
       MM_AT(c.control.ik.kp_period)},
      {"control.ik.sigma_threshold", 1, false, 0.0, 10.0, true, "1",
       "damping starts when the smallest singular value falls below this (Chiaverini 1994)",
       MM_AT(c.control.ik.sigma_threshold)},
      {"control.ik.damping_max", 1, false, 0.0, 10.0, false, "1",
       "largest damping factor, reached at the singularity", MM_AT(c.control.ik.damping_max)},
      {"control.ik.weight_v", 1, false, 0.0, 1e6, true, "1",
       "cost of platform speed against the arm joints' (the platform is the less precise "
       "actuator)",
       MM_AT(c.control.ik.weight_v)},
      {"control.ik.weight_omega", 1, false, 0.0, 1e6, true, "1", "cost of platform turning",
       MM_AT(c.control.ik.weight_omega)},
      {"control.ik.posture_gain", 1, false, 0.0, 100.0, false, "1/s",
       "null-space pull towards the preferred arm posture", MM_AT(c.control.ik.posture_gain)},
      {"control.ik.rot_preferred", 1, false, -6.3, 6.3, false, "rad",
       "preferred revolute angle (inside limits.rot_q)", MM_AT(c.control.ik.rot_preferred)},
      {"control.ik.r_preferred", 1, false, -2.0, 2.0, false, "m",
       "preferred horizontal reach (inside limits.r_q)", MM_AT(c.control.ik.r_preferred)},
      {"control.ik.leash", 1, false, 0.0, 2.0, false, "m",
       "how far the nozzle may go before it drags the platform (smaller features are printed "
       "by the arm alone)",
       MM_AT(c.control.ik.leash)},
      {"control.ik.guide_omega", 1, false, 0.0, 100.0, true, "rad/s",
       "natural frequency of the platform's reference (critically damped)",
       MM_AT(c.control.ik.guide_omega)},
      {"control.ik.heading_omega", 1, false, 0.0, 100.0, true, "rad/s",
       "natural frequency of the reference heading", MM_AT(c.control.ik.heading_omega)},
      {"control.ik.max_turn_rate", 1, false, 0.0, 100.0, true, "rad/s",
       "fastest turn of the reference heading", MM_AT(c.control.ik.max_turn_rate)},
      {"control.ik.max_turn_accel", 1, false, 0.0, 1000.0, true, "rad/s^2",
       "largest angular acceleration of the reference heading", MM_AT(c.control.ik.max_turn_accel)},
      // --- the simulated hardware (drivers/sim): what the datasheets do not say ---
      {"sim.seed", 1, true, 0, 2147483647, false, "1",
       "seed of every random flaw of the simulator: a run is deterministic for a given seed",
       nullptr, [](Config& c) -> int* { return &c.sim.seed; }},
      {"sim.ideal", 1, true, 0, 1, false, "1",
       "1: an ideal robot, without the flaws of its own (wheel and track errors, slip, floor, "
       "backlash, drive friction); motors, boards and encoders stay real",
       nullptr, [](Config& c) -> int* { return &c.sim.ideal; }},
      {"sim.platform.wheel_radius_error", 2, false, -0.2, 0.2, false, "1",
       "left and right wheel radius, true over nominal minus 1: what is left after a "
       "calibration such as Borenstein's UMBmark (+0.1 %, -0.08 %; uncalibrated rubber wheels "
       "differ by 0.5 % and more)",
       MM_AT(c.sim.platform.wheel_radius_error[0])},
      {"sim.platform.track_width_error", 1, false, -0.2, 0.2, false, "1",
       "track width, true over nominal minus 1, after calibration (+0.2 %; the contact "
       "patches' width makes it uncertain by 1 % and more before)",
       MM_AT(c.sim.platform.track_width_error)},
      {"sim.platform.mass", 1, false, 0.0, 1000.0, true, "kg",
       "the platform with the arm, as the wheels carry it; assumed", MM_AT(c.sim.platform.mass)},
      {"sim.platform.inertia", 1, false, 0.0, 1000.0, true, "kg*m^2",
       "about the vertical through the wheel axis; assumed: 4 kg over a 0.3 m square",
       MM_AT(c.sim.platform.inertia)},
      {"sim.platform.rolling_resistance", 1, false, 0.0, 1.0, false, "1",
       "rolling-resistance coefficient of the wheels (rubber on a hard floor: 0.01 to 0.03)",
       MM_AT(c.sim.platform.rolling_resistance)},
      {"sim.platform.slip", 1, false, 0.0, 0.5, false, "1",
       "standard deviation of each wheel's slip ratio (ground speed = rim speed x (1 - s)); "
       "assumed: 0.3 % on a clean floor",
       MM_AT(c.sim.platform.slip)},
      {"sim.platform.slip_time", 1, false, 0.0, 100.0, true, "s",
       "correlation time of the slip (a first-order random process); assumed",
       MM_AT(c.sim.platform.slip_time)},
      {"sim.platform.floor_noise", 1, false, 0.0, 1.0, false, "rad/sqrt(m)",
       "heading random walk per square root of distance rolled, from an uneven floor; assumed",
       MM_AT(c.sim.platform.floor_noise)},
      {"sim.joints.backlash", 3, false, 0.0, 0.1, false, "rad, m, m",
       "backlash of the revolute drive (plastic gear on a threaded rod), the vertical and the "
       "horizontal leadscrew nut; assumed: 0.2 deg, 0.05 mm, 0.05 mm",
       MM_AT(c.sim.joints.backlash[0])},
      {"sim.joints.friction", 3, false, 0.0, 1000.0, false, "N*m, N, N",
       "Coulomb friction of the revolute drive (at the joint) and of each leadscrew nut; "
       "assumed: the drag of a plastic gear and of T8 nuts, a few newtons",
       MM_AT(c.sim.joints.friction[0])},
      {"sim.link.latency", 1, false, 0.0, 1.0, false, "s",
       "from the host's command to the MD25's register: a USB frame (1 ms), the bridge's loop "
       "and three I2C writes at 100 kHz; assumed 4 ms",
       MM_AT(c.sim.link.latency)},
      {"sim.motor.no_load_current", 1, false, 0.0, 10.0, false, "A",
       "EMG30 current at its no-load speed (datasheet: 150 mA); sets K = (V - R*i0)/w0 and the "
       "gearbox friction K*i0",
       MM_AT(c.sim.motor.no_load_current)},
      {"sim.motor.inductance", 1, false, 0.0, 1.0, true, "H",
       "EMG30 armature inductance; assumed: not in the datasheet, 2 mH is typical of a 12 V "
       "motor of this size (L/R = 0.4 ms)",
       MM_AT(c.sim.motor.inductance)},
      {"sim.motor.inertia", 1, false, 0.0, 1.0, true, "kg*m^2",
       "rotor and gearbox inertia at the output shaft; assumed: gives the EMG30 a mechanical "
       "time constant J*R/K^2 of about 40 ms",
       MM_AT(c.sim.motor.inertia)},
      {"sim.motor.coulomb_share", 1, false, 0.0, 1.0, false, "1",
       "share of the no-load friction that is Coulomb (the rest viscous); assumed: a gearbox "
       "loses mostly to sliding friction",
       MM_AT(c.sim.motor.coulomb_share)},
      {"sim.md25.battery_voltage", 1, false, 0.0, 30.0, true, "V",
       "open-circuit battery voltage; a charged 12 V lead-acid battery reads 12.6 V",
       MM_AT(c.sim.md25.battery_voltage)},
      {"sim.md25.battery_resistance", 1, false, 0.0, 10.0, false, "ohm",
       "battery internal resistance with its wiring (the voltage sags with the motors' "
       "current); assumed",
       MM_AT(c.sim.md25.battery_resistance)},
      {"sim.md25.regulation_period", 1, false, 0.0, 1.0, true, "s",
       "loop period of the MD25's speed regulation (encoder feedback); assumed: not documented",
       MM_AT(c.sim.md25.regulation_period)},
      {"sim.md25.regulation_gain", 1, false, 0.0, 1000.0, false, "1/s",
       "the regulator's integral gain: PWM duty added per second per unit of relative speed "
       "error; assumed (not documented): 30/s makes up a motor's friction at a few steps' "
       "speed within about 0.1 s, 'dynamically' as the board's documentation says",
       MM_AT(c.sim.md25.regulation_gain)},
      {"control.platform.law", 1, true, 0, 1, false, "1",
       "the platform's tracking law: 0 the thesis' eq. 35 (with its k4*sign(e_D)*e_L^2 term), "
       "1 Kanayama et al. 1990 (the same without it: smooth, with a Lyapunov proof)",
       nullptr, [](Config& c) -> int* { return &c.control.platform.law; }},
      {"control.platform.k1", 1, false, 0.0, 1000.0, true, "1/s",
       "gain on the error along the driving direction: it decays as exp(-k1*t); 3/s closes it "
       "in about a second, slow against the 100 Hz loop",
       MM_AT(c.control.platform.k1)},
      {"control.platform.k2", 1, false, 0.0, 1e8, true, "1/m^2",
       "lateral gain: the lateral error's natural frequency is v*sqrt(k2), 0.5 rad/s at the "
       "platform's typical 1 cm/s",
       MM_AT(c.control.platform.k2)},
      {"control.platform.k3", 1, false, 0.0, 1e5, true, "1/m",
       "heading gain; k3^2 = 4*k2 damps the lateral error critically (Kanayama's linearisation)",
       MM_AT(c.control.platform.k3)},
      {"control.platform.k4", 1, false, 0.0, 1e6, false, "1/(m*s)",
       "the thesis' extra term k4*sign(e_D)*e_L^2 in v (law 0 only); assumed",
       MM_AT(c.control.platform.k4)},
      {"control.arm.law", 1, true, 0, 1, false, "1",
       "the arm joints' law: 0 Merabet & Gu's nonlinear predictive control (eq. 28-32) on the "
       "Newton-Euler model, 1 feed-forward rates with a PI loop on the joint positions",
       nullptr, [](Config& c) -> int* { return &c.control.arm.law; }},
      {"control.arm.prediction_time", 1, false, 0.0, 10.0, true, "s",
       "the NMPC's prediction time tau: K1 = 10/(3 tau^2), K2 = 5/(2 tau) (docs: derived from "
       "eq. 28-30); 0.1 s gives 18 rad/s and a damping of 0.68, slow against the 100 Hz loop",
       MM_AT(c.control.arm.prediction_time)},
      {"control.arm.observer_rate", 1, false, 0.0, 1000.0, false, "1/s",
       "rate of the NMPC's uncertainty estimate (eq. 32, L = B0*rate): a constant disturbance "
       "is learnt with this time constant's inverse; 20/s, tuned on the simulator (40 still "
       "stable at tau = 0.1 s)",
       MM_AT(c.control.arm.observer_rate)},
      {"control.arm.kp", 1, false, 0.0, 1000.0, false, "1/s",
       "the PI baseline's proportional gain on the joint position error (tuned on the "
       "simulator: 30/s with ki 50 oscillates)",
       MM_AT(c.control.arm.kp)},
      {"control.arm.ki", 1, false, 0.0, 1e5, false, "1/s^2", "the PI baseline's integral gain",
       MM_AT(c.control.arm.ki)},
      {"control.platform.k5", 1, false, 0.0, 100.0, false, "1/s",
       "heading gain independent of the speed (law 1): Kanayama's law alone cannot turn a "
       "standing platform; k5*sin(e_theta) keeps its Lyapunov function decreasing",
       MM_AT(c.control.platform.k5)},
      {"control.odometry.wheel_noise", 1, false, 0.0, 1.0, false, "m^2/m",
       "variance of each wheel's travel per metre rolled (slip, radius errors): the odometry "
       "EKF's process noise; 1e-5 is 3 mm of one sigma per metre",
       MM_AT(c.control.odometry.wheel_noise)},
      {"sim.camera.fps", 1, false, 0.0, 240.0, true, "Hz",
       "frames per second of each simulated camera; assumed: a USB camera gives 30 at "
       "640x480, 15 leaves the host's core time for the rest",
       MM_AT(c.sim.camera.fps)},
      {"sim.camera.latency", 1, false, 0.0, 1.0, false, "s",
       "from a frame's exposure to its arrival at the host (USB transfer, JPEG decoding); "
       "assumed: 40 ms, typical of a UVC camera's MJPEG stream",
       MM_AT(c.sim.camera.latency)},
      {"sim.camera.noise", 1, false, 0.0, 100.0, false, "grey levels",
       "standard deviation of each pixel's noise (8-bit image); assumed: an indoor scene",
       MM_AT(c.sim.camera.noise)},
      {"sim.camera.blur", 1, false, 0.0, 20.0, false, "px",
       "standard deviation of the Gaussian blur of the optics (focus, motion); assumed",
       MM_AT(c.sim.camera.blur)},
      {"sim.camera.exposure", 1, false, 0.0, 10.0, true, "1",
       "brightness gain of the scene: 1 puts the white cards at 220 grey levels, the discs at 30",
       MM_AT(c.sim.camera.exposure)},
      {"sim.camera.clutter", 1, true, 0, 10000, false, "1",
       "random dark and light shapes on the walls around the targets (posters, sockets, "
       "shadows) that the detector must not take for targets",
       nullptr, [](Config& c) -> int* { return &c.sim.camera.clutter; }},
      {"sim.camera.stream_port", 1, true, 0, 65535, false, "1",
       "TCP port on 127.0.0.1 where `mmprint sim` serves both cameras' frames as MJPEG "
       "(http://127.0.0.1:PORT/left.mjpg and /right.mjpg, what vision.cameras.*.source names "
       "for a print on the sim's link); 0: no cameras",
       nullptr, [](Config& c) -> int* { return &c.sim.camera.stream_port; }},
      {"sim.camera.resolution", 2, true, 0, 16384, false, "px",
       "the true cameras' width and height, principal point at the centre, where they are not "
       "the calibrated ones (vision.cameras.*.resolution); 0 0: as calibrated",
       MM_AT(c.sim.camera.resolution[0])},
      {"sim.camera.fov", 1, false, 0.0, 3.0, false, "rad",
       "the true cameras' horizontal field of view, where not the calibrated one (a "
       "calibration error to simulate); 0: as calibrated",
       MM_AT(c.sim.camera.fov)},
      {"sim.camera.baseline", 1, false, 0.0, 2.0, false, "m",
       "the true distance between the two optical centres, about their calibrated midpoint; "
       "0: as calibrated",
       MM_AT(c.sim.camera.baseline)},
      // --- the cameras and the targets (vision/) ---
      {"vision.enabled", 1, true, 0, 1, false, "1",
       "1: the cameras correct the platform's pose (fused with the wheels' odometry); 0: "
       "odometry alone, as print --no-vision",
       nullptr, [](Config& c) -> int* { return &c.vision.enabled; }},
      {"vision.latency", 1, false, 0.0, 1.0, false, "s",
       "a frame's age when it arrives: the filter applies it at the instant it was exposed "
       "and replays the odometry since (measure it: film a clock beside the host's)",
       MM_AT(c.vision.latency)},
      {"vision.pixel_noise", 1, false, 0.0, 100.0, true, "px",
       "standard deviation of a target's sub-pixel centroid (the measurement's covariance "
       "follows from it through the triangulation); 0.025 px: what a 30-mm disc at half a "
       "metre gives, measured on the simulator's frames (blur 0.7 px, noise 2 levels)",
       MM_AT(c.vision.pixel_noise)},
      {"vision.match_gate", 1, false, 0.0, 1000.0, true, "px",
       "farthest a target's centroid may lie from where the predicted pose projects it",
       MM_AT(c.vision.match_gate)},
      {"vision.target_diameter", 1, false, 0.0, 1.0, true, "m",
       "diameter of the black discs on their white cards (docs/vision.md)",
       MM_AT(c.vision.target_diameter)},
      MM_CAMERA(left,
                "the left camera of the pair (as the images are seen: the right one is "
                "to its +x in its own frame)"),
      MM_CAMERA(right, "the right camera of the pair"),
      {"vision.targets", 4, false, -1e6, 1e6, false, "m, m, m, rad",
       "the map: one [x, y, z, yaw] row per target, its disc's centre in the world and the "
       "heading its face looks towards; default: the four walls of a room around the start, "
       "every 10 cm at the cameras' height (docs/vision.md)",
       nullptr, nullptr, nullptr, [](Config& c) { return &c.vision.targets; }, 0, 100000},
      // --- the part and its G-code ---
      {"part.origin", 3, false, -1e6, 1e6, false, "m",
       "where the G-code origin lands in the world (DESIGN.md placement); default: the centre "
       "of a 200-mm bed (100, 100 mm) under the nozzle's start with the default pose and arm",
       MM_AT(c.part.origin[0])},
      {"part.yaw", 1, false, -10.0, 10.0, false, "rad", "rotation of the part about world Z",
       MM_AT(c.part.yaw)},
      {"gcode.arc_tolerance", 1, false, 0.0, 1e-3, true, "m",
       "largest sagitta of the chords that replace a G2/G3 arc; 0.01 mm as Marlin's arc tolerance",
       MM_AT(c.gcode.arc_tolerance)},
      {"gcode.default_feed", 1, false, 0.0, 10.0, true, "m/s",
       "feed before the file's first F word; Marlin's default, 1500 mm/min",
       MM_AT(c.gcode.default_feed)},
      {"gcode.extruders", 1, true, 1, 16, false, "1",
       "number of tools, T0..T(n-1); the thesis robot has one print head", nullptr,
       [](Config& c) -> int* { return &c.gcode.extruders; }},
      {"gcode.max_coordinate", 1, false, 0.0, 1e6, true, "m",
       "a coordinate beyond this is refused as absurd; assumed: a print 100 m across is a mistake",
       MM_AT(c.gcode.max_coordinate)},
      {"gcode.max_hotend_temperature", 1, false, 0.0, 1000.0, true, "degC",
       "hotend targets above this are refused; assumed: the limit of a PTFE-lined hotend",
       MM_AT(c.gcode.max_hotend_temperature)},
      {"gcode.max_bed_temperature", 1, false, 0.0, 1000.0, true, "degC",
       "bed targets above this are refused; assumed (the robot prints on the floor)",
       MM_AT(c.gcode.max_bed_temperature)},
      {"gcode.retraction.length", 1, false, 0.0, 0.1, false, "m",
       "filament pulled back by G10 (M207 S); Marlin's default", MM_AT(c.gcode.retraction.length)},
      {"gcode.retraction.speed", 1, false, 0.0, 1.0, true, "m/s", "filament speed of G10 (M207 F)",
       MM_AT(c.gcode.retraction.speed)},
      {"gcode.retraction.zlift", 1, false, 0.0, 0.1, false, "m",
       "nozzle lift of G10, undone by G11 (M207 Z)", MM_AT(c.gcode.retraction.zlift)},
      {"gcode.retraction.unretract_extra", 1, false, -0.1, 0.1, false, "m",
       "extra filament pushed by G11 (M208 S)", MM_AT(c.gcode.retraction.unretract_extra)},
      {"gcode.retraction.unretract_speed", 1, false, 0.0, 1.0, true, "m/s",
       "filament speed of G11 (M208 F)", MM_AT(c.gcode.retraction.unretract_speed)},
      {"gcode.retraction.swap_length", 1, false, 0.0, 0.5, false, "m",
       "filament pulled back by G10 S1 (tool swap)", MM_AT(c.gcode.retraction.swap_length)},
      {"print_head.extruder_steps", 1, false, 1.0, 1e7, false, "1/m",
       "extruder steps per metre of filament (93 per mm: an MK8-style drive gear at 1/16 "
       "microstepping; assumed)",
       MM_AT(c.print_head.extruder_steps)},
      {"motion.max_velocity.xy", 1, false, 0.0, 10.0, true, "m/s",
       "nozzle speed in the horizontal plane; M203 X/Y are capped here; assumed, half the "
       "platform's limit",
       MM_AT(c.motion.max_velocity_xy)},
      {"motion.max_velocity.z", 1, false, 0.0, 10.0, true, "m/s",
       "nozzle vertical speed; M203 Z is capped here", MM_AT(c.motion.max_velocity_z)},
      {"motion.max_velocity.e", 1, false, 0.0, 10.0, true, "m/s",
       "filament speed; M203 E is capped here", MM_AT(c.motion.max_velocity_e)},
      {"motion.max_acceleration.xy", 1, false, 0.0, 100.0, true, "m/s^2",
       "horizontal nozzle acceleration; M201 X/Y and M204 are capped here",
       MM_AT(c.motion.max_accel_xy)},
      {"motion.max_acceleration.z", 1, false, 0.0, 100.0, true, "m/s^2",
       "vertical nozzle acceleration; M201 Z is capped here", MM_AT(c.motion.max_accel_z)},
      {"motion.max_acceleration.e", 1, false, 0.0, 1000.0, true, "m/s^2",
       "filament acceleration; M201 E and M204 R are capped here", MM_AT(c.motion.max_accel_e)},
      {"motion.acceleration.print", 1, false, 0.0, 100.0, true, "m/s^2",
       "acceleration of extruding moves until M204 P", MM_AT(c.motion.accel_print)},
      {"motion.acceleration.travel", 1, false, 0.0, 100.0, true, "m/s^2",
       "acceleration of travel moves until M204 T", MM_AT(c.motion.accel_travel)},
      {"motion.acceleration.retract", 1, false, 0.0, 1000.0, true, "m/s^2",
       "filament acceleration of retractions until M204 R", MM_AT(c.motion.accel_retract)},
      {"motion.junction_deviation", 1, false, 0.0, 0.01, false, "m",
       "corner speed model (Marlin/Klipper); M205 J is capped here",
       MM_AT(c.motion.junction_deviation)},
      {"motion.min_feed.print", 1, false, 0.0, 1.0, false, "m/s", "slowest extruding feed (M205 S)",
       MM_AT(c.motion.min_feed_print)},
      {"motion.min_feed.travel", 1, false, 0.0, 1.0, false, "m/s", "slowest travel feed (M205 T)",
       MM_AT(c.motion.min_feed_travel)},
  };
  return fields;
}

#undef MM_CAMERA
#undef MM_AT

SourceLocation mark_of(const YAML::Node& n, const std::string& file) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {file, 0, 0};
  return {file, static_cast<std::uint64_t>(m.line + 1), static_cast<std::uint32_t>(m.column + 1)};
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return fmt::format("'{}'", n.Scalar());
  if (n.IsSequence()) return fmt::format("a list of {}", n.size());
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

// `key`: the name in messages (default: the field's own).
double read_number(const YAML::Node& n, const Field& f, const std::string& file,
                   const std::string& key = {}) {
  const std::string& name = key.empty() ? std::string(f.key) : key;
  double v = 0.0;
  bool ok = n.IsScalar();
  if (ok) {
    const std::string& s = n.Scalar();
    // yaml-cpp converts "true"/"yes" to no double, but it does accept ".nan"/".inf".
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
    if (ok && (s == "true" || s == "false")) ok = false;
  }
  if (!ok) {
    throw ConfigError(
        mark_of(n, file), name,
        fmt::format("expected {}, got {}", f.integer ? "an integer" : "a number", describe(n)));
  }
  if (!std::isfinite(v))
    throw ConfigError(mark_of(n, file), name, fmt::format("must be finite, got {}", describe(n)));
  if (f.integer && v != std::floor(v))
    throw ConfigError(mark_of(n, file), name,
                      fmt::format("expected an integer, got {}", describe(n)));
  const bool below = f.lo_open ? v <= f.lo : v < f.lo;
  if (below || v > f.hi) {
    throw ConfigError(mark_of(n, file), name,
                      fmt::format("{} [{}] is out of range: must be {} {} and <= {}", n.Scalar(),
                                  f.unit, f.lo_open ? ">" : ">=", f.lo, f.hi));
  }
  return v;
}

// Recursively checks a mapping against the schema prefixes; reports the first unknown key.
void check_keys(const YAML::Node& map, const std::string& prefix, const std::string& file,
                const std::set<std::string>& leaves, const std::set<std::string>& sections) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar())
      throw ConfigError(mark_of(it->first, file), prefix.empty() ? "(top level)" : prefix,
                        fmt::format("keys must be plain names, got {}", describe(it->first)));
    const std::string name = it->first.Scalar();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (leaves.count(key)) continue;
    if (sections.count(key)) {
      if (!it->second.IsMap())
        throw ConfigError(mark_of(it->second, file), key,
                          fmt::format("expected a mapping, got {}", describe(it->second)));
      check_keys(it->second, key, file, leaves, sections);
      continue;
    }
    std::string known;
    for (const auto& s : sections)
      if ((prefix.empty() && s.find('.') == std::string::npos) ||
          (!prefix.empty() && s.rfind(prefix + ".", 0) == 0 &&
           s.find('.', prefix.size() + 1) == std::string::npos))
        known += (known.empty() ? "" : ", ") + s.substr(prefix.empty() ? 0 : prefix.size() + 1);
    for (const auto& l : leaves)
      if (!prefix.empty() && l.rfind(prefix + ".", 0) == 0 &&
          l.find('.', prefix.size() + 1) == std::string::npos)
        known += (known.empty() ? "" : ", ") + l.substr(prefix.size() + 1);
    throw ConfigError(mark_of(it->first, file), key,
                      fmt::format("unknown key (known here: {})", known));
  }
}

// The node at a dotted path, or an undefined node. Const access never inserts keys.
YAML::Node find(const YAML::Node& node, std::string_view dotted) {
  if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const std::size_t dot = dotted.find('.');
  const std::string head(dotted.substr(0, dot));
  const YAML::Node child = node[head];
  if (!child.IsDefined() || dot == std::string_view::npos) return child;
  return find(child, dotted.substr(dot + 1));
}

}  // namespace

namespace {
Config parse_config_unchecked(std::string_view yaml_text, const std::string& name);
}

Config parse_config(std::string_view yaml_text, const std::string& name) {
  try {
    return parse_config_unchecked(yaml_text, name);
  } catch (const YAML::Exception& e) {  // anything yaml-cpp throws that the checks missed
    throw ConfigError({name, static_cast<std::uint64_t>(e.mark.line + 1),
                       static_cast<std::uint32_t>(e.mark.column + 1)},
                      "(yaml)", e.msg);
  }
}

namespace {
Config parse_config_unchecked(std::string_view yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::ParserException& e) {
    throw ConfigError({name, static_cast<std::uint64_t>(e.mark.line + 1),
                       static_cast<std::uint32_t>(e.mark.column + 1)},
                      "(syntax)", e.msg);
  }
  Config cfg = default_config();
  if (root.IsNull()) return cfg;  // an empty file: all defaults
  if (!root.IsMap())
    throw ConfigError(mark_of(root, name), "(top level)",
                      fmt::format("expected a mapping of sections, got {}", describe(root)));

  std::set<std::string> leaves, sections;
  for (const Field& f : schema()) {
    leaves.insert(f.key);
    std::string k = f.key;
    for (std::size_t dot = k.rfind('.'); dot != std::string::npos; dot = k.rfind('.')) {
      k.resize(dot);
      sections.insert(k);
    }
  }
  check_keys(root, "", name, leaves, sections);

  for (const Field& f : schema()) {
    const YAML::Node n = find(root, f.key);
    if (!n.IsDefined()) continue;
    if (n.IsNull())
      throw ConfigError(mark_of(n, name), f.key,
                        "has no value (leave the key out to keep the default)");
    if (f.at_int) {
      *f.at_int(cfg) = static_cast<int>(read_number(n, f, name));
      continue;
    }
    if (f.at_text) {
      if (!n.IsScalar())
        throw ConfigError(mark_of(n, name), f.key,
                          fmt::format("expected a text, got {}", describe(n)));
      if (n.Scalar().size() > static_cast<std::size_t>(f.hi))
        throw ConfigError(mark_of(n, name), f.key,
                          fmt::format("is longer than {} characters", f.hi));
      *f.at_text(cfg) = n.Scalar();
      continue;
    }
    if (f.at_rows) {
      if (!n.IsSequence())
        throw ConfigError(mark_of(n, name), f.key,
                          fmt::format("expected a list of [{}] rows, got {}", f.unit, describe(n)));
      if (static_cast<int>(n.size()) < f.lo_rows || static_cast<int>(n.size()) > f.hi_rows)
        throw ConfigError(
            mark_of(n, name), f.key,
            fmt::format("has {} rows: from {} to {} are allowed", n.size(), f.lo_rows, f.hi_rows));
      auto& rows = *f.at_rows(cfg);
      rows.assign(n.size(), {});
      for (std::size_t r = 0; r < n.size(); ++r) {
        const YAML::Node row = n[r];
        if (!row.IsSequence() || static_cast<int>(row.size()) != f.count)
          throw ConfigError(mark_of(row, name), fmt::format("{}[{}]", f.key, r),
                            fmt::format("expected a list of {} numbers [{}], got {}", f.count,
                                        f.unit, describe(row)));
        for (int i = 0; i < f.count; ++i)
          rows[r][static_cast<std::size_t>(i)] =
              read_number(row[i], f, name, fmt::format("{}[{}]", f.key, r));
      }
      continue;
    }
    double* dst = f.at(cfg);
    if (f.count == 1) {
      *dst = read_number(n, f, name);
    } else {
      if (!n.IsSequence() || static_cast<int>(n.size()) != f.count)
        throw ConfigError(
            mark_of(n, name), f.key,
            fmt::format("expected a list of {} numbers, got {}", f.count, describe(n)));
      for (int i = 0; i < f.count; ++i) dst[i] = read_number(n[i], f, name);
    }
  }
  try {
    validate(cfg);
  } catch (const ConfigError& e) {
    throw ConfigError({name, 0, 0}, e.key(), e.message());
  }
  return cfg;
}
}  // namespace

Config load_config(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError({file.string(), 0, 0}, "(file)", "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config(ss.str(), file.string());
}

void validate(const Config& c) {
  const auto fail = [](const char* key, std::string msg) {
    throw ConfigError({}, key, std::move(msg));
  };
  // Strokes: [min, max] with min < max.
  const auto stroke = [&](const char* key, const double(&r)[2], const char* unit) {
    if (!(r[0] < r[1]))
      fail(key,
           fmt::format("[{}, {}] {}: the minimum must be below the maximum", r[0], r[1], unit));
  };
  stroke("limits.rot_q", c.limits.rot_q, "rad");
  stroke("limits.z_q", c.limits.z_q, "m");
  stroke("limits.r_q", c.limits.r_q, "m");
  const auto inside = [&](const char* key, double v, const double(&r)[2], const char* range) {
    if (v < r[0] || v > r[1])
      fail(key, fmt::format("{} is outside {} [{}, {}]", v, range, r[0], r[1]));
  };
  inside("control.ik.rot_preferred", c.control.ik.rot_preferred, c.limits.rot_q, "limits.rot_q");
  inside("control.ik.r_preferred", c.control.ik.r_preferred, c.limits.r_q, "limits.r_q");
  inside("platform.initial_arm[0]", c.platform.initial_arm[0], c.limits.rot_q, "limits.rot_q");
  inside("platform.initial_arm[1]", c.platform.initial_arm[1], c.limits.z_q, "limits.z_q");
  inside("platform.initial_arm[2]", c.platform.initial_arm[2], c.limits.r_q, "limits.r_q");
  if (c.motor.rated_speed > c.motor.no_load_speed)
    fail("motor.rated_speed", "exceeds motor.no_load_speed: a motor is fastest without load");
  // No joint may be asked to go faster than its motor turns at its rated speed.
  const double w = c.motor.rated_speed;  // [rad/s] at the output shaft
  constexpr double kTwoPi = 6.283185307179586;
  const auto reachable = [&](const char* key, double limit, double max, const char* unit,
                             const char* how) {
    if (limit > max * (1 + 1e-9))
      fail(key, fmt::format("{} {} is more than the motor gives at its rated speed ({:.4g} {}, {})",
                            limit, unit, max, unit, how));
  };
  reachable("limits.velocity.v", c.limits.velocity.v, w * c.platform.wheel_radius, "m/s",
            "motor.rated_speed × platform.wheel_radius");
  reachable("limits.velocity.omega", c.limits.velocity.omega,
            2 * w * c.platform.wheel_radius / c.platform.track_width, "rad/s",
            "both wheels at rated speed, in opposite directions");
  reachable("limits.velocity.rot_dot", c.limits.velocity.rot_dot, w / c.drive.worm_ratio, "rad/s",
            "motor.rated_speed / drive.worm_ratio");
  reachable("limits.velocity.z_dot", c.limits.velocity.z_dot, w / kTwoPi * c.drive.lead_z, "m/s",
            "motor.rated_speed × drive.lead_z per turn");
  reachable("limits.velocity.r_dot", c.limits.velocity.r_dot, w / kTwoPi * c.drive.lead_r, "m/s",
            "motor.rated_speed × drive.lead_r per turn");

  const MotionLimits& m = c.motion;
  if (m.accel_print > m.max_accel_xy)
    fail("motion.acceleration.print",
         fmt::format("{} m/s^2 exceeds motion.max_acceleration.xy ({} m/s^2)", m.accel_print,
                     m.max_accel_xy));
  if (m.accel_travel > m.max_accel_xy)
    fail("motion.acceleration.travel",
         fmt::format("{} m/s^2 exceeds motion.max_acceleration.xy ({} m/s^2)", m.accel_travel,
                     m.max_accel_xy));
  if (m.accel_retract > m.max_accel_e)
    fail("motion.acceleration.retract",
         fmt::format("{} m/s^2 exceeds motion.max_acceleration.e ({} m/s^2)", m.accel_retract,
                     m.max_accel_e));
  if (m.min_feed_print > m.max_velocity_xy)
    fail("motion.min_feed.print", "exceeds motion.max_velocity.xy");
  if (m.min_feed_travel > m.max_velocity_xy)
    fail("motion.min_feed.travel", "exceeds motion.max_velocity.xy");
  if (c.gcode.default_feed > m.max_velocity_xy)
    fail("gcode.default_feed", fmt::format("{} m/s exceeds motion.max_velocity.xy ({} m/s)",
                                           c.gcode.default_feed, m.max_velocity_xy));
  if (c.gcode.retraction.speed > m.max_velocity_e)
    fail("gcode.retraction.speed", "exceeds motion.max_velocity.e");
  if (c.gcode.retraction.unretract_speed > m.max_velocity_e)
    fail("gcode.retraction.unretract_speed", "exceeds motion.max_velocity.e");
  if (c.print_head.extruder_steps * m.max_velocity_e > 20000)
    fail("print_head.extruder_steps",
         fmt::format("{} steps/m at motion.max_velocity.e = {} m/s asks for {:.0f} steps/s; the "
                     "bridge makes at most 20 000 a second (lower one of the two)",
                     c.print_head.extruder_steps, m.max_velocity_e,
                     c.print_head.extruder_steps * m.max_velocity_e));
  if (c.gcode.retraction.length + c.gcode.retraction.unretract_extra < 0)
    fail("gcode.retraction.unretract_extra", "would pull back more filament than G10 retracts");
  for (const CameraConfig* cam : {&c.vision.left, &c.vision.right}) {
    const bool left = cam == &c.vision.left;
    const double* k = cam->intrinsics;
    if (!(k[0] > 0 && k[1] > 0))
      fail(left ? "vision.cameras.left.intrinsics" : "vision.cameras.right.intrinsics",
           fmt::format("fx = {}, fy = {} px: the focal lengths must be positive", k[0], k[1]));
    if (k[2] < 0 || k[2] > cam->resolution[0] || k[3] < 0 || k[3] > cam->resolution[1])
      fail(left ? "vision.cameras.left.intrinsics" : "vision.cameras.right.intrinsics",
           fmt::format("the principal point ({}, {}) px is outside the {} x {} image", k[2], k[3],
                       cam->resolution[0], cam->resolution[1]));
  }
  const double dx = c.vision.right.position[0] - c.vision.left.position[0],
               dy = c.vision.right.position[1] - c.vision.left.position[1],
               dz = c.vision.right.position[2] - c.vision.left.position[2];
  if (std::sqrt(dx * dx + dy * dy + dz * dz) < 1e-3)
    fail("vision.cameras.right.position",
         "is within 1 mm of the left camera's: a stereo pair needs a baseline");
  if (c.vision.enabled && c.vision.targets.empty())
    fail("vision.targets",
         "is empty while vision.enabled is 1: give the map of the targets, or set "
         "vision.enabled: 0 (odometry alone)");
}

namespace {

// Shortest exact decimal, always with a '.' so that YAML 1.1 readers (PyYAML) see a float.
std::string yaml_number(double v, bool integer) {
  if (integer) return fmt::format("{}", static_cast<long long>(v));
  std::string s = fmt::format("{}", v + 0.0);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  const std::size_t e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

}  // namespace

namespace {
// A dotted key's sections and leaf: "vision.cameras.left.roll" → vision, cameras, left, roll.
std::vector<std::string> key_path(const std::string& key) {
  std::vector<std::string> path;
  for (std::size_t pos = 0;;) {
    const std::size_t dot = key.find('.', pos);
    path.push_back(key.substr(pos, dot == std::string::npos ? key.npos : dot - pos));
    if (dot == std::string::npos) return path;
    pos = dot + 1;
  }
}
}  // namespace

std::string to_yaml(const Config& config) {
  Config c = config;
  std::string out =
      "# mmprint effective configuration (SI units: m, s, rad, degC).\n"
      "# Every key may be given in a --config file; absent keys keep these values.\n";
  std::vector<std::string> open;  // the sections currently open
  for (const Field& f : schema()) {
    const std::vector<std::string> path = key_path(f.key);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < path.size() && open[common] == path[common])
      ++common;
    open.resize(common);
    for (std::size_t d = common; d + 1 < path.size(); ++d) {
      out += fmt::format("{:{}}{}:\n", "", 2 * d, path[d]);
      open.push_back(path[d]);
    }
    std::string value;
    if (f.at_rows) {  // block style: a row a line
      const auto& rows = *f.at_rows(c);
      const std::string indent(2 * (path.size() - 1), ' ');
      const std::string head =
          fmt::format("{}{}:{}", indent, path.back(), rows.empty() ? " []" : "");
      out += fmt::format("{:<40} # [{}] {}\n", head, f.unit, f.doc);
      for (const auto& row : rows) {
        std::string line = indent + "  - [";
        for (std::size_t i = 0; i < row.size(); ++i)
          line += (i ? ", " : "") + yaml_number(row[i], false);
        out += line + "]\n";
      }
      continue;
    }
    if (f.at_text) {
      value = "\"";
      for (const char ch : *f.at_text(c)) {
        if (ch == '"' || ch == '\\') value += '\\';
        value += ch;
      }
      value += '"';
    } else if (f.at_int) {
      value = fmt::format("{}", *f.at_int(c));
    } else if (const double* v = f.at(c); f.count == 1) {
      value = yaml_number(*v, f.integer);
    } else {
      value = "[";
      for (int i = 0; i < f.count; ++i) value += (i ? ", " : "") + yaml_number(v[i], f.integer);
      value += "]";
    }
    const std::string line =
        fmt::format("{:{}}{}: {}", "", 2 * (path.size() - 1), path.back(), value);
    out += fmt::format("{:<40} # [{}] {}\n", line, f.unit, f.doc);
  }
  return out;
}

namespace {
// Down the sections (made where absent) to the leaf; a Node is a handle into its tree.
void set_path(YAML::Node node, const std::vector<std::string>& path, std::size_t d,
              const YAML::Node& value) {
  if (d + 1 == path.size()) {
    node[path[d]] = value;
    return;
  }
  if (!node[path[d]].IsMap()) node[path[d]] = YAML::Node(YAML::NodeType::Map);
  set_path(node[path[d]], path, d + 1, value);
}
}  // namespace

std::string set_config_keys(std::string_view yaml_text, const std::string& name,
                            const Config& values, const std::vector<std::string>& keys) {
  parse_config(yaml_text, name);  // a configuration to begin with
  YAML::Node root = YAML::Load(std::string(yaml_text));
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  Config c = values;
  for (const std::string& key : keys) {
    const auto f = std::find_if(schema().begin(), schema().end(),
                                [&key](const Field& x) { return key == x.key; });
    if (f == schema().end())
      throw ConfigError({name, 0, 0}, key, "not a configuration key");
    YAML::Node value;
    if (f->at_text) {
      value = *f->at_text(c);
    } else if (f->at_int) {
      value = fmt::format("{}", *f->at_int(c));
    } else if (f->at_rows) {
      for (const auto& row : *f->at_rows(c)) {
        YAML::Node r(YAML::NodeType::Sequence);
        for (const double x : row) r.push_back(yaml_number(x, false));
        r.SetStyle(YAML::EmitterStyle::Flow);
        value.push_back(r);
      }
    } else if (const double* v = f->at(c); f->count == 1) {
      value = yaml_number(*v, f->integer);
    } else {
      for (int i = 0; i < f->count; ++i) value.push_back(yaml_number(v[i], f->integer));
      value.SetStyle(YAML::EmitterStyle::Flow);
    }
    set_path(root, key_path(key), 0, value);
  }
  YAML::Emitter out;
  out.SetIndent(2);
  out << root;
  std::string text = std::string(out.c_str()) + "\n";
  parse_config(text, name);  // what was written reads back
  return text;
}

}  // namespace mmprint
