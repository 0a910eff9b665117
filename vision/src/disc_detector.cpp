#include "mmprint/vision/disc_detector.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

namespace mmprint::vision {

namespace {

// The blobs darker than `threshold` in `window` (a view of the image at `origin`) that have a
// disc's size and shape; for each, the sub-pixel centroid of its darkness.
void discs_in(const cv::Mat& window, cv::Point origin, double threshold, const DiscParams& p,
              std::vector<Disc>& out) {
  cv::Mat dark, labels, stats, centroids;
  cv::threshold(window, dark, threshold, 255, cv::THRESH_BINARY_INV);
  const int n = cv::connectedComponentsWithStats(dark, labels, stats, centroids, 8, CV_32S);
  const double min_area = std::numbers::pi * p.min_radius * p.min_radius;
  const double max_area = std::numbers::pi * p.max_radius * p.max_radius;
  for (int i = 1; i < n; ++i) {
    const int x0 = stats.at<int>(i, cv::CC_STAT_LEFT), y0 = stats.at<int>(i, cv::CC_STAT_TOP);
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const double area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < min_area || area > max_area) continue;
    const double fill = area / (static_cast<double>(w) * h);
    if (fill < p.min_fill || fill > p.max_fill) continue;
    if (std::max(w, h) > p.max_elongation * std::min(w, h)) continue;
    // Touching the window's edge: part of it may be outside.
    if (x0 == 0 || y0 == 0 || x0 + w == window.cols || y0 + h == window.rows) continue;
    // The card's level: the mean of the ring just outside the blob's box (the card around a
    // disc is a quarter of its diameter wide: docs/vision.md).
    const int m = std::max(2, static_cast<int>(0.15 * std::max(w, h)));
    const cv::Rect outer =
        cv::Rect(x0 - m, y0 - m, w + 2 * m, h + 2 * m) & cv::Rect(0, 0, window.cols, window.rows);
    double card = 0, disc = 0;
    int n_card = 0, n_disc = 0;
    for (int y = outer.y; y < outer.y + outer.height; ++y) {
      const auto* row = window.ptr<std::uint8_t>(y);
      const auto* lab = labels.ptr<int>(y);
      for (int x = outer.x; x < outer.x + outer.width; ++x) {
        const bool ring = x < x0 - 1 || x > x0 + w || y < y0 - 1 || y > y0 + h;
        if (lab[x] == i) {
          disc += row[x];
          ++n_disc;
        } else if (ring && lab[x] == 0) {
          card += row[x];
          ++n_card;
        }
      }
    }
    if (n_card == 0 || n_disc == 0) continue;
    card /= n_card;
    disc /= n_disc;
    if (card - disc < p.min_contrast) continue;
    // The centroid of the darkness below the card's level, over the blob and its edge (one
    // pixel around its box), other blobs excluded.
    double sw = 0, sx = 0, sy = 0;
    const cv::Rect edge =
        cv::Rect(x0 - 1, y0 - 1, w + 2, h + 2) & cv::Rect(0, 0, window.cols, window.rows);
    for (int y = edge.y; y < edge.y + edge.height; ++y) {
      const auto* row = window.ptr<std::uint8_t>(y);
      const auto* lab = labels.ptr<int>(y);
      for (int x = edge.x; x < edge.x + edge.width; ++x) {
        if (lab[x] != i && lab[x] != 0) continue;
        const double wgt = std::clamp(card - row[x], 0.0, card - disc);
        sw += wgt;
        sx += wgt * x;
        sy += wgt * y;
      }
    }
    if (sw <= 0) continue;
    out.push_back({{origin.x + sx / sw, origin.y + sy / sw},
                   std::sqrt(area / std::numbers::pi),
                   card - disc});
  }
}

}  // namespace

std::optional<Disc> find_disc(const cv::Mat& gray, cv::Point2d expected, double radius, double gate,
                              const DiscParams& p) {
  CV_Assert(gray.type() == CV_8UC1);
  const double half = gate + 1.6 * radius + 4;
  const cv::Rect box = cv::Rect(static_cast<int>(std::floor(expected.x - half)),
                                static_cast<int>(std::floor(expected.y - half)),
                                static_cast<int>(2 * half) + 1, static_cast<int>(2 * half) + 1) &
                       cv::Rect(0, 0, gray.cols, gray.rows);
  if (box.width < 4 || box.height < 4) return std::nullopt;
  const cv::Mat window = gray(box);
  double lo = 0, hi = 0;
  cv::minMaxLoc(window, &lo, &hi);
  if (hi - lo < p.min_contrast) return std::nullopt;
  std::vector<Disc> found;
  discs_in(window, box.tl(), 0.5 * (lo + hi), p, found);
  std::optional<Disc> best;
  double best_d2 = gate * gate;
  for (const Disc& d : found) {
    const double dx = d.centre.x - expected.x, dy = d.centre.y - expected.y;
    if (dx * dx + dy * dy <= best_d2) {
      best_d2 = dx * dx + dy * dy;
      best = d;
    }
  }
  return best;
}

std::vector<Disc> find_discs(const cv::Mat& gray, const DiscParams& p) {
  CV_Assert(gray.type() == CV_8UC1);
  cv::Mat scratch;
  const double otsu = cv::threshold(gray, scratch, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  std::vector<Disc> found;
  discs_in(gray, {0, 0}, otsu, p, found);
  return found;
}

}  // namespace mmprint::vision
