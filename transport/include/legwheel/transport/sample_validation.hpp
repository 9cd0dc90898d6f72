// Input checks on a received SensorSample: NaN, infinite and out-of-range fields are rejected
// before the estimator sees them. Allocation-free, for the 1 kHz path.
#pragma once

#include <chrono>
#include <cstdint>

#include "legwheel/types.hpp"

namespace legwheel::transport {

/// Physical limits of a plausible sample (defaults match the estimator's InputLimits).
struct SampleLimits {
  double max_abs_angle_rad = 1.0e4;   ///< encoder angles (legs may turn continuously in wheel mode)
  double max_abs_torque_nm = 100.0;   ///< torque feedback
  double max_abs_gyro_radps = 50.0;   ///< gyro
  double max_abs_accel_mps2 = 300.0;  ///< accelerometer
  double max_quat_norm_error = 0.1;   ///< | |q_WB| - 1 | allowed
};

/// Result of ValidateSample: ok, or the first offending field (a static string) and value.
struct SampleCheck {
  bool ok = true;
  const char* field = "";   ///< e.g. "motor_torque_nm", "stamp_s"
  int index = -1;           ///< array index inside the field, -1 for scalars
  double value = 0.0;       ///< offending value (the norm for q_WB)
  const char* reason = "";  ///< "not finite" or "out of range"
};

/// Checks every field of `sample` against `limits`. Never allocates.
SampleCheck ValidateSample(const SensorSample& sample, const SampleLimits& limits);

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
