#include "mmprint/runtime/joint_plan.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "mmprint/core/error.hpp"

namespace mmprint::runtime {

namespace {

SourceLocation where(const std::string& file, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return {file, static_cast<std::uint64_t>(m.line + 1), static_cast<std::uint32_t>(m.column + 1)};
}

double number(const std::string& file, const YAML::Node& n, const std::string& key) {
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    throw InputError(where(file, n), fmt::format("{}: expected a number", key));
  return v;
}

// A day: a piece longer than that is a typing mistake (and a CSV of 8.6 M rows a day).
constexpr double kMaxPiece = 86400;

std::string key(const std::string& file, const YAML::Node& n) {
  if (!n.IsScalar()) throw InputError(where(file, n), "expected a key name");
  return n.Scalar();
}

bool has_extension(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot == std::string::npos) return false;
  const std::string ext = path.substr(dot);
  return ext == ".yaml" || ext == ".yml";
}

}  // namespace

bool is_joint_plan_file(const std::string& path) { return has_extension(path); }

planner::JointTrajectory load_joint_plan(const std::string& file, const Config& c) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open the file", file));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_joint_plan(ss.str(), file, c);
}

planner::JointTrajectory parse_joint_plan(const std::string& text, const std::string& file,
                                          const Config& c) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError({file, static_cast<std::uint64_t>(e.mark.line + 1),
                      static_cast<std::uint32_t>(e.mark.column + 1)},
                     e.msg);
  }
  if (!root.IsMap()) throw InputError({file, 1, 1}, "expected a mapping with `pieces:`");
  for (const auto& kv : root) {
    const std::string k = key(file, kv.first);
    if (k != "trajectory" && k != "start" && k != "pieces")
      throw InputError(where(file, kv.first),
                       fmt::format("unknown key '{}' (expected trajectory, start, pieces)", k));
  }
  if (root["trajectory"] &&
      (!root["trajectory"].IsScalar() || root["trajectory"].Scalar() != "joint-space"))
    throw InputError(where(file, root["trajectory"]), "trajectory: only 'joint-space' is known");

  Eigen::Matrix<double, 6, 1> q;
  q << c.platform.initial_pose[0], c.platform.initial_pose[1], c.platform.initial_pose[2],
      c.platform.initial_arm[0], c.platform.initial_arm[1], c.platform.initial_arm[2];
  if (const YAML::Node s = root["start"]) {
    if (!s.IsMap()) throw InputError(where(file, s), "start: expected a mapping of coordinates");
    static const char* names[6] = {"x_q", "y_q", "theta_q", "rot_q", "z_q", "r_q"};
    for (const auto& kv : s) {
      const std::string k = key(file, kv.first);
      int i = 0;
      while (i < 6 && k != names[i]) ++i;
      if (i == 6)
        throw InputError(where(file, kv.first),
                         fmt::format("start: unknown coordinate '{}' (x_q, y_q, theta_q, rot_q, "
                                     "z_q, r_q)",
                                     k));
      q[i] = number(file, kv.second, "start." + k);
      if (std::abs(q[i]) > 1e6)
        throw InputError(where(file, kv.second), fmt::format("start.{}: {} is absurd", k, q[i]));
    }
    const JointLimits& L = c.limits;
    const double* strokes[3] = {L.rot_q, L.z_q, L.r_q};
    for (int k = 0; k < 3; ++k)
      if (q[3 + k] < strokes[k][0] || q[3 + k] > strokes[k][1])
        throw InputError(where(file, s),
                         fmt::format("start: {} = {} is outside its stroke [{}, {}]", names[3 + k],
                                     q[3 + k], strokes[k][0], strokes[k][1]));
  }

  const YAML::Node list = root["pieces"];
  if (!list || !list.IsSequence() || list.size() == 0)
    throw InputError(where(file, list ? list : root), "pieces: expected a list of pieces");
  std::vector<planner::JointPiece> pieces;
  std::vector<SourceLocation> at;
  for (const YAML::Node& n : list) {
    if (!n.IsMap()) throw InputError(where(file, n), "a piece: expected a mapping");
    planner::JointPiece p;
    p.line = where(file, n).line;
    bool has_duration = false;
    for (const auto& kv : n) {
      const std::string k = key(file, kv.first);
      const double v = number(file, kv.second, k);
      if (k == "duration" || k == "hold") {
        if (has_duration)
          throw InputError(where(file, kv.first), "give either duration or hold, once");
        if (!(v > 0 && v <= kMaxPiece))
          throw InputError(where(file, kv.second),
                           fmt::format("{}: must be above 0 s and at most {:g} s", k, kMaxPiece));
        p.duration = v;
        has_duration = true;
      } else if (k == "forward") {
        p.forward = v;
      } else if (k == "turn") {
        p.turn = v;
      } else if (k == "rot_q") {
        p.rot = v;
      } else if (k == "z_q") {
        p.z = v;
      } else if (k == "r_q") {
        p.r = v;
      } else {
        throw InputError(
            where(file, kv.first),
            fmt::format("unknown key '{}' (duration, hold, forward, turn, rot_q, z_q, r_q)", k));
      }
    }
    if (!has_duration) throw InputError(where(file, n), "a piece needs a duration (or hold)");
    if (n["hold"] && (p.forward != 0 || p.turn != 0 || p.rot != 0 || p.z != 0 || p.r != 0))
      throw InputError(where(file, n), "a hold moves nothing: use duration for a motion");
    pieces.push_back(p);
    at.push_back(where(file, n));
  }
  planner::JointTrajectory traj(q, std::move(pieces), c.control.rate_hz);
  const auto bad = traj.check(c.limits);
  if (!bad.empty()) throw InputError(at[bad.front().piece], bad.front().what);
  return traj;
}

}  // namespace mmprint::runtime
