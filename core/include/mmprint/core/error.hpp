// The project's exceptions. Libraries throw these at setup time (configuration, opening a
// file, an unrecoverable input error); only host/ turns them into messages and exit codes.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace mmprint {

// Base of every mmprint exception; what() is the complete user-facing message.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A place in a text input: file name, 1-based line and 1-based byte column (0 = unknown).
struct SourceLocation {
  std::string file;
  std::uint64_t line = 0;
  std::uint32_t column = 0;
};

// "FILE:LINE:COL" (the parts that are known).
std::string to_string(const SourceLocation& where);

// Bad input at a known place: what() reads "FILE:LINE:COL: error: MESSAGE".
class InputError : public Error {
 public:
  InputError(SourceLocation where, std::string message);
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// A bad configuration value: what() names the file place (when known) and the key.
class ConfigError : public Error {
 public:
  ConfigError(SourceLocation where, std::string key, std::string message);
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string key_;
  std::string message_;
};

// A device that cannot be used (a serial port that will not open, a bridge that does not
// answer): what() reads "DEVICE: error: MESSAGE".
class DeviceError : public Error {
 public:
  DeviceError(std::string device, std::string message);
  const std::string& device() const { return device_; }

 private:
  std::string device_;
};

}  // namespace mmprint
