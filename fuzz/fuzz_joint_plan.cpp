// libFuzzer target: the joint-space trajectory files of `mmprint dry-run`. Bad input must end
// in mmprint::InputError; an accepted file must sample to finite coordinates within its strokes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "mmprint/core/error.hpp"
#include "mmprint/runtime/joint_plan.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const mmprint::Config config = mmprint::default_config();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    mmprint::planner::JointTrajectory t = mmprint::runtime::parse_joint_plan(text, "fuzz.yaml", config);
    mmprint::planner::JointSample s;
    const mmprint::JointLimits& L = config.limits;
    for (int i = 0; i < 2000 && t.next(s); ++i) {  // the first 20 s
      if (!s.q.allFinite() || !s.eta.allFinite()) std::abort();
      if (s.q[3] < L.rot_q[0] - 1e-9 || s.q[3] > L.rot_q[1] + 1e-9) std::abort();
      if (s.q[5] < L.r_q[0] - 1e-9 || s.q[5] > L.r_q[1] + 1e-9) std::abort();
    }
  } catch (const mmprint::InputError&) {
  }
  return 0;
}
