#include "mmprint/kinematics/dls_ik.hpp"

#include <numbers>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace mmprint::kinematics {

namespace {

constexpr int kN = 5;  // quasi-velocities

// Smallest eigenvalue of a small symmetric positive semi-definite matrix, without allocating.
template <int M>
double smallest_eigenvalue(const Eigen::Matrix<double, M, M>& a) {
  if constexpr (M == 3) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(a, Eigen::EigenvaluesOnly);
    return es.eigenvalues()[0];
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, M, M>> es(a, Eigen::EigenvaluesOnly);
    return es.eigenvalues()[0];
  }
}

// A lower bound of the smallest eigenvalue of a symmetric positive semi-definite M×M matrix:
// λ_min ≥ det(A)·(M−1)^(M−1)/tr(A)^(M−1), since the other eigenvalues' product is at most
// (tr/(M−1))^(M−1). Zero for a zero matrix.
template <int M>
double eigenvalue_bound(const Eigen::Matrix<double, M, M>& a) {
  const double tr = a.trace();
  if (!(tr > 0)) return 0;
  const double k = (M - 1) / tr;
  return a.determinant() * (M == 3 ? k * k : k * k * k);
}

// y = A⁻¹·b for a symmetric positive semi-definite A whose eigenvalue_bound() is at least
// `floor`; returns that bound (y untouched when it is below). For 3×3, from A's cofactors,
// the determinant shared by the bound and the inverse (the IK's common case, every period).
template <int M>
double solve_spd_if_bounded(const Eigen::Matrix<double, M, M>& a,
                            const Eigen::Matrix<double, M, 1>& b, double floor,
                            Eigen::Matrix<double, M, 1>& y) {
  if constexpr (M == 3) {
    const double tr = a(0, 0) + a(1, 1) + a(2, 2);
    if (!(tr > 0)) return 0;
    // Cofactors of the symmetric matrix (the adjugate is symmetric too).
    const double c00 = a(1, 1) * a(2, 2) - a(1, 2) * a(1, 2);
    const double c01 = a(0, 2) * a(1, 2) - a(0, 1) * a(2, 2);
    const double c02 = a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1);
    const double c11 = a(0, 0) * a(2, 2) - a(0, 2) * a(0, 2);
    const double c12 = a(0, 1) * a(0, 2) - a(0, 0) * a(1, 2);
    const double c22 = a(0, 0) * a(1, 1) - a(0, 1) * a(0, 1);
    const double det = a(0, 0) * c00 + a(0, 1) * c01 + a(0, 2) * c02;
    const double k = 2 / tr;
    const double bound = det * k * k;
    if (bound < floor) return bound;
    const double inv = 1 / det;
    y << (c00 * b[0] + c01 * b[1] + c02 * b[2]) * inv, (c01 * b[0] + c11 * b[1] + c12 * b[2]) * inv,
        (c02 * b[0] + c12 * b[1] + c22 * b[2]) * inv;
    return bound;
  } else {
    const double bound = eigenvalue_bound<M>(a);
    if (bound >= floor) y = a.inverse() * b;
    return bound;
  }
}

// Into [−π, π]: the IEEE remainder is exact.
double wrap_angle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

}  // namespace

IkOptions IkOptions::from_config(const Config& c) {
  const IkConfig& k = c.control.ik;
  IkOptions o;
  o.with_yaw = k.yaw_task != 0;
  o.period = 1.0 / c.control.rate_hz;
  o.kp_period = k.kp_period;
  o.sigma_threshold = k.sigma_threshold;
  o.damping_max = k.damping_max;
  o.weights << k.weight_v, k.weight_omega, 1.0, 1.0, 1.0;
  o.posture_gain = k.posture_gain;
  o.rot_preferred = k.rot_preferred;
  o.r_preferred = k.r_preferred;
  o.limits = c.limits;
  return o;
}

DlsIk::DlsIk(const RobotModel& model, const IkOptions& options)
    : model_(model), o_(options), w_inv_sqrt_(options.weights.cwiseSqrt().cwiseInverse()) {
  // The distance an arm joint needs to stop from its velocity limit in steps of T (see the
  // braking bound in solve()); beyond it the stroke does not restrict the velocity.
  const JointLimits& L = o_.limits;
  const double v[3] = {L.velocity.rot_dot, L.velocity.z_dot, L.velocity.r_dot};
  const double a[3] = {L.acceleration.rot_dot, L.acceleration.z_dot, L.acceleration.r_dot};
  for (int k = 0; k < 3; ++k) {
    const double u = a[k] * o_.period;
    const double n = std::ceil(v[k] / u);
    stop_distance_[k] = o_.period * (n * v[k] - u * n * (n - 1) / 2) * (1 + 1e-9);
  }
}

IkStatus DlsIk::step(const IkInput& in, IkResult& out) const noexcept {
  return o_.with_yaw ? solve<4>(in, out) : solve<3>(in, out);
}

template <int M>
IkStatus DlsIk::solve(const IkInput& in, IkResult& out) const noexcept {
  using JM = Eigen::Matrix<double, M, kN>;
  using VM = Eigen::Matrix<double, M, 1>;
  using AM = Eigen::Matrix<double, M, M>;
  const Q& q = in.q;
  const double T = o_.period;
  const JointLimits& L = o_.limits;

  // Closed-loop task velocity (eq. 12): feed-forward plus K_P times the error.
  Zeta x;
  JacobianQv jqv;
  model_.task_and_jacobian_qv(q, in.heading ? *in.heading : Heading::of(q), x, jqv);
  VM e = (in.x_desired - x).template head<M>();
  if constexpr (M == 4) e[3] = wrap_angle(e[3]);
  out.error = e.template head<3>().norm();
  out.position = x.template head<3>();
  const VM xdot = in.xdot_desired.template head<M>() + (o_.kp_period / T) * e;
  const JM J = jqv.template topRows<M>();

  // Bounds of every quasi-velocity for this period: velocity, acceleration, and (arm joints)
  // what keeps the joint inside its stroke at the end of the period.
  const double vmax[kN] = {L.velocity.v, L.velocity.omega, L.velocity.rot_dot, L.velocity.z_dot,
                           L.velocity.r_dot};
  const double amax[kN] = {L.acceleration.v, L.acceleration.omega, L.acceleration.rot_dot,
                           L.acceleration.z_dot, L.acceleration.r_dot};
  Eta lo, hi;
  for (int i = 0; i < kN; ++i) {
    lo[i] = std::max(-vmax[i], in.eta_previous[i] - amax[i] * T);
    hi[i] = std::min(vmax[i], in.eta_previous[i] + amax[i] * T);
  }
  // Arm joints: inside the stroke at the end of the period, and never faster than what can
  // still stop before its end at the acceleration limit in steps of T. Decelerating by
  // u = a·T per step from v covers D(v) = T·(n·v − u·n(n−1)/2), n = ⌈v/u⌉; the bound is the
  // largest v with D(v) ≤ x. It is consistent from step to step (D(v − u) = D(v) − v·T), so
  // the stroke and the acceleration limit never contradict each other.
  const double* strokes[3] = {L.rot_q, L.z_q, L.r_q};
  bool conflict = false;  // the previous η leaves no way to respect every bound
  for (int k = 0; k < 3; ++k) {
    const int i = kRotDot + k;
    const double qi = q[kRotQ + k];
    const double u = amax[i] * T;
    const auto braking = [&](double dist) {
      if (dist <= 0) return 0.0;
      // The continuous bound √(2ax + u²/4) − u/2 is an upper bound; walk down to the segment.
      long n = std::max(1L, static_cast<long>(std::ceil(
                                (std::sqrt(2 * amax[i] * dist + 0.25 * u * u) - 0.5 * u) / u)));
      for (;;) {
        const double v =
            (dist / T + u * static_cast<double>(n * (n - 1)) / 2) / static_cast<double>(n);
        if (n == 1 || v > static_cast<double>(n - 1) * u)
          return std::min(v, static_cast<double>(n) * u);
        --n;
      }
    };
    // Far from a stroke end the braking bound is above the velocity limit: skip it.
    const double to_min = qi - strokes[k][0], to_max = strokes[k][1] - qi;
    const double s_lo = to_min >= stop_distance_[k] ? -vmax[i] : -braking(to_min);
    const double s_hi = to_max >= stop_distance_[k] ? vmax[i] : braking(to_max);
    lo[i] = std::max(lo[i], s_lo);
    hi[i] = std::min(hi[i], s_hi);
    if (lo[i] > hi[i]) {
      // The stroke wins over the acceleration: the value of [s_lo, s_hi] nearest to what the
      // acceleration allows.
      conflict = true;
      const double v = std::clamp(in.eta_previous[i], std::min(s_lo, s_hi), std::max(s_lo, s_hi));
      lo[i] = hi[i] = v;
    }
  }
  for (int i = 0; i < kRotDot; ++i) {
    if (lo[i] > hi[i]) {  // an η_previous beyond the velocity limit: back within it
      conflict = true;
      lo[i] = hi[i] = std::clamp(in.eta_previous[i], -vmax[i], vmax[i]);
    }
  }

  // Secondary objective: the platform's preferred motion, and the preferred arm posture
  // (gradient of a quadratic cost).
  Eta eta_null = Eta::Zero();
  eta_null[kV] = in.v_preferred;
  eta_null[kOmega] = in.omega_preferred;
  eta_null[kRotDot] = -o_.posture_gain * (q[kRotQ] - o_.rot_preferred);
  eta_null[kRDot] = -o_.posture_gain * (q[kRq] - o_.r_preferred);

  const Eta& w_inv_sqrt = w_inv_sqrt_;
  // The posture velocity the free variables start from, already inside this period's bounds:
  // the task is then met by the least (weighted) change from it.
  const Eta posture = eta_null.cwiseMax(lo).cwiseMin(hi);

  // The common case first — every variable free, far from a singularity, nothing past a
  // bound: η = posture + D·jwᵀ·A⁻¹·(ẋ − J·posture), the same as the first pass below with
  // scale 1 and λ = 0, with A⁻¹ (3×3 or 4×4) from its cofactors, one product instead of a
  // factorisation and two solves. Anything else goes through the full algorithm.
  // A fast path's η is the answer when every variable lies within its bounds.
  const auto accept = [&](const Eta& eta, double bound) {
    bool inside = eta.allFinite();
    for (int i = 0; i < kN && inside; ++i)
      inside = eta[i] >= lo[i] - 1e-12 && eta[i] <= hi[i] + 1e-12;
    if (!inside) return false;
    out.eta = eta.cwiseMax(lo).cwiseMin(hi);
    out.sigma_min = std::sqrt(bound);
    out.damping = 0;
    out.task_scale = 1;
    out.saturated = 0;
    out.status = IkStatus::ok;
    return true;
  };
  if (o_.constant_damping > 0) return saturate<M>(J, xdot, lo, hi, posture, conflict, out);
  if constexpr (M == 3) {
    // The position task of this robot: the vertical leadscrew alone moves z and moves nothing
    // else (row 2 of J is its unit vector, column 3 has nothing else): the problem splits
    // into a 2×2 one for x, y over (v, ω, rot_q', r_q') and z_q' = its own. The same
    // solution as the general case below, in fewer operations; checked, not assumed.
    if (!conflict && J(2, 0) == 0 && J(2, 1) == 0 && J(2, 2) == 0 && J(2, 4) == 0 &&
        J(0, 3) == 0 && J(1, 3) == 0 && J(2, 3) != 0) {
      const Eta w2 = w_inv_sqrt.cwiseProduct(w_inv_sqrt);  // W⁻¹
      double a00 = 0, a01 = 0, a11 = 0, r0 = xdot[0], r1 = xdot[1];
      for (const int i : {0, 1, 2, 4}) {
        a00 += J(0, i) * J(0, i) * w2[i];
        a01 += J(0, i) * J(1, i) * w2[i];
        a11 += J(1, i) * J(1, i) * w2[i];
        r0 -= J(0, i) * posture[i];
        r1 -= J(1, i) * posture[i];
      }
      const double a22 = J(2, 3) * J(2, 3) * w2[3], r2 = xdot[2] - J(2, 3) * posture[3];
      const double det2 = a00 * a11 - a01 * a01, tr = a00 + a11 + a22;
      const double bound = tr > 0 ? det2 * a22 * (2 / tr) * (2 / tr) : 0.0;  // eigenvalue_bound<3>
      if (bound >= o_.sigma_threshold * o_.sigma_threshold) {
        const double y0 = (a11 * r0 - a01 * r1) / det2, y1 = (a00 * r1 - a01 * r0) / det2;
        Eta eta;
        for (const int i : {0, 1, 2, 4}) eta[i] = posture[i] + w2[i] * (J(0, i) * y0 + J(1, i) * y1);
        eta[3] = posture[3] + w2[3] * J(2, 3) * (r2 / a22);
        if (accept(eta, bound)) return out.status;
      }
      return saturate<M>(J, xdot, lo, hi, posture, conflict, out);
    }
  }
  if (!conflict) {
    const JM jw = J * w_inv_sqrt.asDiagonal();
    const AM a = jw * jw.transpose();
    const VM rhs = xdot - J * posture;
    VM y = VM::Zero();
    const double bound = solve_spd_if_bounded<M>(a, rhs, o_.sigma_threshold * o_.sigma_threshold, y);
    if (bound >= o_.sigma_threshold * o_.sigma_threshold) {
      const Eta eta = posture + w_inv_sqrt.cwiseProduct(jw.transpose() * y);
      if (accept(eta, bound)) return out.status;
    }
  }

  return saturate<M>(J, xdot, lo, hi, posture, conflict, out);
}

// Everything the fast path does not cover: some variable at a bound, damping near a
// singularity, or a task that must be scaled down. Out of line, so that the common case keeps
// a small frame.
template <int M>
IkStatus DlsIk::saturate(const Eigen::Matrix<double, M, 5>& J,
                         const Eigen::Matrix<double, M, 1>& xdot, const Eta& lo, const Eta& hi,
                         const Eta& posture, bool conflict, IkResult& out) const noexcept {
  using JM = Eigen::Matrix<double, M, kN>;
  using AM = Eigen::Matrix<double, M, M>;
  const Eta& w_inv_sqrt = w_inv_sqrt_;
  // Saturation in the Null Space (Flacco, De Luca & Khatib 2012, Algorithm 1), with the
  // weighted, damped inverse in place of the pseudo-inverse.
  Eta free = Eta::Ones();   // 1: the variable is free, 0: fixed at a bound
  Eta fixed = Eta::Zero();  // the values of the fixed ones
  Eta best_free = free, best_fixed = fixed;
  double best_scale = 0;
  Eta eta = Eta::Zero();
  double scale = 1, damping = 0, sigma = 0;
  // η(scale) = b + scale·g with b = en − D·jwᵀ·A⁻¹·J·en and g = D·jwᵀ·A⁻¹·ẋ, A = jw·jwᵀ + λ²I,
  // for a choice of free variables (en holds the fixed ones' values).
  const auto solve_with = [&](const Eta& fr, const Eta& fx, bool record) {
    const Eta en = (fr.array() > 0).select(posture, fx);
    const Eta d = w_inv_sqrt.cwiseProduct(fr);
    const JM jw = J * d.asDiagonal();
    AM a = jw * jw.transpose();
    const double eps = o_.sigma_threshold;
    // When the lower bound of λ_min already clears ε², no eigen-decomposition is needed and σ
    // is reported as the bound.
    const double bound = eigenvalue_bound<M>(a);
    const double s2 = bound >= eps * eps ? bound : std::max(0.0, smallest_eigenvalue<M>(a));
    const double sv = std::sqrt(s2);
    const double lambda2 =
        o_.constant_damping > 0
            ? o_.constant_damping * o_.constant_damping
            : (sv < eps ? (1 - (sv / eps) * (sv / eps)) * o_.damping_max * o_.damping_max : 0.0);
    if (record) {
      sigma = sv;
      damping = std::sqrt(lambda2);
    }
    a.diagonal().array() += std::max(lambda2, 1e-14);
    const Eigen::LLT<AM> llt(a);
    struct Parts {
      Eta g, b;  // η(scale) = b + scale·g
      double sigma;
    };
    return Parts{d.asDiagonal() * (jw.transpose() * llt.solve(xdot)),
                 en - d.asDiagonal() * (jw.transpose() * llt.solve(J * en)), sv};
  };
  for (int iteration = 0; iteration <= kN; ++iteration) {
    const auto p = solve_with(free, fixed, iteration == 0);
    if (iteration > 0 && (free.sum() < M || p.sigma < 1e-9)) {
      // The variables left free cannot do the whole task: the best scaled solution found.
      scale = best_scale;
      free = best_free;
      const auto q2 = solve_with(best_free, best_fixed, false);
      eta = q2.b + scale * q2.g;
      break;
    }
    eta = p.b + p.g;
    bool exceeded = false;
    for (int i = 0; i < kN; ++i)
      if (free[i] > 0 && (eta[i] < lo[i] - 1e-12 || eta[i] > hi[i] + 1e-12)) exceeded = true;
    if (!exceeded) {
      scale = 1;
      break;
    }
    // The largest task scale that keeps the free variables inside their bounds, and the
    // variable that sets it (the most critical one).
    double s_max = 1e300, s_min = -1e300;
    int critical = -1;
    for (int i = 0; i < kN; ++i) {
      if (free[i] == 0) continue;
      const double lower = lo[i] - p.b[i], upper = hi[i] - p.b[i];
      double smax_i = 1e300, smin_i = -1e300;
      if (p.g[i] > 1e-15) {
        smax_i = upper / p.g[i];
        smin_i = lower / p.g[i];
      } else if (p.g[i] < -1e-15) {
        smax_i = lower / p.g[i];
        smin_i = upper / p.g[i];
      } else if (lower > 0 || upper < 0) {
        smax_i = -1;  // the null-space part alone is out of bounds: saturate it
      }
      if (smax_i < s_max) {
        s_max = smax_i;
        critical = i;
      }
      s_min = std::max(s_min, smin_i);
    }
    const double task_scale =
        (s_min > s_max || s_max < 0 || s_min > 1) ? 0.0 : std::min(s_max, 1.0);
    if (task_scale > best_scale) {
      best_scale = task_scale;
      best_free = free;
      best_fixed = fixed;
    }
    if (critical < 0) critical = 0;
    // Fix the critical variable at the bound it runs into; the others take over.
    free[critical] = 0;
    fixed[critical] = std::clamp(eta[critical], lo[critical], hi[critical]);
  }
  // Numerical safety: nothing leaves its bounds, ever.
  for (int i = 0; i < kN; ++i) eta[i] = std::clamp(eta[i], lo[i], hi[i]);

  out.eta = eta;
  out.sigma_min = sigma;
  out.damping = damping;
  out.task_scale = scale;
  out.saturated = 0;
  for (int i = 0; i < kN; ++i)
    if (free[i] == 0) out.saturated |= static_cast<std::uint8_t>(1u << i);
  // Failed only when no valid command came out; a task scaled down to nothing in this period
  // (the limits leave no room for it) is degraded: the command is still within every bound.
  if (!eta.allFinite()) {
    out.eta.setZero();
    out.status = IkStatus::failed;
  } else if (damping > 0 || out.saturated != 0 || scale < 1 || conflict) {
    out.status = IkStatus::degraded;
  } else {
    out.status = IkStatus::ok;
  }
  return out.status;
}

Q DlsIk::integrate(const Q& q, const Heading& h, const Eta& eta) const noexcept {
  const double T = o_.period;
  Q n = q;
  const double v = eta[kV], w = eta[kOmega];
  // The unicycle's exact motion for constant v and ω over T: a chord of length
  // v·T·sinc(ω·T/2) along the mean heading θ + ω·T/2 (eq. 6 integrated). The half turn's
  // sine and cosine by their series where it is small — the usual case, |ω·T/2| ≤ 0.01 rad:
  // the first term left out is below 10⁻²² — and the mean heading by the sum formulas.
  const double half = 0.5 * w * T;
  double sinc, sh, ch;
  if (std::abs(half) < 1e-2) {
    const double h2 = half * half;
    sinc = 1 - h2 / 6 * (1 - h2 / 20 * (1 - h2 / 42));
    sh = half * sinc;
    ch = 1 - h2 / 2 * (1 - h2 / 12 * (1 - h2 / 30 * (1 - h2 / 56)));
  } else {
    sh = std::sin(half);
    ch = std::cos(half);
    sinc = sh / half;
  }
  const double chord = v * T * sinc;
  n[kXq] += chord * (h.c * ch - h.s * sh);  // cos(θ + ω·T/2)
  n[kYq] += chord * (h.s * ch + h.c * sh);  // sin(θ + ω·T/2)
  n[kThetaQ] += w * T;
  const double* strokes[3] = {o_.limits.rot_q, o_.limits.z_q, o_.limits.r_q};
  for (int k = 0; k < 3; ++k)
    n[kRotQ + k] = std::clamp(q[kRotQ + k] + eta[kRotDot + k] * T, strokes[k][0], strokes[k][1]);
  return n;
}

template IkStatus DlsIk::solve<3>(const IkInput&, IkResult&) const noexcept;
template IkStatus DlsIk::solve<4>(const IkInput&, IkResult&) const noexcept;

}  // namespace mmprint::kinematics
