// Contact-estimation metrics (design/evaluation.md), computed from a recording's ground truth
// and the estimator's answers. Plain C++, offline only (allocates, may throw).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "legwheel/types.hpp"

namespace legwheel {

struct EvaluationOptions {
  double settle_time_s = 1.0;    ///< samples with stamp < this are excluded (start-up, drop)
  double cycle_period_s = 0.0;   ///< > 0: trim the evaluated span to whole gait cycles
  double event_window_s = 0.15;  ///< an estimated edge within +-this of a true one matches it
  bool skip_warm_up = true;      ///< also exclude estimates flagged kEstimateWarmUp
};

/// Summary of a distribution.
struct Stats {
  long count = 0;
  double mean = 0.0, p50 = 0.0, p90 = 0.0, p99 = 0.0, max = 0.0, rms = 0.0;
};
/// Stats of `values` (empty: all zero, count 0; any NaN: every statistic NaN).
Stats ComputeStats(std::vector<double> values);

struct EventDelays {
  long true_events = 0;  ///< true touchdowns (or lift-offs) in the span
  long matched = 0;      ///< with an estimated edge of the same kind within the window
  Stats delay_ms;        ///< estimated minus true edge time, ms (negative: early)
};

struct EvaluationResult {
  long samples = 0;                             ///< evaluated samples
  double t_begin_s = 0.0, t_end_s = 0.0;        ///< evaluated span
  std::array<double, kNumLegs> leg_accuracy{};  ///< per leg
  double single_leg_accuracy = 0.0;             ///< mean of leg_accuracy
  double overall_accuracy = 0.0;                ///< all four legs right
  double precision = 0.0, recall = 0.0;         ///< of stance, all legs pooled
  EventDelays touchdown, liftoff;
  // Contact point (leg plane, hip frame), over samples where truth and estimate both say stance.
  Stats point_error_m;              ///< all such samples; .rms is the headline RMS
  double point_coverage = 0.0;      ///< those samples / true-stance samples
  Stats point_error_all_correct_m;  ///< ... where every leg's state is right
  Stats point_error_misdetected_m;  ///< ... where some other leg is misdetected
  std::array<Stats, kNumLegs> point_error_leg_m;
  double segment_agreement = 0.0;  ///< fraction of both-stance samples, same segment
  Stats compute_time_us;           ///< per-sample estimator time
};

/// Metrics of `estimates` against `truth` (matched by seq; samples without a partner are
/// skipped). Throws std::invalid_argument if nothing is left to evaluate.
EvaluationResult Evaluate(const std::vector<GroundTruth>& truth,
                          const std::vector<ContactEstimate>& estimates,
                          const EvaluationOptions& options);

/// The result as a JSON object (pretty-printed, SI units as named in the keys).
std::string ToJson(const EvaluationResult& r, int indent = 2);

}  // namespace legwheel
