// Input checks on a received SensorSample (NaN, infinite and out-of-range fields are rejected
// before the estimator sees them) and the rate limiter of their log lines. Allocation-free,
// for the 1 kHz path.
#pragma once

#include <chrono>
#include <cstdint>

#include "legwheel/sample_validation.hpp"

namespace legwheel::transport {

/// The sample validator is common to the transport and the estimator (one rule for both):
/// legwheel/sample_validation.hpp.
using legwheel::SampleCheck;
using legwheel::SampleLimits;
using legwheel::ValidateSample;

/// Lets one log line through per `period`, and says how many were suppressed meanwhile.
/// Usage: if (limiter.Allow(now, &suppressed)) log(..., suppressed).
class RateLimiter {
 public:
  /// `period_s` > 0: minimum time between two allowed events, s.
  explicit RateLimiter(double period_s)
      : period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(period_s))) {}
  /// True if an event at `now` may be logged; *suppressed receives the number of events
  /// swallowed since the last allowed one.
  bool Allow(std::chrono::steady_clock::time_point now, uint64_t* suppressed);

 private:
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point last_{};
  bool any_ = false;
  uint64_t suppressed_ = 0;
};

}  // namespace legwheel::transport
