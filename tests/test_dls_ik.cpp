// The inverse kinematics step: convergence (FK → IK → FK), hard limits under any demand,
// named singular poses, and no heap allocation inside the cycle.
#include <numbers>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>

#include "mmprint/kinematics/dls_ik.hpp"

using namespace mmprint;
using namespace mmprint::kinematics;

// Counts every heap allocation of this test program.
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// GCC 12 at -O1 inlines the replaced operator new into its callers and then takes this free()
// for a mismatch (a false alarm: the pair is malloc/free).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace {

constexpr double kPi = std::numbers::pi;

Q start_pose(const IkOptions& o) {
  Q q = Q::Zero();
  q[kRotQ] = o.rot_preferred;
  q[kZq] = 0.05;
  q[kRq] = o.r_preferred;
  return q;
}

// Runs the closed loop towards a fixed target; returns the final q.
Q converge(const DlsIk& ik, Q q, const Zeta& target, int steps, IkResult& last) {
  Eta eta = Eta::Zero();
  for (int k = 0; k < steps; ++k) {
    IkInput in{q, eta, target, Zeta::Zero()};
    ik.step(in, last);
    eta = last.eta;
    q = ik.integrate(q, eta);
  }
  return q;
}

}  // namespace

TEST(DlsIk, ForwardInverseForwardRoundTrip) {
  const Config c = default_config();
  const RobotModel model(c.geometry);
  // Without the posture objective the closed loop alone converges to the target exactly; with
  // it the arm keeps moving in the null space, and the discrete steps leave a residual of the
  // order of (η·T)², far below the 0.05 mm a print needs.
  for (const double gain : {0.0, 0.5}) {
    IkOptions o = IkOptions::from_config(c);
    o.posture_gain = gain;
    const DlsIk ik(model, o);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1, 1);
    double worst = 0;
    for (int trial = 0; trial < 200; ++trial) {
      // A reachable target: the nozzle of a random configuration near the start.
      Q qt = start_pose(o);
      qt[kXq] += 0.05 * u(rng);
      qt[kYq] += 0.05 * u(rng);
      qt[kThetaQ] += 0.2 * u(rng);
      qt[kRotQ] += 0.5 * u(rng);
      qt[kZq] += 0.04 * u(rng);
      qt[kRq] += 0.08 * u(rng);
      const Zeta target = model.task(qt);
      IkResult r;
      const Q q = converge(ik, start_pose(o), target, 3000, r);
      worst = std::max(worst, (model.nozzle(q) - target.head<3>()).norm());
    }
    EXPECT_LT(worst, gain == 0 ? 1e-12 : 1e-7);
    std::printf(
        "FK -> IK -> FK over 200 seeded targets, posture gain %.1f: worst residual %.3g m\n", gain,
        worst);
  }
}

TEST(DlsIk, ClosedLoopErrorShrinksByOneMinusKpT) {
  const Config c = default_config();
  const RobotModel model(c.geometry);
  const IkOptions o = IkOptions::from_config(c);
  const DlsIk ik(model, o);
  const Q q = start_pose(o);
  Zeta target = model.task(q);
  target[0] += 1e-6;  // 1 µm away: K_P·e is far inside every velocity and acceleration limit
  IkResult r;
  const Q q1 = converge(ik, q, target, 1, r);
  EXPECT_EQ(r.status, IkStatus::ok);
  const double e0 = 1e-6, e1 = (model.nozzle(q1) - target.head<3>()).norm();
  EXPECT_NEAR(e1 / e0, 1 - o.kp_period, 1e-3);
}

TEST(DlsIk, HardLimitsAreNeverExceeded) {
  const Config c = default_config();
  const RobotModel model(c.geometry);
  IkOptions o = IkOptions::from_config(c);
  const DlsIk ik(model, o);
  const JointLimits& L = o.limits;
  const double vmax[5] = {L.velocity.v, L.velocity.omega, L.velocity.rot_dot, L.velocity.z_dot,
                          L.velocity.r_dot};
  const double amax[5] = {L.acceleration.v, L.acceleration.omega, L.acceleration.rot_dot,
                          L.acceleration.z_dot, L.acceleration.r_dot};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  Q q = start_pose(o);
  Eta eta = Eta::Zero();
  int degraded = 0;
  for (int k = 0; k < 20000; ++k) {
    // Every 400 steps a new, far and fast target: the limits must hold whatever is asked.
    static Zeta target, velocity;
    if (k % 400 == 0) {
      target << q[kXq] + 2 * u(rng), q[kYq] + 2 * u(rng), 0.3 * u(rng), 0;
      velocity << 2 * u(rng), 2 * u(rng), 0.5 * u(rng), 0;
    }
    IkResult r;
    ik.step({q, eta, target, velocity}, r);
    ASSERT_NE(r.status, IkStatus::failed) << "step " << k;
    degraded += r.status == IkStatus::degraded;
    for (int i = 0; i < 5; ++i) {
      ASSERT_LE(std::abs(r.eta[i]), vmax[i] * (1 + 1e-12)) << "η" << i << " step " << k;
      ASSERT_LE(std::abs(r.eta[i] - eta[i]), amax[i] * o.period * (1 + 1e-9) + 1e-15)
          << "acceleration of η" << i << " step " << k;
    }
    eta = r.eta;
    const Q next = ik.integrate(q, eta);
    // The integrator does not need to clamp: the bounds already keep every joint inside.
    for (int k2 = 0; k2 < 3; ++k2) {
      const double* s = k2 == 0 ? L.rot_q : k2 == 1 ? L.z_q : L.r_q;
      const double raw = q[kRotQ + k2] + eta[kRotDot + k2] * o.period;
      ASSERT_GE(raw, s[0] - 1e-12);
      ASSERT_LE(raw, s[1] + 1e-12);
    }
    q = next;
  }
  EXPECT_GT(degraded, 0);  // such demands must have hit the limits
}

TEST(DlsIk, SingularPoseIsDegraded) {
  // r_q = 0 with the arm along the heading: the nozzle cannot move sideways at all.
  Config c = default_config();
  c.limits.r_q[0] = 0.0;
  const RobotModel model(c.geometry);
  const IkOptions o = IkOptions::from_config(c);
  const DlsIk ik(model, o);
  Q q = Q::Zero();
  q[kRotQ] = kPi / 2;
  q[kZq] = 0.05;
  q[kRq] = 0.0;
  Zeta target = model.task(q);
  target[1] += 1e-3;
  IkResult r;
  ik.step({q, Eta::Zero(), target, Zeta::Zero()}, r);
  EXPECT_EQ(r.status, IkStatus::degraded);
  EXPECT_LT(r.sigma_min, o.sigma_threshold);
  EXPECT_GT(r.damping, 0);
  EXPECT_TRUE(r.eta.allFinite());
  // Away from it, in the middle of the strokes: no damping.
  ik.step({start_pose(o), Eta::Zero(), model.task(start_pose(o)), Zeta::Zero()}, r);
  EXPECT_EQ(r.status, IkStatus::ok);
  EXPECT_EQ(r.damping, 0);
}

TEST(DlsIk, PositionAndYawTask) {
  const Config c = default_config();
  const RobotModel model(c.geometry);
  IkOptions o = IkOptions::from_config(c);
  o.with_yaw = true;
  const DlsIk ik(model, o);
  Q qt = start_pose(o);
  qt[kThetaQ] = 0.1;
  qt[kRotQ] = -0.2;
  qt[kXq] = 0.02;
  const Zeta target = model.task(qt);
  IkResult r;
  const Q q = converge(ik, start_pose(o), target, 2000, r);
  EXPECT_LT((model.task(q) - target).norm(), 1e-9);
}

TEST(DlsIk, NoHeapAllocationInTheCycle) {
  const Config c = default_config();
  const RobotModel model(c.geometry);
  for (const bool yaw : {false, true}) {
    IkOptions o = IkOptions::from_config(c);
    o.with_yaw = yaw;
    const DlsIk ik(model, o);
    Q q = start_pose(o);
    Eta eta = Eta::Zero();
    Zeta target = model.task(q);
    IkResult r;
    const long before = g_allocations.load();
    for (int k = 0; k < 10000; ++k) {
      target[0] += 1e-5;
      ik.step({q, eta, target, Zeta::Zero()}, r);
      eta = r.eta;
      q = ik.integrate(q, eta);
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << (yaw ? "4-D task" : "3-D task");
  }
}

// The platform's step against the unicycle's closed-form arc for constant v and ω:
//   x += v/ω·(sin(θ + ωT) − sin θ),  y += −v/ω·(cos(θ + ωT) − cos θ),  θ += ωT
// on both sides of the half turn |ωT/2| = 0.01 rad where integrate() switches from the
// series to the library's sine and cosine, and for a straight line (ω = 0).
TEST(DlsIk, IntegrationFollowsTheExactArc) {
  const Config c = default_config();
  const RobotModel model(c.geometry);
  const IkOptions o = IkOptions::from_config(c);
  const DlsIk ik(model, o);
  const double T = o.period;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi), speed(-0.05, 0.05);
  for (const double half : {0.0, 1e-9, 1e-5, 0.003, 0.0099999, 0.0100001, 0.02, -0.0099999, -0.05}) {
    for (int n = 0; n < 50; ++n) {
      Q q = start_pose(o);
      q[kXq] = speed(rng);
      q[kYq] = speed(rng);
      q[kThetaQ] = angle(rng);
      Eta eta = Eta::Zero();
      eta[kV] = speed(rng);
      eta[kOmega] = 2 * half / T;
      const Q next = ik.integrate(q, eta);
      const double th = q[kThetaQ], w = eta[kOmega], v = eta[kV];
      double dx = v * T * std::cos(th), dy = v * T * std::sin(th);
      if (w != 0) {
        // sin(θ+ωT) − sin θ = 2·cos(θ + ωT/2)·sin(ωT/2): no cancellation for a small turn.
        dx = v / w * 2 * std::cos(th + half) * std::sin(half);
        dy = v / w * 2 * std::sin(th + half) * std::sin(half);
      }
      ASSERT_NEAR(next[kXq] - q[kXq], dx, 1e-17 + 1e-14 * std::abs(dx)) << half;
      ASSERT_NEAR(next[kYq] - q[kYq], dy, 1e-17 + 1e-14 * std::abs(dy)) << half;
      ASSERT_DOUBLE_EQ(next[kThetaQ], th + w * T);
      // The heading given or computed: the same step.
      const Q given = ik.integrate(q, Heading::of(q), eta);
      ASSERT_EQ(given, next);
    }
  }
}

// Where no bound is active and far from a singularity, the step is the weighted least-change
// solution  η = p + W⁻¹·Jᵀ·(J·W⁻¹·Jᵀ)⁻¹·(ẋ − J·p)  (p: the posture velocity, ẋ: the
// closed-loop task velocity), computed here with dynamic-size matrices and a full solve.
TEST(DlsIk, UnboundedStepIsTheWeightedLeastChange) {
  Config c = default_config();
  const RobotModel model(c.geometry);
  const IkOptions o = IkOptions::from_config(c);
  const DlsIk ik(model, o);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  int checked = 0;
  for (int n = 0; n < 300; ++n) {
    Q q = start_pose(o);
    q[kXq] = 0.1 * u(rng);
    q[kYq] = 0.1 * u(rng);
    q[kThetaQ] = 3 * u(rng);
    q[kRotQ] = 0.8 * u(rng);
    q[kZq] = 0.05 + 0.03 * u(rng);
    q[kRq] = 0.175 + 0.08 * u(rng);
    IkInput in;
    in.q = q;
    in.eta_previous = Eta::Zero();
    in.x_desired = model.task(q) + Zeta(2e-6 * u(rng), 2e-6 * u(rng), 2e-6 * u(rng), 0);
    in.xdot_desired = Zeta(1e-4 * u(rng), 1e-4 * u(rng), 5e-5 * u(rng), 0);
    IkResult r;
    ik.step(in, r);
    if (r.status != IkStatus::ok) continue;
    // The reference, from scratch.
    const Eigen::MatrixXd J = model.jacobian_qv(q).topRows<3>();
    const Eigen::VectorXd winv = o.weights.cwiseInverse();
    Eigen::VectorXd p = Eigen::VectorXd::Zero(5);
    p[kRotDot] = -o.posture_gain * (q[kRotQ] - o.rot_preferred);
    p[kRDot] = -o.posture_gain * (q[kRq] - o.r_preferred);
    // The posture velocity within this period's bounds: from η_prev = 0, ±a·T (the guide's
    // preferred v, ω are zero here).
    const JointLimits& L = o.limits;
    const double amax[5] = {L.acceleration.v, L.acceleration.omega, L.acceleration.rot_dot,
                            L.acceleration.z_dot, L.acceleration.r_dot};
    for (int i = 0; i < 5; ++i) p[i] = std::clamp(p[i], -amax[i] * o.period, amax[i] * o.period);
    const Eigen::Vector3d e = (in.x_desired - model.task(q)).head<3>();
    const Eigen::Vector3d xdot = in.xdot_desired.head<3>() + (o.kp_period / o.period) * e;
    const Eigen::MatrixXd A = J * winv.asDiagonal() * J.transpose();
    const Eigen::VectorXd ref = p + winv.asDiagonal() * J.transpose() * A.fullPivLu().solve(xdot - J * p);
    for (int i = 0; i < 5; ++i) ASSERT_NEAR(r.eta[i], ref[i], 1e-12 + 1e-9 * std::abs(ref[i])) << n;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}
