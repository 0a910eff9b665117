// A job — a sliced part or a joint-space plan — as the robot's planned control periods: the
// one path from a file to what the robot is asked to do, shared by every command (dry-run
// records it, print closes the loop on it). Every refusal of the job (a move out of the
// vertical reach, a joint plan past its limits) is made here, once, at its line.
//
//   G-code:      reader → planner (lookahead, time laws, the joints' caps) → sampler (the
//                control rate) → feed-forward (guide, closed-loop IK: q_d, η_d, the loads)
//   joint plan:  the pieces' cubic laws sampled at the control rate (q_d, η_d), the loads
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "mmprint/control/feedforward.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/core/joint_space.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/kinematics/dls_ik.hpp"
#include "mmprint/planner/joint_trajectory.hpp"
#include "mmprint/planner/trajectory.hpp"
#include "mmprint/runtime/resume.hpp"

namespace mmprint::runtime {

// One planned control period.
struct PlanPoint {
  double t = 0;                                         // [s] trajectory time
  std::uint64_t line = 0;                               // the G-code line being executed (0: none)
  Eigen::Vector3d nozzle = Eigen::Vector3d::Zero();     // [m] x_d, the planned nozzle (world)
  Eigen::Vector3d nozzle_fk = Eigen::Vector3d::Zero();  // [m] FK of q_d (x_d for a joint plan)
  double e = 0;                                         // [m] of filament, cumulative
  kinematics::Q q = kinematics::Q::Zero();              // q_d at the start of the period
  JointCommand command;  // η_d over the period, and the arm's loads for it
  kinematics::IkStatus ik = kinematics::IkStatus::ok;
  double ik_error = 0;   // [m] |x_d − FK(q_d)| before the IK's step
  bool staging = false;  // the move to the job's start (start_move.hpp), not the job itself
  // [m] where the platform guide's leash stands (platform_guide.hpp): it moves when the path
  // leaves what the arm reaches from where the platform stands (a joint plan's: zero).
  Eigen::Vector2d leash = Eigen::Vector2d::Zero();
};

class Plan {
 public:
  virtual ~Plan() = default;
  // The next period, false after the last (the robot standing at the end). Throws
  // InputError for bad input, naming its place.
  virtual bool next(PlanPoint& point) = 0;
  // Where the robot stands at the start: q_d of the first period.
  virtual kinematics::Q start() const = 0;
  virtual std::uint64_t bytes_read() const { return 0; }
  virtual std::optional<std::uint64_t> size() const { return std::nullopt; }
  virtual int layer() const { return 0; }  // layer changes passed
  // The line of an M112 (the job ended there, every motor is to stop at once), or 0.
  virtual std::uint64_t emergency_line() const { return 0; }
  // [m] the file's filament count at the plan's e = 0 (a resumed job's: resume.hpp).
  virtual double e_origin() const { return 0; }
};

// A part's G-code. The reader outlives the plan.
class GcodePlan final : public Plan {
 public:
  // thesis_method: the thesis' split of the motion (control::Feedforward's).
  GcodePlan(gcode::Reader& reader, const Config& config, bool thesis_method = false);

  bool next(PlanPoint& point) override;
  kinematics::Q start() const override { return control::Feedforward::initial_q(config_); }
  std::uint64_t bytes_read() const override { return reader_.bytes_read(); }
  std::optional<std::uint64_t> size() const override { return reader_.size(); }
  int layer() const override { return layer_; }
  std::uint64_t emergency_line() const override { return m112_; }
  double e_origin() const override { return e_origin_; }

  // Before the first next(): the job goes on from `point` (resume.hpp) — the lines before
  // it read, not moved; the nozzle brought there `lift` above it, lowered, `prime` [m] of
  // filament pushed. Next() throws InputError if the file has no move at or after its line.
  void resume_from(const ResumePoint& point, double lift, double prime);

  const planner::PlannerStats& planner_stats() const { return planner_.stats(); }
  const planner::JointCaps& joint_caps() const { return planner_.joint_caps(); }

 private:
  void take(const gcode::Item& item);
  void emit(const planner::Sample& now, const planner::Sample& next, PlanPoint& out);

  gcode::Reader& reader_;
  const Config& config_;
  control::Feedforward feedforward_;
  planner::Planner planner_;
  planner::Sampler sampler_;
  double z_low_, z_high_;  // [m] the nozzle's vertical reach (world)
  // The feed-forward needs each sample and the next: a period is planned one sample late.
  planner::Sample now_, next_;
  bool have_now_ = false, read_all_ = false, stood_ = false;
  int layer_ = 0;
  std::uint64_t m112_ = 0;
  void approach(const Eigen::Vector3d& at, double e_at, std::uint64_t line);
  std::optional<ResumePoint> resume_;  // until the job reaches it
  double lift_ = 0, prime_ = 0;
  double e_origin_ = 0;
};

// A joint-space plan (examples/thesis-trajectory.yaml): the nozzle is where q_d puts it, and
// there is no extrusion.
class JointPlan final : public Plan {
 public:
  JointPlan(planner::JointTrajectory trajectory, const Config& config);

  bool next(PlanPoint& point) override;
  kinematics::Q start() const override { return start_; }
  const planner::JointTrajectory& trajectory() const { return trajectory_; }

 private:
  planner::JointTrajectory trajectory_;
  kinematics::RobotModel model_;
  ArmDynamics dynamics_;
  double period_;
  kinematics::Q start_;
  QuasiVelocity eta_before_ = QuasiVelocity::Zero();
  std::uint64_t line_ = 0;
};

// The configuration a plan runs with on a robot that starts where the plan does (the
// simulator's: a joint plan's start is its platform pose and arm posture).
Config starting_at(const Config& config, const kinematics::Q& start);

}  // namespace mmprint::runtime
