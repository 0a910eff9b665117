// The robot brought from where it stands to where a plan starts, before the plan's first
// period: the nozzle lifted clear first (print.pause_lift above the higher of the two), then
// the platform turned to face the plan's start, driven to it and turned to its heading, then
// the arm's revolute joint and horizontal leadscrew set to their first values and the nozzle
// lowered onto the plan's — each segment on a minimum-jerk time law at half its joints' speed
// limits. A plan whose start the platform would have to drive further than
// print.max_start_drive to reach is refused: the robot is placed by hand, not driven blind
// across a room.
#pragma once

#include <string>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/runtime/plan.hpp"

namespace mmprint::runtime {

class StartMove final : public Plan {
 public:
  // Throws InputError (naming `name`, the plan's file) when the start is out of reach.
  StartMove(Plan& plan, const kinematics::Q& from, const Config& config,
            const std::string& name = "");

  bool next(PlanPoint& point) override;
  kinematics::Q start() const override { return from_; }
  std::uint64_t bytes_read() const override { return plan_.bytes_read(); }
  std::optional<std::uint64_t> size() const override { return plan_.size(); }
  int layer() const override { return plan_.layer(); }
  std::uint64_t emergency_line() const override { return plan_.emergency_line(); }
  double e_origin() const override { return plan_.e_origin(); }

  double duration() const { return duration_; }  // [s] of the move before the plan
  // Whether the robot standing at `from` needs a move to start `plan` (1 mm, 1 mrad apart).
  static bool needed(const kinematics::Q& from, const kinematics::Q& start);

 private:
  Plan& plan_;
  kinematics::Q from_;
  std::vector<PlanPoint> move_;
  std::size_t next_ = 0;
  double duration_ = 0;
};

}  // namespace mmprint::runtime
