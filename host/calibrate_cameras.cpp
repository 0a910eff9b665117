// mmprint calibrate-cameras: the stereo pair's calibration from chessboard views, into a
// configuration file. Part of mmprint-vision only (OpenCV's calib3d, imgcodecs, videoio).
#include <numbers>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "mmprint/camera/video_frames.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/atomic_file.hpp"
#include "mmprint/host/commands.hpp"
#include "mmprint/core/progress.hpp"
#include "src/console.hpp"
#include "mmprint/vision/calibration.hpp"
#include "mmprint/vision/stereo_rig.hpp"

namespace mmprint::host {

namespace {

namespace fs = std::filesystem;
using Corners = std::vector<cv::Point2f>;

struct View {
  std::string name;  // "left.png + right.png", or "live view 3"
  Corners left, right;
  cv::Mat left_image, right_image;  // kept for --pictures only
};

// The keys the calibration sets.
const std::vector<std::string> kKeys = {
    "vision.cameras.left.intrinsics",  "vision.cameras.left.distortion",
    "vision.cameras.left.resolution",  "vision.cameras.right.intrinsics",
    "vision.cameras.right.distortion", "vision.cameras.right.resolution",
    "vision.cameras.right.position",   "vision.cameras.right.direction",
    "vision.cameras.right.roll",       "vision.pixel_noise"};

double max_shift(const Corners& a, const Corners& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, static_cast<double>(std::hypot(a[i].x - b[i].x, a[i].y - b[i].y)));
  return m;
}
double mean_shift(const Corners& a, const Corners& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += std::hypot(a[i].x - b[i].x, a[i].y - b[i].y);
  return s / static_cast<double>(a.size());
}

// The views from image files: every pair with the board in both.
std::vector<View> views_from_files(const CalibrateCamerasOptions& o, const vision::Chessboard& b,
                                   cv::Size& size, bool keep_images) {
  std::vector<View> views;
  Progress progress("calibrate", o.left.size(), !o.quiet && stderr_is_terminal());
  for (std::size_t i = 0; i < o.left.size(); ++i) {
    const std::string* names[2] = {&o.left[i], &o.right[i]};
    cv::Mat img[2];
    for (int k = 0; k < 2; ++k) {
      img[k] = cv::imread(*names[k], cv::IMREAD_GRAYSCALE);
      if (img[k].empty())
        throw InputError({*names[k], 0, 0},
                         fs::exists(*names[k]) ? "not an image that OpenCV can read"
                                               : "no such file");
      if (size.empty()) size = img[k].size();
      if (img[k].size() != size)
        throw InputError({*names[k], 0, 0},
                         fmt::format("{} x {} pixels, where {} has {} x {}: one resolution for "
                                     "both cameras and every view",
                                     img[k].cols, img[k].rows, o.left.front(), size.width,
                                     size.height));
    }
    const auto l = vision::find_chessboard(img[0], b), r = vision::find_chessboard(img[1], b);
    progress.update_now(i + 1, fmt::format("view {} of {}", i + 1, o.left.size()));
    if (!l || !r) {
      progress.clear();
      fmt::print(stderr, "{}: the board ({} x {} inner corners) is not seen whole{}; view skipped\n",
                 *names[!l ? 0 : 1], b.cols, b.rows, !l && !r ? " (nor in " + *names[1] + ")" : "");
      continue;
    }
    View v{fmt::format("{} + {}", fs::path(*names[0]).filename().string(),
                       fs::path(*names[1]).filename().string()),
           *l, *r, {}, {}};
    if (keep_images) {
      v.left_image = img[0];
      v.right_image = img[1];
    }
    views.push_back(std::move(v));
  }
  return views;
}

// The views from the cameras: the board seen whole by both, still (two pairs in a row agree to
// a pixel), in a pose unlike the ones taken (its corners 5 % of the image's diagonal away).
std::vector<View> views_live(const CalibrateCamerasOptions& o, const Config& config,
                             const vision::Chessboard& b, cv::Size& size, bool keep_images) {
  camera::VideoFrames frames(config.vision);  // throws DeviceError naming the key
  size = cv::Size(static_cast<int>(config.vision.left.resolution[0]),
                  static_cast<int>(config.vision.left.resolution[1]));
  const double diagonal = std::hypot(size.width, size.height);
  fmt::print(stderr,
             "calibrate-cameras: hold the board ({} x {} inner corners) still in front of both "
             "cameras; a view is taken when both see it whole and still; then move it (near, "
             "far, tilted, towards the corners). {} views; Ctrl-C stops.\n",
             b.cols, b.rows, o.views);
  std::vector<View> views;
  std::optional<View> last;
  Progress progress("calibrate", static_cast<std::uint64_t>(o.views),
                    !o.quiet && stderr_is_terminal());
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto since = start;
  std::string state = "waiting for the board";
  while (static_cast<int>(views.size()) < o.views) {
    if (interrupted()) return views;
    if (clock::now() - since > std::chrono::duration<double>(o.timeout))
      throw DeviceError("vision.cameras",
                        fmt::format("no new view for {:.0f} s ({} of {} taken): {}", o.timeout,
                                    views.size(), o.views, state));
    vision::FramePair pair;
    const double now = std::chrono::duration<double>(clock::now() - start).count();
    if (!frames.next(now, pair)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    const auto l = vision::find_chessboard(pair.left, b), r = vision::find_chessboard(pair.right, b);
    if (!l || !r) {
      state = !l && !r ? "neither camera sees the whole board"
                       : fmt::format("the {} camera does not see the whole board", !l ? "left" : "right");
      last.reset();
    } else {
      View v{fmt::format("live view {}", views.size() + 1), *l, *r, {}, {}};
      const bool still =
          last && max_shift(last->left, v.left) < 1.0 && max_shift(last->right, v.right) < 1.0;
      const bool fresh = std::all_of(views.begin(), views.end(), [&](const View& w) {
        return mean_shift(w.left, v.left) > 0.05 * diagonal;
      });
      if (!still) {
        state = "the board moves: hold it still";
      } else if (!fresh) {
        state = "a pose already taken: move the board";
      } else {
        if (keep_images) {
          v.left_image = pair.left;
          v.right_image = pair.right;
        }
        views.push_back(v);
        since = clock::now();
        state = "taken: move the board to a new pose";
      }
      last = std::move(v);
    }
    progress.update_now(views.size(),
                         fmt::format("{} of {} views; {}", views.size(), o.views, state));
  }
  return views;
}

void write_pictures(const std::string& dir, const std::vector<View>& views,
                    const vision::Chessboard& b) {
  fs::create_directories(dir);
  for (std::size_t i = 0; i < views.size(); ++i) {
    cv::Mat side[2];
    const cv::Mat* img[2] = {&views[i].left_image, &views[i].right_image};
    const Corners* c[2] = {&views[i].left, &views[i].right};
    for (int k = 0; k < 2; ++k) {
      cv::cvtColor(*img[k], side[k], cv::COLOR_GRAY2BGR);
      cv::drawChessboardCorners(side[k], cv::Size(b.cols, b.rows), *c[k], true);
    }
    cv::Mat both;
    cv::hconcat(side[0], side[1], both);
    const std::string name = (fs::path(dir) / fmt::format("view_{:02d}.png", i + 1)).string();
    if (!cv::imwrite(name, both)) throw Error(fmt::format("{}: cannot write the picture", name));
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int run_calibrate_cameras(const CalibrateCamerasOptions& o) {
  std::optional<Config> loaded = command_config(o.config);
  if (!loaded) return kExitUsage;
  Config config = *loaded;
  if (o.live != o.left.empty() || o.left.empty() != o.right.empty()) {
    fmt::print(stderr,
               "calibrate-cameras: give the views as images (--left IMG... --right IMG...) or "
               "take them from the cameras (--live), one of the two\n");
    return kExitUsage;
  }
  if (o.left.size() != o.right.size()) {
    fmt::print(stderr,
               "calibrate-cameras: {} images for the left camera and {} for the right: the views "
               "are pairs, taken at once, given in the same order\n",
               o.left.size(), o.right.size());
    return kExitUsage;
  }
  const vision::Chessboard board{o.cols, o.rows, o.square};
  cv::Size size;
  std::vector<View> views;
  try {
    views = o.live ? views_live(o, config, board, size, !o.pictures.empty())
                   : views_from_files(o, board, size, !o.pictures.empty());
  } catch (const InputError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitInput;
  } catch (const Error& e) {  // a camera
    fmt::print(stderr, "{}\n", e.what());
    return kExitDevice;
  }
  if (interrupted()) {
    fmt::print(stderr, "calibrate-cameras: interrupted after {} views; nothing written\n",
                views.size());
    return kExitInterrupted;
  }
  if (!o.live && size != cv::Size(static_cast<int>(config.vision.left.resolution[0]),
                                  static_cast<int>(config.vision.left.resolution[1])))
    fmt::print(stderr, "calibrate-cameras: the images are {} x {}: the configuration's "
               "resolution becomes that\n", size.width, size.height);

  std::vector<Corners> left, right;
  for (const View& v : views) {
    left.push_back(v.left);
    right.push_back(v.right);
  }
  vision::StereoCalibration cal;
  try {
    cal = vision::calibrate_stereo(left, right, board, size);
  } catch (const Error& e) {
    fmt::print(stderr, "calibrate-cameras: {}\n", e.what());
    return kExitInput;
  }
  vision::apply_calibration(cal, config.vision);

  // The report: what was found, and how well each view fits it.
  fmt::print("calibrate-cameras: {} views of a {} x {} board of {:g} mm squares, {} x {} px\n",
             cal.views, board.cols, board.rows, board.square * 1e3, size.width, size.height);
  const vision::CameraCalibration* cams[2] = {&cal.left, &cal.right};
  for (int k = 0; k < 2; ++k) {
    const auto& c = *cams[k];
    fmt::print(
        "  {:<6} fx {:.2f} fy {:.2f} cx {:.2f} cy {:.2f} px; k1 {:.4f} k2 {:.4f} p1 {:.5f} p2 "
        "{:.5f} k3 {:.4f}; reprojection {:.3f} px RMS\n",
        k == 0 ? "left" : "right", c.intrinsics[0], c.intrinsics[1], c.intrinsics[2],
        c.intrinsics[3], c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3],
        c.distortion[4], c.rms);
  }
  const Eigen::Vector3d centre_l(config.vision.left.position[0], config.vision.left.position[1],
                                 config.vision.left.position[2]);
  const Eigen::Vector3d centre_r(config.vision.right.position[0], config.vision.right.position[1],
                                 config.vision.right.position[2]);
  const double turn = std::acos(std::clamp((cal.r.trace() - 1) / 2, -1.0, 1.0));
  fmt::print(
      "  pair   baseline {:.2f} mm, the right camera turned {:.3f} deg from the left; "
      "reprojection {:.3f} px RMS\n"
      "  right camera on the platform: position [{:.4f}, {:.4f}, {:.4f}] m, direction [{:.4f}, "
      "{:.4f}] rad, roll {:.4f} rad (from the left camera's, as configured)\n",
      (centre_r - centre_l).norm() * 1e3, turn * 180 / std::numbers::pi, cal.rms, centre_r.x(), centre_r.y(),
      centre_r.z(), config.vision.right.direction[0], config.vision.right.direction[1],
      config.vision.right.roll);
  // Views that fit worse than the rest: a board that moved, a pair not taken at once.
  std::vector<double> all;
  for (int k = 0; k < 2; ++k) all.insert(all.end(), cams[k]->view_rms.begin(), cams[k]->view_rms.end());
  std::sort(all.begin(), all.end());
  const double median = all.empty() ? 0 : all[all.size() / 2];
  for (std::size_t i = 0; i < views.size(); ++i)
    for (int k = 0; k < 2; ++k)
      if (i < cams[k]->view_rms.size() && cams[k]->view_rms[i] > std::max(3 * median, 0.5))
        fmt::print(stderr,
                   "calibrate-cameras: warning: {} fits the {} camera to {:.2f} px RMS against "
                   "{:.2f} for most views: retake it (the board moved or bent?)\n",
                   views[i].name, k == 0 ? "left" : "right", cams[k]->view_rms[i], median);
  if (cal.rms > 1.0)
    fmt::print(stderr,
               "calibrate-cameras: warning: {:.2f} px RMS for the pair: check --board and "
               "--square, and that each pair of images was taken at one moment\n",
               cal.rms);

  try {
    if (!o.pictures.empty()) write_pictures(o.pictures, views, board);
    const std::string base = o.config.empty() ? std::string() : read_text(o.config);
    std::time_t now = std::time(nullptr);
    char when[32];
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M", std::localtime(&now));
    const std::string text = fmt::format(
        "# vision.cameras: calibrated by mmprint calibrate-cameras {} from {} views ({:.3f} px "
        "RMS){}\n{}",
        when, cal.views, cal.rms,
        o.config.empty() ? std::string() : fmt::format("; the other keys from {}", o.config),
        set_config_keys(base, o.config.empty() ? o.output : o.config, config, kKeys));
    std::vector<std::string> images = o.left;  // never replaced (the configuration may be)
    images.insert(images.end(), o.right.begin(), o.right.end());
    AtomicFile out(o.output, images);
    out.write(text);
    out.commit();
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitUsage;
  }
  fmt::print("calibrate-cameras: written to {}{}\n", o.output,
             o.pictures.empty() ? std::string() : fmt::format(" (the views drawn in {})", o.pictures));
  return kExitOk;
}

}  // namespace mmprint::host
