// One key of the configuration, as the library that owns its section describes it: where its
// value lives in the section's struct, its shape, unit, range and source. Each library keeps
// its section — the struct with its defaults and a table of these — in its own config/
// headers (kinematics/config, drivers/config, …); core's reader, writer and `config show`
// are made of those tables alone, so a key cannot be read under one name and shown under
// another.
//
//   {.name = "wheel_radius", .unit = "m", .min = 0.0, .max = 1.0, .min_open = true,
//    .source = "datasheet: …", .number = [](PlatformConfig& s) { return &s.wheel_radius; }}
#pragma once

#include <array>
#include <string>
#include <vector>

namespace mmprint {

template <class Section>
struct ConfigKey {
  const char* name;         // within its section, dotted below it: "md25.regulation_gain"
  int count = 1;            // 1: a number; n: a list of n ([a, b], [x, y, z] …)
  bool whole = false;       // each number must be an integer (a pixel count)
  const char* unit;         // "m", "rad/s", "1" (none), "text"
  double min = 0, max = 0;  // every number's range (a text's: its length)
  bool min_open = false;    // min itself is not allowed (strictly positive values)
  const char* source;       // what it is and where its default comes from (thesis, datasheet,
                            // or assumed, and why)
  // Where the value lives; exactly one of these.
  double* (*number)(Section&) = nullptr;  // `count` doubles from here
  int* (*integer)(Section&) = nullptr;
  std::string* (*text)(Section&) = nullptr;
  std::vector<std::array<double, 4>>* (*rows)(Section&) = nullptr;  // rows of 4 numbers
  int max_rows = 0;                                                 // (rows only)
};

}  // namespace mmprint
