// Range checks for command-line numbers (header-only, CLI11), the same rule as the config
// files: a value must be a finite number inside its range. CLI::Range alone lets NaN through
// (every comparison with NaN is false), so floating-point flags use these instead.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <sstream>
#include <string>

namespace legwheel::cli {

/// A CLI11 validator: a finite number in [lo, hi], or in (lo, hi] when `lo_open`. The error
/// names the value and the allowed range (CLI11 prefixes the flag's name).
inline CLI::Validator FiniteRange(double lo, double hi, bool lo_open = false) {
  std::ostringstream range;
  range.precision(15);
  range << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
  const std::string text = range.str();
  return CLI::Validator(
      [lo, hi, lo_open, text](std::string& in) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(in, v)) return "'" + in + "' is not a number";
        if (!std::isfinite(v)) {
          return "value " + in + " is not a finite number; allowed range " + text;
        }
        if (v < lo || v > hi || (lo_open && v == lo)) {
          return "value " + in + " is outside the allowed range " + text;
        }
        return std::string();
      },
      "FINITE in " + text);
}

/// A finite number > 0 and <= hi (timeouts, periods).
inline CLI::Validator FinitePositive(double hi) { return FiniteRange(0.0, hi, true); }

}  // namespace legwheel::cli
