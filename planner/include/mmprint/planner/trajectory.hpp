// The timed nozzle trajectory of a job, in bounded memory: Moves and Actions in, a timeline of
// segments out (each move on its time law, dwells standing still), sampled at a fixed rate.
//
//   Planner planner(config);               // limits, joint caps, S-curve time law
//   planner.set_start(nozzle_now);          // a lead-in travel to the first move (line 0)
//   for each item: planner.add(move or action);  while (planner.pop(segment)) sampler.push(segment);
//   planner.finish();  ...  sampler.finish();
//   while (sampler.next(sample)) ...        // false: needs more segments, or done()
//
// Barriers — dwells, temperature waits, M400, tool changes, motors off — stop the nozzle:
// the lookahead plans to rest before them. Extrusion follows the path: a move's filament
// advances in proportion to the distance along it (E-only moves: along the filament itself).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/core/job.hpp"
#include "mmprint/planner/joint_caps.hpp"
#include "mmprint/planner/lookahead.hpp"
#include "mmprint/planner/ring_queue.hpp"
#include "mmprint/planner/time_law.hpp"

namespace mmprint::planner {

struct Segment {
  enum class Kind : std::uint8_t { move, dwell };
  Kind kind = Kind::move;
  PlannedMove plan;  // move: the move and its speeds; dwell: plan.move.end is where it stands
  TimeLaw law;       // move only
  double duration = 0;  // [s]
  std::uint64_t line = 0;
};

// A move the joints slowed, for the summary.
struct SlowedMove {
  std::uint64_t line = 0;
  double v_cartesian = 0;  // [m/s] what the feed and the Cartesian limits allowed
  double v_max = 0;        // [m/s] what the joints allow
  CapSource by = CapSource::none;
};

struct PlannerStats {
  std::uint64_t moves = 0, slowed = 0;
  std::array<std::uint64_t, 4> slowed_by{};  // indexed by CapSource
  std::vector<SlowedMove> worst;             // the most slowed (largest ratio), at most kWorst
  double distance = 0;                       // [m] nozzle path
  double dwell = 0;                          // [s]
  std::uint64_t barriers = 0;                // stops for waits, dwells, syncs
  static constexpr std::size_t kWorst = 5;
};

class Planner {
 public:
  explicit Planner(const Config& config, std::size_t lookahead = 512);

  // Where the nozzle is when the job starts (and its filament position [m]): the first move
  // is preceded by a travel from there (line 0) if it starts elsewhere.
  void set_start(const Eigen::Vector3d& nozzle);

  void add(const Move& move);
  void add(const Action& action);
  void finish();  // the end of the job: plans to rest

  bool pop(Segment& out);  // the next segment of the timeline, in order

  const PlannerStats& stats() const { return stats_; }
  const JointCaps& joint_caps() const { return caps_; }

 private:
  void push(const Move& move);
  void drain();  // moves out of the lookahead into the timeline
  void barrier();

  Lookahead lookahead_;
  JointCaps caps_;
  double travel_feed_;
  RingQueue<Segment> ready_;
  double worst_threshold_ = 0;  // the least slowed ratio in a full stats_.worst
  bool have_start_ = false, started_ = false;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();  // end of the last move pushed
  double e_ = 0;                                        // [m] filament at that end
  double travel_accel_;
  PlannerStats stats_;
};

struct Sample {
  double t = 0;  // [s]
  std::uint64_t line = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // [m/s]
  double e = 0;                                        // [m] cumulative filament
};

class Sampler {
 public:
  explicit Sampler(double rate_hz);

  void push(const Segment& segment);
  void finish() { finished_ = true; }
  // Where the nozzle stands if no segment ever comes (a job without moves).
  void set_start(const Eigen::Vector3d& position) { start_ = position; }

  // The sample at the next tick k/rate, once the segments covering it are known. After the end
  // of the last segment, one sample at the end (at the next tick), then done().
  bool next(Sample& out);
  bool done() const { return done_; }

 private:
  void evaluate(const Segment& s, double t0, double t, Sample& out) const;

  double rate_;
  RingQueue<std::pair<double, Segment>> segments_;  // with their start times
  double end_ = 0;
  std::uint64_t tick_ = 0;
  bool finished_ = false, done_ = false;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
};

}  // namespace mmprint::planner
