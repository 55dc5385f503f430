// Argument checks of the analytic library's public functions: a value outside the range a
// function documents is a programmer error, reported as std::invalid_argument naming the
// function, the argument, its value and the rule (never a NaN, an infinity or a plausible
// wrong number).
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace smear::analytic::detail {

[[noreturn]] inline void invalid_argument(const std::string& where, const char* name, double value,
                                          const char* rule) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  throw std::invalid_argument(where + ": " + name + " = " + buf + " " + rule);
}

/// Throws unless `ok`; `rule` is the allowed range in words ("must be in [0, 90)"). Nothing
/// is allocated unless it throws (predict() checks every layer on every call).
inline void require(bool ok, const char* where, const char* name, double value, const char* rule) {
  if (!ok) invalid_argument(where, name, value, rule);
}

inline bool finite_at_least(double v, double lo) { return std::isfinite(v) && v >= lo; }
inline bool finite_above(double v, double lo) { return std::isfinite(v) && v > lo; }

}  // namespace smear::analytic::detail
