#include "mmprint/core/job.hpp"

namespace mmprint {

std::string_view to_string(MoveKind kind) {
  switch (kind) {
    case MoveKind::travel:
      return "travel";
    case MoveKind::extrude:
      return "extrude";
    case MoveKind::retract:
      return "retract";
    case MoveKind::unretract:
      return "unretract";
  }
  return "?";
}

std::string_view to_string(ActionKind kind) {
  switch (kind) {
    case ActionKind::dwell:
      return "dwell";
    case ActionKind::temperature:
      return "temperature";
    case ActionKind::fan:
      return "fan";
    case ActionKind::message:
      return "message";
    case ActionKind::emergency_stop:
      return "emergency_stop";
    case ActionKind::progress:
      return "progress";
    case ActionKind::layer_change:
      return "layer_change";
    case ActionKind::feature:
      return "feature";
    case ActionKind::tool_change:
      return "tool_change";
    case ActionKind::motors_off:
      return "motors_off";
    case ActionKind::sync:
      return "sync";
    case ActionKind::limits:
      return "limits";
  }
  return "?";
}

}  // namespace mmprint
