// The simulator's section of the configuration: the plant's true parameters where they differ
// from the nominal ones, its flaws, and what the datasheets do not give. The structs carry
// their defaults; the table its keys' units, ranges and sources (value, unit, why).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "mmprint/core/config_schema.hpp"

namespace mmprint {

// The simulated hardware's flaws and the figures the datasheets do not give (sim/).
// Each default is documented in config.cpp's schema: value, unit, why.
struct SimMotorConfig {
  double no_load_current = 0.15;  // [A] EMG30 datasheet: 150 mA at 216 rpm, 12 V
  double inductance = 2e-3;       // [H] armature; assumed
  double inertia = 1.5e-3;        // [kg·m²] rotor and gearbox at the output shaft; assumed
  double coulomb_share = 0.6;     // [1] of the no-load friction that is Coulomb; assumed
};

struct SimMd25Config {
  // [1] the true speed of a byte step against md25.speed_per_step, less 1: the boards'
  // regulation reference is not exactly the figure measured on the thesis' board; assumed
  double speed_per_step_error = 0.01;
  double battery_voltage = 12.6;    // [V] open-circuit, a charged 12 V lead-acid battery
  double battery_resistance = 0.1;  // [Ω] internal, with the wiring; assumed
  double regulation_period = 0.01;  // [s] the speed regulator's loop; assumed
  double regulation_gain = 30.0;    // [1/s] duty added per unit of relative speed error; assumed
};

struct SimPlatformConfig {
  double wheel_radius_error[2] = {0.001, -0.0008};  // [1] left, right: true/nominal − 1
  double track_width_error = 0.002;                 // [1] true/nominal − 1
  double mass = 4.0;                                // [kg] platform with the arm
  double inertia = 0.06;             // [kg·m²] about the vertical through the wheel axis
  double rolling_resistance = 0.02;  // [1] rolling-resistance coefficient of the wheels
  double slip = 0.003;               // [1] standard deviation of each wheel's slip ratio
  double slip_time = 0.5;            // [s] correlation time of the slip
  double floor_noise = 2e-4;         // [rad/√m] heading random walk of an uneven floor
};

struct SimJointsConfig {
  double backlash[3] = {3e-3, 0.05e-3, 0.05e-3};  // [rad, m, m] rot_q, z_q, r_q
  double friction[3] = {0.05, 4.0, 3.0};          // [N·m, N, N] Coulomb, at each joint
};

struct SimLinkConfig {
  double latency = 0.004;  // [s] host command to MD25 register (USB, bridge loop, I2C)
};

// The simulated cameras (sim/camera): what the images are made of. Geometry and
// optics are the vision section's (the simulator's cameras are the calibrated ones).
struct SimCameraConfig {
  double fps = 15.0;       // [Hz] frames per second of each camera
  double latency = 0.04;   // [s] from exposure to the frame's arrival at the host
  double noise = 2.0;      // [grey levels] standard deviation of the pixels' noise
  double blur = 0.7;       // [px] standard deviation of the optics' (and motion's) blur
  double exposure = 1.0;   // [1] brightness gain of the scene
  int clutter = 60;        // [1] random shapes on the walls around the targets
  int stream_port = 8090;  // [1] `mmprint sim` serves both cameras as MJPEG on 127.0.0.1 here
  // The true cameras, where they differ from the host's calibration (vision.cameras): 0 keeps
  // the calibrated value (the simulated cameras are then exactly the calibrated ones).
  double resolution[2] = {0, 0};  // [px] width, height (the principal point at the centre)
  double fov = 0;                 // [rad] horizontal field of view
  double baseline = 0;            // [m] the optical centres' distance (about their midpoint)
};

// The true robot where it differs from its drawing (geometry:): offsets added to each key,
// and what the drawing has no key for.
struct SimGeometry {
  double hplat = 0;  // [m]
  double dbase = 0;  // [m]
  double alpha = 0;  // [rad]
  double ee = 0;     // [m]
  double reach = 0;  // [m] the nozzle's distance from the revolute axis less r_q (the arm's
                     //     length against the zero of its leadscrew)
};

struct SimConfig {
  int seed = 1;   // [1] of every random flaw: a run is deterministic for a given seed
  int ideal = 0;  // [1] 1: no flaw of the robot itself (errors, slip, floor, backlash, drive
                  //     friction); the motors, boards and encoders stay as they are
  SimMotorConfig motor;
  SimMd25Config md25;
  SimPlatformConfig platform;
  SimJointsConfig joints;
  SimLinkConfig link;
  SimCameraConfig camera;
  SimGeometry geometry;
  // Timed faults of the robot (sim/faults.hpp reads them): slip, stall, encoder_dead,
  // camera_blackout, bump — none by default.
  std::vector<ConfigRecord> faults;
};

}  // namespace mmprint

namespace mmprint::sim {

// sim.faults: each kind and its fields (seconds of the job, metres, radians).
inline const std::vector<RecordKind>& fault_kinds() {
  static const std::vector<std::string> kMotors = {"left_wheel", "right_wheel", "rot", "z", "r"};
  const RecordField at{.name = "at", .unit = "s", .min = 0, .max = 1e7, .required = true};
  const RecordField lasts{.name = "for", .unit = "s", .min = 0, .max = 1e6, .required = true};
  const RecordField motor{.name = "motor", .unit = "text", .required = true, .choices = kMotors};
  const auto push = [](const char* name, const char* unit, double most) {  // ± most
    return RecordField{.name = name, .unit = unit, .min = -most, .max = most};
  };
  static const std::vector<RecordKind> kinds = {
      {"slip",
       {at,
        lasts,
        {.name = "wheel", .unit = "text", .required = true, .choices = {"left", "right"}},
        {.name = "fraction", .unit = "1", .min = 0, .max = 1, .required = true}}},
      {"stall", {at, lasts, motor}},
      {"encoder_dead", {at, {.name = "for", .unit = "s", .min = 0, .max = 1e6}, motor}},
      {"camera_blackout", {at, lasts}},
      {"bump", {at, push("dx", "m", 1), push("dy", "m", 1), push("dtheta", "rad", 3.2)}},
  };
  return kinds;
}

// sim: every flaw and true parameter of the simulated robot.
inline const std::vector<ConfigKey<SimConfig>>& sim_keys() {
  static const std::vector<ConfigKey<SimConfig>> keys = {
      {.name = "seed",
       .unit = "1",
       .min = 0,
       .max = 2147483647,
       .source = "seed of every random flaw of the simulator: a run is deterministic for a given "
                 "seed",
       .integer = [](SimConfig& s) { return &s.seed; }},
      {.name = "ideal",
       .unit = "1",
       .min = 0,
       .max = 1,
       .source = "1: an ideal robot, without the flaws of its own (wheel and track errors, slip, "
                 "floor, backlash, drive friction); motors, boards and encoders stay real",
       .integer = [](SimConfig& s) { return &s.ideal; }},
      {.name = "geometry.hplat",
       .unit = "m",
       .min = -0.02,
       .max = 0.02,
       .source = "the true arm base's height above geometry.hplat's (the robot against its "
                 "drawing)",
       .number = [](SimConfig& s) { return &s.geometry.hplat; }},
      {.name = "geometry.dbase",
       .unit = "m",
       .min = -0.02,
       .max = 0.02,
       .source = "the true base offset's length over geometry.dbase's",
       .number = [](SimConfig& s) { return &s.geometry.dbase; }},
      {.name = "geometry.alpha",
       .unit = "rad",
       .min = -0.05,
       .max = 0.05,
       .source = "the true base offset's angle over geometry.alpha's",
       .number = [](SimConfig& s) { return &s.geometry.alpha; }},
      {.name = "geometry.ee",
       .unit = "m",
       .min = -0.02,
       .max = 0.02,
       .source = "the true nozzle offset over geometry.ee's (a longer nozzle: positive)",
       .number = [](SimConfig& s) { return &s.geometry.ee; }},
      {.name = "geometry.reach",
       .unit = "m",
       .min = -0.02,
       .max = 0.02,
       .source = "the nozzle's true distance from the revolute axis less r_q: the arm's length "
                 "against the zero of its leadscrew (0 on the drawing)",
       .number = [](SimConfig& s) { return &s.geometry.reach; }},
      {.name = "platform.wheel_radius_error",
       .count = 2,
       .unit = "1",
       .min = -0.2,
       .max = 0.2,
       .source =
           "left and right wheel radius, true over nominal minus 1: what is left after a "
           "calibration such as Borenstein's UMBmark (+0.1 %, -0.08 %; uncalibrated rubber wheels "
           "differ by 0.5 % and more)",
       .number = [](SimConfig& s) { return &s.platform.wheel_radius_error[0]; }},
      {.name = "platform.track_width_error",
       .unit = "1",
       .min = -0.2,
       .max = 0.2,
       .source = "track width, true over nominal minus 1, after calibration (+0.2 %; the contact "
                 "patches' width makes it uncertain by 1 % and more before)",
       .number = [](SimConfig& s) { return &s.platform.track_width_error; }},
      {.name = "platform.mass",
       .unit = "kg",
       .min = 0.5,
       .max = 200.0,
       .source = "the platform with the arm, as the wheels carry it; assumed",
       .number = [](SimConfig& s) { return &s.platform.mass; }},
      {.name = "platform.inertia",
       .unit = "kg*m^2",
       .min = 1e-3,
       .max = 100.0,
       .source = "about the vertical through the wheel axis; assumed: 4 kg over a 0.3 m square",
       .number = [](SimConfig& s) { return &s.platform.inertia; }},
      {.name = "platform.rolling_resistance",
       .unit = "1",
       .min = 0.0,
       .max = 1.0,
       .source = "rolling-resistance coefficient of the wheels (rubber on a hard floor: 0.01 to "
                 "0.03)",
       .number = [](SimConfig& s) { return &s.platform.rolling_resistance; }},
      {.name = "platform.slip",
       .unit = "1",
       .min = 0.0,
       .max = 0.5,
       .source = "standard deviation of each wheel's slip ratio (ground speed = rim speed x (1 - "
                 "s)); assumed: 0.3 % on a clean floor",
       .number = [](SimConfig& s) { return &s.platform.slip; }},
      {.name = "platform.slip_time",
       .unit = "s",
       .min = 0.01,
       .max = 10.0,
       .source = "correlation time of the slip (a first-order random process); assumed",
       .number = [](SimConfig& s) { return &s.platform.slip_time; }},
      {.name = "platform.floor_noise",
       .unit = "rad/sqrt(m)",
       .min = 0.0,
       .max = 1.0,
       .source = "heading random walk per square root of distance rolled, from an uneven floor; "
                 "assumed",
       .number = [](SimConfig& s) { return &s.platform.floor_noise; }},
      {.name = "joints.backlash",
       .count = 3,
       .unit = "rad, m, m",
       .min = 0.0,
       .max = 0.01,
       .source = "backlash of the revolute drive (plastic gear on a threaded rod), the vertical "
                 "and the horizontal leadscrew nut; assumed: 0.2 deg, 0.05 mm, 0.05 mm",
       .number = [](SimConfig& s) { return &s.joints.backlash[0]; }},
      {.name = "joints.friction",
       .count = 3,
       .unit = "N*m, N, N",
       .min = 0.0,
       .max = 50.0,
       .source = "Coulomb friction of the revolute drive (at the joint) and of each leadscrew "
                 "nut; assumed: the drag of a plastic gear and of T8 nuts, a few newtons",
       .number = [](SimConfig& s) { return &s.joints.friction[0]; }},
      {.name = "link.latency",
       .unit = "s",
       .min = 0.0,
       .max = 0.1,
       .source = "from the host's command to the MD25's register: a USB frame (1 ms), the "
                 "bridge's loop and three I2C writes at 100 kHz; assumed 4 ms",
       .number = [](SimConfig& s) { return &s.link.latency; }},
      {.name = "motor.no_load_current",
       .unit = "A",
       .min = 0.0,
       .max = 5.0,
       .source = "EMG30 current at its no-load speed (datasheet: 150 mA); sets K = (V - R*i0)/w0 "
                 "and the gearbox friction K*i0",
       .number = [](SimConfig& s) { return &s.motor.no_load_current; }},
      {.name = "motor.inductance",
       .unit = "H",
       .min = 1e-5,
       .max = 0.05,
       .source = "EMG30 armature inductance; assumed: not in the datasheet, 2 mH is typical of a "
                 "12 V motor of this size (L/R = 0.4 ms)",
       .number = [](SimConfig& s) { return &s.motor.inductance; }},
      {.name = "motor.inertia",
       .unit = "kg*m^2",
       .min = 1e-6,
       .max = 0.01,
       .source = "rotor and gearbox inertia at the output shaft; assumed: gives the EMG30 a "
                 "mechanical time constant J*R/K^2 of about 40 ms",
       .number = [](SimConfig& s) { return &s.motor.inertia; }},
      {.name = "motor.coulomb_share",
       .unit = "1",
       .min = 0.0,
       .max = 1.0,
       .source = "share of the no-load friction that is Coulomb (the rest viscous); assumed: a "
                 "gearbox loses mostly to sliding friction",
       .number = [](SimConfig& s) { return &s.motor.coulomb_share; }},
      {.name = "md25.speed_per_step_error",
       .unit = "1",
       .min = -0.5,
       .max = 0.5,
       .source = "the true speed of a byte step against md25.speed_per_step, less 1: the thesis "
                 "measured one board; assumed 1 %",
       .number = [](SimConfig& s) { return &s.md25.speed_per_step_error; }},
      {.name = "md25.battery_voltage",
       .unit = "V",
       .min = 6.0,
       .max = 30.0,
       .source = "open-circuit battery voltage; a charged 12 V lead-acid battery reads 12.6 V",
       .number = [](SimConfig& s) { return &s.md25.battery_voltage; }},
      {.name = "md25.battery_resistance",
       .unit = "ohm",
       .min = 0.0,
       .max = 10.0,
       .source = "battery internal resistance with its wiring (the voltage sags with the motors' "
                 "current); assumed",
       .number = [](SimConfig& s) { return &s.md25.battery_resistance; }},
      {.name = "md25.regulation_period",
       .unit = "s",
       .min = 1e-3,
       .max = 0.1,
       .source = "loop period of the MD25's speed regulation (encoder feedback); assumed: not "
                 "documented",
       .number = [](SimConfig& s) { return &s.md25.regulation_period; }},
      {.name = "md25.regulation_gain",
       .unit = "1/s",
       .min = 0.0,
       .max = 1000.0,
       .source = "the regulator's integral gain: PWM duty added per second per unit of relative "
                 "speed error; assumed (not documented): 30/s makes up a motor's friction at a few "
                 "steps' "
                 "speed within about 0.1 s, 'dynamically' as the board's documentation says",
       .number = [](SimConfig& s) { return &s.md25.regulation_gain; }},
      {.name = "camera.fps",
       .unit = "Hz",
       .min = 1.0,
       .max = 240.0,
       .source = "frames per second of each simulated camera; assumed: a USB camera gives 30 at "
                 "640x480, 15 leaves the host's core time for the rest",
       .number = [](SimConfig& s) { return &s.camera.fps; }},
      {.name = "camera.latency",
       .unit = "s",
       .min = 0.0,
       .max = 1.0,
       .source = "from a frame's exposure to its arrival at the host (USB transfer, JPEG "
                 "decoding); assumed: 40 ms, typical of a UVC camera's MJPEG stream",
       .number = [](SimConfig& s) { return &s.camera.latency; }},
      {.name = "camera.noise",
       .unit = "grey levels",
       .min = 0.0,
       .max = 100.0,
       .source = "standard deviation of each pixel's noise (8-bit image); assumed: an indoor "
                 "scene",
       .number = [](SimConfig& s) { return &s.camera.noise; }},
      {.name = "camera.blur",
       .unit = "px",
       .min = 0.0,
       .max = 20.0,
       .source = "standard deviation of the Gaussian blur of the optics (focus, motion); assumed",
       .number = [](SimConfig& s) { return &s.camera.blur; }},
      {.name = "camera.exposure",
       .unit = "1",
       .min = 0.1,
       .max = 10.0,
       .source = "brightness gain of the scene: 1 puts the white cards at 220 grey levels, the "
                 "discs at 30",
       .number = [](SimConfig& s) { return &s.camera.exposure; }},
      {.name = "camera.clutter",
       .unit = "1",
       .min = 0,
       .max = 10000,
       .source = "random dark and light shapes on the walls around the targets (posters, sockets, "
                 "shadows) that the detector must not take for targets",
       .integer = [](SimConfig& s) { return &s.camera.clutter; }},
      {.name = "camera.stream_port",
       .unit = "1",
       .min = 0,
       .max = 65535,
       .source =
           "TCP port on 127.0.0.1 where `mmprint sim` serves both cameras' frames as MJPEG "
           "(http://127.0.0.1:PORT/left.mjpg and /right.mjpg, what vision.cameras.*.source names "
           "for a print on the sim's link); 0: no cameras",
       .integer = [](SimConfig& s) { return &s.camera.stream_port; }},
      {.name = "camera.resolution",
       .count = 2,
       .whole = true,
       .unit = "px",
       .min = 0,
       .max = 4096,
       .source = "the true cameras' width and height, principal point at the centre; 0 0: as "
                 "calibrated (vision.cameras.*.resolution), which any other size must equal",
       .number = [](SimConfig& s) { return &s.camera.resolution[0]; }},
      {.name = "camera.fov",
       .unit = "rad",
       .min = 0.0,
       .max = 3.0,
       .source = "the true cameras' horizontal field of view, where not the calibrated one (a "
                 "calibration error to simulate); 0: as calibrated",
       .number = [](SimConfig& s) { return &s.camera.fov; }},
      {.name = "camera.baseline",
       .unit = "m",
       .min = 0.0,
       .max = 2.0,
       .source = "the true distance between the two optical centres, about their calibrated "
                 "midpoint; 0: as calibrated",
       .number = [](SimConfig& s) { return &s.camera.baseline; }},
      {.name = "faults",
       .unit = "list",
       .source = "timed faults of the simulated robot, at `at` seconds of the job (of the "
                 "simulation for `mmprint sim`), each for `for` seconds: slip (a wheel loses "
                 "`fraction` of its motion on the floor), stall (a motor's shaft jammed), "
                 "encoder_dead (a motor's counts frozen: `for` 0, the rest of the run), "
                 "camera_blackout (both cameras' frames black), bump (the platform pushed by dx, "
                 "dy [m], dtheta [rad] at once); motors: left_wheel, right_wheel, rot, z, r; none "
                 "by default",
       .records = [](SimConfig& s) { return &s.faults; },
       .kinds = &fault_kinds(),
       .max_rows = 1000},
  };
  return keys;
}

}  // namespace mmprint::sim
