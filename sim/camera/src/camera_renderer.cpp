#include "mmprint/sim_camera/camera_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

namespace mmprint::sim {

namespace {
constexpr int kShift = 4;                                 // 1/16-pixel vertices
constexpr double kWhite = 220, kBlack = 30, kWall = 150;  // grey levels at exposure 1

// A flat polygon in the plane of a target: centre c, its face looking towards `yaw`, `pts`
// given as (along the wall, up) offsets.
std::vector<Eigen::Vector3d> on_wall(const Eigen::Vector3d& c, double yaw,
                                     const std::vector<Eigen::Vector2d>& pts) {
  const Eigen::Vector3d along(std::sin(yaw), -std::cos(yaw), 0), up(0, 0, 1);
  std::vector<Eigen::Vector3d> out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.push_back(c + p.x() * along + p.y() * up);
  return out;
}

std::vector<Eigen::Vector2d> circle(double r, int n = 64) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    pts.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return pts;
}

// `out` = `scene` + the noise tile from `at` on, saturated to 8 bits (in one pass: convertTo,
// add and convertTo again read and wrote each pixel three times).
void add_noise(const cv::Mat& scene, const cv::Mat& noise, cv::Point at, cv::Mat out) {
  for (int y = 0; y < scene.rows; ++y) {
    const std::uint8_t* s = scene.ptr<std::uint8_t>(y);
    const std::int16_t* n = noise.ptr<std::int16_t>(at.y + y) + at.x;
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    const int cols = scene.cols;  // a local count: the loop the compiler vectorises
    for (int x = 0; x < cols; ++x)
      o[x] = static_cast<std::uint8_t>(std::clamp(static_cast<int>(s[x]) + n[x], 0, 255));
  }
}

// A rectangle's outline with each side cut in `k` (the lens bends straight edges).
std::vector<Eigen::Vector2d> rectangle(double w, double h, int k = 8) {
  const Eigen::Vector2d corner[4] = {
      {-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}};
  std::vector<Eigen::Vector2d> pts;
  for (int s = 0; s < 4; ++s)
    for (int i = 0; i < k; ++i)
      pts.push_back(corner[s] + (corner[(s + 1) % 4] - corner[s]) * (static_cast<double>(i) / k));
  return pts;
}
}  // namespace

VisionConfig true_cameras(const Config& config) {
  VisionConfig v = config.vision;
  const SimCameraConfig& s = config.sim.camera;
  for (CameraConfig* c : {&v.left, &v.right}) {
    const double w0 = c->resolution[0];
    if (s.resolution[0] > 0 && s.resolution[1] > 0) {
      // The same lens on another sensor size: the focal length in pixels scales with it.
      const double scale = s.resolution[0] / w0;
      c->intrinsics[0] *= scale;
      c->intrinsics[1] *= scale;
      c->resolution[0] = s.resolution[0];
      c->resolution[1] = s.resolution[1];
      c->intrinsics[2] = 0.5 * (s.resolution[0] - 1);
      c->intrinsics[3] = 0.5 * (s.resolution[1] - 1);
    }
    if (s.fov > 0) {
      const double f = 0.5 * c->resolution[0] / std::tan(0.5 * s.fov);
      c->intrinsics[1] *= f / c->intrinsics[0];
      c->intrinsics[0] = f;
    }
  }
  if (s.baseline > 0) {
    Eigen::Vector3d l(v.left.position[0], v.left.position[1], v.left.position[2]);
    Eigen::Vector3d r(v.right.position[0], v.right.position[1], v.right.position[2]);
    const Eigen::Vector3d mid = 0.5 * (l + r), u = (r - l).normalized();
    l = mid - 0.5 * s.baseline * u;
    r = mid + 0.5 * s.baseline * u;
    for (int i = 0; i < 3; ++i) {
      v.left.position[i] = l(i);
      v.right.position[i] = r(i);
    }
  }
  return v;
}

namespace {
std::array<vision::CameraModel, 2> cameras_of(const VisionConfig& v) {
  return {vision::CameraModel::from_config(v.left), vision::CameraModel::from_config(v.right)};
}
}  // namespace

CameraRenderer::CameraRenderer(const Config& config)
    : cameras_{cameras_of(true_cameras(config))},
      wall_level_(kWall),
      c_(config.sim.camera),
      seed_(static_cast<std::uint64_t>(config.sim.seed)) {
  const VisionConfig& v = config.vision;
  const double d = v.target_diameter;
  std::mt19937_64 rng(seed_ * 7919 + 17);
  std::uniform_real_distribution<double> u(0, 1);
  // The clutter: on the walls of the targets, between them, never over a card.
  if (!v.targets.empty()) {
    for (int i = 0; i < c_.clutter; ++i) {
      const auto& t = v.targets[static_cast<std::size_t>(rng() % v.targets.size())];
      const Eigen::Vector3d base(t[0], t[1], t[2]);
      for (int attempt = 0; attempt < 20; ++attempt) {
        const double along = (u(rng) - 0.5) * 0.4, up = (u(rng) - 0.5) * 0.5;
        const bool decoy = u(rng) < 0.25;  // a dark disc of a target's size
        const double w = decoy ? d : 0.01 + 0.08 * u(rng), h = decoy ? d : 0.01 + 0.08 * u(rng);
        // Clear of every card (1.5 d square) by a margin.
        const Eigen::Vector3d at = on_wall(base, t[3], {{along, up}})[0];
        bool clear = true;
        for (const auto& o : v.targets) {
          const Eigen::Vector3d oc(o[0], o[1], o[2]);
          const double dz = std::abs(at.z() - oc.z()), dh = (at - oc).head<2>().norm();
          if (dh < 0.75 * d + w / 2 + 0.01 && dz < 0.75 * d + h / 2 + 0.01) clear = false;
        }
        if (!clear) continue;
        // Slightly in front of the wall, so that it draws over it.
        const Eigen::Vector3d front(std::cos(t[3]) * 1e-4, std::sin(t[3]) * 1e-4, 0);
        shapes_.push_back({on_wall(at + front, t[3], decoy ? circle(d / 2) : rectangle(w, h)),
                           decoy ? kBlack + 10 * u(rng) : 20 + 220 * u(rng), t[3]});
        break;
      }
    }
  }
  for (const auto& t : v.targets) {
    const Eigen::Vector3d c(t[0], t[1], t[2]);
    shapes_.push_back({on_wall(c, t[3], rectangle(1.5 * d, 1.5 * d)), kWhite, t[3]});
    shapes_.push_back({on_wall(c, t[3], circle(d / 2)), kBlack, t[3]});
  }
  for (Shape& sh : shapes_) {  // each shape's bounding sphere, for the culling
    sh.centre.setZero();
    for (const auto& p : sh.outline) sh.centre += p;
    sh.centre /= static_cast<double>(sh.outline.size());
    for (const auto& p : sh.outline) sh.radius = std::max(sh.radius, (p - sh.centre).norm());
  }
  // The noise tile: twice the larger image each way, so that any offset gives either camera
  // a whole frame (the two need not be of one size).
  int width = 0, height = 0;
  for (const vision::CameraModel& cam : cameras_) {
    width = std::max(width, cam.size.width);
    height = std::max(height, cam.size.height);
  }
  // The optics' blur: a Gaussian of the width cv::GaussianBlur takes for 8-bit images (6 σ + 1
  // taps, odd), its kernel made once (cv::GaussianBlur makes its own at each call, in
  // software floating point: a fifth of a --fast print's time).
  const int taps = std::max(3, cvRound(6 * c_.blur + 1) | 1);
  blur_reach_ = taps / 2;
  if (c_.blur > 0) blur_kernel_ = cv::getGaussianKernel(taps, c_.blur, CV_32F);
  noise_.create(2 * height, 2 * width, CV_16S);
  cv::RNG cv_rng(seed_ * 104729 + 3);
  cv_rng.fill(noise_, cv::RNG::NORMAL, 0.0, c_.noise);
}

std::vector<CameraRenderer::Drawn> CameraRenderer::project(
    int camera, const Eigen::Vector3d& pose, const std::vector<cv::Rect>* windows) const {
  const vision::CameraModel& cam = cameras_[camera];
  const double e = c_.exposure;
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  std::vector<Drawn> out;
  std::vector<cv::Point3d> pts;
  std::vector<cv::Point2d> px;
  // The lens model's field, with a margin for the distortion: a shape whose bounding sphere
  // lies outside it (or behind) is not projected at all.
  const double fx = cam.k(0, 0), fy = cam.k(1, 1), cx = cam.k(0, 2), cy = cam.k(1, 2);
  // The camera's centre in the world: a shape on a wall it stands behind is not drawn.
  const Eigen::Vector2d eye =
      pose.head<2>() + Eigen::Vector2d(c * cam.centre.x() - s * cam.centre.y(),
                                       s * cam.centre.x() + c * cam.centre.y());
  for (const Shape& sh : shapes_) {
    if ((eye - sh.centre.head<2>()).dot(Eigen::Vector2d(std::cos(sh.yaw), std::sin(sh.yaw))) <= 0)
      continue;
    {
      const double dx = sh.centre.x() - pose.x(), dy = sh.centre.y() - pose.y();
      const Eigen::Vector3d q =
          cam.to_camera(Eigen::Vector3d(c * dx + s * dy, -s * dx + c * dy, sh.centre.z()));
      if (q.z() < 0.05 + sh.radius) continue;
      const double u = cx + fx * q.x() / q.z(), v = cy + fy * q.y() / q.z();
      const double margin = 1.3 * fx * sh.radius / q.z() + 0.25 * cam.size.width;
      if (u < -margin || v < -margin || u > cam.size.width + margin || v > cam.size.height + margin)
        continue;
      if (windows) {
        // Where the lens puts its centre, and twice its pinhole size around that (the lens
        // stretches a shape by far less): a shape clear of every window is not drawn there.
        pts.assign(1, cv::Point3d(q.x(), q.y(), q.z()));
        cam.project(pts, px);
        const double reach = 2 * fx * sh.radius / q.z() + 8;
        const cv::Rect around(static_cast<int>(px[0].x - reach), static_cast<int>(px[0].y - reach),
                              static_cast<int>(2 * reach) + 1, static_cast<int>(2 * reach) + 1);
        if (std::none_of(windows->begin(), windows->end(),
                         [&](const cv::Rect& w) { return !(w & around).empty(); }))
          continue;
      }
    }
    pts.clear();
    bool visible = true;
    for (const Eigen::Vector3d& w : sh.outline) {
      const double dx = w.x() - pose.x(), dy = w.y() - pose.y();
      const Eigen::Vector3d p(c * dx + s * dy, -s * dx + c * dy, w.z());
      const Eigen::Vector3d q = cam.to_camera(p);
      if (q.z() < 0.05) {
        visible = false;
        break;
      }
      pts.emplace_back(q.x(), q.y(), q.z());
    }
    if (!visible) continue;
    cam.project(pts, px);
    Drawn d;
    d.level = std::min(255.0, sh.level * e);
    bool near = false;
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const cv::Point2d& p : px) {
      near = near ||
             (p.x > -50 && p.y > -50 && p.x < cam.size.width + 50 && p.y < cam.size.height + 50);
      // Far outside, the lens model folds back: clip there.
      const double qx = std::clamp(p.x, -4000.0, 4000.0), qy = std::clamp(p.y, -4000.0, 4000.0);
      x0 = std::min(x0, qx);
      y0 = std::min(y0, qy);
      x1 = std::max(x1, qx);
      y1 = std::max(y1, qy);
      d.polygon.emplace_back(static_cast<int>(std::lround(qx * (1 << kShift))),
                             static_cast<int>(std::lround(qy * (1 << kShift))));
    }
    if (!near) continue;
    // The pixels its anti-aliased edge may touch.
    d.box = cv::Rect(static_cast<int>(std::floor(x0)) - 1, static_cast<int>(std::floor(y0)) - 1,
                     static_cast<int>(std::ceil(x1) - std::floor(x0)) + 3,
                     static_cast<int>(std::ceil(y1) - std::floor(y0)) + 3);
    out.push_back(std::move(d));
  }
  return out;
}

void CameraRenderer::fill(const std::vector<Drawn>& shapes, cv::Mat& img, cv::Point origin) const {
  img.setTo(cv::Scalar(std::min(255.0, wall_level_ * c_.exposure)));
  const cv::Rect area(origin, img.size());
  const cv::Point offset(-origin.x * (1 << kShift), -origin.y * (1 << kShift));
  for (const Drawn& d : shapes) {
    if ((d.box & area).empty()) continue;
    const cv::Point* pts = d.polygon.data();
    const int n = static_cast<int>(d.polygon.size());
    cv::fillPoly(img, &pts, &n, 1, cv::Scalar(d.level), cv::LINE_AA, kShift, offset);
  }
}

void CameraRenderer::draw(int camera, const Eigen::Vector3d& pose, cv::Mat& img) const {
  img.create(cameras_[camera].size, CV_8UC1);
  fill(project(camera, pose), img, {0, 0});
}

void CameraRenderer::blur(const cv::Mat& in, cv::Mat& out) const {
  cv::sepFilter2D(in, out, CV_8U, blur_kernel_, blur_kernel_, cv::Point(-1, -1), 0,
                  cv::BORDER_REFLECT_101);
}

cv::Rect CameraRenderer::noise_offset(int camera, std::uint64_t frame) const {
  // Each frame and camera reads the tile from its own place.
  const cv::Size size = cameras_[camera].size;
  std::mt19937_64 pick(seed_ ^ (frame * 2654435761ULL + static_cast<std::uint64_t>(camera) * 97));
  const int ox = static_cast<int>(pick() % static_cast<std::uint64_t>(size.width));
  const int oy = static_cast<int>(pick() % static_cast<std::uint64_t>(size.height));
  return {ox, oy, size.width, size.height};
}

void CameraRenderer::render(int camera, const Eigen::Vector3d& pose, std::uint64_t frame,
                            cv::Mat& out) const {
  cv::Mat img;
  draw(camera, pose, img);
  if (c_.blur > 0) blur(img, img);
  if (c_.noise > 0) {
    // A whole frame through OpenCV's own loops (the same sums as add_noise): under the
    // sanitizers an instrumented loop over 300 000 pixels made `mmprint sim`'s streams late
    // (CameraStream.IsReadByTheCaptureCodeAtTheRightTime: 25 ms on average).
    cv::Mat wide;
    img.convertTo(wide, CV_16S);
    wide += noise_(noise_offset(camera, frame));
    wide.convertTo(out, CV_8U);
  } else {
    out = img;
  }
}

void CameraRenderer::render(int camera, const Eigen::Vector3d& pose, std::uint64_t frame,
                            cv::Mat& out, const std::vector<cv::Rect>& regions,
                            const std::vector<cv::Rect>* stale) const {
  // The regions with the blur's reach around them: what is drawn.
  const int pad = blur_reach_;
  std::vector<cv::Rect> padded;
  for (const cv::Rect& r : regions)
    padded.emplace_back(r.x - pad, r.y - pad, r.width + 2 * pad, r.height + 2 * pad);
  const std::vector<Drawn> shapes = project(camera, pose, &padded);
  const cv::Scalar wall(std::min(255.0, wall_level_ * c_.exposure));
  const cv::Rect all(0, 0, cameras_[camera].size.width, cameras_[camera].size.height);
  if (stale && out.size() == all.size() && out.type() == CV_8UC1) {
    for (const cv::Rect& r : *stale) out(r & all).setTo(wall);
  } else {
    out.create(all.size(), CV_8UC1);
    out.setTo(wall);
  }
  const cv::Rect tile = noise_offset(camera, frame);
  cv::Mat scene, blurred;
  for (const cv::Rect& r0 : regions) {
    const cv::Rect r = r0 & all;
    if (r.empty()) continue;
    // Drawn with the scene around it (the blur's kernel reaches past the region's edge), so
    // that the region is what the whole frame's blur gives there.
    const cv::Rect outer =
        cv::Rect(r.x - pad, r.y - pad, r.width + 2 * pad, r.height + 2 * pad) & all;
    scene.create(outer.size(), CV_8UC1);
    fill(shapes, scene, outer.tl());
    if (c_.blur > 0)
      blur(scene, blurred);
    else
      blurred = scene;
    const cv::Rect inner(r.x - outer.x, r.y - outer.y, r.width, r.height);
    if (c_.noise > 0)
      add_noise(blurred(inner), noise_, tile.tl() + r.tl(), out(r));
    else
      blurred(inner).copyTo(out(r));
  }
}

}  // namespace mmprint::sim
