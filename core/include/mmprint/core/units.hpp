// Units. Inside mmprint everything is SI (m, s, rad, N, N·m, V; temperatures in °C, the SI
// derived unit). Millimetres, mm/min and inches exist only at the G-code boundary and in
// user-facing text; these helpers are the only conversions.
#pragma once

#include <cmath>
#include <numbers>

namespace mmprint::units {

inline constexpr double mm = 1e-3;       // [m]
inline constexpr double inch = 25.4e-3;  // [m]
inline constexpr double minute = 60.0;   // [s]

constexpr double mm_to_m(double v_mm) { return v_mm * mm; }
constexpr double m_to_mm(double v_m) { return v_m / mm; }
constexpr double mm_per_min_to_m_per_s(double v) { return v * mm / minute; }
constexpr double m_per_s_to_mm_per_min(double v) { return v / mm * minute; }
constexpr double rad_to_deg(double v_rad) { return v_rad * 180 / std::numbers::pi; }

// An angle brought into [−π, π]: the difference of two headings.
inline double wrap_angle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

}  // namespace mmprint::units
