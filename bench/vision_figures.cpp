// The cameras' figures (issue 7): a bundled part whose print drives the platform 2.4 m, with
// 3 % wheel slip, side by side in one run with the same seed — the cameras fused with the
// wheels (mmprint), the wheels alone, and the thesis' scheme (eq. 19–26 on one pair of
// targets, three independent Kalman filters) on the same frames.
//
//   build/bench/vision_figures [PART.gcode] [--slip S] [--pictures DIR]
// (default: examples/parts/rail600.gcode, slip 0.03). Targets: with vision, the platform's
// estimate within 2 mm RMS of the truth and the nozzle within 0.5 mm RMS while extruding
// (true nozzle against the G-code's path, as mmcheck truth measures it); without, several
// times worse. Exit 1 when a target is missed.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/host/print.hpp"
#include "mmprint/sim/robot.hpp"
#include "mmprint/sim/sim_frames.hpp"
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
    const double h = std::remainder(est.z() - truth.z(), 2 * 3.141592653589793);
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
  a = s[0];
  b = s[1];
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string part = MMPRINT_SOURCE_DIR "/examples/parts/rail600.gcode";
  std::string pictures;
  double slip = 0.03;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--slip" && i + 1 < argc)
      slip = std::stod(argv[++i]);
    else if (a == "--pictures" && i + 1 < argc)
      pictures = argv[++i];
    else
      part = a;
  }
  try {
    Config config = default_config();
    config.sim.platform.slip = slip;
    struct Run {
      const char* name;
      bool vision;
      host::PrintReport r;
    } runs[2] = {{"cameras + wheels (mmprint)", true, {}}, {"wheels alone", false, {}}};
    Rms thesis_raw, thesis_kf, ours_single;
    double nees = 0;
    std::uint64_t thesis_missing = 0;
    cv::Mat first_frame;
    // The thesis' filters: random walks of a platform at the part's speeds (30 mm/s: 2 mm a
    // 15-Hz frame; 0.02 rad/s of heading), measured with the single-frame scatter of eq. 19–26
    // (a few mm, 5 mrad) — tuned for it, not against it.
    const double dt = 1.0 / config.sim.camera.fps;
    vision::ThesisFilters kf(
        Eigen::Vector3d(std::pow(0.03 * dt, 2), std::pow(0.03 * dt, 2), std::pow(0.02 * dt, 2)),
        Eigen::Vector3d(4e-6, 4e-6, 2.5e-5));
    for (Run& run : runs) {
      gcode::Reader reader(gcode::open_source(part), part, config);
      host::PrintRun pr;
      pr.fast = true;
      if (!pictures.empty()) {
        pr.log = pictures + fmt::format("/{}_log.csv", run.vision ? "vision" : "odometry");
        pr.truth_log = pictures + fmt::format("/{}_truth.csv", run.vision ? "vision" : "odometry");
      }
      if (run.vision) {
        pr.vision = [&](const sim::Robot* truth) -> std::unique_ptr<PoseSource> {
          auto source = sim::make_sim_cameras(config, *truth);
          const vision::StereoLocaliser* loc = &source->localiser();
          source->observe([&, loc](const vision::FramePair& f, const vision::PairReport& rep,
                                   const std::optional<vision::PoseFix>& fix) {
            if (first_frame.empty()) first_frame = f.left.clone();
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
      run.r = host::print_on_sim(reader, config, pr);
    }
    fmt::print("{} with the default configuration, {:.1f} % wheel slip, seed {}\n", part,
               100 * slip, config.sim.seed);
    fmt::print("{:<30} {:>14} {:>13} {:>14} {:>14} {:>10}\n", "", "platform [mm]", "heading [mrad]",
               "nozzle rms [mm]", "nozzle max [mm]", "speed");
    for (const Run& run : runs)
      fmt::print("{:<30} {:>14.3f} {:>13.3f} {:>15.3f} {:>15.3f} {:>9.0f}×\n", run.name,
                 run.r.pose_rms * 1e3, run.r.heading_rms * 1e3, run.r.rms * 1e3, run.r.max * 1e3,
                 run.r.duration / run.r.wall);
    fmt::print("  (platform: the estimate's position against the truth, RMS over every period)\n");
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
    if (!pictures.empty() && !first_frame.empty())
      cv::imwrite(pictures + "/camera_frame.png", first_frame);
    const host::PrintReport& v = runs[0].r;
    const host::PrintReport& o = runs[1].r;
    const bool ok =
        v.pose_rms <= 2e-3 && v.rms <= 0.5e-3 && o.pose_rms >= 3 * v.pose_rms && o.rms >= 3 * v.rms;
    fmt::print(
        "targets (platform ≤ 2 mm, nozzle ≤ 0.5 mm RMS with vision; without, ≥ 3× worse): {}\n",
        ok ? "met" : "NOT met");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "vision_figures: {}\n", e.what());
    return 2;
  }
}
