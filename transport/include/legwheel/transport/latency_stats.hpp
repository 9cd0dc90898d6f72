// Fixed-memory latency statistics (histogram of 0.5 us bins up to 50 ms plus an exact max),
// for the 1 kHz paths: Add() never allocates, so a run of any length costs 400 kB.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace legwheel::transport {

/// Percentiles of one latency series, microseconds.
struct LatencySummary {
  uint64_t count = 0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  double mean_us = 0.0;
};

/// Histogram of durations in microseconds. Percentiles are exact to the bin width (0.5 us);
/// values above 50 ms land in an overflow bin and still count for max and mean.
class LatencyHistogram {
 public:
  static constexpr double kBinUs = 0.5;
  static constexpr int kNumBins = 100000;
  /// Allocates the bins once (400 kB), all counts zero.
  LatencyHistogram();
  /// Adds one duration, us (negative values count as 0). Never allocates.
  void Add(double value_us);
  /// Clears every count.
  void Clear();
  /// p50, p99 (upper edge of the bin holding the quantile, capped at max), max and mean.
  LatencySummary Summary() const;

 private:
  std::vector<uint32_t> bins_;  // kNumBins + 1 (overflow)
  uint64_t count_ = 0;
  double sum_us_ = 0.0;
  double max_us_ = 0.0;
};

/// JSON object text {"count": n, "p50": .., "p99": .., "max": .., "mean": ..} (values in us), for
/// summary.json ("e2e_latency_us", "estimator_compute_us").
std::string LatencyJson(const LatencySummary& summary);

}  // namespace legwheel::transport
