#include "legwheel/transport/latency_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace legwheel::transport {

LatencyHistogram::LatencyHistogram() : bins_(kNumBins + 1, 0) {}

void LatencyHistogram::Add(double value_us) {
  if (!(value_us > 0.0)) value_us = 0.0;  // also maps NaN to 0
  const double b = value_us / kBinUs;
  const int bin = b >= kNumBins ? kNumBins : static_cast<int>(b);
  ++bins_[bin];
  ++count_;
  sum_us_ += value_us;
  max_us_ = std::max(max_us_, value_us);
}

void LatencyHistogram::Clear() {
  std::fill(bins_.begin(), bins_.end(), 0u);
  count_ = 0;
  sum_us_ = 0.0;
  max_us_ = 0.0;
}

LatencySummary LatencyHistogram::Summary() const {
  LatencySummary s;
  s.count = count_;
  if (count_ == 0) return s;
  s.max_us = max_us_;
  s.mean_us = sum_us_ / static_cast<double>(count_);
  auto quantile = [&](double q) {
    const uint64_t rank = static_cast<uint64_t>(std::ceil(q * static_cast<double>(count_)));
    uint64_t cum = 0;
    for (int i = 0; i <= kNumBins; ++i) {
      cum += bins_[i];
      if (cum >= rank && cum > 0) return std::min(max_us_, (i + 1) * kBinUs);
    }
    return max_us_;
  };
  s.p50_us = quantile(0.50);
  s.p99_us = quantile(0.99);
  return s;
}

std::string LatencyJson(const LatencySummary& s) {
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "{\"count\": %llu, \"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f, \"mean\": %.1f}",
                static_cast<unsigned long long>(s.count), s.p50_us, s.p99_us, s.max_us, s.mean_us);
  return buf;
}

}  // namespace legwheel::transport
