// Chessboard views as the simulated cameras see them, written as image pairs: what to try
// `mmprint calibrate-cameras` on without a rig (and how its pictures in docs/ were made).
//
//   build/bench/chessboard_views OUT_DIR [--config F] [--views N] [--seed S] [--board CxR]
//                                [--square M]
// writes OUT_DIR/left_00.png, right_00.png, … of the true cameras (sim::true_cameras: the
// configuration's, or sim.camera's resolution, fov and baseline where set), then
//   mmprint calibrate-cameras --left OUT_DIR/left_*.png --right OUT_DIR/right_*.png -o cal.yaml
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/sim_camera/chessboard_views.hpp"

int main(int argc, char** argv) {
  using namespace mmprint;
  std::string out, config;
  int views = 15, seed = 1;
  vision::Chessboard board;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        fmt::print(stderr, "chessboard_views: {} needs a value\n", a);
        std::exit(1);
      }
      return argv[++i];
    };
    if (a == "--config") {
      config = value();
    } else if (a == "--views") {
      views = std::atoi(value().c_str());
    } else if (a == "--seed") {
      seed = std::atoi(value().c_str());
    } else if (a == "--square") {
      board.square = std::atof(value().c_str());
    } else if (a == "--board") {
      const std::string v = value();
      if (std::sscanf(v.c_str(), "%dx%d", &board.cols, &board.rows) != 2) {
        fmt::print(stderr, "chessboard_views: --board {}: expected COLSxROWS\n", v);
        return 1;
      }
    } else if (a.rfind("--", 0) == 0 || !out.empty()) {
      fmt::print(stderr,
                 "usage: chessboard_views OUT_DIR [--config F] [--views N] [--seed S] "
                 "[--board CxR] [--square M]\n");
      return 1;
    } else {
      out = a;
    }
  }
  if (out.empty() || views < 1 || board.cols < 3 || board.rows < 3 || !(board.square > 0)) {
    fmt::print(stderr, "usage: chessboard_views OUT_DIR [--config F] [--views N >= 1] [--seed S] "
                       "[--board CxR] [--square M]\n");
    return 1;
  }
  try {
    const Config c = config.empty() ? default_config() : load_config(config);
    const sim::ChessboardViews rig(c, board);
    const auto poses = rig.poses(views, static_cast<std::uint64_t>(seed));
    std::filesystem::create_directories(out);
    for (std::size_t i = 0; i < poses.size(); ++i)
      for (int k = 0; k < 2; ++k) {
        cv::Mat img;
        rig.render(k, poses[i], i, img);
        const std::string name =
            (std::filesystem::path(out) / fmt::format("{}_{:02d}.png", k == 0 ? "left" : "right", i))
                .string();
        if (!cv::imwrite(name, img)) {
          fmt::print(stderr, "chessboard_views: cannot write {}\n", name);
          return 1;
        }
      }
    fmt::print("{} views of a {} x {} board of {:g} mm squares in {}\n", poses.size(), board.cols,
               board.rows, board.square * 1e3, out);
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 1;
  }
  return 0;
}
