// Scoring the estimates a simulator received over DDS (estimates.csv, in arrival order), two
// ways:
//  - answered: each answered seq once (its first answer), as the estimator produced it;
//  - controller's view: every sample k scored against the newest estimate the simulator had
//    received by the time it published sample k (what a controller running there would use),
//    as long as that estimate is fresh: one the simulator marked stale on arrival, or one
//    answering a sample more than the stale limit older than k, is not used.
// Arrival times come from estimate_arrivals.csv (written by sim_server in DDS modes): per
// estimate, the seq of the sample the simulator had just published when it arrived.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "legwheel/types.hpp"

namespace legwheel {

/// When one estimate reached the simulator.
struct EstimateArrival {
  uint64_t seq = 0;              ///< seq the estimate answers
  uint64_t received_at_seq = 0;  ///< seq of the newest sample published when it arrived
};

/// Reads estimate_arrivals.csv (header "seq,received_at_seq"). Throws
/// std::runtime_error naming the file and line on a malformed row.
std::vector<EstimateArrival> ReadArrivals(const std::string& path);

/// Each seq once (the first answer received), sorted by seq.
std::vector<ContactEstimate> AnsweredBySeq(const std::vector<ContactEstimate>& received);

/// What the controller's view left uncovered, beyond the samples before the first estimate.
struct ControllerViewGaps {
  uint64_t estimates_stale_skipped = 0;  ///< estimates the simulator marked kEstimateStale
  uint64_t samples_too_old = 0;          ///< samples whose newest estimate was older than the limit
};

/// The controller's view: one estimate per truth sample, relabelled with that sample's seq and
/// stamp, holding the newest (highest seq) estimate received at or before it. `arrivals[i]`
/// belongs to `received[i]`; with no arrivals (lockstep recording) each estimate counts as
/// received at its own seq. Estimates flagged kEstimateStale are never used. With
/// max_age_s > 0, a sample whose newest estimate answers a sample stamped more than max_age_s
/// before it gets no entry (a controller drops an estimate that old); max_age_s = 0: no limit.
/// Samples before the first usable arrival get no entry either (uncovered). `gaps`, when not
/// null, receives the counts of both exclusions.
std::vector<ContactEstimate> ControllerView(const std::vector<GroundTruth>& truth,
                                            const std::vector<ContactEstimate>& received,
                                            const std::vector<EstimateArrival>& arrivals,
                                            double max_age_s = 0.0,
                                            ControllerViewGaps* gaps = nullptr);

}  // namespace legwheel
