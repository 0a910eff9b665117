// Kinematics speed, side by side with orocos KDL on the same 12-row chain (thesis Table 1):
// forward kinematics, the Jacobian, and one complete IK step. KDL's FK is checked against
// ours before anything is timed.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolvervel_wdls.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>

#include "mmprint/kinematics/dls_ik.hpp"
#include "mmprint/kinematics/robot_model.hpp"

namespace {

using namespace mmprint;
using namespace mmprint::kinematics;

const Config& config() {
  static const Config c = default_config();
  return c;
}
const RobotModel& model() {
  static const RobotModel m(config().geometry);
  return m;
}

// The same rows as KDL segments. A KDL Segment stores f_tip relative to joint.pose(0), which
// would cancel a joint offset: the joints here have none, every row's constants go into
// Frame::DH (= RotZ(θ)·TransZ(d)·TransX(a)·RotX(α), the thesis' eq. 3).
KDL::Chain kdl_chain() {
  KDL::Chain chain;
  const DhChain dh = model().dh_chain();  // (iterating a temporary's rows would dangle)
  for (const DhRow& r : dh.rows()) {
    const KDL::Frame f = KDL::Frame::DH(r.a, r.alpha, r.d, r.theta);
    const KDL::Joint j = r.joint == DhJoint::revolute    ? KDL::Joint(KDL::Joint::RotZ)
                         : r.joint == DhJoint::prismatic ? KDL::Joint(KDL::Joint::TransZ)
                                                         : KDL::Joint(KDL::Joint::None);
    chain.addSegment(KDL::Segment(j, f));
  }
  return chain;
}

// KDL numbers its joints in chain order: y_q, x_q, θ_q, rot_q, z_q, r_q (rows 2, 3, 6, 9-11).
KDL::JntArray to_kdl(const Q& q) {
  KDL::JntArray j(6);
  const int order[6] = {kYq, kXq, kThetaQ, kRotQ, kZq, kRq};
  for (int i = 0; i < 6; ++i) j(i) = q[order[i]];
  return j;
}

std::vector<Q> poses() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Q> out(256);
  for (Q& q : out)
    q << u(rng), u(rng), 3 * u(rng), 1.5 * u(rng), 0.07 + 0.07 * u(rng), 0.175 + 0.12 * u(rng);
  return out;
}

std::vector<KDL::JntArray> kdl_poses() {
  std::vector<KDL::JntArray> out;
  for (const Q& q : poses()) out.push_back(to_kdl(q));
  return out;
}

// Refuse to time anything unless KDL and mmprint compute the same nozzle position.
[[maybe_unused]] const bool kChecked = [] {
  KDL::Chain chain = kdl_chain();
  KDL::ChainFkSolverPos_recursive fk(chain);
  double worst = 0;
  for (const Q& q : poses()) {
    KDL::Frame f;
    fk.JntToCart(to_kdl(q), f);
    const Eigen::Vector3d ours = model().nozzle(q);
    worst = std::max(worst, (Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z()) - ours).norm());
  }
  std::fprintf(stderr, "KDL FK vs mmprint FK on 256 poses: worst %.3g m\n", worst);
  if (worst > 1e-12) std::abort();
  return true;
}();

void BM_Fk_ClosedForm(benchmark::State& state) {
  const auto qs = poses();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(model().nozzle(qs[i++ & 255]));
}
BENCHMARK(BM_Fk_ClosedForm);

void BM_Fk_DhChain(benchmark::State& state) {
  const auto qs = poses();
  const DhChain chain = model().dh_chain();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(chain.forward(qs[i++ & 255]));
}
BENCHMARK(BM_Fk_DhChain);

void BM_Fk_Kdl(benchmark::State& state) {
  const auto js = kdl_poses();
  KDL::Chain chain = kdl_chain();
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::Frame f;
  std::size_t i = 0;
  for (auto _ : state) {
    fk.JntToCart(js[i++ & 255], f);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_Fk_Kdl);

void BM_Jacobian_Qv(benchmark::State& state) {
  const auto qs = poses();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(model().jacobian_qv(qs[i++ & 255]));
}
BENCHMARK(BM_Jacobian_Qv);

void BM_Jacobian_Kdl(benchmark::State& state) {
  const auto js = kdl_poses();
  KDL::Chain chain = kdl_chain();
  KDL::ChainJntToJacSolver solver(chain);
  KDL::Jacobian jac(6);
  std::size_t i = 0;
  for (auto _ : state) {
    solver.JntToJac(js[i++ & 255], jac);
    benchmark::DoNotOptimize(jac.data.data());
  }
}
BENCHMARK(BM_Jacobian_Kdl);

// One complete mmprint IK step: 3-D task, five quasi-velocities, variable damping, the
// null-space posture objective and the limits (SNS). Each pose tracks a nozzle moving at
// 11 mm/s with the previous step's η (the steady state of a print); the limits are checked
// and none binds.
void BM_IkStep(benchmark::State& state) {
  const auto qs = poses();
  IkOptions o = IkOptions::from_config(config());
  const DlsIk ik(model(), o);
  Zeta velocity;
  velocity << 0.01, 0.005, 0, 0;
  std::vector<Eta> previous(qs.size());
  IkResult r;
  for (std::size_t k = 0; k < qs.size(); ++k) {  // warm start: η of the same demand
    Eta eta = Eta::Zero();
    for (int it = 0; it < 200; ++it) {
      ik.step({qs[k], eta, model().task(qs[k]), velocity}, r);
      eta = r.eta;
    }
    previous[k] = eta;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 255;
    ik.step({qs[k], previous[k], model().task(qs[k]), velocity}, r);
    benchmark::DoNotOptimize(r.eta.data());
  }
}
BENCHMARK(BM_IkStep);

// The same from rest with a demand the acceleration limits cannot meet in one step: several
// SNS iterations (the worst case).
void BM_IkStep_Saturating(benchmark::State& state) {
  const auto qs = poses();
  IkOptions o = IkOptions::from_config(config());
  const DlsIk ik(model(), o);
  IkResult r;
  std::size_t i = 0;
  for (auto _ : state) {
    const Q& q = qs[i++ & 255];
    Zeta target = model().task(q);
    target[0] += 1e-4;
    Zeta velocity;
    velocity << 0.01, 0.005, 0, 0;
    ik.step({q, Eta::Zero(), target, velocity}, r);
    benchmark::DoNotOptimize(r.eta.data());
  }
}
BENCHMARK(BM_IkStep_Saturating);

// KDL's weighted damped least-squares velocity IK on the same chain (6-D twist, 6 joints).
void BM_IkStep_KdlWdls(benchmark::State& state) {
  const auto js = kdl_poses();
  KDL::Chain chain = kdl_chain();
  KDL::ChainIkSolverVel_wdls solver(chain, 1e-5, 150);
  solver.setLambda(0.02);
  KDL::JntArray qdot(6);
  const KDL::Twist twist(KDL::Vector(0.01, 0.005, 0), KDL::Vector(0, 0, 0));
  std::size_t i = 0;
  for (auto _ : state) {
    solver.CartToJnt(js[i++ & 255], twist, qdot);
    benchmark::DoNotOptimize(qdot.data.data());
  }
}
BENCHMARK(BM_IkStep_KdlWdls);

}  // namespace

BENCHMARK_MAIN();
