#include "mmprint/kinematics/newton_euler.hpp"

#include <numbers>
#include <cmath>
#include <stdexcept>

#include "mmprint/kinematics/robot_model.hpp"

namespace mmprint::kinematics {

NewtonEuler::NewtonEuler(DhChain chain, std::vector<LinkInertia> links,
                         const Eigen::Vector3d& gravity)
    : chain_(std::move(chain)), links_(std::move(links)), gravity_(gravity) {
  if (links_.size() != chain_.rows().size())
    throw std::invalid_argument("NewtonEuler: one LinkInertia per chain row");
}

Eigen::VectorXd NewtonEuler::torques(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                     const Eigen::VectorXd& qdd, bool with_gravity) const {
  const auto& rows = chain_.rows();
  const std::size_t n = rows.size();
  std::vector<Eigen::Vector3d> p(n + 1), z(n + 1), w(n + 1), wd(n + 1), a(n + 1), c(n), ac(n);
  std::vector<Eigen::Matrix3d> R(n + 1);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  p[0].setZero();
  R[0].setIdentity();
  z[0] = Eigen::Vector3d::UnitZ();
  w[0].setZero();
  wd[0].setZero();
  a[0] = with_gravity ? Eigen::Vector3d(-gravity_) : Eigen::Vector3d::Zero();
  // Forward: row i moves frame i about (revolute) or along (prismatic) z_{i-1}.
  for (std::size_t i = 0; i < n; ++i) {
    const DhRow& r = rows[i];
    double d = r.d, theta = r.theta;
    double dq = 0, ddq = 0;
    if (r.joint == DhJoint::revolute) theta += q[r.q];
    if (r.joint == DhJoint::prismatic) d += q[r.q];
    if (r.joint != DhJoint::fixed) {
      dq = qd[r.q];
      ddq = qdd[r.q];
    }
    t = t * DhChain::row_transform(d, theta, r.a, r.alpha);
    p[i + 1] = t.translation();
    R[i + 1] = t.linear();
    z[i + 1] = R[i + 1].col(2);
    const Eigen::Vector3d& axis = z[i];
    const Eigen::Vector3d rr = p[i + 1] - p[i];
    if (r.joint == DhJoint::revolute) {
      w[i + 1] = w[i] + dq * axis;
      wd[i + 1] = wd[i] + ddq * axis + dq * w[i].cross(axis);
      a[i + 1] = a[i] + wd[i + 1].cross(rr) + w[i + 1].cross(w[i + 1].cross(rr));
    } else {
      w[i + 1] = w[i];
      wd[i + 1] = wd[i];
      a[i + 1] = a[i] + wd[i + 1].cross(rr) + w[i + 1].cross(w[i + 1].cross(rr));
      if (r.joint == DhJoint::prismatic) a[i + 1] += 2 * dq * w[i + 1].cross(axis) + ddq * axis;
    }
    const Eigen::Vector3d rc = R[i + 1] * links_[i].com;
    c[i] = p[i + 1] + rc;
    ac[i] = a[i + 1] + wd[i + 1].cross(rc) + w[i + 1].cross(w[i + 1].cross(rc));
  }
  // Backward: the force f and moment m (about frame i-1's origin) that row i transmits.
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(chain_.coordinates());
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), m = Eigen::Vector3d::Zero();
  for (std::size_t k = n; k-- > 0;) {
    const LinkInertia& L = links_[k];
    const Eigen::Matrix3d I = R[k + 1] * L.inertia * R[k + 1].transpose();
    const Eigen::Vector3d F = L.mass * ac[k];
    const Eigen::Vector3d N = I * wd[k + 1] + w[k + 1].cross(I * w[k + 1]);
    // Moment about p[k]: the outer link's moment carried over, plus this link's own.
    m = m + (p[k + 1] - p[k]).cross(f) + (c[k] - p[k]).cross(F) + N;
    f = f + F;
    const DhRow& r = rows[k];
    if (r.joint == DhJoint::revolute) tau[r.q] += m.dot(z[k]);
    if (r.joint == DhJoint::prismatic) tau[r.q] += f.dot(z[k]);
  }
  return tau;
}

Eigen::MatrixXd NewtonEuler::mass_matrix(const Eigen::VectorXd& q) const {
  const int nq = coordinates();
  Eigen::MatrixXd b(nq, nq);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nq);
  for (int j = 0; j < nq; ++j) b.col(j) = torques(q, zero, Eigen::VectorXd::Unit(nq, j), false);
  return b;
}

Eigen::VectorXd NewtonEuler::coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  return torques(q, qd, Eigen::VectorXd::Zero(coordinates()), false);
}

Eigen::VectorXd NewtonEuler::gravity(const Eigen::VectorXd& q) const {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(coordinates());
  return torques(q, zero, zero, true);
}

Eigen::MatrixXd NewtonEuler::coriolis_matrix(const Eigen::VectorXd& q,
                                             const Eigen::VectorXd& qd) const {
  const int nq = coordinates();
  const double h = 1e-6;
  std::vector<Eigen::MatrixXd> db(nq);  // ∂B/∂q_i
  for (int i = 0; i < nq; ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    db[i] = (mass_matrix(qp) - mass_matrix(qm)) / (2 * h);
  }
  // c_kj = Σ_i ½ (∂b_kj/∂q_i + ∂b_ki/∂q_j − ∂b_ij/∂q_k) q'_i
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(nq, nq);
  for (int k = 0; k < nq; ++k)
    for (int j = 0; j < nq; ++j)
      for (int i = 0; i < nq; ++i)
        c(k, j) += 0.5 * (db[i](k, j) + db[j](k, i) - db[k](i, j)) * qd[i];
  return c;
}

double NewtonEuler::potential_energy(const Eigen::VectorXd& q) const {
  const auto& rows = chain_.rows();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  double v = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const DhRow& r = rows[i];
    double d = r.d, theta = r.theta;
    if (r.joint == DhJoint::revolute) theta += q[r.q];
    if (r.joint == DhJoint::prismatic) d += q[r.q];
    t = t * DhChain::row_transform(d, theta, r.a, r.alpha);
    v -= links_[i].mass * gravity_.dot(t * links_[i].com);
  }
  return v;
}

NewtonEuler arm_dynamics(const Config& config) {
  const ArmDynamics& m = config.dynamics;
  // The arm's base frame is row 8's: with the platform at rest and level, its z axis is
  // vertical (up), so gravity is −9.81 m/s² along it (checked in the tests from rows 1–8).
  constexpr double h = std::numbers::pi / 2;
  DhChain arm;
  arm.add({0, 0, 0, 0, DhJoint::revolute, 0});    // row 9: rot_q about the vertical
  arm.add({0, 0, 0, -h, DhJoint::prismatic, 1});  // row 10: z_q up the column
  arm.add({0, 0, 0, -h, DhJoint::prismatic, 2});  // row 11: r_q along the horizontal arm
  std::vector<LinkInertia> links(3);
  // The column: on the revolute axis, its inertia about it (z of frame 9 is vertical).
  links[0].mass = m.rot_mass;
  links[0].inertia(2, 2) = m.rot_inertia;
  // The vertical carriage: a mass on the axis.
  links[1].mass = m.z_mass;
  // The horizontal arm with the head: frame 11 sits on the nozzle axis with y_11 pointing
  // back along the arm to the column and z_11 down; the COM is r_com back along the arm; a
  // slender body, so inertia about the two axes across it.
  links[2].mass = m.r_mass;
  links[2].com = Eigen::Vector3d(0, m.r_com, 0);
  links[2].inertia = Eigen::Vector3d(m.r_inertia, 0, m.r_inertia).asDiagonal();
  return NewtonEuler(arm, links, Eigen::Vector3d(0, 0, -9.81));
}

}  // namespace mmprint::kinematics
