// RateLimiter (sample_validation.hpp); ValidateSample itself lives in legwheel_common.
#include "legwheel/transport/sample_validation.hpp"

namespace legwheel::transport {
bool RateLimiter::Allow(std::chrono::steady_clock::time_point now, uint64_t* suppressed) {
  if (!any_ || now - last_ >= period_) {
    *suppressed = suppressed_;
    suppressed_ = 0;
    last_ = now;
    any_ = true;
    return true;
  }
  ++suppressed_;
  return false;
}

}  // namespace legwheel::transport
