// The cameras' figures (issue 7): a bundled part whose print drives the platform 2.4 m, with
// 3 % wheel slip, side by side in one run with the same seed — the cameras fused with the
// wheels (mmprint), the wheels alone, and the thesis' scheme (eq. 19–26 on one pair of
// targets, three independent Kalman filters) on the same frames.
//
//   build/bench/vision_figures [PART.gcode] [--config F] [--slip S] [--pictures DIR]
// (default: examples/parts/rail600.gcode, examples/robots/rail.yaml, slip 0.03). The figures
// README.md and docs/vision.md quote — the platform's estimate against the truth, the true
// nozzle against the G-code's path while extruding (as mmcheck truth measures it), with and
// without the cameras — each within 25 % of its quote (bench/figures.hpp). Exit 1 when one is
// missed.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "figures.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/core/csv_columns.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/runtime/print.hpp"
#include "mmprint/sim/robot.hpp"
#include "mmprint/sim_camera/camera_renderer.hpp"
#include "mmprint/sim_camera/sim_frames.hpp"
#include "mmprint/vision/thesis_stereo.hpp"

#ifndef MMPRINT_SOURCE_DIR
#define MMPRINT_SOURCE_DIR "."
#endif

namespace {

using namespace mmprint;

struct Rms {
  double s2 = 0, h2 = 0;
  std::uint64_t n = 0;
  void add(const Eigen::Vector3d& est, const Eigen::Vector3d& truth) {
    s2 += (est.head<2>() - truth.head<2>()).squaredNorm();
    const double h = std::remainder(est.z() - truth.z(), 2 * std::numbers::pi);
    h2 += h * h;
    ++n;
  }
  double pos() const { return n ? std::sqrt(s2 / static_cast<double>(n)) : 0; }
  double heading() const { return n ? std::sqrt(h2 / static_cast<double>(n)) : 0; }
};

// The pair nearest the left image's centre: the thesis' one pair of targets.
bool central_pair(const vision::PairReport& rep, const vision::StereoLocaliser& loc,
                  vision::Sighting& a, vision::Sighting& b) {
  if (rep.sightings.size() < 2) return false;
  std::vector<vision::Sighting> s = rep.sightings;
  const double cx = loc.rig().principal().x;
  std::sort(s.begin(), s.end(), [cx](const auto& p, const auto& q) {
    return std::abs(p.left_rect.x - cx) < std::abs(q.left_rect.x - cx);
  });
  // Eq. 19 needs both on one wall: the next nearest with the first one's face.
  for (std::size_t i = 1; i < s.size(); ++i)
    if (std::abs(loc.target_yaw(s[i].id) - loc.target_yaw(s[0].id)) < 1e-6) {
      a = s[0];
      b = s[i];
      return true;
    }
  return false;
}

// The G-code's extruding segments (world), for the nozzle's distance to the path.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> extruding_path(const std::string& part,
                                                                        const Config& config) {
  gcode::Reader reader(open_source(part), part, config);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> out;
  while (const gcode::Item* item = reader.next())
    if (item->type == gcode::Item::Type::move && item->move.kind == MoveKind::extrude &&
        item->move.length() > 1e-9)
      out.emplace_back(item->move.start, item->move.end);
  return out;
}

// The nozzle's distance to the path as mmcheck truth measures it: the extruding moves joined
// into one polyline, followed in order — a sample may match a point ahead of the last match
// by at most 1.5 times its own step plus 2 mm, never one behind (the rail's two sides, 0.4 mm
// apart, are not confused).
class PathFollower {
 public:
  explicit PathFollower(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& moves) {
    for (const auto& [a, b] : moves) {
      if (v_.empty() || (v_.back() - a).norm() > 1e-12) v_.push_back(a);
      v_.push_back(b);
    }
    cum_.push_back(0);
    for (std::size_t i = 1; i < v_.size(); ++i)
      cum_.push_back(cum_.back() + (v_[i] - v_[i - 1]).norm());
  }
  double distance(const Eigen::Vector3d& p) {
    const double step = has_prev_ ? (p - prev_).norm() : 0.0;
    prev_ = p;
    has_prev_ = true;
    const double reach = at_ + 1.5 * step + 0.002;
    double best = 1e9, best_t = 0;
    std::size_t best_k = k_;
    for (std::size_t k = k_; k + 1 < v_.size(); ++k) {
      if (k > k_ && cum_[k] > reach) break;
      const Eigen::Vector3d ab = v_[k + 1] - v_[k];
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - v_[k]).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d = (v_[k] + t * ab - p).norm();
      if (d < best - 1e-12) {
        best = d;
        best_k = k;
        best_t = t;
      }
    }
    const double at = cum_[best_k] + best_t * (cum_[best_k + 1] - cum_[best_k]);
    if (best_k > k_) {
      k_ = best_k;
      at_ = at;
    } else if (at > at_) {
      at_ = at;
    }
    return best;
  }

 private:
  std::vector<Eigen::Vector3d> v_;
  std::vector<double> cum_;
  std::size_t k_ = 0;
  double at_ = 0;
  Eigen::Vector3d prev_ = Eigen::Vector3d::Zero();
  bool has_prev_ = false;
};

// The numeric columns of a CSV the print wrote, by name (the project's CSV reader).
std::vector<std::vector<double>> read_columns(const std::string& path,
                                              const std::vector<std::string_view>& names) {
  CsvColumns csv(path, names, "a log of mmprint print");
  std::vector<std::vector<double>> out(names.size());
  std::vector<double> row(names.size());
  while (csv.next(row))
    for (std::size_t k = 0; k < names.size(); ++k) out[k].push_back(row[k]);
  return out;
}

// The estimate's position error against the truth over the print, both runs, on a log scale.
void draw_errors(const std::string& dir) {
  const cv::Size size(1000, 460);
  cv::Mat img(size, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, right = 20, top = 56, bottom = 50;
  const double lo = -2, hi = 2;  // log10 of mm: 0.01 … 100 mm
  double t_end = 1;
  struct Series {
    const char* run;
    cv::Scalar colour;
    const char* label;
  } series[2] = {{"odometry", cv::Scalar(40, 40, 200), "wheels alone"},
                 {"vision", cv::Scalar(160, 90, 20), "cameras + wheels"}};
  std::vector<std::vector<double>> t(2), e(2);
  for (int k = 0; k < 2; ++k) {
    const auto est = read_columns(dir + "/" + series[k].run + "_log.csv", {"t", "x_q", "y_q"});
    const auto tru = read_columns(dir + "/" + series[k].run + "_truth.csv", {"t", "x_q", "y_q"});
    const std::size_t n = std::min(est[0].size(), tru[0].size());
    for (std::size_t i = 0; i < n; i += 5) {
      t[k].push_back(tru[0][i]);
      e[k].push_back(std::hypot(est[1][i] - tru[1][i], est[2][i] - tru[2][i]) * 1e3);
    }
    if (!t[k].empty()) t_end = std::max(t_end, t[k].back());
  }
  const auto px = [&](double tt, double mm) {
    const double y = std::clamp(std::log10(std::max(mm, 1e-3)), lo, hi);
    return cv::Point(left + static_cast<int>((size.width - left - right) * tt / t_end),
                     top + static_cast<int>((size.height - top - bottom) * (hi - y) / (hi - lo)));
  };
  for (int d = -2; d <= 2; ++d) {
    cv::line(img, px(0, std::pow(10, d)), px(t_end, std::pow(10, d)), cv::Scalar(225, 225, 225));
    cv::putText(img, fmt::format("{:g} mm", std::pow(10, d)),
                px(0, std::pow(10, d)) + cv::Point(-75, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  cv::line(img, px(0, 2.0), px(t_end, 2.0), cv::Scalar(120, 200, 120), 1, cv::LINE_AA);
  cv::putText(img, "2 mm target", px(t_end, 2.0) + cv::Point(-110, -6), cv::FONT_HERSHEY_SIMPLEX,
              0.45, cv::Scalar(60, 140, 60), 1, cv::LINE_AA);
  for (int s = 0; s <= static_cast<int>(t_end); s += 20)
    cv::putText(img, fmt::format("{} s", s), px(s, 0.01) + cv::Point(-10, 20),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  for (int k = 0; k < 2; ++k) {
    std::vector<cv::Point> pts;
    for (std::size_t i = 0; i < t[k].size(); ++i) pts.push_back(px(t[k][i], e[k][i]));
    cv::polylines(img, pts, false, series[k].colour, 1, cv::LINE_AA);
    cv::putText(img, series[k].label, cv::Point(left + 20 + 260 * k, 44), cv::FONT_HERSHEY_SIMPLEX,
                0.55, series[k].colour, 1, cv::LINE_AA);
  }
  cv::putText(img, "the platform's position, estimate - truth", cv::Point(left, 20),
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::imwrite(dir + "/pose_error.png", img);
}

}  // namespace

int main(int argc, char** argv) {
  std::string part = MMPRINT_SOURCE_DIR "/examples/parts/rail600.gcode";
  std::string pictures, config_file = MMPRINT_SOURCE_DIR "/examples/robots/rail.yaml";
  double slip = 0.03;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--slip" && i + 1 < argc)
      slip = std::stod(argv[++i]);
    else if (a == "--config" && i + 1 < argc)
      config_file = argv[++i];
    else if (a == "--pictures" && i + 1 < argc)
      pictures = argv[++i];
    else
      part = a;
  }
  cv::setNumThreads(0);  // one core, as mmprint-vision runs
  try {
    Config config = load_config(config_file);
    config.sim.platform.slip = slip;
    struct Run {
      const char* name;
      bool vision;
      runtime::PrintReport r;
      double travel = 0, path_rms = 0, path_p95 = 0, path_max = 0;  // [m]
    } runs[2] = {{"cameras + wheels (mmprint)", true, {}}, {"wheels alone", false, {}}};
    const auto path = extruding_path(part, config);
    const std::string logs = pictures.empty()
                                 ? (std::filesystem::temp_directory_path() /
                                    ("mmprint_vision_figures_" + std::to_string(::getpid())))
                                       .string()
                                 : pictures;
    std::filesystem::create_directories(logs);
    Rms thesis_raw, thesis_kf, ours_single;
    double nees = 0;
    std::uint64_t thesis_missing = 0;
    cv::Mat first_frame;
    const sim::CameraRenderer whole(config);
    // The thesis' filters: random walks of a platform at the part's speeds (30 mm/s: 2 mm a
    // 15-Hz frame; 0.02 rad/s of heading), measured with the single-frame scatter of eq. 19–26
    // (a few mm, 5 mrad) — tuned for it, not against it.
    const double dt = 1.0 / config.sim.camera.fps;
    vision::ThesisFilters kf(
        Eigen::Vector3d(std::pow(0.03 * dt, 2), std::pow(0.03 * dt, 2), std::pow(0.02 * dt, 2)),
        Eigen::Vector3d(4e-6, 4e-6, 2.5e-5));
    for (Run& run : runs) {
      gcode::Reader reader(open_source(part), part, config);
      runtime::PrintOptions pr;
      pr.log = logs + fmt::format("/{}_log.csv", run.vision ? "vision" : "odometry");
      pr.truth_log = logs + fmt::format("/{}_truth.csv", run.vision ? "vision" : "odometry");
      if (run.vision) {
        pr.cameras = [&](const runtime::Machine& m) -> std::unique_ptr<PoseSource> {
          // As print --sim --fast: the images only where the search reads.
          auto source = sim::make_sim_cameras(
              config, [&m] { return Eigen::Vector3d(m.truth()->q.head<3>()); }, true);
          const vision::StereoLocaliser* loc = &source->localiser();
          source->observe([&, loc](const vision::FramePair& f, const vision::PairReport& rep,
                                   const std::optional<vision::PoseFix>& fix) {
            if (first_frame.empty() && f.exposure > 30 && f.truth)  // printing: a whole frame
              whole.render(0, *f.truth, 1, first_frame);
            if (!f.truth) return;
            if (fix) {
              ours_single.add(fix->pose, *f.truth);
              Eigen::Vector3d e = fix->pose - *f.truth;
              nees += e.dot(fix->covariance.inverse() * e);
            }
            vision::Sighting a, b;
            std::optional<Eigen::Vector3d> p;
            if (central_pair(rep, *loc, a, b)) p = vision::thesis_pose(*loc, a, b);
            if (!p) {
              ++thesis_missing;
              return;
            }
            thesis_raw.add(*p, *f.truth);
            thesis_kf.add(kf.update(*p), *f.truth);
          });
          return source;
        };
      }
      runtime::GcodePlan plan(reader, config);
      run.r = runtime::simulate(plan, config, pr);
      // The true nozzle against the G-code's path while extruding (mmcheck truth's measure),
      // and how far the platform really drove.
      const auto truth = read_columns(pr.truth_log, {"t", "x_q", "y_q", "x", "y", "z", "e"});
      std::vector<double> d;
      PathFollower follower(path);
      for (std::size_t i = 1; i < truth[0].size(); ++i) {
        run.travel += std::hypot(truth[1][i] - truth[1][i - 1], truth[2][i] - truth[2][i - 1]);
        if (truth[6][i] > truth[6][i - 1] + 1e-6)
          d.push_back(follower.distance({truth[3][i], truth[4][i], truth[5][i]}));
      }
      double s2 = 0;
      for (const double x : d) s2 += x * x;
      run.path_rms = d.empty() ? 0 : std::sqrt(s2 / static_cast<double>(d.size()));
      std::sort(d.begin(), d.end());
      run.path_p95 =
          d.empty() ? 0 : d[static_cast<std::size_t>(0.95 * static_cast<double>(d.size() - 1))];
      run.path_max = d.empty() ? 0 : d.back();
    }
    fmt::print("{} with {}, {:.1f} % wheel slip, seed {}\n", part, config_file, 100 * slip,
               config.sim.seed);
    fmt::print("{:<28} {:>7} {:>9} {:>8} {:>21} {:>20} {:>6}\n", "", "travel", "platform",
               "heading", "nozzle on the path", "nozzle vs the plan", "speed");
    fmt::print("{:<28} {:>7} {:>9} {:>8} {:>21} {:>20}\n", "", "[m]", "rms [mm]", "[mrad]",
               "rms/p95/max [mm]", "rms/max [mm]");
    for (const Run& run : runs)
      fmt::print(
          "{:<28} {:>7.2f} {:>9.3f} {:>8.3f} {:>7.3f}/{:.3f}/{:<7.3f} {:>11.3f}/{:<8.3f} "
          "{:>5.0f}×\n",
          run.name, run.travel, run.r.pose_rms * 1e3, run.r.heading_rms * 1e3, run.path_rms * 1e3,
          run.path_p95 * 1e3, run.path_max * 1e3, run.r.rms * 1e3, run.r.max * 1e3,
          run.r.duration / run.r.wall);
    fmt::print(
        "  (platform: the estimate's position against the truth, every period; nozzle on the "
        "path: the true nozzle's distance to the G-code's extruding moves, as mmcheck truth "
        "measures it; vs the plan: to where the plan wanted it at that instant)\n");
    fmt::print("the same frames, pose against the truth at each exposure:\n");
    fmt::print("  {:<44} {:>8.3f} mm {:>8.3f} mrad ({} frames)\n",
               "mmprint, one frame (before fusion)", ours_single.pos() * 1e3,
               ours_single.heading() * 1e3, ours_single.n);
    fmt::print("  {:<44} {:>8.3f} mm {:>8.3f} mrad\n", "thesis, eq. 19-26 (one pair, unfiltered)",
               thesis_raw.pos() * 1e3, thesis_raw.heading() * 1e3);
    fmt::print("  {:<44} {:>8.3f} mm {:>8.3f} mrad ({} frames without a pair)\n",
               "thesis, eq. 19-26 and three Kalman filters", thesis_kf.pos() * 1e3,
               thesis_kf.heading() * 1e3, thesis_missing);
    fmt::print("  (its covariance: mean normalised error {:.2f}, 3 if honest)\n",
               nees / static_cast<double>(std::max<std::uint64_t>(1, ours_single.n)));
    fmt::print("cameras: {}; fused {}, gated {}\n", runs[0].r.vision, runs[0].r.vision_applied,
               runs[0].r.vision_gated);
    if (!pictures.empty()) {
      if (!first_frame.empty()) cv::imwrite(pictures + "/camera_frame.png", first_frame);
      draw_errors(pictures);
      fmt::print("pictures: {}/camera_frame.png, {}/pose_error.png\n", pictures, pictures);
    }
    const runtime::PrintReport& v = runs[0].r;
    const runtime::PrintReport& o = runs[1].r;
    bench::Figures table;
    table.near("rail600: the platform's travel", runs[0].travel, 2.7, "m");  // README: 2.7 m
    table.near("rail600, cameras: the platform's estimate against the truth, RMS", v.pose_rms * 1e3,
               0.33, "mm");
    table.near("rail600, cameras: the true nozzle on the path, RMS", runs[0].path_rms * 1e3, 0.35,
               "mm");
    table.near("rail600, wheels alone: the platform's estimate, RMS", o.pose_rms * 1e3, 11.5, "mm");
    table.near("rail600, wheels alone: the true nozzle on the path, RMS", runs[1].path_rms * 1e3,
               12.3, "mm");
    table.near("the thesis' scheme on the same frames: position RMS", thesis_kf.pos() * 1e3, 1.67,
               "mm");
    return table.report() ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "vision_figures: {}\n", e.what());
    return 2;
  }
}
