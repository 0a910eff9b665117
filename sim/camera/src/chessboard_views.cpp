#include "mmprint/sim_camera/chessboard_views.hpp"

#include "mmprint/sim_camera/camera_renderer.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

namespace mmprint::sim {

namespace {
constexpr int kEdgeSteps = 12;  // points along each edge: the lens bends straight edges
constexpr int kShift = 4;       // sub-pixel bits of the polygons' vertices
constexpr int kSuper = 8;       // the drawing's finer pixels a pixel, each way
}  // namespace

ChessboardViews::ChessboardViews(const Config& config, const vision::Chessboard& board)
    : board_(board), c_(config.sim.camera) {
  const VisionConfig truth = true_cameras(config);  // what a calibration should find
  cams_[0] = vision::CameraModel::from_config(truth.left);
  cams_[1] = vision::CameraModel::from_config(truth.right);
}

Eigen::Vector3d ChessboardViews::in_camera(int camera, const BoardPose& pose,
                                           const Eigen::Vector3d& p) const {
  const Eigen::Vector3d left = pose.r * p + pose.t;
  if (camera == 0) return left;
  // Through the platform: the left camera's frame → the platform's → the right camera's.
  return cams_[1].to_camera(cams_[0].centre + cams_[0].axes * left);
}

std::vector<cv::Point2d> ChessboardViews::corners(int camera, const BoardPose& pose) const {
  std::vector<cv::Point3d> pts;
  for (const cv::Point3f& q : board_.corners()) {
    const Eigen::Vector3d c = in_camera(camera, pose, Eigen::Vector3d(q.x, q.y, q.z));
    pts.emplace_back(c.x(), c.y(), c.z());
  }
  std::vector<cv::Point2d> px;
  cams_[camera].project(pts, px);
  return px;
}

bool ChessboardViews::wholly_seen(const BoardPose& pose) const {
  // The board with its margin (one square all round) inside both images, 10 px in.
  const double s = board_.square;
  const double x0 = -2 * s, y0 = -2 * s, x1 = (board_.cols + 1) * s, y1 = (board_.rows + 1) * s;
  for (int k = 0; k < 2; ++k) {
    std::vector<cv::Point3d> pts;
    for (int i = 0; i <= kEdgeSteps; ++i) {
      const double a = static_cast<double>(i) / kEdgeSteps;
      for (const Eigen::Vector3d& p :
           {Eigen::Vector3d(x0 + a * (x1 - x0), y0, 0), Eigen::Vector3d(x0 + a * (x1 - x0), y1, 0),
            Eigen::Vector3d(x0, y0 + a * (y1 - y0), 0), Eigen::Vector3d(x1, y0 + a * (y1 - y0), 0)}) {
        const Eigen::Vector3d c = in_camera(k, pose, p);
        if (c.z() < 0.1) return false;
        pts.emplace_back(c.x(), c.y(), c.z());
      }
    }
    std::vector<cv::Point2d> px;
    cams_[k].project(pts, px);
    for (const cv::Point2d& p : px)
      if (p.x < 10 || p.y < 10 || p.x > cams_[k].size.width - 11 || p.y > cams_[k].size.height - 11)
        return false;
  }
  return true;
}

std::vector<BoardPose> ChessboardViews::poses(int n, std::uint64_t seed) const {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double w = (board_.cols - 1) * board_.square, h = (board_.rows - 1) * board_.square;
  // Where the pair looks at once: ahead of the middle of the baseline.
  const Eigen::Vector3d right_in_left =
      cams_[0].to_camera(cams_[1].centre) - cams_[0].to_camera(cams_[0].centre);
  std::vector<BoardPose> out;
  for (int tries = 0; static_cast<int>(out.size()) < n && tries < 200 * n; ++tries) {
    const double depth = 0.35 + 0.25 * (u(rng) + 1);  // 0.35 … 0.85 m
    const Eigen::Matrix3d r =
        (Eigen::AngleAxisd(0.26 * u(rng), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(0.7 * u(rng), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(0.7 * u(rng), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    // The board's centre somewhere in the view, its corners reaching the image's edges.
    const Eigen::Vector3d centre(0.5 * right_in_left.x() + 0.45 * depth * u(rng),
                                 0.5 * right_in_left.y() + 0.33 * depth * u(rng), depth);
    BoardPose p{r, centre - r * Eigen::Vector3d(w / 2, h / 2, 0)};
    if (wholly_seen(p)) out.push_back(p);
  }
  return out;
}

void ChessboardViews::render(int camera, const BoardPose& pose, std::uint64_t frame,
                             cv::Mat& out) const {
  const vision::CameraModel& cam = cams_[camera];
  const double g = c_.exposure;
  // Drawn kSuper times finer and averaged down: each pixel the exact share of black in it
  // (cv::fillPoly's own anti-aliasing is off by up to a pixel where two squares meet, and a
  // corner is all that a calibration measures).
  cv::Mat fine(cam.size.height * kSuper, cam.size.width * kSuper, CV_8UC1,
               cv::Scalar(std::min(255.0, 110 * g)));  // the room behind the board
  const auto polygon = [&](double x0, double y0, double x1, double y1, double level) {
    std::vector<cv::Point3d> pts;
    const Eigen::Vector3d c[4] = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
    for (int e = 0; e < 4; ++e)
      for (int i = 0; i < kEdgeSteps; ++i) {
        const double a = static_cast<double>(i) / kEdgeSteps;
        const Eigen::Vector3d p = in_camera(camera, pose, (1 - a) * c[e] + a * c[(e + 1) % 4]);
        pts.emplace_back(p.x(), p.y(), p.z());
      }
    std::vector<cv::Point2d> px;
    cam.project(pts, px);
    // A pixel's centre at integer coordinates, in both images.
    std::vector<cv::Point> poly;
    for (const cv::Point2d& p : px)
      poly.emplace_back(
          static_cast<int>(std::lround(((p.x + 0.5) * kSuper - 0.5) * (1 << kShift))),
          static_cast<int>(std::lround(((p.y + 0.5) * kSuper - 0.5) * (1 << kShift))));
    cv::fillPoly(fine, std::vector<std::vector<cv::Point>>{poly},
                 cv::Scalar(std::min(255.0, level * g)), cv::LINE_8, kShift);
  };
  const double s = board_.square;
  // The card: one square's margin beyond the squares all round, white.
  polygon(-2 * s, -2 * s, (board_.cols + 1) * s, (board_.rows + 1) * s, 225);
  // The squares: (cols + 1) × (rows + 1) of them, the inner corners where four meet; the
  // first (top left, around corner 0's up-left) black.
  for (int r = -1; r < board_.rows; ++r)
    for (int c = -1; c < board_.cols; ++c)
      if (((r + c) & 1) == 0) polygon(c * s, r * s, (c + 1) * s, (r + 1) * s, 25);
  cv::resize(fine, out, cam.size, 0, 0, cv::INTER_AREA);
  if (c_.blur > 0) cv::GaussianBlur(out, out, cv::Size(0, 0), c_.blur);
  if (c_.noise > 0) {
    cv::Mat noise(out.size(), CV_16SC1);
    cv::RNG rng(0x9e3779b97f4a7c15ULL ^ (frame * 2 + static_cast<std::uint64_t>(camera)));
    rng.fill(noise, cv::RNG::NORMAL, 0, c_.noise);
    cv::Mat wide;
    out.convertTo(wide, CV_16SC1);
    wide += noise;
    wide.convertTo(out, CV_8UC1);
  }
}

}  // namespace mmprint::sim
