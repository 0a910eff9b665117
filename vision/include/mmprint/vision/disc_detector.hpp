// The targets in an image: black discs on white cards (docs/vision.md), found as dark blobs of
// a disc's shape and located to a fraction of a pixel by the intensity-weighted centroid of
// their darkness against the card — blur and anti-aliased edges move weight symmetrically, so
// the centroid stays on the disc's centre where a thresholded blob's would move by a pixel.
//
// Two searches: find_disc looks in a window around where the predicted pose puts a target
// (the tracking case: a few thousand pixels read, not the whole frame); find_discs looks at
// the whole image (acquisition, calibration checks, tests).
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace mmprint::vision {

struct DiscParams {
  double min_radius = 2.5;     // [px] smaller blobs are noise
  double max_radius = 120.0;   // [px]
  double min_contrast = 30.0;  // [grey levels] card minus disc
  double min_fill = 0.62;      // area over its bounding box (an ellipse fills π/4 = 0.785)
  double max_fill = 0.92;
  double max_elongation = 4.0;  // longer side over shorter side of the bounding box
};

struct Disc {
  cv::Point2d centre;   // [px] sub-pixel, raw (distorted) image coordinates
  double radius = 0;    // [px] of a circle of the blob's area
  double contrast = 0;  // [grey levels] card minus disc
};

// The window find_disc reads in an image of `size`: the gate and the disc's reach around
// `expected` (empty when that lies outside the image).
cv::Rect search_window(cv::Point2d expected, double radius, double gate, cv::Size size);

// The disc nearest `expected` within `gate` pixels, in an 8-bit grey image; `radius` is the
// expected radius [px] (sets the window: search_window).
std::optional<Disc> find_disc(const cv::Mat& gray, cv::Point2d expected, double radius, double gate,
                              const DiscParams& params = {});

// Every disc in the image.
std::vector<Disc> find_discs(const cv::Mat& gray, const DiscParams& params = {});

}  // namespace mmprint::vision
