// The trajectory CSV of `mmprint dry-run` (its columns a contract scripts rely on), written
// fast (millions of rows a second) in constant memory:
//   t, line, x_d, y_d, z_d, x, y, z, x_q, y_q, theta_q, rot_q, z_q, r_q, v, omega, rot_dot,
//   z_dot, r_dot, beta_left, beta_right, beta_rot, beta_z, beta_r, e
// SI units (e in mm of filament, cumulative). Numbers are fixed-point without trailing zeros:
// 7 decimals for t, lengths, angles and rates (0.1 µm, 0.1 µrad: far below what an encoder
// count resolves, and enough that FK(q) of the rounded q still matches x, y, z to 1 µm), 6 for
// e (1 nm of filament).
#pragma once

#include <Eigen/Core>
#include <array>
#include <climits>
#include <cstdint>
#include <string>
#include <vector>

#include "mmprint/core/atomic_file.hpp"

namespace mmprint::runtime {

struct TrajectoryRow {
  double t = 0;                                   // [s]
  std::uint64_t line = 0;                         // G-code line (0: none)
  Eigen::Vector3d x_d = Eigen::Vector3d::Zero();  // [m] planned nozzle position
  Eigen::Vector3d x = Eigen::Vector3d::Zero();    // [m] FK of the commanded q
  Eigen::Matrix<double, 6, 1> q = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 5, 1> eta = Eigen::Matrix<double, 5, 1>::Zero();
  std::array<std::uint8_t, 5> beta{128, 128, 128, 128, 128};
  double e_mm = 0;  // [mm] cumulative filament
};

class TrajectoryCsv {
 public:
  static const char* header();  // the header line, without its newline

  // Throws Error if it cannot be created, or would replace one of `inputs` (the files the run
  // reads) or a file that is not a regular one (AtomicFile).
  explicit TrajectoryCsv(const std::string& path, const std::vector<std::string>& inputs = {});
  void add(const TrajectoryRow& row);
  void commit();  // everything written, renamed into place
  std::uint64_t rows() const { return rows_; }
  std::uint64_t bytes() const { return bytes_; }
  const std::string& path() const { return file_.path(); }

 private:
  struct Cell {  // a column's last value (in units of its last digit) and where its text is
    std::int64_t key = INT64_MIN;
    const char* text = nullptr;  // in the buffer (null after a flush)
    std::uint8_t length = 0;
  };
  template <int D>
  static char* cached(char* p, double v, Cell& cell);
  void flush();
  std::array<Cell, 18> cells_{};
  Cell line_cell_;
  AtomicFile file_;
  std::string buffer_;
  std::size_t used_ = 0;
  std::uint64_t rows_ = 0, bytes_ = 0;
};

// Appends v in fixed point rounded to `decimals` (≤ 9) digits after the point, trailing zeros
// dropped, at p; returns the end. "-0" never appears. Falls back to %.17g for |v| ≥ 1e9.
// p needs room for 32 bytes: the digits are stored 8 at a time, past the end.
char* write_fixed(char* p, double v, int decimals);

}  // namespace mmprint::runtime
