// The control section of the configuration: the control rate, the platform's tracking law,
// the arm's law, the odometry (control.ik is the kinematics' own). The structs carry their
// defaults; the table its keys' units, ranges and sources.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "mmprint/core/config_schema.hpp"
#include "mmprint/kinematics/kinematics_config.hpp"

namespace mmprint {

// The platform's tracking law (control/platform_law.hpp).
struct PlatformLawConfig {
  int law = 1;       // [1] 0: the thesis' eq. 35, 1: Kanayama et al. 1990
  double k1 = 3.0;   // [1/s] along the driving direction
  double k2 = 2500;  // [1/m²] lateral
  double k3 = 100;   // [1/m] heading (k3² = 4·k2: critically damped)
  double k4 = 50;    // [1/(m·s)] the thesis' k4·sign(e_D)·e_L² term (law 0 only)
  double k5 = 0.5;   // [1/s] heading gain that does not vanish at standstill (law 1 only)
  // [m/s] above this reference speed the feedback keeps the bandwidth it has at it (law 1):
  // k2 and k3 scale by (gain_speed/|v_d|)² and gain_speed/|v_d|. 0: derived from the arm
  // (PlatformTracking::derived_gain_speed).
  double gain_speed = 0;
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
  // [m²/s, rad²/s] variance the pose gains a second whatever the wheels do: x and y, heading
  double drift_noise[2] = {1e-8, 1e-8};
  // [s] camera poses that agree with each other, refused by the gate this long, replace the
  // estimate (control/pose_fusion.hpp)
  double relocalise_after = 1.0;
};

struct ControlConfig {
  double rate_hz = 100.0;  // [Hz] control and trajectory sampling rate
  IkConfig ik;
  PlatformLawConfig platform;
  ArmLawConfig arm;
  OdometryConfig odometry;
};

}  // namespace mmprint

namespace mmprint::control {

// control: the rate and the laws (control.ik: kinematics::ik_keys).
inline const std::vector<ConfigKey<ControlConfig>>& control_keys() {
  static const std::vector<ConfigKey<ControlConfig>> keys = {
      {.name = "rate_hz",
       .unit = "Hz",
       .min = 50.0,
       .max = 1000.0,
       .source = "control and trajectory sampling rate (the thesis ran the loop at 100 Hz)",
       .number = [](ControlConfig& s) { return &s.rate_hz; }},
      {.name = "platform.law",
       .unit = "1",
       .min = 0,
       .max = 1,
       .source =
           "the platform's tracking law: 0 the thesis' eq. 35 (with its k4*sign(e_D)*e_L^2 "
           "term), 1 Kanayama et al. 1990 (the same without it: smooth, with a Lyapunov proof)",
       .integer = [](ControlConfig& s) { return &s.platform.law; }},
      {.name = "platform.k1",
       .unit = "1/s",
       .min = 0.0,
       .max = 15.0,
       .min_open = true,
       .source = "gain on the error along the driving direction: it decays as exp(-k1*t); 3/s "
                 "closes it in about a second, slow against the 100 Hz loop",
       .number = [](ControlConfig& s) { return &s.platform.k1; }},
      {.name = "platform.k2",
       .unit = "1/m^2",
       .min = 0.0,
       .max = 1e8,
       .min_open = true,
       .source = "lateral gain: the lateral error's natural frequency is v*sqrt(k2), 0.5 rad/s at "
                 "the platform's typical 1 cm/s",
       .number = [](ControlConfig& s) { return &s.platform.k2; }},
      {.name = "platform.k3",
       .unit = "1/m",
       .min = 0.0,
       .max = 1e5,
       .min_open = true,
       .source = "heading gain; k3^2 = 4*k2 damps the lateral error critically (Kanayama's "
                 "linearisation)",
       .number = [](ControlConfig& s) { return &s.platform.k3; }},
      {.name = "platform.k4",
       .unit = "1/(m*s)",
       .min = 0.0,
       .max = 1e6,
       .source = "the thesis' extra term k4*sign(e_D)*e_L^2 in v (law 0 only); assumed",
       .number = [](ControlConfig& s) { return &s.platform.k4; }},
      {.name = "platform.k5",
       .unit = "1/s",
       .min = 0.0,
       .max = 100.0,
       .source = "heading gain independent of the speed (law 1): Kanayama's law alone cannot turn "
                 "a standing platform; k5*sin(e_theta) keeps its Lyapunov function decreasing",
       .number = [](ControlConfig& s) { return &s.platform.k5; }},
      {.name = "platform.gain_speed",
       .unit = "m/s",
       .min = 0.0,
       .max = 10.0,
       .source = "above this reference speed the law's heading bandwidth v*k3 (and the lateral "
                 "v*sqrt(k2)) stops growing with v (law 1); 0: derived, limits.acceleration.rot_dot"
                 " / (limits.velocity.rot_dot * k3) = 0.027 m/s by default, so that the platform's "
                 "heading corrections stay slow enough for the revolute joint to take them out of "
                 "the nozzle's path",
       .number = [](ControlConfig& s) { return &s.platform.gain_speed; }},
      {.name = "arm.law",
       .unit = "1",
       .min = 0,
       .max = 1,
       .source =
           "the arm joints' law: 0 Merabet & Gu's nonlinear predictive control (eq. 28-32) "
           "on the Newton-Euler model, 1 feed-forward rates with a PI loop on the joint positions",
       .integer = [](ControlConfig& s) { return &s.arm.law; }},
      {.name = "arm.prediction_time",
       .unit = "s",
       .min = 0.07,
       .max = 10.0,
       .source =
           "the NMPC's prediction time tau: K1 = 10/(3 tau^2), K2 = 5/(2 tau) (docs: "
           "derived from eq. 28-30); 0.1 s gives 18 rad/s and a damping of 0.68, slow against the "
           "100 Hz loop",
       .number = [](ControlConfig& s) { return &s.arm.prediction_time; }},
      {.name = "arm.observer_rate",
       .unit = "1/s",
       .min = 0.0,
       .max = 1000.0,
       .source =
           "rate of the NMPC's uncertainty estimate (eq. 32, L = B0*rate): a constant "
           "disturbance is learnt with this time constant's inverse; 20/s, tuned on the simulator "
           "(40 still stable at tau = 0.1 s)",
       .number = [](ControlConfig& s) { return &s.arm.observer_rate; }},
      {.name = "arm.kp",
       .unit = "1/s",
       .min = 0.0,
       .max = 1000.0,
       .source = "the PI baseline's proportional gain on the joint position error (tuned on the "
                 "simulator: 30/s with ki 50 oscillates)",
       .number = [](ControlConfig& s) { return &s.arm.kp; }},
      {.name = "arm.ki",
       .unit = "1/s^2",
       .min = 0.0,
       .max = 1e5,
       .source = "the PI baseline's integral gain",
       .number = [](ControlConfig& s) { return &s.arm.ki; }},
      {.name = "odometry.wheel_noise",
       .unit = "m^2/m",
       .min = 0.0,
       .max = 1.0,
       .source = "variance of each wheel's travel per metre rolled (slip, radius errors): the "
                 "odometry EKF's process noise; 1e-5 is 3 mm of one sigma per metre",
       .number = [](ControlConfig& s) { return &s.odometry.wheel_noise; }},
      {.name = "odometry.drift_noise",
       .count = 2,
       .unit = "m^2/s, rad^2/s",
       .min = 0.0,
       .max = 1.0,
       .source =
           "variance the pose's position and heading gain a second whatever the wheels do, "
           "so that the cameras are heard again after the platform has stood still a while (0.1 mm "
           "and 0.1 mrad in a second); assumed",
       .number = [](ControlConfig& s) { return &s.odometry.drift_noise[0]; }},
      {.name = "odometry.relocalise_after",
       .unit = "s",
       .min = 0.2,
       .max = 60.0,
       .source =
           "camera poses that agree with each other and are refused by the fusion's gate this "
           "long replace the estimate: the odometry is what is wrong (a slip, a bump, a start "
           "far from where it was told). 1 s: a few tens of camera poses, enough to tell one "
           "steady offset from outliers, short enough that the nozzle is not led astray long",
       .number = [](ControlConfig& s) { return &s.odometry.relocalise_after; }},
  };
  return keys;
}

}  // namespace mmprint::control
