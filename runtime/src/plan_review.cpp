#include "mmprint/runtime/plan_review.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mmprint/core/line_reader.hpp"
#include "mmprint/core/text.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/gcode/reader.hpp"

namespace mmprint::runtime {

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;

// The largest eigenvalue of a 2×2 covariance's square root: the 1-σ along the worst direction.
double worst_sigma(const Eigen::Matrix2d& c) {
  const double m = 0.5 * (c(0, 0) + c(1, 1));
  const double d = 0.5 * (c(0, 0) - c(1, 1));
  return std::sqrt(std::max(0.0, m + std::hypot(d, c(0, 1))));
}
}  // namespace

PlanReview::PlanReview(const Config& c, TargetsInView in_view)
    : track_(c.platform.track_width),
      in_view_(std::move(in_view)),
      odometry_(
          c.platform.track_width, c.control.odometry.wheel_noise,
          kTwoPi * c.platform.wheel_radius / c.motor.encoder_counts,
          Eigen::Vector2d(c.control.odometry.drift_noise[0], c.control.odometry.drift_noise[1])) {}

void PlanReview::add(const PlanPoint& p) {
  const Eigen::Vector3d pose = p.q.head<3>();
  if ((pose.head<2>() - looked_at_.head<2>()).norm() > kLookAgain ||
      std::abs(units::wrap_angle(pose.z() - looked_at_.z())) > kLookAgainHeading) {
    seen_ = in_view_ && in_view_(pose) >= 2;
    looked_at_ = pose;
  }
  if (first_) {
    first_ = false;
    last_ = p;
    if (!seen_) {
      odometry_.reset(pose);
      extend(dark_, blind_, true, p, 0, 0, 0);
    }
    return;
  }
  // The wheels' travel from the platform's planned motion over the period.
  const Eigen::Vector3d before = last_.q.head<3>();
  const double turn = units::wrap_angle(pose.z() - before.z());
  const double mid = before.z() + turn / 2;
  const Eigen::Vector2d step = pose.head<2>() - before.head<2>();
  const double along = step.x() * std::cos(mid) + step.y() * std::sin(mid);
  const double left = along - turn * track_ / 2, right = along + turn * track_ / 2;
  const bool dragged = (p.leash - last_.leash).norm() > kLeashStill;
  const double extruded = p.e > last_.e + 1e-12 ? (p.nozzle - last_.nozzle).norm() : 0.0;
  extruded_ += extruded;
  const double driven = step.norm(), turned = std::abs(turn);

  extend(drive_, driving_, dragged && extruded > 0, p, extruded, driven, turned);
  if (!seen_ && !dark_.on) odometry_.reset(before);
  if (!seen_) odometry_.predict(left, right, p.t - last_.t);
  extend(dark_, blind_, !seen_, p, extruded, driven, turned);
  last_ = p;
}

void PlanReview::extend(Open& open, std::vector<PlanStretch>& done, bool now, const PlanPoint& p,
                        double extruded, double driven, double turned) {
  // A blind stretch ends at the first period the cameras see again (they correct the pose
  // there); a driving one when the platform has not driven while extruding for kJoin.
  const double join = &open == &drive_ ? kJoin : 0.0;
  if (!now) {
    if (open.on && p.t - open.last_t > join) close(open, done);
    return;
  }
  if (!open.on) {
    open.on = true;
    open.s = PlanStretch{};
    open.s.start = p.t;
  }
  if (open.s.first_line == 0) open.s.first_line = p.line;  // before the file's first move: 0
  open.s.last_line = std::max(open.s.last_line, p.line);
  open.s.end = p.t;
  open.s.extruded += extruded;
  open.s.driven += driven;
  open.s.turned += turned;
  open.last_t = p.t;
}

void PlanReview::close(Open& open, std::vector<PlanStretch>& done) {
  if (!open.on) return;
  open.on = false;
  if (&open == &dark_) drift(open.s);
  done.push_back(open.s);
}

void PlanReview::drift(PlanStretch& s) const {
  const Eigen::Matrix3d& c = odometry_.covariance();
  s.drift_position = worst_sigma(c.topLeftCorner<2, 2>());
  s.drift_heading = std::sqrt(std::max(0.0, c(2, 2)));
  // The nozzle at (x, y) + R(θ)·d: its error is the position's plus θ's times the lever arm,
  // perpendicular to it; the worst direction's σ of J·C·Jᵀ, J = [I | d⊥] with |d| the lever.
  const Eigen::Vector2d d = (last_.nozzle.head<2>() - last_.q.head<2>());
  Eigen::Matrix<double, 2, 3> j;
  j << 1, 0, -d.y(), 0, 1, d.x();
  s.drift_nozzle = worst_sigma(j * c * j.transpose());
}

void PlanReview::finish() {
  close(drive_, driving_);
  close(dark_, blind_);
}

// --- the pass over a job, and what check says of it ---------------------------------------

PlanReview review_job(const std::string& file, const Config& config, TargetsInView in_view,
                      const std::function<void(std::uint64_t)>& progress) {
  gcode::Reader reader(open_source(file), file, config, {});  // its warnings: the caller's
  GcodePlan plan(reader, config);
  PlanReview review(config, std::move(in_view));
  PlanPoint point;
  for (std::uint64_t n = 1; plan.next(point); ++n) {
    review.add(point);
    if (progress && n % 4096 == 0) progress(plan.bytes_read());
  }
  review.finish();
  return review;
}

namespace {

// A length as a person reads it: millimetres below a metre.
std::string mm(double m) {
  return std::abs(m) < 1 ? fmt::format("{:.1f} mm", units::m_to_mm(m)) : fmt::format("{:.3f} m", m);
}

std::string lines(const PlanStretch& s) {
  return s.first_line == s.last_line ? fmt::format("line {}", s.first_line)
                                     : fmt::format("lines {}–{}", s.first_line, s.last_line);
}

// The stretches to list: the `most` largest by `size`, in the file's order.
std::vector<const PlanStretch*> largest(const std::vector<PlanStretch>& all, std::size_t most,
                                        double PlanStretch::*size) {
  std::vector<const PlanStretch*> v;
  for (const PlanStretch& s : all) v.push_back(&s);
  std::stable_sort(v.begin(), v.end(), [&](auto* a, auto* b) { return a->*size > b->*size; });
  if (v.size() > most) v.resize(most);
  std::sort(v.begin(), v.end(), [](auto* a, auto* b) { return a->start < b->start; });
  return v;
}

std::string count(std::size_t n, const char* one) {
  return fmt::format("{} {}{}", n, one, n == 1 ? "" : "es");
}

}  // namespace

ReviewReport report(const PlanReview& r, const std::string& file, const Config& config) {
  constexpr std::size_t kListed = 5;
  ReviewReport out;
  const std::string leash = "control.ik.leash, " + mm(config.control.ik.leash);
  const auto warn = [&](const PlanStretch& s, std::string message, const char* key) {
    gcode::Diagnostic d;
    d.where = {file, s.first_line, 1};
    d.message = std::move(message);
    d.key = key;
    out.warnings.push_back(std::move(d));
  };

  const std::vector<PlanStretch>& drive = r.driving();
  if (drive.empty()) {
    out.rows.emplace_back("platform",
                          "stands while the nozzle extrudes: the arm reaches all of "
                          "it from where the platform stands (within " +
                              leash + ")");
  } else {
    double extruded = 0;
    for (const PlanStretch& s : drive) extruded += s.extruded;
    out.rows.emplace_back(
        "platform",
        fmt::format("drives while the nozzle extrudes, in {}: {} of the {:.3f} m extruded "
                    "({:.1f} %) lies beyond the arm's reach from where the platform stands "
                    "({}); the platform's own error adds to the nozzle's there",
                    count(drive.size(), "stretch"), mm(extruded), r.extruded(),
                    r.extruded() > 0 ? 100 * extruded / r.extruded() : 0.0, leash));
    for (const PlanStretch* s : largest(drive, kListed, &PlanStretch::extruded))
      out.rows.emplace_back(
          "", fmt::format("{}: {} extruded, the platform driving {} and "
                          "turning {:.1f}°",
                          lines(*s), mm(s->extruded), mm(s->driven), units::rad_to_deg(s->turned)));
    if (drive.size() > kListed)
      out.rows.emplace_back("", fmt::format("… and {} shorter", drive.size() - kListed));
    for (const PlanStretch& s : drive)
      warn(s,
           fmt::format("the nozzle extrudes {} from here to line {} while the platform drives "
                       "{}: the path leaves the arm's reach from where the platform stands ({})",
                       mm(s.extruded), s.last_line, mm(s.driven), leash),
           "platform drives while extruding");
  }

  const std::vector<PlanStretch>& dark = r.blind();
  const auto drift = [](const PlanStretch& s) {
    return fmt::format(
        "drift expected by its end {} at the nozzle, {:.1f} mrad of heading (1 σ "
        "of control.odometry's error model)",
        mm(s.drift_nozzle), 1e3 * s.drift_heading);
  };
  if (!r.has_cameras()) {
    const PlanStretch none;
    const PlanStretch& s = dark.empty() ? none : dark.front();
    out.rows.emplace_back("cameras", fmt::format("none (vision.enabled 0, or --no-vision): "
                                                 "odometry alone, the platform rolling {}; {}",
                                                 mm(s.driven), drift(s)));
  } else if (dark.empty()) {
    out.rows.emplace_back("cameras",
                          "at least two targets of the map in view of both cameras all along");
  } else {
    out.rows.emplace_back("cameras", fmt::format("fewer than two targets of the map in view, "
                                                 "in {}: odometry alone there",
                                                 count(dark.size(), "stretch")));
    for (const PlanStretch* s : largest(dark, kListed, &PlanStretch::drift_nozzle))
      out.rows.emplace_back("", fmt::format("{} ({}): the platform rolling {}, {} extruded; {}",
                                            lines(*s), format_duration(s->end - s->start),
                                            mm(s->driven), mm(s->extruded), drift(*s)));
    if (dark.size() > kListed)
      out.rows.emplace_back("", fmt::format("… and {} with less drift", dark.size() - kListed));
    for (const PlanStretch& s : dark)
      if (s.extruded > 0)
        warn(s,
             fmt::format("the platform leaves the cameras' view of the target map here, to line "
                         "{} ({}): {} extruded on odometry alone while it rolls {}; {}",
                         s.last_line, format_duration(s.end - s.start), mm(s.extruded),
                         mm(s.driven), drift(s)),
             "out of the target map");
  }
  return out;
}

}  // namespace mmprint::runtime
