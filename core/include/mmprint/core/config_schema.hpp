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
#include <map>
#include <string>
#include <vector>

namespace mmprint {

// One mapping of a list of them (sim.faults): its `kind`, and its fields — each a number or,
// where its kind names the choices, one of them. Fields not given hold their fallback.
struct ConfigRecord {
  std::string kind;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> names;
  double number(const std::string& field) const {
    const auto it = numbers.find(field);
    return it == numbers.end() ? 0.0 : it->second;
  }
  std::string name(const std::string& field) const {
    const auto it = names.find(field);
    return it == names.end() ? std::string() : it->second;
  }
  bool operator==(const ConfigRecord&) const = default;
};

// A field of one kind of record.
struct RecordField {
  const char* name;
  const char* unit;  // "text" for a choice
  double min = 0, max = 0;
  bool required = false;
  double fallback = 0;               // a number not given (not required)
  std::vector<std::string> choices = {};  // a text's values (the first: its fallback)
};

// One kind of record, `kind: NAME` in the mapping, and the fields it takes.
struct RecordKind {
  const char* kind;
  std::vector<RecordField> fields;
};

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
  std::vector<ConfigRecord>* (*records)(Section&) = nullptr;        // mappings of `kinds`
  const std::vector<RecordKind>* kinds = nullptr;                   // (records only)
  int max_rows = 0;                                                 // (rows, records)
};

}  // namespace mmprint
