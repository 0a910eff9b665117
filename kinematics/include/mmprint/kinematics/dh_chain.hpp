// A serial chain in standard Denavit–Hartenberg form (thesis eq. 2–3):
//   A_i = Rot_z(θ_i) · Trans_z(d_i) · Trans_x(a_i) · Rot_x(α_i),
// each row constant or driven by one generalised coordinate q_k added to θ (revolute) or to
// d (prismatic). Like KDL's Chain, but rows may share nothing with the number of joints: the
// thesis' table has 12 rows for 6 coordinates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace mmprint::kinematics {

enum class DhJoint { fixed, revolute, prismatic };

struct DhRow {
  double d = 0, theta = 0, a = 0, alpha = 0;  // [m, rad, m, rad] constants of the row
  DhJoint joint = DhJoint::fixed;
  int q = -1;  // index of the coordinate added to theta (revolute) or d (prismatic)
};

class DhChain {
 public:
  void add(const DhRow& row);
  const std::vector<DhRow>& rows() const { return rows_; }
  int coordinates() const { return coordinates_; }  // 1 + the largest q index

  // T_0^n(q), eq. 2. q must hold at least coordinates() values.
  Eigen::Isometry3d forward(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  // The homogeneous transform of one row, eq. 3.
  static Eigen::Isometry3d row_transform(double d, double theta, double a, double alpha);

 private:
  std::vector<DhRow> rows_;
  int coordinates_ = 0;
};

}  // namespace mmprint::kinematics
