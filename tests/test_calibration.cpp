// The stereo pair's calibration from a chessboard: views rendered with known cameras
// (sim::ChessboardViews) give the cameras back — intrinsics, distortion, the right camera's
// place — through the library and through `mmprint calibrate-cameras`, from image files and
// live from recordings; the configuration file keeps its other keys.
#include <numbers>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>

#include "mmprint/core/error.hpp"
#include "mmprint/sim_camera/camera_renderer.hpp"
#include "mmprint/sim_camera/chessboard_views.hpp"
#include "mmprint/sim_camera/sim_frames.hpp"
#include "mmprint/vision/stereo_pose.hpp"
#include "mmprint/vision/calibration.hpp"
#include "mmprint/vision/stereo_rig.hpp"
#include "testing.hpp"

using namespace mmprint;
namespace fs = std::filesystem;

namespace {

// The images and files of a run, removed at its end.
class TempFiles : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / ("mmprint_calib_" + std::to_string(::getpid())), ec);
  }
};
const auto* const kTempFiles = ::testing::AddGlobalTestEnvironment(new TempFiles);

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("mmprint_calib_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A rig whose right camera is not the ideal one: turned and rolled a little, as a real
// pair mounted by hand is.
Config real_rig() {
  Config c = default_config();
  c.vision.right.direction[0] += 0.012;
  c.vision.right.direction[1] += 0.006;
  c.vision.right.roll = 0.015;
  c.vision.right.position[0] += 0.002;
  c.vision.right.intrinsics[0] = 560.0;
  c.vision.right.intrinsics[1] = 561.5;
  c.vision.right.intrinsics[2] = 322.0;
  c.vision.right.intrinsics[3] = 236.0;
  c.vision.right.distortion[0] = -0.10;
  return c;
}

struct Rendered {
  std::vector<std::vector<cv::Point2f>> left, right;
};

Rendered find_all(const Config& c, const vision::Chessboard& board, int n, std::uint64_t seed,
                  double* worst = nullptr, double* rms = nullptr) {
  const sim::ChessboardViews views(c, board);
  const auto poses = views.poses(n, seed);
  EXPECT_EQ(static_cast<int>(poses.size()), n);
  Rendered out;
  double sum = 0, max = 0;
  int count = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    for (int k = 0; k < 2; ++k) {
      cv::Mat img;
      views.render(k, poses[i], i, img);
      const auto found = vision::find_chessboard(img, board);
      if (!found) {
        ADD_FAILURE() << "view " << i << " camera " << k << ": no board found";
        return out;
      }
      const auto truth = views.corners(k, poses[i]);
      for (std::size_t j = 0; j < truth.size(); ++j) {
        const double e = std::hypot((*found)[j].x - truth[j].x, (*found)[j].y - truth[j].y);
        sum += e * e;
        max = std::max(max, e);
        ++count;
      }
      (k == 0 ? out.left : out.right).push_back(*found);
    }
  }
  if (worst) *worst = max;
  if (rms) *rms = std::sqrt(sum / std::max(1, count));
  return out;
}

using Result = mmprint::testing::CommandResult;

Result sh(const std::string& args) {
  return mmprint::testing::run_command(std::string(MMPRINT_BINARY) + " " + args);
}

void expect_recovered(const VisionConfig& got, const VisionConfig& want, double px_tol) {
  const CameraConfig* g[2] = {&got.left, &got.right};
  const CameraConfig* w[2] = {&want.left, &want.right};
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k == 0 ? "left" : "right");
    EXPECT_NEAR(g[k]->intrinsics[0], w[k]->intrinsics[0], 0.003 * w[k]->intrinsics[0]);
    EXPECT_NEAR(g[k]->intrinsics[1], w[k]->intrinsics[1], 0.003 * w[k]->intrinsics[1]);
    EXPECT_NEAR(g[k]->intrinsics[2], w[k]->intrinsics[2], px_tol);
    EXPECT_NEAR(g[k]->intrinsics[3], w[k]->intrinsics[3], px_tol);
    EXPECT_EQ(g[k]->resolution[0], w[k]->resolution[0]);
  }
  // The right camera's offset along the view (the cameras' depth) is the least well observed:
  // a millimetre or two from a dozen views.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got.right.position[i], want.right.position[i], 3e-3);
  EXPECT_NEAR(got.right.direction[0], want.right.direction[0], 2e-3);
  EXPECT_NEAR(got.right.direction[1], want.right.direction[1], 2e-3);
  EXPECT_NEAR(got.right.roll, want.right.roll, 2e-3);
}

// What a calibration is for: the platform's pose from the room's targets, seen by the true
// cameras and computed with the calibrated ones. Returns the worst position error [m] and
// heading error [rad] over a few poses (infinite when one gives no pose).
std::pair<double, double> localise(const Config& truth, const VisionConfig& calibrated) {
  const sim::CameraRenderer renderer(truth);
  const vision::StereoLocaliser loc(calibrated);
  double worst = 0, worst_heading = 0;
  for (const Eigen::Vector3d& pose :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.05, -0.02, 0.1), Eigen::Vector3d(0.12, 0.03, -0.12)}) {
    cv::Mat l, r;
    renderer.render(0, pose, 1, l);
    renderer.render(1, pose, 1, r);
    const auto fix = loc.locate(l, r, pose);
    if (!fix) return {INFINITY, INFINITY};
    worst = std::max(worst, (fix->pose.head<2>() - pose.head<2>()).norm());
    worst_heading = std::max(worst_heading, std::abs(fix->pose.z() - pose.z()));
  }
  return {worst, worst_heading};
}

void expect_localises(const Config& truth, const VisionConfig& calibrated, double tol_m,
                      double tol_rad) {
  const auto [with, with_heading] = localise(truth, calibrated);
  const auto [without, without_heading] = localise(truth, default_config().vision);
  const auto [exact, exact_heading] = localise(truth, truth.vision);
  std::printf("the pose from the calibrated cameras within %.3f mm, %.3f mrad (the true "
              "ones: %.3f mm, %.3f mrad; the uncalibrated defaults: %.3f mm, %.3f mrad)\n",
              with * 1e3, with_heading * 1e3, exact * 1e3, exact_heading * 1e3, without * 1e3,
              without_heading * 1e3);
  EXPECT_LT(with, tol_m);
  EXPECT_LT(with_heading, tol_rad);
  EXPECT_GT(without, 5 * with);  // the calibration is what made it right
}

}  // namespace

TEST(Calibration, CameraAxesAndTheirAnglesRoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  for (int i = 0; i < 200; ++i) {
    const double yaw = 2 * u(rng), pitch = u(rng), roll = 2 * u(rng);
    const Eigen::Matrix3d a = vision::camera_axes(yaw, pitch, roll);
    EXPECT_LT((a.transpose() * a - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(a.determinant(), 1.0, 1e-12);
    const Eigen::Vector3d back = vision::axes_angles(a);
    EXPECT_LT((vision::camera_axes(back(0), back(1), back(2)) - a).norm(), 1e-9);
    EXPECT_NEAR(std::remainder(back(0) - yaw, 2 * std::numbers::pi), 0, 1e-9);
    EXPECT_NEAR(back(1), pitch, 1e-9);
    EXPECT_NEAR(std::remainder(back(2) - roll, 2 * std::numbers::pi), 0, 1e-9);
  }
  // Roll turns the image about the optical axis: the axis stays, x turns towards y.
  const Eigen::Matrix3d level = vision::camera_axes(0.3, 0.2), turned = vision::camera_axes(0.3, 0.2, 0.1);
  EXPECT_LT((level.col(2) - turned.col(2)).norm(), 1e-15);
  EXPECT_NEAR(turned.col(0).dot(level.col(1)), std::sin(0.1), 1e-15);
  EXPECT_LT((vision::camera_axes(0.3, 0.2, 0) - level).norm(), 1e-15);
}

TEST(Calibration, FindsTheBoardsCornersToAFewHundredthsOfAPixel) {
  const Config c = real_rig();
  const vision::Chessboard board;
  double worst = 0, rms = 0;
  find_all(c, board, 8, 11, &worst, &rms);
  RecordProperty("corner_rms_px", std::to_string(rms));
  std::printf("corners: %.4f px RMS, %.4f px at worst\n", rms, worst);
  EXPECT_LT(rms, 0.025);   // measured 0.0199 px
  EXPECT_LT(worst, 0.08);  // measured 0.0641 px
  // A picture without the board: nothing.
  cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(128));
  EXPECT_FALSE(vision::find_chessboard(blank, board));
}

TEST(Calibration, RecoversTheCamerasAndTheRightCamerasPlace) {
  const Config truth = real_rig();
  const vision::Chessboard board;
  const Rendered r = find_all(truth, board, 15, 5);
  const vision::StereoCalibration cal = vision::calibrate_stereo(r.left, r.right, board, {640, 480});
  EXPECT_EQ(cal.views, 15);
  EXPECT_LT(cal.left.rms, 0.028);   // measured 0.0222 px
  EXPECT_LT(cal.right.rms, 0.024);  // measured 0.0188 px
  EXPECT_LT(cal.rms, 0.027);        // measured 0.0212 px
  EXPECT_EQ(cal.left.view_rms.size(), 15u);
  // The calibration into a configuration whose right camera is wrong: it comes out right.
  Config c = default_config();
  c.vision.right.position[0] = 0.3;
  c.vision.right.direction[0] = 0;
  vision::apply_calibration(cal, c.vision);
  expect_recovered(c.vision, truth.vision, 1.5);
  // Measured 0.421 mm, 0.493 mrad (gcc's build), 0.356 mm, 0.407 mrad (clang's).
  expect_localises(truth, c.vision, 0.53e-3, 0.62e-3);
  EXPECT_NO_THROW(validate(c));
  // Too few views.
  try {
    vision::calibrate_stereo({r.left[0], r.left[1]}, {r.right[0], r.right[1]}, board, {640, 480});
    FAIL() << "calibrated from two views";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
}

TEST(Calibration, SetsKeysInAConfigurationFileKeepingTheOthers) {
  Config c = default_config();
  c.vision.left.intrinsics[0] = 600.25;
  c.vision.right.roll = -0.0125;
  const std::string text =
      "# the robot\npart:\n  origin: [0.0, -0.275, 0.0]   # the bed\nvision:\n  latency: 0.05\n";
  const std::string out = set_config_keys(
      text, "robot.yaml", c, {"vision.cameras.left.intrinsics", "vision.cameras.right.roll"});
  const Config back = parse_config(out, "out.yaml");
  EXPECT_DOUBLE_EQ(back.vision.left.intrinsics[0], 600.25);
  EXPECT_DOUBLE_EQ(back.vision.right.roll, -0.0125);
  EXPECT_DOUBLE_EQ(back.part.origin[1], -0.275);  // kept
  EXPECT_DOUBLE_EQ(back.vision.latency, 0.05);    // kept
  EXPECT_DOUBLE_EQ(back.vision.left.intrinsics[1], default_config().vision.left.intrinsics[1]);
  // Into an empty file; a key that is not one; a file that is not a configuration.
  EXPECT_DOUBLE_EQ(parse_config(set_config_keys("", "new.yaml", c, {"vision.cameras.left.intrinsics"}),
                                "x")
                       .vision.left.intrinsics[0],
                   600.25);
  EXPECT_THROW(set_config_keys(text, "robot.yaml", c, {"vision.cameras.left.focus"}), ConfigError);
  EXPECT_THROW(set_config_keys("vision: [1, 2", "bad.yaml", c, {"vision.latency"}), ConfigError);
  EXPECT_THROW(set_config_keys("vision:\n  latency: fast\n", "bad.yaml", c, {"vision.latency"}),
               ConfigError);
}

TEST(Calibration, TheCommandCalibratesFromImagesIntoTheConfigurationFile) {
  const Config truth = real_rig();
  const vision::Chessboard board;
  const sim::ChessboardViews views(truth, board);
  const fs::path dir = temp_dir("files");
  std::string left, right;
  const auto poses = views.poses(14, 21);
  for (std::size_t i = 0; i < poses.size(); ++i)
    for (int k = 0; k < 2; ++k) {
      cv::Mat img;
      views.render(k, poses[i], i, img);
      const fs::path f = dir / fmt::format("{}_{:02d}.png", k == 0 ? "left" : "right", i);
      ASSERT_TRUE(cv::imwrite(f.string(), img));
      std::string& list = k == 0 ? left : right;
      list += ' ';
      list += f.string();
    }
  // One pair where the right camera does not see the board: skipped, said so.
  cv::imwrite((dir / "left_99.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));
  cv::imwrite((dir / "right_99.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));
  left += " " + (dir / "left_99.png").string();
  right += " " + (dir / "right_99.png").string();
  const fs::path cfg = dir / "robot.yaml";
  std::ofstream(cfg) << "# my robot\npart:\n  origin: [0.0, -0.275, 0.0]\n";
  const fs::path pictures = dir / "pictures";
  const Result r = sh("calibrate-cameras -q --left" + left + " --right" + right +
                      " --board 9x6 --square 0.025 --config " + cfg.string() + " -o " +
                      cfg.string() + " --pictures " + pictures.string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("14 views of a 9 x 6 board of 25 mm squares"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("left_99.png: the board (9 x 6 inner corners) is not seen whole"),
            std::string::npos)
      << r.err;
  const Config got = load_config(cfg);
  expect_recovered(got.vision, truth.vision, 1.5);
  // Measured 0.222 mm, 0.306 mrad (gcc's build), 0.287 mm, 0.429 mrad (clang's, the sanitizers').
  expect_localises(truth, got.vision, 0.36e-3, 0.54e-3);
  EXPECT_DOUBLE_EQ(got.part.origin[1], -0.275);  // the file's own key, kept
  EXPECT_TRUE(fs::exists(pictures / "view_14.png"));
  EXPECT_EQ(cv::imread((pictures / "view_01.png").string()).cols, 1280);

  // What goes wrong, said.
  Result bad = sh("calibrate-cameras --left" + left + " --right " + (dir / "right_00.png").string() +
                  " -o " + (dir / "x.yaml").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("15 images for the left camera and 1 for the right"), std::string::npos)
      << bad.err;
  bad = sh("calibrate-cameras --left " + (dir / "nothing.png").string() + " --right " +
           (dir / "right_00.png").string() + " -o " + (dir / "x.yaml").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("nothing.png: error: no such file"), std::string::npos) << bad.err;
  bad = sh("calibrate-cameras --left " + (dir / "left_99.png").string() + " --right " +
           (dir / "right_99.png").string() + " -o " + (dir / "x.yaml").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("0 views with the board seen by both cameras"), std::string::npos)
      << bad.err;
  bad = sh("calibrate-cameras --board 9x9 --live -o " + (dir / "x.yaml").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("9x9"), std::string::npos) << bad.err;
  bad = sh("calibrate-cameras -o " + (dir / "x.yaml").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("--live"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "x.yaml"));  // nothing half-written
}

TEST(Calibration, TheCommandTakesItsViewsLiveFromTheCameras) {
  // Recordings of a board held still in each pose for two seconds, as cameras see it (and
  // read as they would be: at their frame rate): --live takes a view when the board is whole
  // and still in both and in a new pose. Two seconds leave a slow build (the sanitizers'
  // finds a board in a few tenths of a second) the two pairs a pose needs.
  const Config truth = real_rig();
  const vision::Chessboard board;
  const sim::ChessboardViews views(truth, board);
  const fs::path dir = temp_dir("live");
  const auto poses = views.poses(10, 8);
  // The first `count` poses for both cameras, and a configuration naming the two files.
  const auto record = [&](const std::string& stem, std::size_t count, fs::path& cfg,
                          std::string& left) {
    std::string names[2];
    for (int k = 0; k < 2; ++k) {
      names[k] = (dir / (stem + (k == 0 ? "_left.avi" : "_right.avi"))).string();
      cv::VideoWriter w(names[k], cv::CAP_OPENCV_MJPEG,
                        cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 15.0, cv::Size(640, 480),
                        true);
      ASSERT_TRUE(w.isOpened()) << names[k];
      for (std::size_t i = 0; i < count; ++i) {
        cv::Mat img, bgr;
        views.render(k, poses[i], i, img);
        cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
        for (int f = 0; f < 30; ++f) w.write(bgr);
      }
    }
    cfg = dir / (stem + ".yaml");
    std::ofstream(cfg) << "vision:\n  cameras:\n    left: {source: \"" << names[0]
                       << "\"}\n    right: {source: \"" << names[1] << "\"}\n";
    left = names[0];
  };
  fs::path cfg, one_pose_cfg;
  std::string left_source, unused;
  ASSERT_NO_FATAL_FAILURE(record("poses", poses.size(), cfg, left_source));
  const fs::path out = dir / "calibrated.yaml";
  Result r = sh("calibrate-cameras -q --live --views 7 --timeout 5 --config " + cfg.string() + " -o " +
                out.string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("7 views"), std::string::npos) << r.out;
  const Config got = load_config(out);
  // Through JPEG, seven views: a little looser than from the PNGs.
  expect_recovered(got.vision, truth.vision, 3.0);
  // Measured 0.196 … 0.453 mm, 0.250 … 0.384 mrad (live: the views the capture happens to take,
  // across runs and builds).
  expect_localises(truth, got.vision, 0.57e-3, 0.48e-3);
  EXPECT_EQ(got.vision.left.source, left_source);  // the file's own keys, kept
  // More views than the recording has (one pose): the command gives up, naming the cameras.
  ASSERT_NO_FATAL_FAILURE(record("one_pose", 1, one_pose_cfg, unused));
  r = sh("calibrate-cameras -q --live --views 40 --timeout 2 --config " + one_pose_cfg.string() +
         " -o " + (dir / "never.yaml").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("vision.cameras: error: no new view for 2 s"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "never.yaml"));
}

TEST(Calibration, FindsTheSimulatorsTrueCamerasWhereTheyAreNotTheConfiguredOnes) {
  // sim.camera's field of view and baseline make the simulated cameras other than the
  // configured calibration — what a wrong calibration is to the host, found by calibrating.
  Config c = default_config();
  c.sim.camera.fov = 1.10;        // 63° where the configuration says 60°
  c.sim.camera.baseline = 0.125;  // 12.5 cm where it says 12
  const VisionConfig truth = sim::true_cameras(c);
  EXPECT_NEAR(truth.left.intrinsics[0], 320.0 / std::tan(0.55), 1e-9);
  EXPECT_NEAR(truth.right.position[0] - truth.left.position[0], 0.125, 1e-12);
  EXPECT_NEAR(truth.left.position[0] + truth.right.position[0], 0.0, 1e-12);  // same midpoint
  const vision::Chessboard board;
  const Rendered r = find_all(c, board, 15, 9);
  const vision::StereoCalibration cal = vision::calibrate_stereo(r.left, r.right, board, {640, 480});
  Config calibrated = c;
  vision::apply_calibration(cal, calibrated.vision);
  EXPECT_NEAR(calibrated.vision.left.intrinsics[0], truth.left.intrinsics[0], 0.003 * 523);
  EXPECT_NEAR(calibrated.vision.right.intrinsics[0], truth.right.intrinsics[0], 0.003 * 523);
  EXPECT_NEAR(cal.t.norm(), 0.125, 2e-3);
  // The pair's geometry is found, not where the pair sits on the platform: the left camera
  // stays as configured (here 2.5 mm from the true one, the midpoint being the same) — the
  // platform's pose is then off by that much and no more (the heading is right).
  Config truth_config = default_config();  // the true cameras, as a configuration
  truth_config.vision = truth;
  const auto [off, off_heading] = localise(truth_config, calibrated.vision);
  EXPECT_NEAR(off, 0.0025, 0.8e-3);
  EXPECT_LT(off_heading, 0.32e-3);  // measured 0.251 mrad
  // With the left camera measured where it truly is, the pose is right.
  Config measured = c;
  for (int i = 0; i < 3; ++i) measured.vision.left.position[i] = truth.left.position[i];
  vision::apply_calibration(cal, measured.vision);
  // Measured 0.173 mm, 0.244 mrad (gcc's build), 0.257 mm, 0.203 mrad (clang's).
  expect_localises(truth_config, measured.vision, 0.32e-3, 0.31e-3);
  // Another resolution than the calibration's: refused where the frames would reach the host.
  Config other = default_config();
  other.sim.camera.resolution[0] = 800;
  other.sim.camera.resolution[1] = 600;
  EXPECT_EQ(sim::true_cameras(other).left.intrinsics[2], 399.5);
  try {
    sim::SimFrames frames(other, [] { return Eigen::Vector3d::Zero(); });
    FAIL() << "took 800 x 600 frames for a 640 x 480 calibration";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "sim.camera.resolution");
    EXPECT_NE(std::string(e.what()).find("800 x 600 frames"), std::string::npos) << e.what();
  }
}
