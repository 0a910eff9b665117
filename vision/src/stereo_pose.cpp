#include "mmprint/vision/stereo_pose.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "mmprint/vision/disc_detector.hpp"

namespace mmprint::vision {

namespace {
constexpr double kChi2Two999 = 13.816;  // χ²(2 dof) at 99.9 %
constexpr double kChi2One999 = 10.828;  // χ²(1 dof) at 99.9 %
constexpr double kFacing = 0.34;        // cos 70°: a disc seen more obliquely is not used
constexpr int kOutline = 32;            // points on a disc's rim for its image's centroid

Eigen::Matrix2d rot(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}
}  // namespace

StereoLocaliser::StereoLocaliser(const VisionConfig& c)
    : rig_(c), radius_(0.5 * c.target_diameter), sigma_(c.pixel_noise), gate_(c.match_gate) {
  for (const auto& t : c.targets) {
    map_.emplace_back(t[0], t[1], t[2]);
    yaw_.push_back(t[3]);
  }
}

std::vector<StereoLocaliser::Expected> StereoLocaliser::expect(const Eigen::Vector3d& pose) const {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  std::vector<int> ids;
  std::vector<cv::Point3d> in_left, in_right;
  std::vector<double> radius;
  for (int id = 0; id < targets(); ++id) {
    const Eigen::Vector3d& m = map_[static_cast<std::size_t>(id)];
    const double dx = m.x() - pose.x(), dy = m.y() - pose.y();
    const Eigen::Vector3d p(c * dx + s * dy, -s * dx + c * dy, m.z());  // platform frame
    const double yaw = yaw_[static_cast<std::size_t>(id)] - pose.z();
    const Eigen::Vector3d normal(std::cos(yaw), std::sin(yaw), 0);
    bool ok = true;
    double r_px = 0;
    Eigen::Vector3d cam[2];
    for (int k = 0; k < 2 && ok; ++k) {
      const CameraModel& model = k == 0 ? rig_.left() : rig_.right();
      cam[k] = model.to_camera(p);
      const Eigen::Vector3d to_camera = model.centre - p;
      ok = cam[k].z() > 0.05 && normal.dot(to_camera) > kFacing * to_camera.norm();
      r_px = std::max(r_px, model.k(0, 0) * radius_ / cam[k].z());
    }
    if (!ok) continue;
    ids.push_back(id);
    // The centre, then the outline (kOutline points on the disc's rim, in its wall's plane).
    const Eigen::Vector3d along(std::sin(yaw), -std::cos(yaw), 0), up(0, 0, 1);
    static const std::array<Eigen::Vector2d, kOutline> rim = [] {
      std::array<Eigen::Vector2d, kOutline> r;
      for (int j = 0; j < kOutline; ++j) {
        const double a = 2 * std::numbers::pi * j / kOutline;
        r[static_cast<std::size_t>(j)] = {std::cos(a), std::sin(a)};
      }
      return r;
    }();
    for (int k = 0; k < 2; ++k) {
      const CameraModel& model = k == 0 ? rig_.left() : rig_.right();
      auto& pts = k == 0 ? in_left : in_right;
      pts.emplace_back(cam[k].x(), cam[k].y(), cam[k].z());
      for (const Eigen::Vector2d& on : rim) {
        const Eigen::Vector3d q = model.to_camera(p + radius_ * (on.x() * along + on.y() * up));
        pts.emplace_back(q.x(), q.y(), std::max(q.z(), 1e-3));
      }
    }
    radius.push_back(r_px);
  }
  std::vector<cv::Point2d> pl, pr;
  rig_.left().project(in_left, pl);
  rig_.right().project(in_right, pr);
  // The area centroid of a closed polygon (the shoelace formula) less the centre's image.
  const auto bias = [](const std::vector<cv::Point2d>& px, std::size_t at) {
    const cv::Point2d centre = px[at];
    double a2 = 0, cx = 0, cy = 0;
    for (int j = 0; j < kOutline; ++j) {
      const cv::Point2d p = px[at + 1 + j] - centre, q = px[at + 1 + (j + 1) % kOutline] - centre;
      const double cross = p.x * q.y - q.x * p.y;
      a2 += cross;
      cx += (p.x + q.x) * cross;
      cy += (p.y + q.y) * cross;
    }
    return std::abs(a2) > 1e-12 ? cv::Point2d(cx / (3 * a2), cy / (3 * a2)) : cv::Point2d(0, 0);
  };
  std::vector<Expected> out;
  const auto inside = [](const cv::Point2d& q, const cv::Size& size, double margin) {
    return q.x >= margin && q.y >= margin && q.x <= size.width - 1 - margin &&
           q.y <= size.height - 1 - margin;
  };
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::size_t at = i * (kOutline + 1);
    const double margin = 1.6 * radius[i] + 3;
    if (inside(pl[at], rig_.left().size, margin) && inside(pr[at], rig_.right().size, margin))
      out.push_back({ids[i], pl[at], pr[at], radius[i], bias(pl, at), bias(pr, at)});
  }
  return out;
}

int StereoLocaliser::findable(const Eigen::Vector3d& pose) const {
  const std::vector<Expected> in_view = expect(pose);
  const double least = std::max(kFindableRadius, DiscParams{}.min_radius);
  return static_cast<int>(std::count_if(in_view.begin(), in_view.end(),
                                        [&](const Expected& e) { return e.radius >= least; }));
}

bool StereoLocaliser::triangulate(Sighting& s) const {
  std::vector<cv::Point2d> raw{s.left}, rect;
  rig_.rectify_left(raw, rect);
  s.left_rect = rect[0];
  raw[0] = s.right;
  rig_.rectify_right(raw, rect);
  s.right_rect = rect[0];
  return rig_.triangulate(s.left_rect, s.right_rect, sigma_, s.point, s.covariance);
}

std::optional<PoseFix> StereoLocaliser::fit(std::vector<Sighting> seen,
                                            const Eigen::Vector3d& initial,
                                            std::string* why) const {
  const auto fail = [&](std::string m) -> std::optional<PoseFix> {
    if (why) *why = std::move(m);
    return std::nullopt;
  };
  PoseFix fix;
  for (;;) {
    if (seen.size() < 2)
      return fail(fmt::format("{} target{} agreeing: two are needed for a heading", seen.size(),
                              seen.size() == 1 ? "" : "s"));
    Eigen::Vector3d x = initial;
    Eigen::Matrix3d h;
    std::vector<double> chi2(seen.size());
    for (int iter = 0; iter < 8; ++iter) {
      const Eigen::Matrix2d r = rot(x.z());
      Eigen::Matrix2d dr;
      dr << -r(1, 0), -r(0, 0), r(0, 0), -r(1, 0);  // dR/dθ
      h.setZero();
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < seen.size(); ++i) {
        const Sighting& s = seen[i];
        const Eigen::Vector2d p = s.point.head<2>();
        const Eigen::Vector2d m = map_[static_cast<std::size_t>(s.id)].head<2>();
        const Eigen::Vector2d res = m - x.head<2>() - r * p;
        const Eigen::Matrix2d w =
            (r * s.covariance.topLeftCorner<2, 2>() * r.transpose()).inverse();
        Eigen::Matrix<double, 2, 3> j;
        j.leftCols<2>() = -Eigen::Matrix2d::Identity();
        j.col(2) = -dr * p;
        h += j.transpose() * w * j;
        g += j.transpose() * w * res;
      }
      const Eigen::Vector3d step = -h.ldlt().solve(g);
      x += step;
      if (step.head<2>().norm() < 1e-10 && std::abs(step.z()) < 1e-10) break;
    }
    // The residuals at the solution.
    {
      const Eigen::Matrix2d r = rot(x.z());
      fix.chi2 = 0;
      for (std::size_t i = 0; i < seen.size(); ++i) {
        const Sighting& s = seen[i];
        const Eigen::Vector2d res =
            map_[static_cast<std::size_t>(s.id)].head<2>() - x.head<2>() - r * s.point.head<2>();
        const Eigen::Matrix2d w =
            (r * s.covariance.topLeftCorner<2, 2>() * r.transpose()).inverse();
        chi2[i] = res.dot(w * res);
        fix.chi2 += chi2[i];
      }
    }
    if (seen.size() == 2) {
      if (!(fix.chi2 <= kChi2One999))
        return fail(fmt::format("the two targets disagree with their mapped spacing (χ² {:.1f})",
                                fix.chi2));
    } else {
      const auto worst = std::max_element(chi2.begin(), chi2.end());
      if (!(*worst <= kChi2Two999)) {
        seen.erase(seen.begin() + (worst - chi2.begin()));
        ++fix.rejected;
        continue;
      }
    }
    fix.pose = x;
    fix.pose.z() = std::remainder(x.z(), 2 * std::numbers::pi);
    fix.covariance = h.inverse();
    for (const Sighting& s : seen) fix.targets.push_back(s.id);
    return fix;
  }
}

SearchWindows StereoLocaliser::search_windows(const std::vector<Expected>& expected,
                                              double gate) const {
  gate = std::min(gate, gate_);
  SearchWindows w;
  for (const Expected& e : expected) {
    w.left.push_back(search_window(e.left, e.radius, gate, rig_.left().size));
    w.right.push_back(search_window(e.right, e.radius, gate, rig_.right().size));
  }
  return w;
}

std::optional<PoseFix> StereoLocaliser::locate(const cv::Mat& left, const cv::Mat& right,
                                               const Eigen::Vector3d& predicted,
                                               PairReport* report) const {
  return locate(left, right, predicted, expect(predicted), gate_, report);
}

std::optional<PoseFix> StereoLocaliser::locate(const cv::Mat& left, const cv::Mat& right,
                                               const Eigen::Vector3d& predicted,
                                               const std::vector<Expected>& expected, double gate,
                                               PairReport* report, SideBySide* lanes) const {
  PairReport local;
  PairReport& rep = report ? *report : local;
  rep = {};
  gate = std::min(gate, gate_);
  rep.expected = static_cast<int>(expected.size());
  std::vector<Sighting> seen;
  std::vector<cv::Point2d> raw_l, raw_r;
  // Each image's discs (with `lanes`, the two images at once), then the targets found in both.
  std::vector<std::optional<Disc>> in[2];
  const auto search = [&](int k) {
    const cv::Mat& image = k == 0 ? left : right;
    in[k].clear();
    for (const Expected& e : expected)
      in[k].push_back(find_disc(image, k == 0 ? e.left : e.right, e.radius, gate));
  };
  if (lanes) {
    lanes->run(search);
  } else {
    search(0);
    search(1);
  }
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Expected& e = expected[i];
    const std::optional<Disc>& l = in[0][i];
    const std::optional<Disc>& r = in[1][i];
    if (!l || !r) continue;
    rep.offset = std::max({rep.offset, cv::norm(l->centre - e.left - e.left_bias),
                           cv::norm(r->centre - e.right - e.right_bias)});
    Sighting s;
    s.id = e.id;
    s.left = l->centre - e.left_bias;
    s.right = r->centre - e.right_bias;
    seen.push_back(s);
    raw_l.push_back(s.left);
    raw_r.push_back(s.right);
  }
  std::vector<cv::Point2d> rl, rr;
  rig_.rectify_left(raw_l, rl);
  rig_.rectify_right(raw_r, rr);
  const double row_tolerance = std::max(1.0, 5 * sigma_);
  std::vector<Sighting> good;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    Sighting& s = seen[i];
    s.left_rect = rl[i];
    s.right_rect = rr[i];
    if (std::abs(s.left_rect.y - s.right_rect.y) > row_tolerance) continue;
    if (!rig_.triangulate(s.left_rect, s.right_rect, sigma_, s.point, s.covariance)) continue;
    // On a flat floor the platform frame's z is the world's: the target's height is known.
    const double z_sigma = std::sqrt(s.covariance(2, 2));
    if (std::abs(s.point.z() - map_[static_cast<std::size_t>(s.id)].z()) >
        std::max(5 * z_sigma, 0.005))
      continue;
    good.push_back(s);
  }
  rep.found = static_cast<int>(good.size());
  rep.sightings = good;
  // Why there is too little to fit, where it is not the fit's business.
  if (expected.empty()) {
    rep.why = "no target of the map in both cameras' view from the predicted pose";
    return std::nullopt;
  }
  if (good.size() < 2) {
    rep.why = fmt::format(
        "{} of the {} targets expected in view found in both images{}: two are needed for a "
        "heading",
        good.size(), expected.size(),
        seen.size() > good.size()
            ? fmt::format(" ({} more off their rows or heights)", seen.size() - good.size())
            : std::string());
    return std::nullopt;
  }
  return fit(std::move(good), predicted, &rep.why);
}

}  // namespace mmprint::vision
