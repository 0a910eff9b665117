#include "mmprint/runtime/moves_csv.hpp"

#include <cmath>
#include <iterator>

#include "mmprint/core/units.hpp"

namespace mmprint::runtime {

namespace {
// Rounds away the noise below the printed precision so that no "-0.000000000" appears.
inline double clean(double v, double quantum) { return std::abs(v) < quantum / 2 ? 0.0 : v; }
}  // namespace

MovesCsv::MovesCsv(const std::string& path, const std::vector<std::string>& inputs)
    : file_(path, inputs) {
  buffer_.append(std::string_view("line,kind,x,y,z,e,feed\n"));
}

void MovesCsv::add(const Move& m) {
  fmt::format_to(std::back_inserter(buffer_), "{},{},{:.9f},{:.9f},{:.9f},{:.6f},{:.6f}\n", m.line,
                 to_string(m.kind), clean(m.end.x(), 1e-9), clean(m.end.y(), 1e-9),
                 clean(m.end.z(), 1e-9), clean(units::m_to_mm(m.e), 1e-6), m.feed);
  if (buffer_.size() > (1 << 16)) flush();
}

void MovesCsv::commit() {
  flush();
  file_.commit();
}

void MovesCsv::flush() {
  file_.write(std::string_view(buffer_.data(), buffer_.size()));
  buffer_.clear();
}

}  // namespace mmprint::runtime
