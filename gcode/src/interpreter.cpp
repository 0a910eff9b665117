#include "mmprint/gcode/interpreter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "mmprint/core/text.hpp"
#include "mmprint/core/units.hpp"

namespace mmprint::gcode {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;
constexpr double kMaxFeed = 600000.0;  // [mm/min] 10 m/s: beyond it a feed is absurd
// [mm/min] below it a feed is suspect: a centimetre takes ten minutes (slicers write 60 and up)
constexpr double kSlowFeed = 1.0;
// [s] a dwell longer than this is suspect (slicers' dwells are seconds; cooling waits minutes)
constexpr double kLongDwell = 600.0;
constexpr double kMaxE = 1e7;          // [mm] 10 km of filament
constexpr double kMaxDwell = 86400.0;  // [s]
constexpr int kMaxArcTurns = 100;      // G2/G3 P
constexpr double kMaxArcChords = 1e7;  // more chords than this for one arc is absurd

std::string name_of(const Command& c) {
  return c.sub >= 0 ? fmt::format("{}{}.{}", c.letter, c.code, c.sub)
                    : fmt::format("{}{}", c.letter, c.code);
}

std::uint32_t letters_mask(const char* s) {
  std::uint32_t m = 0;
  for (; *s; ++s) m |= 1u << (*s - 'A');
  return m;
}

// The codes a slicer's start and end G-code use that mean nothing to this machine: bed
// levelling, firmware queries, beeps, printer-model checks. Accepted and reported as notes.
bool no_effect_here(const Command& c) {
  if (c.letter == 'G') {
    switch (c.code) {
      case 29:
      case 80:
      case 81:
        return true;  // bed levelling (Marlin, Prusa)
      default:
        return false;
    }
  }
  switch (c.code) {
    case 17:  // enable steppers (they are enabled when moving)
    case 105:
    case 114:
    case 115:
    case 119:  // reports
    case 110:  // set line number (serial hosts)
    case 155:  // temperature auto-report
    case 300:  // beep
    case 420:  // bed levelling state
    case 486:  // object labels for cancelling
    case 500:
    case 501:
    case 502:
    case 503:
    case 504:  // EEPROM
    case 555:  // Prusa print area
    case 593:  // input shaping
    case 862:  // Prusa printer/firmware checks (M862.x)
    case 900:  // linear advance
    case 907:  // stepper currents
    case 141:
    case 191:  // chamber heater (none on this machine)
      return true;
    default:
      return false;
  }
}

// "9m 55s", "1h 2m 3s", "1d 2h 3m 4s" -> seconds.
std::optional<double> parse_duration(std::string_view s) {
  double total = 0;
  bool any = false;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && s[i] == ' ') ++i;
    double v = 0;
    std::size_t j = i;
    while (j < s.size() && s[j] >= '0' && s[j] <= '9') v = v * 10 + (s[j++] - '0');
    if (j == i || j >= s.size()) break;
    switch (s[j]) {
      case 'd':
        total += v * 86400;
        break;
      case 'h':
        total += v * 3600;
        break;
      case 'm':
        total += v * 60;
        break;
      case 's':
        total += v;
        break;
      default:
        return std::nullopt;
    }
    any = true;
    i = j + 1;
  }
  if (!any) return std::nullopt;
  return total;
}

std::optional<double> parse_leading_number(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  double v = 0, scale = 0;
  bool any = false;
  for (; i < s.size(); ++i) {
    const char c = s[i];
    if (c >= '0' && c <= '9') {
      any = true;
      if (scale == 0) {
        v = v * 10 + (c - '0');
      } else {
        v += (c - '0') * scale;
        scale /= 10;
      }
    } else if (c == '.' && scale == 0) {
      scale = 0.1;
    } else {
      break;
    }
  }
  if (!any) return std::nullopt;
  return v;
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

constexpr double kMaxLayerTag = 1e6;  // Cura's ;LAYER:n beyond this is not a layer's number

}  // namespace

bool is_opaque(const Command& c) {
  if (c.sub >= 0) return true;
  if (c.letter == 'T') return false;
  if (c.letter == 'G') {
    switch (c.code) {
      case 0:
      case 1:
      case 2:
      case 3:
      case 4:
      case 10:
      case 11:
      case 17:
      case 18:
      case 19:
      case 20:
      case 21:
      case 28:
      case 90:
      case 91:
      case 92:
        return false;
      default:
        return true;
    }
  }
  switch (c.code) {
    case 18:
    case 73:
    case 82:
    case 83:
    case 84:
    case 104:
    case 106:
    case 107:
    case 109:
    case 112:
    case 140:
    case 190:
    case 201:
    case 203:
    case 204:
    case 205:
    case 207:
    case 208:
    case 220:
    case 221:
    case 400:
      return false;
    default:
      return true;  // M117/M118 included: their argument is text
  }
}

Interpreter::Interpreter(const Config& config, std::string file_name, Options options)
    : config_(config), file_(std::move(file_name)), options_(std::move(options)) {
  max_mm_ = units::m_to_mm(config_.gcode.max_coordinate);
  cos_yaw_ = std::cos(config_.part.yaw);
  sin_yaw_ = std::sin(config_.part.yaw);
  feed_ = units::m_per_s_to_mm_per_min(config_.gcode.default_feed);
  limits_ = config_.motion;
  world_ = to_world(pos_);
  emit_limits();
}

void Interpreter::fail(std::uint32_t column, const std::string& message) const {
  throw InputError({file_, line_, column}, message);
}

void Interpreter::warn(std::uint32_t column, const std::string& message, const std::string& key) {
  if (options_.strict) fail(column, message + " (an error with --strict)");
  if (options_.on_diagnostic)
    options_.on_diagnostic({Diagnostic::Severity::warning, {file_, line_, column}, message, key});
}

void Interpreter::warn_at(std::uint64_t line, std::uint32_t column, const std::string& message,
                          const std::string& key) {
  line_ = line;
  warn(column, message, key);
}

void Interpreter::note(std::uint32_t column, const std::string& message, const std::string& key) {
  if (options_.on_diagnostic)
    options_.on_diagnostic({Diagnostic::Severity::note, {file_, line_, column}, message, key});
}

Eigen::Vector3d Interpreter::to_world(const double p[3]) const {
  const double x = units::mm_to_m(p[0]), y = units::mm_to_m(p[1]), z = units::mm_to_m(p[2]);
  const Eigen::Vector3d& o = config_.part.origin;
  return {o.x() + cos_yaw_ * x - sin_yaw_ * y, o.y() + sin_yaw_ * x + cos_yaw_ * y, o.z() + z};
}

bool Interpreter::e_relative() const {
  switch (e_mode_) {
    case EMode::relative:
      return true;
    case EMode::absolute:
      return false;
    case EMode::follow_xyz:
      return rel_xyz_;
  }
  return false;
}

Item& Interpreter::push(Item::Type type) {
  if (count_ == kQueue) throw std::logic_error("gcode::Interpreter: output queue overflow");
  Item& it = queue_[(head_ + count_) % kQueue];
  ++count_;
  it.type = type;
  return it;
}

Action& Interpreter::push_action(ActionKind kind) {
  Item& it = push(Item::Type::action);
  Action& a = it.action;
  a.kind = kind;
  a.line = line_;
  a.value = 0;
  a.value2 = 0;
  a.index = 0;
  a.heater = Heater::hotend;
  a.wait = false;
  a.inferred = false;
  a.text.clear();
  return a;
}

void Interpreter::emit_limits() { push_action(ActionKind::limits).limits = limits_; }

const Item* Interpreter::next() {
  if (count_ == 0 && arc_.active) emit_arc_chord();
  if (count_ == 0) return nullptr;
  const Item* it = &queue_[head_];
  head_ = (head_ + 1) % kQueue;
  --count_;
  return it;
}

void Interpreter::check_params(const Block& b, const Command& c, const char* allowed,
                               const char* flags_ok) const {
  const std::uint32_t bad = b.mask & ~letters_mask(allowed);
  const std::uint32_t bad_flags = (b.flags & ~letters_mask(flags_ok) & ~bad) | (b.strings & ~bad);
  if (!bad && !bad_flags) return;
  // Report the leftmost offender.
  std::uint32_t best_col = ~0u;
  char best = 0;
  bool is_flag = false;
  for (int L = 0; L < 26; ++L) {
    const std::uint32_t bit = 1u << L;
    if (((bad | bad_flags) & bit) && b.params[L].column < best_col) {
      best_col = b.params[L].column;
      best = static_cast<char>('A' + L);
      is_flag = (bad_flags & bit) != 0;
    }
  }
  if (is_flag)
    fail(best_col, fmt::format("{} needs a number{}", best,
                               (b.strings >> (best - 'A')) & 1u ? ", not a string" : ""));
  if (c.letter == 'G' && (c.code == 2 || c.code == 3) && best == 'K')
    fail(best_col, "K belongs to G18/G19 arcs, which this machine does not support");
  fail(best_col, fmt::format("{} does not take a parameter {}", name_of(c), best));
}

double Interpreter::length_param(const Block& b, char letter) const {
  const double v = b.value(letter) * scale_;
  if (std::abs(v) > max_mm_)
    fail(b.column(letter),
         fmt::format("{} {} mm is absurd: beyond the {} m of gcode.max_coordinate", letter, v,
                     config_.gcode.max_coordinate));
  return v;
}

double Interpreter::feed_param(const Block& b) {
  if (!b.has('F')) return feed_;
  const double f = b.value('F') * scale_;
  if (f < 0)
    fail(b.column('F'),
         fmt::format("F {} is negative: a feed rate must be positive", b.value('F')));
  if (f > kMaxFeed)
    fail(b.column('F'),
         fmt::format("F {} mm/min is absurd (more than {} m/s)", f, kMaxFeed / 60000.0));
  if (f == 0) {
    warn(b.column('F'), "F0 is ignored (as on Marlin): the feed stays at the last one", "F0");
    return feed_;
  }
  if (f < kSlowFeed)
    warn(b.column('F'),
         fmt::format("F{:g} is absurdly slow: a centimetre takes {} (a mistyped feed?)", f,
                     format_duration(10.0 / f * 60.0)),
         "slow feed");
  feed_ = f;
  return feed_;
}

void Interpreter::execute(const Block& b, std::uint64_t line) {
  line_ = line;
  if (b.percent) {
    if (percent_ == Percent::none && !started_) {
      percent_ = Percent::open;
    } else if (percent_ == Percent::open) {
      percent_ = Percent::closed;
    } else if (percent_ == Percent::none) {
      // A '%' after other lines: the end of a program that did not open with one.
      percent_ = Percent::closed;
    }
    return;
  }
  if (!b.comment.empty()) comment(b.comment);
  if (b.command_count > 0 || b.mask != 0) started_ = true;
  if (b.placeholders != 0) {
    for (int L = 0; L < 26; ++L)
      if ((b.placeholders >> L) & 1u)
        warn(b.params[L].column,
             fmt::format("{} is followed by a slicer placeholder the slicer did not replace: "
                         "the word is ignored (Marlin would read {}0, Klipper would stop)",
                         static_cast<char>('A' + L), static_cast<char>('A' + L)),
             "placeholder");
  }
  if (b.command_count == 0) {
    if (b.mask != 0) {
      std::uint32_t col = ~0u;
      for (int L = 0; L < 26; ++L)
        if ((b.mask >> L) & 1u) col = std::min(col, b.params[L].column);
      warn(col, "a line with parameters but no G/M/T command is ignored (as on Marlin)",
           "no command");
    }
    return;
  }
  const Command& first = b.commands[0];
  if (first.letter == 'M') return command_m(b, first);
  if (first.letter == 'T') return command_t(b, first);

  // G line: the modal settings first (units, plane, distance mode), then the one command
  // that uses the parameters.
  const Command* main = nullptr;
  for (int i = 0; i < b.command_count; ++i) {
    const Command& c = b.commands[i];
    const bool modal = c.sub < 0 && (c.code == 17 || c.code == 18 || c.code == 19 || c.code == 20 ||
                                     c.code == 21 || c.code == 90 || c.code == 91);
    if (modal) {
      command_g(b, c);
      continue;
    }
    if (main != nullptr)
      fail(c.column, fmt::format("{} and {} on one line would share their parameters: put them "
                                 "on separate lines",
                                 name_of(*main), name_of(c)));
    main = &c;
  }
  if (main != nullptr) {
    command_g(b, *main);
  } else if (b.mask != 0) {
    // Only modal codes: they take no parameters.
    check_params(b, first, "");
  }
}

void Interpreter::command_g(const Block& b, const Command& c) {
  if (c.sub >= 0) return not_executed(c);
  switch (c.code) {
    case 0:
    case 1:
      return linear(b, c);
    case 2:
    case 3:
      return arc(b, c, c.code == 2);
    case 4: {
      check_params(b, c, "PS");
      double seconds = 0;
      if (b.has('P')) seconds = b.value('P') / 1000.0;
      if (b.has('S')) seconds = b.value('S');
      const char L = b.has('S') ? 'S' : 'P';
      if (seconds < 0) fail(b.column(L), "G4 dwell time is negative");
      if (seconds > kMaxDwell)
        fail(b.column(L), fmt::format("G4 dwell of {} s is absurd (more than a day)", seconds));
      if (seconds > kLongDwell)
        warn(b.column(L), fmt::format("G4 dwell of {} is unusually long", format_duration(seconds)),
             "long dwell");
      push_action(ActionKind::dwell).value = seconds;
      return;
    }
    case 10:
    case 11:
      return firmware_retract(b, c, c.code == 10);
    case 17:
      return;
    case 18:
    case 19:
      fail(c.column, fmt::format("{} selects the {} plane for arcs: this machine only supports "
                                 "G17 (XY) arcs",
                                 name_of(c), c.code == 18 ? "XZ" : "YZ"));
    case 20:
    case 21:
      scale_ = c.code == 20 ? 25.4 : 1.0;
      return;
    case 28:
      return home(b, c);
    case 90:
    case 91:
      rel_xyz_ = c.code == 91;
      e_mode_ = EMode::follow_xyz;  // Marlin: G90/G91 also set E, cancelling M82/M83
      return;
    case 92:
      return set_position(b, c);
    default:
      break;
  }
  not_executed(c);
}

void Interpreter::not_executed(const Command& c) {
  if (no_effect_here(c)) {
    note(c.column, fmt::format("{} has no effect on this machine: skipped", name_of(c)),
         c.sub >= 0 ? fmt::format("{}{}.x", c.letter, c.code) : name_of(c));
    return;
  }
  warn(c.column, fmt::format("unknown command {}: ignored", name_of(c)), name_of(c));
}

void Interpreter::motion_target(const Block& b, double target[3]) const {
  static constexpr char kAxes[3] = {'X', 'Y', 'Z'};
  for (int i = 0; i < 3; ++i) {
    target[i] = pos_[i];
    if (!b.has(kAxes[i])) continue;
    const double v = length_param(b, kAxes[i]);
    target[i] = rel_xyz_ ? pos_[i] + v : v - shift_[i];
    if (std::abs(target[i]) > max_mm_)
      fail(b.column(kAxes[i]), fmt::format("{} goes to {} mm, beyond the {} m of "
                                           "gcode.max_coordinate",
                                           kAxes[i], target[i], config_.gcode.max_coordinate));
  }
}

double Interpreter::filament_change(const Block& b) {
  if (!b.has('E')) return 0.0;
  const double v = b.value('E') * scale_;
  if (std::abs(v) > kMaxE)
    fail(b.column('E'), fmt::format("E {} mm is absurd (more than 10 km of filament)", v));
  double de = 0;
  if (e_relative()) {
    de = v;
    e_logical_ += v;
  } else {
    de = v - e_logical_;
    e_logical_ = v;
  }
  return de;
}

void Interpreter::check_hot(const Block& b, double de) {
  if (de * flow_ <= 0 || hotend_set_ || cold_warned_) return;
  cold_warned_ = true;
  warn(b.column('E'),
       "extrudes with no hotend temperature set (no M104 or M109 with S above 0 before it): "
       "the filament would be pushed into a cold nozzle (said once)",
       "cold_extrusion");
}

void Interpreter::check_extrusion(const Block& b, double de, double xy, double path) const {
  const PrintHeadConfig& head = config_.print_head;
  const double e = de * flow_;  // [mm] what the extruder will push (M221 included)
  if (e == 0) return;
  const double only = units::m_to_mm(head.max_extrude_only_distance);
  if (xy == 0 || e < 0) {  // extrude-only, a retraction, or a wipe that retracts as it goes
    if (std::abs(e) > only)
      fail(b.column('E'),
           fmt::format("{} {:.3f} mm of filament without moving X or Y: more than "
                       "print_head.max_extrude_only_distance ({:g} mm)",
                       e > 0 ? "pushes" : "pulls back", std::abs(e), only));
    return;
  }
  const double d = units::m_to_mm(head.filament_diameter);
  const double filament_area = kPi / 4 * d * d;                               // [mm²]
  const double max_area = head.max_extrude_cross_section * 1e6;               // [mm²]
  const double max_ratio = max_area / filament_area;                          // [mm of E / mm]
  if (e <= units::m_to_mm(head.nozzle_diameter) * max_ratio) return;  // a dab: let it be
  const double area = e / path * filament_area;
  if (area > max_area)
    fail(b.column('E'),
         fmt::format("extrudes a line of {:.3f} mm² ({:.3f} mm of {:g}-mm filament over {:.3f} "
                     "mm): more than print_head.max_extrude_cross_section ({:.3f} mm²) — is the "
                     "file sliced for another nozzle or filament, or its E mode (M82/M83) "
                     "not the one it meant?",
                     area, e, d, path, max_area));
}

void Interpreter::linear(const Block& b, const Command& c) {
  check_params(b, c, "XYZEF");
  double target[3];
  motion_target(b, target);
  const double de = filament_change(b);
  if (de != 0) {
    const double dx = target[0] - pos_[0], dy = target[1] - pos_[1], dz = target[2] - pos_[2];
    check_extrusion(b, de, std::hypot(dx, dy), std::sqrt(dx * dx + dy * dy + dz * dz));
    check_hot(b, de);
  }
  const double feed = feed_param(b);
  if (target[0] == pos_[0] && target[1] == pos_[1] && target[2] == pos_[2] && de == 0) return;
  emit_move(target, units::mm_to_m(de), units::mm_per_min_to_m_per_s(feed) * speed_factor_,
            MoveSource::linear);
}

void Interpreter::emit_move(const double target[3], double de, double feed, MoveSource source) {
  const bool moves = target[0] != pos_[0] || target[1] != pos_[1] || target[2] != pos_[2];
  MoveKind kind = MoveKind::travel;
  if (de > 0)
    kind = moves ? MoveKind::extrude : MoveKind::unretract;
  else if (de < 0)
    kind = MoveKind::retract;

  if (kind == MoveKind::extrude) {
    const double z = target[2];
    // Without slicer tags, a layer starts where extrusion first reaches a new height, at
    // least kMinLayer above the last (so that a helix or a vase spiral is not a layer per
    // chord).
    constexpr double kMinLayer = 0.05;  // [mm]
    if (layer_pending_ || (!layer_tags_ && z > last_extrude_z_ + kMinLayer - 1e-9)) {
      Action& a = push_action(ActionKind::layer_change);
      a.index = ++layer_index_;
      a.value = layer_pending_ ? kNaN : to_world(target).z();
      a.inferred = !layer_pending_;
      layer_pending_ = false;
      last_extrude_z_ = z;
    }
  }

  Item& it = push(Item::Type::move);
  Move& m = it.move;
  m.start = world_;
  for (int i = 0; i < 3; ++i) pos_[i] = target[i];
  world_ = to_world(pos_);
  m.end = world_;
  m.de = de;
  e_total_ += de;
  m.e = e_total_;
  m.feed = feed;
  m.accel = kind == MoveKind::extrude  ? limits_.accel_print
            : kind == MoveKind::travel ? limits_.accel_travel
                                       : (moves ? limits_.accel_print : limits_.accel_retract);
  m.flow = flow_;
  m.line = line_;
  m.extruder = static_cast<std::uint8_t>(tool_);
  m.kind = kind;
  m.source = source;
}

void Interpreter::arc(const Block& b, const Command& c, bool cw) {
  check_params(b, c, "XYZEFIJRP");
  const bool has_r = b.has('R');
  const bool has_ij = b.has('I') || b.has('J');
  if (has_r && has_ij) fail(b.column('R'), "an arc takes either R or I/J, not both");
  if (!has_r && !has_ij)
    fail(c.column, fmt::format("{} needs I/J (centre) or R (radius)", name_of(c)));

  double target[3];
  motion_target(b, target);
  int turns = 0;
  if (b.has('P')) {
    const double p = b.value('P');
    if (p < 0 || p != std::floor(p) || p > kMaxArcTurns)
      fail(b.column('P'),
           fmt::format("P (extra full turns) must be a whole number from 0 to {}", kMaxArcTurns));
    turns = static_cast<int>(p);
  }
  const double de = filament_change(b);
  const double feed = feed_param(b);
  const double tol = units::m_to_mm(config_.gcode.arc_tolerance);

  const double sx = pos_[0], sy = pos_[1];
  const double ex = target[0], ey = target[1];
  double cx = 0, cy = 0;
  if (has_r) {
    // Centre from the radius: on the chord's perpendicular bisector, at distance h from its
    // midpoint; R < 0 selects the arc longer than half a circle (Marlin, LinuxCNC).
    const double r = length_param(b, 'R');
    const double hx = (ex - sx) / 2, hy = (ey - sy) / 2;
    const double half = std::hypot(hx, hy);
    if (half == 0)
      fail(b.column('R'),
           "an R arc needs an end point different from its start (a full circle "
           "needs I/J)");
    if (std::abs(r) < half - tol)
      fail(b.column('R'), fmt::format("R {} mm is shorter than half the chord ({} mm): no circle "
                                      "joins the two points",
                                      std::abs(r), half));
    const double h = std::sqrt(std::max(0.0, r * r - half * half));
    const double side = (cw != (r < 0)) ? -1.0 : 1.0;
    cx = sx + hx - hy / half * side * h;
    cy = sy + hy + hx / half * side * h;
  } else {
    const double i = b.has('I') ? length_param(b, 'I') : 0.0;
    const double j = b.has('J') ? length_param(b, 'J') : 0.0;
    if (i == 0 && j == 0)
      fail(b.column(b.has('I') ? 'I' : 'J'), "I and J are both zero: the arc has no radius");
    cx = sx + i;
    cy = sy + j;
  }
  const double r0 = std::hypot(sx - cx, sy - cy);
  const double r1 = std::hypot(ex - cx, ey - cy);
  if (!has_r && std::abs(r1 - r0) > tol)
    fail(c.column, fmt::format("the end point is {:.4f} mm off the circle (radius {:.4f} mm at the "
                               "start, {:.4f} mm at the end; tolerance {} mm)",
                               std::abs(r1 - r0), r0, r1, tol));

  // Swept angle, counter-clockwise positive; start == end is a full circle.
  const double a0 = std::atan2(sy - cy, sx - cx);
  const double a1 = std::atan2(ey - cy, ex - cx);
  double sweep = a1 - a0;
  const bool closed = std::abs(ex - sx) < 1e-9 && std::abs(ey - sy) < 1e-9;
  if (cw) {
    if (sweep >= 0) sweep -= 2 * kPi;
    if (closed || sweep < -2 * kPi) sweep = -2 * kPi;
  } else {
    if (sweep <= 0) sweep += 2 * kPi;
    if (closed || sweep > 2 * kPi) sweep = 2 * kPi;
  }
  if (!closed && std::abs(std::abs(sweep) - 2 * kPi) < 1e-12) sweep = 0;  // numerically tiny arc
  sweep += (cw ? -2 * kPi : 2 * kPi) * turns;

  // Chords of a circle of radius r with sagitta s span 2·acos(1 − s/r); a quarter turn at most.
  const double rmax = std::max(r0, r1);
  double theta_max = kPi / 2;
  if (tol < rmax) theta_max = std::min(theta_max, 2 * std::acos(1 - tol / rmax));
  const double chords = std::max(1.0, std::ceil(std::abs(sweep) / theta_max - 1e-9));
  if (chords > kMaxArcChords)
    fail(c.column, fmt::format("this arc would need {:.3g} chords (radius {:.1f} mm, tolerance {} "
                               "mm): more than {:g} is absurd",
                               chords, rmax, tol, kMaxArcChords));
  const auto n = static_cast<std::uint64_t>(chords);
  if (de != 0) {  // the whole arc at once: its chords share its cross-section
    const double around = std::abs(sweep) * (r0 + r1) / 2;
    check_extrusion(b, de, around, std::hypot(around, target[2] - pos_[2]));
    check_hot(b, de);
  }

  arc_.active = true;
  arc_.cx = cx;
  arc_.cy = cy;
  arc_.a0 = a0;
  arc_.sweep = sweep;
  arc_.r0 = r0;
  arc_.r1 = r1;
  arc_.z0 = pos_[2];
  arc_.dz = target[2] - pos_[2];
  for (int k = 0; k < 3; ++k) arc_.end[k] = target[k];
  arc_.de = units::mm_to_m(de);
  arc_.e0 = e_total_;
  arc_.n = n;
  arc_.k = 0;
  arc_.line = line_;
  arc_.feed = units::mm_per_min_to_m_per_s(feed) * speed_factor_;
}

void Interpreter::emit_arc_chord() {
  Arc& a = arc_;
  const std::uint64_t k = ++a.k;
  double p[3];
  double de;
  if (k >= a.n) {
    for (int i = 0; i < 3; ++i) p[i] = a.end[i];
    de = a.e0 + a.de - e_total_;  // the remainder: the arc's filament adds up exactly
    a.active = false;
  } else {
    const double t = static_cast<double>(k) / static_cast<double>(a.n);
    const double ang = a.a0 + a.sweep * t;
    const double r = a.r0 + (a.r1 - a.r0) * t;
    p[0] = a.cx + r * std::cos(ang);
    p[1] = a.cy + r * std::sin(ang);
    p[2] = a.z0 + a.dz * t;
    de = a.de / static_cast<double>(a.n);
  }
  const std::uint64_t saved = line_;
  line_ = a.line;
  emit_move(p, de, a.feed, MoveSource::arc);  // queues the chord (and maybe a layer change)
  line_ = saved;
}

void Interpreter::home(const Block& b, const Command& c) {
  check_params(b, c, "XYZWOLR", "XYZWOLR");
  const bool any = b.has('X') || b.has('Y') || b.has('Z');
  double target[3] = {pos_[0], pos_[1], pos_[2]};
  for (int i = 0; i < 3; ++i) {
    if (any && !b.has("XYZ"[i])) continue;
    target[i] = 0;  // machine zero, as a Cartesian printer homed at its minimum
    shift_[i] = 0;  // homing clears the G92 shift of the axis (Marlin)
  }
  // Emitted even when already there: homing is an event of the job, not only a displacement.
  emit_move(target, 0.0, config_.gcode.default_feed, MoveSource::home);
}

void Interpreter::set_position(const Block& b, const Command& c) {
  check_params(b, c, "XYZE");
  for (int i = 0; i < 3; ++i) {
    const char L = "XYZ"[i];
    if (b.has(L)) shift_[i] = length_param(b, L) - pos_[i];
  }
  if (b.has('E')) {
    const double v = b.value('E') * scale_;
    if (std::abs(v) > kMaxE) fail(b.column('E'), fmt::format("E {} mm is absurd", v));
    e_logical_ = v;
  }
}

void Interpreter::firmware_retract(const Block& b, const Command& c, bool retract) {
  if (retract && (b.has('P') || b.has('L') || b.has('R')))
    fail(c.column,
         "G10 with P/L/R sets tool offsets or temperatures (LinuxCNC, "
         "RepRapFirmware): not supported; Marlin's G10 [S1] retracts");
  check_params(b, c, retract ? "S" : "");
  const FirmwareRetraction& fw = config_.gcode.retraction;
  if (retract) {
    if (retracted_) return;  // Marlin: already retracted
    const bool swap = b.has('S') && b.value('S') > 0;
    const double len = swap ? fw.swap_length : fw.length;
    emit_move(pos_, -len, fw.speed, MoveSource::firmware_retract);
    retracted_ = true;
    retracted_by_ = len;
    retracted_swap_ = swap;
    if (fw.zlift > 0) {
      double up[3] = {pos_[0], pos_[1], pos_[2] + units::m_to_mm(fw.zlift)};
      emit_move(up, 0.0, limits_.max_velocity_z, MoveSource::firmware_retract);
      lifted_by_ = units::m_to_mm(fw.zlift);
    }
  } else {
    if (!retracted_) return;  // Marlin: nothing to undo
    if (lifted_by_ > 0) {
      double down[3] = {pos_[0], pos_[1], pos_[2] - lifted_by_};
      emit_move(down, 0.0, limits_.max_velocity_z, MoveSource::firmware_retract);
      lifted_by_ = 0;
    }
    emit_move(pos_, retracted_by_ + (retracted_swap_ ? swap_extra_ : fw.unretract_extra),
              fw.unretract_speed, MoveSource::firmware_retract);
    retracted_ = false;
  }
}

void Interpreter::command_t(const Block& b, const Command& c) {
  check_params(b, c, "");
  if (c.sub >= 0) fail(c.column, fmt::format("bad tool number {}", name_of(c)));
  if (c.code >= config_.gcode.extruders)
    fail(c.column,
         fmt::format("tool T{} does not exist: this machine has {} extruder{} "
                     "(gcode.extruders)",
                     c.code, config_.gcode.extruders, config_.gcode.extruders == 1 ? "" : "s"));
  if (c.code == tool_) return;
  tool_ = c.code;
  push_action(ActionKind::tool_change).index = tool_;
}

void Interpreter::command_m(const Block& b, const Command& c) {
  const auto tool_index = [&](char letter) {
    if (!b.has(letter)) return tool_;
    const double t = b.value(letter);
    if (t < 0 || t != std::floor(t) || t >= config_.gcode.extruders)
      fail(b.column(letter),
           fmt::format("tool {} does not exist: this machine has {} "
                       "extruder{} (gcode.extruders)",
                       t, config_.gcode.extruders, config_.gcode.extruders == 1 ? "" : "s"));
    return static_cast<int>(t);
  };
  const auto percent = [&](char letter, double lo, double hi) {
    const double v = b.value(letter);
    if (!(v >= lo && v <= hi))
      fail(b.column(letter),
           fmt::format("{} {}{}: {} must be from {} to {}", name_of(c), letter, v, letter, lo, hi));
    return v;
  };
  const auto temperature = [&](Heater heater, bool wait) {
    const char L = b.has('S') ? 'S' : (b.has('R') ? 'R' : 0);
    double t = kNaN;  // no S/R: wait for the target already set
    if (L) {
      t = b.value(L);
      const double max = heater == Heater::bed ? config_.gcode.max_bed_temperature
                                               : config_.gcode.max_hotend_temperature;
      if (t < 0) fail(b.column(L), fmt::format("temperature {} °C is negative", t));
      if (t > max)
        fail(b.column(L), fmt::format("{} °C is above this machine's {} limit of {} °C "
                                      "(gcode.max_{}_temperature)",
                                      t, heater == Heater::bed ? "bed" : "hotend", max,
                                      heater == Heater::bed ? "bed" : "hotend"));
      if (heater == Heater::hotend) hotend_set_ = t > 0;
    } else if (!wait) {
      return;  // M104/M140 without S: nothing to set
    }
    Action& a = push_action(ActionKind::temperature);
    a.heater = heater;
    a.index = heater == Heater::hotend ? tool_index('T') : 0;
    a.value = t;
    a.wait = wait;
  };

  if (c.sub >= 0) {
    return not_executed(c);
  }
  switch (c.code) {
    case 82:
    case 83:
      check_params(b, c, "");
      e_mode_ = c.code == 83 ? EMode::relative : EMode::absolute;
      return;
    case 104:
      check_params(b, c, "STBF", "F");
      return temperature(Heater::hotend, false);
    case 109:
      check_params(b, c, "SRTBF", "F");
      return temperature(Heater::hotend, true);
    case 140:
      check_params(b, c, "SI");
      return temperature(Heater::bed, false);
    case 190:
      check_params(b, c, "SRI");
      return temperature(Heater::bed, true);
    case 106:
    case 107: {
      check_params(b, c, c.code == 106 ? "SPT" : "P");
      double s = c.code == 106 ? 255.0 : 0.0;
      if (c.code == 106 && b.has('S')) s = percent('S', 0, 255);
      int index = 0;
      if (b.has('P')) index = static_cast<int>(percent('P', 0, 7));
      Action& a = push_action(ActionKind::fan);
      a.index = index;
      a.value = s / 255.0;
      return;
    }
    case 73: {
      check_params(b, c, "PRQSCD");
      if (!b.has('P') && !b.has('R')) return;  // silent-mode (Q/S) and change (C/D) figures only
      Action& a = push_action(ActionKind::progress);
      a.value = b.has('P') ? percent('P', 0, 100) : -1.0;
      a.value2 = b.has('R') ? percent('R', 0, 1e6) * 60.0 : -1.0;
      return;
    }
    case 18:
    case 84: {
      check_params(b, c, "XYZES", "XYZE");
      Action& a = push_action(ActionKind::motors_off);
      a.value = kNaN;
      if (b.has('S') && !(b.has('X') || b.has('Y') || b.has('Z') || b.has('E')))
        a.value = percent('S', 0, kMaxDwell);  // sets the idle timeout instead
      return;
    }
    case 112:
      check_params(b, c, "");
      push_action(ActionKind::emergency_stop);
      halted_ = true;
      return;
    case 117:
    case 118: {
      Action& a = push_action(ActionKind::message);
      a.text.assign(b.text);
      return;
    }
    case 400:
      check_params(b, c, "");
      push_action(ActionKind::sync);
      return;
    case 201:
    case 203:
    case 204:
    case 205:
    case 207:
    case 208:
    case 220:
    case 221:
      return set_limits(b, c);
    default:
      break;
  }
  not_executed(c);
}

void Interpreter::set_limits(const Block& b, const Command& c) {
  const MotionLimits& machine = config_.motion;
  // A value from the file in `unit` (mm/s, mm/s², mm or mm/min; scaled by G20), capped at
  // the machine's own limit.
  const auto capped = [&](char L, double machine_max, const char* key, const char* unit,
                          double per = 1.0) {
    const double v = b.value(L) * scale_ * units::mm * per;
    if (v < 0) fail(b.column(L), fmt::format("{} {} is negative", name_of(c), L));
    // A zero speed or acceleration limit would stop the machine for good; a zero junction
    // deviation or minimum feed is a legitimate setting.
    if (v == 0 && c.code != 205)
      fail(b.column(L),
           fmt::format("{} {}0 would stop the machine: the value must be positive", name_of(c), L));
    if (v > machine_max) {
      const double shown = machine_max / units::mm / per;
      warn(b.column(L),
           fmt::format("{} {}{} asks for {:g} {}, above this machine's {:g} {} ({}): using {:g}",
                       name_of(c), L, b.value(L), v / units::mm / per, unit, shown, unit, key,
                       shown),
           fmt::format("{} {} capped", name_of(c), L));
      return machine_max;
    }
    return v;
  };
  // M201/M203: X and Y share the horizontal limit (the smaller of the two wins).
  using Field = double MotionLimits::*;
  const auto per_axis = [&](Field xy, Field z, Field e, const std::string& key, const char* unit) {
    check_params(b, c, "XYZET");
    if (b.has('X') || b.has('Y')) {
      double v = machine.*xy;
      for (const char L : {'X', 'Y'})
        if (b.has(L)) v = std::min(v, capped(L, machine.*xy, (key + ".xy").c_str(), unit));
      limits_.*xy = v;
    }
    if (b.has('Z')) limits_.*z = capped('Z', machine.*z, (key + ".z").c_str(), unit);
    if (b.has('E')) limits_.*e = capped('E', machine.*e, (key + ".e").c_str(), unit);
  };
  switch (c.code) {
    case 201:  // max acceleration per axis [mm/s²]
      per_axis(&MotionLimits::max_accel_xy, &MotionLimits::max_accel_z, &MotionLimits::max_accel_e,
               "motion.max_acceleration", "mm/s²");
      break;
    case 203:  // max feed per axis [mm/s]
      per_axis(&MotionLimits::max_velocity_xy, &MotionLimits::max_velocity_z,
               &MotionLimits::max_velocity_e, "motion.max_velocity", "mm/s");
      break;
    case 204:  // accelerations in use [mm/s²]
      check_params(b, c, "PRTS");
      if (b.has('S'))
        limits_.accel_print = limits_.accel_travel =
            capped('S', machine.max_accel_xy, "motion.max_acceleration.xy", "mm/s²");
      if (b.has('P'))
        limits_.accel_print =
            capped('P', machine.max_accel_xy, "motion.max_acceleration.xy", "mm/s²");
      if (b.has('T'))
        limits_.accel_travel =
            capped('T', machine.max_accel_xy, "motion.max_acceleration.xy", "mm/s²");
      if (b.has('R'))
        limits_.accel_retract =
            capped('R', machine.max_accel_e, "motion.max_acceleration.e", "mm/s²");
      break;
    case 205:  // junction deviation [mm], minimum feeds [mm/s], jerk [mm/s]
      check_params(b, c, "XYZEJSTB");
      if (b.has('J'))
        limits_.junction_deviation =
            capped('J', machine.junction_deviation, "motion.junction_deviation", "mm");
      if (b.has('S'))
        limits_.min_feed_print =
            capped('S', machine.max_velocity_xy, "motion.max_velocity.xy", "mm/s");
      if (b.has('T'))
        limits_.min_feed_travel =
            capped('T', machine.max_velocity_xy, "motion.max_velocity.xy", "mm/s");
      if ((b.has('X') || b.has('Y') || b.has('Z') || b.has('E') || b.has('B')) && !jerk_noted_) {
        note(c.column,
             "M205 X/Y/Z/E (jerk) and B: the planner limits corners by junction "
             "deviation instead",
             "M205 jerk");
        jerk_noted_ = true;
      }
      break;
    case 207: {  // firmware retraction: S length [mm], F feed [mm/min], Z lift [mm], W swap
      check_params(b, c, "SFZW");
      FirmwareRetraction& fw = config_.gcode.retraction;
      if (b.has('S')) fw.length = units::mm_to_m(std::clamp(length_param(b, 'S'), 0.0, 100.0));
      if (b.has('W')) fw.swap_length = units::mm_to_m(std::clamp(length_param(b, 'W'), 0.0, 500.0));
      if (b.has('Z')) fw.zlift = units::mm_to_m(std::clamp(length_param(b, 'Z'), 0.0, 100.0));
      if (b.has('F'))
        fw.speed =
            capped('F', machine.max_velocity_e, "motion.max_velocity.e", "mm/min", 1.0 / 60.0);
      return;
    }
    case 208: {  // firmware unretraction: S extra [mm], F feed [mm/min]
      check_params(b, c, "SFWR");
      FirmwareRetraction& fw = config_.gcode.retraction;
      if (b.has('S'))
        fw.unretract_extra = units::mm_to_m(std::clamp(length_param(b, 'S'), -100.0, 100.0));
      if (b.has('W')) swap_extra_ = units::mm_to_m(std::clamp(length_param(b, 'W'), -100.0, 100.0));
      if (b.has('F'))
        fw.unretract_speed =
            capped('F', machine.max_velocity_e, "motion.max_velocity.e", "mm/min", 1.0 / 60.0);
      return;
    }
    case 220:  // speed factor [%]
      check_params(b, c, "SBR", "BR");
      if (b.has('S')) {
        const double v = b.value('S');
        if (!(v >= 1 && v <= 1000)) fail(b.column('S'), "M220 S (speed factor) must be 1..1000 %");
        speed_factor_ = v / 100.0;
      }
      return;
    case 221:  // flow factor [%]
      check_params(b, c, "ST");
      if (b.has('S')) {
        const double v = b.value('S');
        if (!(v >= 1 && v <= 1000)) fail(b.column('S'), "M221 S (flow factor) must be 1..1000 %");
        flow_ = v / 100.0;
      }
      return;
    default:
      return;
  }
  emit_limits();
}

void Interpreter::comment(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  s.remove_prefix(i);
  if (s.empty()) return;
  switch (s[0]) {
    case 'L':
      if (starts_with(s, "LAYER:")) {  // Cura: ;LAYER:n
        layer_tags_ = true;
        Action& a = push_action(ActionKind::layer_change);
        // Raft layers count below zero (";LAYER:-2"); the number is Cura's own.
        const bool below = s.size() > 6 && s[6] == '-';
        // A number no part has (beyond a million layers: the fuzzer's 2e19) counts on as an
        // untagged layer would, rather than overflowing the index.
        const auto n = parse_leading_number(s.substr(below ? 7 : 6));
        const bool usable = n && *n <= kMaxLayerTag;
        layer_index_ = usable ? static_cast<int>(below ? -*n : *n) : layer_index_ + 1;
        a.index = layer_index_;
        a.value = kNaN;
        layer_pending_ = false;
      } else if (s == "LAYER_CHANGE") {       // PrusaSlicer: ;LAYER_CHANGE then ;Z:
        if (!layer_tags_) layer_index_ = -1;  // tags take over from inferred layers
        layer_tags_ = true;
        layer_pending_ = true;
      }
      return;
    case 'Z':
      if (layer_pending_ && starts_with(s, "Z:")) {
        if (auto z = parse_leading_number(s.substr(2))) {
          double p[3] = {0, 0, *z - shift_[2]};
          Action& a = push_action(ActionKind::layer_change);
          a.index = ++layer_index_;
          a.value = to_world(p).z();
          layer_pending_ = false;
        }
      }
      return;
    case 'T':
      if (starts_with(s, "TYPE:")) {
        push_action(ActionKind::feature).text.assign(s.substr(5));
      } else if (starts_with(s, "TIME_ELAPSED:")) {  // Cura
        if (auto t = parse_leading_number(s.substr(13)); t && cura_total_time_ > 0) {
          Action& a = push_action(ActionKind::progress);
          a.value = std::min(100.0, 100.0 * *t / cura_total_time_);
          a.value2 = std::max(0.0, cura_total_time_ - *t);
        }
      } else if (starts_with(s, "TIME:")) {
        // CuraEngine writes 6666 as a placeholder that the Cura application replaces; a
        // file sliced by CuraEngine alone keeps it.
        if (auto t = parse_leading_number(s.substr(5)); t && *t != 6666) {
          cura_total_time_ = *t;
          info_.estimated_time = *t;
        }
      }
      return;
    case 'F':
      if (starts_with(s, "Filament used:")) {  // Cura: ";Filament used: 1.234m"
        if (auto f = parse_leading_number(s.substr(14)); f && *f > 0) info_.filament = *f;
      }
      return;
    case 'E':
      if (s == "End of Gcode" && footer_ == Footer::cura) footer_seen_ = true;
      return;
    case 'G':
      if (starts_with(s, "Generated with ") && info_.generator.empty()) {
        info_.generator = std::string(s.substr(15));
        if (starts_with(s.substr(15), "Cura")) footer_ = Footer::cura;
      }
      return;
    case 'g':
      if (starts_with(s, "generated by ") && info_.generator.empty()) {
        std::string_view g = s.substr(13);
        if (const std::size_t on = g.find(" on "); on != std::string_view::npos)
          g = g.substr(0, on);
        info_.generator = std::string(g);
        if (starts_with(g, "PrusaSlicer")) footer_ = Footer::prusa;
        if (starts_with(g, "Slic3r")) footer_ = Footer::slic3r;
      }
      return;
    case 'e':
      if (starts_with(s, "estimated printing time (normal mode) = ")) {
        if (auto t = parse_duration(s.substr(40))) info_.estimated_time = *t;
      }
      return;
    case 'f':
      if (starts_with(s, "filament used [mm] = ")) {  // PrusaSlicer
        if (auto f = parse_leading_number(s.substr(21))) info_.filament = units::mm_to_m(*f);
      } else if (starts_with(s, "filament used = ")) {  // Slic3r: "532.2mm (1.3cm3)"
        if (auto f = parse_leading_number(s.substr(16))) info_.filament = units::mm_to_m(*f);
        if (footer_ == Footer::slic3r) footer_seen_ = true;
      }
      return;
    case 'p':
      if (s == "prusaslicer_config = end" && footer_ == Footer::prusa) footer_seen_ = true;
      return;
    default:
      return;
  }
}

void Interpreter::finish(std::uint64_t last_line) {
  line_ = last_line;
  if (percent_ == Percent::open)
    fail(1, "the file opens with '%' but ends without the closing '%': it looks truncated");
  if (footer_ != Footer::none && !footer_seen_) {
    const char* what = footer_ == Footer::prusa  ? "'; prusaslicer_config = end'"
                       : footer_ == Footer::cura ? "';End of Gcode'"
                                                 : "the '; filament used =' summary";
    fail(1, fmt::format("the file ends before {}, which {} always writes at the end: it looks "
                        "truncated",
                        what, info_.generator));
  }
}

}  // namespace mmprint::gcode
