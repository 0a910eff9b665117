#include "mmprint/core/error.hpp"

#include <fmt/format.h>

namespace mmprint {

std::string to_string(const SourceLocation& w) {
  std::string s = w.file.empty() ? std::string("<input>") : w.file;
  if (w.line > 0) {
    s += fmt::format(":{}", w.line);
    if (w.column > 0) s += fmt::format(":{}", w.column);
  }
  return s;
}

InputError::InputError(SourceLocation where, std::string message)
    : Error(fmt::format("{}: error: {}", to_string(where), message)),
      where_(std::move(where)),
      message_(std::move(message)) {}

static std::string config_message(const SourceLocation& w, const std::string& key,
                                  const std::string& msg) {
  if (w.file.empty() && w.line == 0) return fmt::format("config: error: {}: {}", key, msg);
  return fmt::format("{}: error: {}: {}", to_string(w), key, msg);
}

ConfigError::ConfigError(SourceLocation where, std::string key, std::string message)
    : Error(config_message(where, key, message)),
      key_(std::move(key)),
      message_(std::move(message)) {}

DeviceError::DeviceError(std::string device, std::string message)
    : Error(device + ": error: " + message), device_(std::move(device)) {}

}  // namespace mmprint
