#include "mmprint/runtime/diagnostics.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace mmprint::runtime {

void DiagnosticLog::add(const gcode::Diagnostic& d) {
  const bool warning = d.severity == gcode::Diagnostic::Severity::warning;
  (warning ? warnings_ : notes_)++;
  const std::string key = (warning ? "w:" : "n:") + d.key;
  auto it = groups_.find(key);
  if (it == groups_.end()) {
    if (groups_.size() >= kKindsKept) {
      ++dropped_;
      return;
    }
    it = groups_.emplace(key, Group{d, 0, {}, groups_.size()}).first;
  }
  Group& g = it->second;
  ++g.count;
  if (g.lines.size() < kLinesKept) g.lines.push_back(d.where.line);
}

std::vector<std::string> DiagnosticLog::warning_lines() const {
  std::vector<const Group*> ws;
  for (const auto& [key, g] : groups_)
    if (g.first.severity == gcode::Diagnostic::Severity::warning) ws.push_back(&g);
  std::sort(ws.begin(), ws.end(), [](auto* a, auto* b) { return a->order < b->order; });
  std::vector<std::string> out;
  for (const Group* g : ws) {
    std::string s = fmt::format("{}: warning: {}", to_string(g->first.where), g->first.message);
    if (g->count > 1) {
      s += fmt::format(" ({} times: lines {}", g->count, fmt::join(g->lines, ", "));
      s += g->count > g->lines.size() ? ", ...)" : ")";
    }
    out.push_back(std::move(s));
  }
  if (dropped_ > 0) out.push_back(fmt::format("... and {} more warnings of other kinds", dropped_));
  return out;
}

std::string DiagnosticLog::notes_summary() const {
  std::vector<const Group*> ns;
  for (const auto& [key, g] : groups_)
    if (g.first.severity == gcode::Diagnostic::Severity::note) ns.push_back(&g);
  std::sort(ns.begin(), ns.end(), [](auto* a, auto* b) { return a->order < b->order; });
  std::string s;
  for (const Group* g : ns) {
    if (!s.empty()) s += ", ";
    s += fmt::format("{} (line {}{})", g->first.key, g->first.where.line,
                     g->count > 1 ? fmt::format(", {} times", g->count) : "");
  }
  return s;
}

}  // namespace mmprint::runtime
