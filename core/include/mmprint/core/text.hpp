// Small formatting helpers for user-facing text.
#pragma once

#include <cstdint>
#include <string>

namespace mmprint {

std::string format_duration(double seconds);      // "1 h 02 min 03 s", "9 min 55 s", "12.3 s"
std::string format_count(std::uint64_t n);        // "1 234 567"
std::string format_signed_count(std::int64_t n);  // "-1 234 567", "1 234"
std::string format_bytes(std::uint64_t n);        // "12.3 MB"

}  // namespace mmprint
