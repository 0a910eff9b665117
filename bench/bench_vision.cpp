// The vision pipeline's cost per stereo pair at 640×480 (issue 7: ≤ 5 ms on one core):
// detection in both images around the predicted targets, rectification, eq. 18/20, the
// pose fit — on pairs the simulator rendered at poses along the default map. For scale, the
// whole-image search (acquisition, no prediction), the simulator's own rendering, the JPEG
// round trip of `mmprint sim`'s streams, and calibrate-cameras' board detection.
#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/sim_camera/camera_renderer.hpp"
#include "mmprint/sim_camera/chessboard_views.hpp"
#include "mmprint/sim_camera/sim_frames.hpp"
#include "mmprint/vision/calibration.hpp"
#include "mmprint/vision/stereo_pose.hpp"

namespace {

using namespace mmprint;

struct Pairs {
  std::vector<cv::Mat> left, right;
  std::vector<Eigen::Vector3d> truth;
};

const Pairs& pairs() {
  static const Pairs p = [] {
    Pairs out;
    const Config c = default_config();
    const sim::CameraRenderer r(c);
    for (int i = 0; i < 16; ++i) {
      const Eigen::Vector3d pose(-0.2 + 0.15 * i, 0.01 * (i % 3), 0.02 * ((i % 5) - 2));
      cv::Mat l, rr;
      r.render(0, pose, static_cast<std::uint64_t>(i), l);
      r.render(1, pose, static_cast<std::uint64_t>(i), rr);
      out.left.push_back(l);
      out.right.push_back(rr);
      out.truth.push_back(pose);
    }
    return out;
  }();
  return p;
}

void BM_LocatePair(benchmark::State& state) {
  const vision::StereoLocaliser loc(default_config().vision);
  const Pairs& p = pairs();
  std::size_t i = 0, fixes = 0, targets = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % p.left.size();
    const auto fix =
        loc.locate(p.left[k], p.right[k], p.truth[k] + Eigen::Vector3d(0.003, -0.002, 0.01));
    if (fix) {
      ++fixes;
      targets += fix->targets.size();
    }
    benchmark::DoNotOptimize(fix);
  }
  state.counters["targets/pair"] =
      static_cast<double>(targets) / static_cast<double>(std::max<std::size_t>(1, fixes));
  state.counters["fixes"] = static_cast<double>(fixes) / static_cast<double>(i);
}
BENCHMARK(BM_LocatePair)->Unit(benchmark::kMillisecond);

void BM_FindDiscsWholeImage(benchmark::State& state) {
  const Pairs& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % p.left.size();
    benchmark::DoNotOptimize(vision::find_discs(p.left[k]));
    benchmark::DoNotOptimize(vision::find_discs(p.right[k]));
  }
}
BENCHMARK(BM_FindDiscsWholeImage)->Unit(benchmark::kMillisecond);

void BM_RenderPair(benchmark::State& state) {
  const Config c = default_config();
  const sim::CameraRenderer r(c);
  cv::Mat l, rr;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    const Eigen::Vector3d pose(0.001 * static_cast<double>(frame % 1000), 0.01, 0.02);
    r.render(0, pose, frame, l);
    r.render(1, pose, frame, rr);
    ++frame;
  }
}
BENCHMARK(BM_RenderPair)->Unit(benchmark::kMillisecond);

// What `print --sim --fast` renders for each pair (sim::SimFrames with `regions_only`: the
// scene drawn, blurred and noised only in the search's windows, told by the host), the
// platform walking along the default map at the cube's pace (15 pairs a second), searched
// within the cube's average gate (2.3 px: its print's summary).
void BM_SimFramesRegionsPair(benchmark::State& state) {
  const Config c = default_config();
  double now = 0;
  const auto pose = [&now] {
    return Eigen::Vector3d(-0.2 + 0.01 * now, 0.01 * std::sin(now), 0.02);
  };
  sim::SimFrames frames(c, pose, true);
  const vision::StereoLocaliser loc(c.vision);
  const vision::FrameSource::Windows windows = [&] {
    return loc.search_windows(loc.expect(pose()), 2.3);
  };
  vision::FramePair pair;
  std::size_t pairs = 0;
  for (auto _ : state) {
    // One exposure a call: the latency's pair comes out a call later.
    now += 1.0 / c.sim.camera.fps;
    if (frames.next(now, pair, windows)) ++pairs;
    benchmark::DoNotOptimize(pair);
  }
  state.counters["pairs"] = static_cast<double>(pairs);
}
BENCHMARK(BM_SimFramesRegionsPair)->Unit(benchmark::kMillisecond);

// What `mmprint sim` does for each pair it serves: both images JPEG-encoded (quality 90, as
// sim::CameraStream), and what the host then does to read one back (FFmpeg's decoding is the
// same libjpeg work).
void BM_EncodeDecodePair(benchmark::State& state) {
  const Pairs& p = pairs();
  std::vector<std::uint8_t> jpeg;
  cv::Mat back;
  std::size_t i = 0, bytes = 0;
  for (auto _ : state) {
    for (const cv::Mat* img : {&p.left[i % 16], &p.right[i % 16]}) {
      cv::imencode(".jpg", *img, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
      bytes += jpeg.size();
      back = cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE);
    }
    ++i;
  }
  state.counters["kB_a_frame"] = static_cast<double>(bytes) / (2.0 * static_cast<double>(i)) / 1e3;
}
BENCHMARK(BM_EncodeDecodePair)->Unit(benchmark::kMillisecond);

// calibrate-cameras: one view's board found and refined (sector detector, cv::cornerSubPix,
// the point-symmetry refinement) in one 640 x 480 image.
void BM_FindChessboard(benchmark::State& state) {
  const Config c = default_config();
  const vision::Chessboard board;
  const sim::ChessboardViews views(c, board);
  std::vector<cv::Mat> images;
  for (const auto& pose : views.poses(8, 3)) {
    images.emplace_back();
    views.render(0, pose, images.size(), images.back());
  }
  std::size_t i = 0, found = 0;
  for (auto _ : state) found += vision::find_chessboard(images[i++ % images.size()], board) ? 1 : 0;
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(i);
}
BENCHMARK(BM_FindChessboard)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(0);  // one core, as the print runs (mmprint-vision does the same)
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
