#include "mmprint/kinematics/platform_guide.hpp"

#include <numbers>
#include <algorithm>
#include <cmath>

namespace mmprint::kinematics {

namespace {
constexpr double kPi = std::numbers::pi, kHalfPi = kPi / 2;
// Into [−π, π]: the IEEE remainder is exact (no sines and an arctangent to do it).
double wrap(double a) { return std::remainder(a, 2 * kPi); }
}  // namespace

GuideOptions GuideOptions::from_config(const Config& c) {
  const IkConfig& k = c.control.ik;
  GuideOptions o;
  o.leash = k.leash;
  o.position_omega = k.guide_omega;
  o.heading_omega = k.heading_omega;
  o.max_turn_rate = k.max_turn_rate;
  o.max_turn_accel = k.max_turn_accel;
  return o;
}

PlatformGuide::PlatformGuide(const RobotModel& model, const IkOptions& ik,
                             const GuideOptions& options)
    : model_(model), ik_(ik), o_(options) {
  Q q = Q::Zero();
  q[kRotQ] = ik_.rot_preferred;
  q[kRq] = ik_.r_preferred;
  offset_ = model_.nozzle(q).head<2>();  // at θ_q = 0 the platform frame is the world's
}

void PlatformGuide::reset(const Q& q) {
  theta_r_ = q[kThetaQ];
  omega_r_ = 0;
  c_ = c_f_ = model_.nozzle(q).head<2>();
  c_f_dot_.setZero();
}

void PlatformGuide::update(const Q& q, const Zeta& x_d, IkInput& in) {
  const double T = ik_.period;
  // The leash: c moves only by what the nozzle pulls beyond `leash`.
  const Eigen::Vector2d to_nozzle = x_d.head<2>() - c_;
  const double dist = to_nozzle.norm();
  if (dist > o_.leash) c_ += (dist - o_.leash) / dist * to_nozzle;
  // c_f'' = ω²·(c − c_f) − 2ω·c_f' (critically damped), semi-implicit Euler.
  const double wp = o_.position_omega;
  c_f_dot_ += T * (wp * wp * (c_ - c_f_) - 2 * wp * c_f_dot_);
  c_f_ += T * c_f_dot_;
  // θ_r: the same filter on the direction c_f moves in, its rate and acceleration bounded.
  if (c_f_dot_.norm() > o_.min_speed) {
    // The platform drives either way: of the direction of motion and its reverse, the
    // heading takes the nearer, so that a path that turns back is followed in reverse gear
    // instead of by swinging the platform (and the arm's reach with it) through half a turn.
    double target = std::atan2(c_f_dot_.y(), c_f_dot_.x());
    if (std::abs(wrap(target - theta_r_)) > kHalfPi) target += kPi;
    const double wh = o_.heading_omega;
    const double accel = std::clamp(wh * wh * wrap(target - theta_r_) - 2 * wh * omega_r_,
                                    -o_.max_turn_accel, o_.max_turn_accel);
    omega_r_ = std::clamp(omega_r_ + T * accel, -o_.max_turn_rate, o_.max_turn_rate);
  } else {
    omega_r_ = std::clamp(0.0, omega_r_ - T * o_.max_turn_accel, omega_r_ + T * o_.max_turn_accel);
  }
  theta_r_ += T * omega_r_;
  const double omega_r = omega_r_;
  if (theta_r_ != trig_theta_) {  // θ_r stands still whenever the platform does not turn
    trig_theta_ = theta_r_;
    cos_r_ = std::cos(theta_r_);
    sin_r_ = std::sin(theta_r_);
  }
  const double cr = cos_r_, sr = sin_r_;
  const Eigen::Vector2d world_offset(cr * offset_.x() - sr * offset_.y(),
                                     sr * offset_.x() + cr * offset_.y());
  const Eigen::Vector2d b_r = c_f_ - world_offset;
  // ḃ_r = ċ_f − θ̇_r·J·R·p* (J: a quarter turn); its part along the heading is v_r.
  const Eigen::Vector2d bdot_r =
      c_f_dot_ - omega_r * Eigen::Vector2d(-world_offset.y(), world_offset.x());
  const double v_r = bdot_r.dot(Eigen::Vector2d(cr, sr));
  // Kanayama's law in the platform frame.
  const Heading h = in.heading ? *in.heading : Heading::of(q);
  const double ct = h.c, st = h.s;
  const Eigen::Vector2d d(b_r.x() - q[kXq], b_r.y() - q[kYq]);
  const double e_x = ct * d.x() + st * d.y();
  const double e_y = -st * d.x() + ct * d.y();
  // cos and sin of the heading error e_θ = θ_r − θ by the difference formulas.
  const double cos_e = cr * ct + sr * st, sin_e = sr * ct - cr * st;
  in.v_preferred = v_r * cos_e + o_.k_x * e_x;
  in.omega_preferred = omega_r + v_r * o_.k_y * e_y + o_.k_theta * sin_e;
}

}  // namespace mmprint::kinematics
