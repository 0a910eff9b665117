#include "mmprint/runtime/sim_server.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "mmprint/core/units.hpp"
#include "mmprint/runtime/sim_bridge.hpp"

namespace mmprint::runtime {

SimServer::SimServer(const Config& config, const SimServerOptions& o,
                     std::unique_ptr<CameraStreams> cameras)
    : config_(config),
      options_(o),
      cameras_(std::move(cameras)),
      pty_(o.pty_link),
      bridge_(make_sim_bridge(config, o.firmware)) {
  if (!o.truth_log.empty())
    truth_.emplace(o.truth_log, "t,x_q,y_q,theta_q,rot_q,z_q,r_q,x,y,z,e", o.inputs);
}

std::optional<std::string> SimServer::camera_url(int camera) const {
  if (!cameras_) return std::nullopt;
  return cameras_->url(camera);
}

SimServerReport SimServer::run(const Operator& op, const std::function<int()>& resets,
                               const std::function<void(double, const std::string&)>& status,
                               const std::function<void(double)>& reset_done) {
  using Clock = std::chrono::steady_clock;
  const auto period_ms = static_cast<std::uint32_t>(
      std::max(1, static_cast<int>(std::lround(1000.0 / config_.control.rate_hz))));
  SimServerReport r;
  auto next = Clock::now();
  std::uint8_t in[512];
  sim::SimulatedBridge& bridge = *bridge_;
  while (!op.interrupted() && (options_.seconds <= 0 || bridge.time() < options_.seconds)) {
    if (resets() > 0) {
      bridge.reset();
      reset_done(bridge.time());
    }
    for (std::size_t n; (n = pty_.read(in, sizeof in)) > 0;) bridge.receive(in, n);
    pty_.write(bridge.advance(1));
    if (cameras_) cameras_->set_pose(bridge.robot().q().head<3>(), bridge.robot().time());
    if (truth_ && bridge.now_ms() % period_ms == 0) {
      const sim::Robot& robot = bridge.robot();
      const sim::TrueQ& q = robot.q();
      const Eigen::Vector3d p = robot.nozzle();
      // e: the steps the print head's stepper made, in mm of filament.
      const double e = units::m_to_mm(static_cast<double>(bridge.extruder_steps()) /
                                      config_.print_head.extruder_steps);
      truth_->row({robot.time(), q[0], q[1], q[2], q[3], q[4], q[5], p.x(), p.y(), p.z(), e});
    }
    if (bridge.now_ms() % 200 == 0) status(bridge.time(), bridge.activity());
    next += std::chrono::milliseconds(1);
    const auto now = Clock::now();
    if (now > next + std::chrono::milliseconds(50)) {  // the machine fell behind: catch up
      ++r.overruns;
      next = now;
    }
    std::this_thread::sleep_until(next);
  }
  if (truth_) truth_->commit();
  r.time = bridge.time();
  r.bridge = bridge.summary();
  if (cameras_) r.cameras = cameras_->summary();
  return r;
}

}  // namespace mmprint::runtime
