// Checks of command-line values shared by the sub-commands (CLI11 validators). A failed
// check is a CLI::ValidationError, which main.cpp turns into exit code 2.
#pragma once

#include <CLI/CLI.hpp>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstdio>
#include <string>

namespace smear::cli {

/// The largest seed a command takes: 2^53 − 1, so that the seed a result file records as a
/// JSON number reads back as the same integer.
inline constexpr std::uint64_t kMaxSeed = 9007199254740991ull;

/// Whether `s` is a plain decimal integer: 1 to max_digits digits, no sign, no blanks and no
/// leading zero (CLI11 converts a leading zero as octal: `--samples 010` ran 8 samples and
/// `--seed 010` was seed 8; review).
inline bool plain_decimal(const std::string& s, std::size_t max_digits) {
  return !s.empty() && s.size() <= max_digits && s.find_first_not_of("0123456789") == std::string::npos &&
         !(s.size() > 1 && s[0] == '0');
}

/// Why `s` is not a usable real number, or "" when it is (then `v` holds it): the whole text
/// must convert (strtod: no blanks, no trailing characters), the value must be finite, and
/// a nonzero number so small that it reads as 0 is refused (as 0, `--timeout 1e-400` meant
/// "no limit" while 1e-300 timed out at once; commit review). A denormal is kept.
inline std::string real_number_problem(const std::string& s, double& v) {
  if (s.empty()) return "is empty";
  if (std::isspace(static_cast<unsigned char>(s[0]))) return "is not a number";
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  const bool range_error = errno == ERANGE;
  if (end != s.c_str() + s.size()) return "is not a number";
  if (std::isnan(v)) return "is not a finite number";
  if (std::isinf(v)) return range_error ? "is too large in magnitude" : "is not a finite number";
  if (range_error && v == 0.0) return "is too small to represent (it would read as 0)";
  return "";
}

/// How a validator's message names the value it refuses ("value 1,5", or "the value" when
/// it is empty).
inline std::string refused_value(const std::string& s) { return s.empty() ? "the value" : "value " + s; }

/// CLI11's Range lets NaN through (every comparison with it is false): options that are
/// numbers must also be finite (found by helper qa: `--strain nan` silently meant the default).
/// For an option with a range use number_in, which checks this too.
inline const CLI::Validator kFinite(
    [](std::string& s) {
      double v = 0;
      const std::string why = real_number_problem(s, v);
      return why.empty() ? std::string() : refused_value(s) + " " + why;
    },
    "FINITE");

/// A seed: a plain_decimal in [0, kMaxSeed]. An unsigned option alone takes "-1" as 2^64 − 1
/// and saturates a longer number without a word (found by helper qa).
inline const CLI::Validator kSeed(
    [](std::string& s) {
      const std::string rule = "seed " + s + " is not an integer in [0, 9007199254740991]";
      if (!plain_decimal(s, 16)) return rule;
      return std::stoull(s) <= kMaxSeed ? std::string() : rule;
    },
    "in [0 - 9007199254740991]");

/// A count or index option: a plain_decimal in [lo, hi]. CLI11's Range on an integer option
/// tested the text before converting it, so `--samples abc` read "Value abc not in range",
/// and `--particles 1.5` the same (left from helper qa, thirteenth session).
inline CLI::Validator whole_number_in(std::uint64_t lo, std::uint64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& s) {
        // "value 20 is not a whole number in [21, 2000]" read as if 20 were no whole number
        // (new-user review): a number out of range says so, a malformed one says that
        if (s.empty()) return refused_value(s) + " is empty: give a whole number in " + range;
        if (!plain_decimal(s, 19)) {
          const auto all_digits = [](const std::string& t) {
            return !t.empty() && t.find_first_not_of("0123456789") == std::string::npos;
          };
          const bool digits = all_digits(s);
          if (digits && s.size() > 1 && s[0] == '0')
            return "value " + s + " has a leading zero: give a whole number in " + range +
                   " without one";
          // a negative integer is a whole number out of range, not a malformed one
          const bool negative = s[0] == '-' && all_digits(s.substr(1)) &&
                                s.find_first_not_of('0', 1) != std::string::npos;  // not "-0"
          if (!negative && (!digits || s.size() <= 19))
            return "value " + s + " is not a whole number: give one in " + range;
        } else {
          const std::uint64_t v = std::stoull(s);
          if (v >= lo && v <= hi) return std::string();
        }
        return "value " + s + " is outside " + range;
      },
      "in " + range);
}

/// A real-valued option in [lo, hi] ((lo, hi] with `lo_open`), finite, saying so as the count
/// options do: CLI11's Range read "Value 100 not in range 200.000000 to 4000.000000"
/// (modeller review).
inline CLI::Validator number_in(double lo, double hi, bool lo_open = false) {
  auto text = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(buf);
  };
  const std::string range = (lo_open ? "(" : "[") + text(lo) + ", " + text(hi) + "]";
  return CLI::Validator(
      [lo, hi, lo_open, range](std::string& s) {
        double v = 0;
        const std::string why = real_number_problem(s, v);
        if (!why.empty()) return refused_value(s) + " " + why + ": give a number in " + range;
        const bool inside = (lo_open ? v > lo : v >= lo) && v <= hi;
        return inside ? std::string() : "value " + s + " is outside " + range;
      },
      "in " + range);
}

/// An output path given on the command line must not be empty: `--plot ""` used to mean
/// "no figure" and `--out ""` standard output, silently (found by helper qa).
inline const CLI::Validator kNonEmptyPath(
    [](std::string& s) { return s.empty() ? std::string("the path is empty") : std::string(); },
    "");

}  // namespace smear::cli
