// The robot's own parameters: geometry (thesis Table 1), the platform, joint strokes and
// limits, the drive trains, the EMG30 motors, the arm's masses and the control rate. The
// defaults describe the thesis robot; config.cpp's schema says, for each, its unit and its
// source (thesis, datasheet, or assumed and why).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace mmprint {

// Thesis Table 1: where the arm stands on the platform and where the nozzle is on the arm.
struct Geometry {
  double hplat = 0.15;  // [m] height of the arm's base frame above the wheel-axis frame
  double dbase = 0.10;  // [m] distance from the wheel-axis centre to the arm's base
  double alpha = 0.0;   // [rad] angle of that offset (Table 1 rows 6 and 8)
  double ee = 0.15;     // [m] nozzle offset along the last frame's z, which points down
};

struct PlatformConfig {
  double wheel_radius = 0.05;  // [m]
  double track_width = 0.25;   // [m] distance between the wheels' contact points
  Eigen::Vector3d initial_pose = Eigen::Vector3d::Zero();  // [m, m, rad] x_q, y_q, θ_q at start
  Eigen::Vector3d initial_arm{0.0, 0.005, 0.175};          // [rad, m, m] rot_q, z_q, r_q at start
};

// η = [v, ω, rot_q', z_q', r_q'] (errata: eq. 8 holds velocities).
struct QuasiLimits {
  double v = 0.0;        // [m/s]
  double omega = 0.0;    // [rad/s]
  double rot_dot = 0.0;  // [rad/s]
  double z_dot = 0.0;    // [m/s]
  double r_dot = 0.0;    // [m/s]
};

struct JointLimits {
  double rot_q[2] = {-1.5707963267948966, 1.5707963267948966};  // [rad] revolute stroke
  double z_q[2] = {0.0, 0.15};                                  // [m] vertical leadscrew
  double r_q[2] = {0.05, 0.30};                                 // [m] horizontal leadscrew
  QuasiLimits velocity{0.30, 1.5, 0.55, 0.020, 0.020};
  QuasiLimits acceleration{0.50, 3.0, 1.5, 0.10, 0.10};
};

// How each motor's output shaft moves its joint.
struct DriveConfig {
  double worm_ratio = 30.0;  // [1] motor output turns per turn of the revolute joint
  double lead_z = 8e-3;      // [m/rev] vertical leadscrew travel per turn
  double lead_r = 8e-3;      // [m/rev] horizontal leadscrew travel per turn
  // [rad, m, m] the drives' backlash as measured on the robot: the host's estimate of each
  // joint keeps the gap between motor and joint (0: none compensated).
  double backlash[3] = {3e-3, 0.05e-3, 0.05e-3};
};

// EMG30 gear motor, at its output shaft (after the 30:1 gearbox).
struct MotorConfig {
  double voltage = 12.0;             // [V] rated
  double rated_speed = 17.802358;    // [rad/s] 170 rpm
  double no_load_speed = 22.619467;  // [rad/s] 216 rpm
  double rated_torque = 0.1471;      // [N·m] 1.5 kg·cm
  double stall_current = 2.5;        // [A]
  double encoder_counts = 360.0;     // [1/rev] counts per output revolution
};

// Masses and inertias of the arm's moving parts, for the dynamics (eq. 27).
struct ArmDynamics {
  double rot_mass = 0.60;     // [kg] what the revolute joint turns: column and carriages
  double rot_inertia = 2e-3;  // [kg·m²] of the column about the revolute axis
  double z_mass = 0.45;       // [kg] what the vertical leadscrew lifts (carriage, arm, head)
  double r_mass = 0.30;       // [kg] horizontal arm and print head
  double r_inertia = 1e-3;    // [kg·m²] of the horizontal arm about its centre of mass
  double r_com = 0.0;         // [m] centre of mass of the horizontal arm from the nozzle axis
};

// How the nozzle's motion is split between the platform and the arm (kinematics/dls_ik.hpp,
// kinematics/platform_guide.hpp).
struct IkConfig {
  int yaw_task = 0;               // [1] 0: position task (3-D), 1: position and yaw (4-D)
  double kp_period = 0.5;         // [1] K_P·T of the closed loop, in (0, 1)
  double sigma_threshold = 0.02;  // [1] damping starts below this smallest singular value
  double damping_max = 0.02;      // [1] the largest damping λ_max
  double weight_v = 400.0;        // [1] cost of platform speed against arm joint speeds
  double weight_omega = 400.0;    // [1] cost of platform turning
  double posture_gain = 0.5;      // [1/s] pull towards the preferred arm posture
  double rot_preferred = 0.0;     // [rad] preferred revolute joint angle
  double r_preferred = 0.175;     // [m] preferred horizontal reach
  double leash = 0.03;            // [m] nozzle excursion the arm alone takes before the
                                  //     platform follows
  double guide_omega = 1.5;       // [rad/s] natural frequency of the platform's reference
  double heading_omega = 1.0;     // [rad/s] natural frequency of its heading
  double max_turn_rate = 0.3;     // [rad/s] fastest turn of the reference heading
  double max_turn_accel = 0.5;    // [rad/s²] its largest angular acceleration
};

// The simulated hardware's flaws and the figures the datasheets do not give (drivers/sim).
// Each default is documented in config.cpp's schema: value, unit, why.
struct SimMotorConfig {
  double no_load_current = 0.15;  // [A] EMG30 datasheet: 150 mA at 216 rpm, 12 V
  double inductance = 2e-3;       // [H] armature; assumed
  double inertia = 1.5e-3;        // [kg·m²] rotor and gearbox at the output shaft; assumed
  double coulomb_share = 0.6;     // [1] of the no-load friction that is Coulomb; assumed
};

struct SimMd25Config {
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

// The print head on the bridge: its extruder's stepper (STEP/DIR on the Arduino).
struct PrintHeadConfig {
  double extruder_steps = 93000.0;  // [1/m] steps per metre of filament (93 per mm: an MK8-style
                                    // drive gear at 1/16 microstepping; assumed)
};

// The simulated cameras (drivers/sim_camera): what the images are made of. Geometry and
// optics are the vision section's (the simulator's cameras are the calibrated ones).
struct SimCameraConfig {
  double fps = 15.0;      // [Hz] frames per second of each camera
  double latency = 0.04;  // [s] from exposure to the frame's arrival at the host
  double noise = 2.0;     // [grey levels] standard deviation of the pixels' noise
  double blur = 0.7;      // [px] standard deviation of the optics' (and motion's) blur
  double exposure = 1.0;  // [1] brightness gain of the scene
  int clutter = 60;       // [1] random shapes on the walls around the targets
  int stream_port = 8090;  // [1] `mmprint sim` serves both cameras as MJPEG on 127.0.0.1 here
  // The true cameras, where they differ from the host's calibration (vision.cameras): 0 keeps
  // the calibrated value (the simulated cameras are then exactly the calibrated ones).
  double resolution[2] = {0, 0};  // [px] width, height (the principal point at the centre)
  double fov = 0;                 // [rad] horizontal field of view
  double baseline = 0;            // [m] the optical centres' distance (about their midpoint)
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
};

// One camera of the platform's stereo pair: where it is, where it looks, its calibration.
// Platform frame: x forward, y left, z up, origin at the wheel axis' centre on the floor.
struct CameraConfig {
  // What cv::VideoCapture opens: a device index ("0"), a file or a URL; "" for the simulator's
  // own stream (print --sim) — a real robot names its cameras here.
  std::string source;
  double position[3] = {0, 0, 0.2};                 // [m] optical centre in the platform frame
  double direction[2] = {1.5707963267948966, 0.0};  // [rad] optical axis: yaw (from x towards
                                                    // y), pitch (downwards positive)
  double roll = 0.0;  // [rad] about the optical axis (> 0: the picture turns clockwise)
  double intrinsics[4] = {554.26, 554.26, 319.5, 239.5};  // [px] fx, fy, cx, cy
  double distortion[5] = {-0.12, 0.05, 0.0, 0.0, 0.0};    // [1] k1, k2, p1, p2, k3 (OpenCV's)
  double resolution[2] = {640, 480};                      // [px] width, height
};

// The stereo cameras and the targets they see (vision/).
struct VisionConfig {
  int enabled = 1;                // [1] 0: odometry alone (as --no-vision)
  double latency = 0.04;          // [s] a frame's age when it arrives (exposure to host)
  double pixel_noise = 0.025;     // [px] standard deviation of a target's centroid
  double match_gate = 20.0;       // [px] farthest a target may be seen from where it is expected
  double target_diameter = 0.03;  // [m] of the black discs
  CameraConfig left, right;
  // The map: one row per target, [x, y, z, yaw] — the disc's centre in the world [m] and the
  // heading its face looks towards [rad].
  std::vector<std::array<double, 4>> targets;
};

// The platform's tracking law (control/platform_law.hpp).
struct PlatformLawConfig {
  int law = 1;       // [1] 0: the thesis' eq. 35, 1: Kanayama et al. 1990
  double k1 = 3.0;   // [1/s] along the driving direction
  double k2 = 2500;  // [1/m²] lateral
  double k3 = 100;   // [1/m] heading (k3² = 4·k2: critically damped)
  double k4 = 50;    // [1/(m·s)] the thesis' k4·sign(e_D)·e_L² term (law 0 only)
  double k5 = 0.5;   // [1/s] heading gain that does not vanish at standstill (law 1 only)
};

// The arm joints' control law (control/arm_control.hpp).
struct ArmLawConfig {
  int law = 0;                   // [1] 0: Merabet & Gu's NMPC (eq. 28–32), 1: feed-forward + PI
  double prediction_time = 0.1;  // [s] τ of the NMPC: K1 = 10/(3τ²), K2 = 5/(2τ)
  double observer_rate = 20.0;   // [1/s] of the uncertainty estimate (eq. 32): L = B0·rate
  double kp = 10.0;              // [1/s] the PI baseline's proportional gain
  double ki = 20.0;              // [1/s²] its integral gain
};

// Wheel odometry in the EKF (control/odometry_ekf.hpp).
struct OdometryConfig {
  double wheel_noise = 1e-5;  // [m²/m] variance of each wheel's travel per metre rolled
};

struct ControlConfig {
  double rate_hz = 100.0;  // [Hz] control and trajectory sampling rate
  IkConfig ik;
  PlatformLawConfig platform;
  ArmLawConfig arm;
  OdometryConfig odometry;
};

}  // namespace mmprint
