#include "mmprint/vision/disc_detector.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace mmprint::vision {

namespace {

// The blobs darker than `threshold` in `window` (a view of the image at `origin`) that have a
// disc's size and shape; for each, the sub-pixel centroid of its darkness.
void discs_in(const cv::Mat& window, cv::Point origin, double threshold, const DiscParams& p,
              std::vector<Disc>& out) {
  cv::Mat dark, labels;
  cv::threshold(window, dark, threshold, 255, cv::THRESH_BINARY_INV);
  const int n = cv::connectedComponents(dark, labels, 8, CV_32S);
  // Each blob's area and box, in one pass (connectedComponentsWithStats takes six times as
  // long as the labelling itself on a search window: bench_vision's BM_FindDisc).
  struct Blob {
    int area = 0, x0 = INT_MAX, y0 = INT_MAX, x1 = -1, y1 = -1;
  };
  std::vector<Blob> blobs(static_cast<std::size_t>(n));
  for (int y = 0; y < labels.rows; ++y) {
    const int* lab = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) {
      if (lab[x] == 0) continue;
      Blob& b = blobs[static_cast<std::size_t>(lab[x])];
      ++b.area;
      b.x0 = std::min(b.x0, x);
      b.x1 = std::max(b.x1, x);
      b.y0 = std::min(b.y0, y);
      b.y1 = std::max(b.y1, y);
    }
  }
  const double min_area = std::numbers::pi * p.min_radius * p.min_radius;
  const double max_area = std::numbers::pi * p.max_radius * p.max_radius;
  for (int i = 1; i < n; ++i) {
    const Blob& b = blobs[static_cast<std::size_t>(i)];
    const int x0 = b.x0, y0 = b.y0, w = b.x1 - b.x0 + 1, h = b.y1 - b.y0 + 1;
    const double area = b.area;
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

cv::Rect search_window(cv::Point2d expected, double radius, double gate, cv::Size size) {
  // What discs_in reads of a disc found up to `gate` from `expected`: its box (r + 1 with the
  // blur) and the card's ring around it (0.15 of the box: 0.3 r), and 3 px clear of the
  // window's edge, which a blob must not touch. (1.6 r read 35 % more pixels: bench_print.)
  const double half = gate + 1.35 * radius + 4;
  if (!(std::abs(expected.x) < 1e6 && std::abs(expected.y) < 1e6 && half < 1e6)) return {};
  return cv::Rect(static_cast<int>(std::floor(expected.x - half)),
                  static_cast<int>(std::floor(expected.y - half)), static_cast<int>(2 * half) + 1,
                  static_cast<int>(2 * half) + 1) &
         cv::Rect(0, 0, size.width, size.height);
}

std::optional<Disc> find_disc(const cv::Mat& gray, cv::Point2d expected, double radius, double gate,
                              const DiscParams& p) {
  CV_Assert(gray.type() == CV_8UC1);
  const cv::Rect box = search_window(expected, radius, gate, gray.size());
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
