// The estimator's side of the DDS link: takes SensorSamples, filters other robot ids, checks
// every field (ValidateSample), follows the seq numbers, and publishes ContactEstimates.
//
// Per sample the service does (estimator_service/service_main.cpp):
//   switch (link.NextSample(0.1, &sample, &info)) {
//     case SampleEvent::kGap:       estimator.Reset(); [[fallthrough]];
//     case SampleEvent::kSample:    bridge info.missing samples; estimator.Step(sample, &est);
//                                   if (!info.superseded) link.Publish(est); break;
//     case SampleEvent::kDuplicate: link.Publish(last estimate); break;  // simulator resent it
//     case SampleEvent::kTimeout:   break;  // check for shutdown, loop
//   }
// Degradation, in order: a newer sample already queued supersedes the one being handled (it is
// stepped but not answered); a backlog longer than backlog_max_samples is stale (the estimator
// was stopped or starved) and dropped except for its newest sample (kGap); a gap of at most
// bridge_max_samples lost samples is handed on as kSample with info.missing set, so the caller
// can bridge it without resetting; longer gaps, and a seq going backwards (simulator
// restarted), are kGap. Silence longer than outage_log_s and the resumption are logged once
// each, with their length.
// A resent copy of a sample that is still queued, or handed on and not yet answered, is not
// queued again (counted in copies_merged): one answer, carrying the first copy's write time.
// Rejected samples never reach the caller: the link answers them itself with an estimate
// carrying kEstimateBadInput (so a lockstep simulator is not left waiting), counts them and
// logs them rate-limited (logger "transport").
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "legwheel/transport/latency_stats.hpp"
#include "legwheel/transport/sample_validation.hpp"
#include "legwheel/transport/transport_options.hpp"
#include "legwheel/types.hpp"

namespace legwheel::transport {

/// What NextSample() produced.
enum class SampleEvent {
  kTimeout,    ///< nothing valid arrived within the timeout
  kSample,     ///< *out holds the next valid sample, in sequence or after a short gap
               ///< (SampleInfo::missing > 0: bridge it, no reset)
  kGap,        ///< *out holds a valid sample whose seq does not follow the previous one (long gap,
               ///< stale backlog dropped, or the simulator restarted): reset before using it
  kDuplicate,  ///< *out repeats the previous seq (the simulator resent it): answer it again
  kLateDuplicate,  ///< internal: a late copy of an older seq, skipped (never returned)
};

/// More about the sample NextSample() returned.
struct SampleInfo {
  uint64_t missing = 0;     ///< seqs lost (or dropped) just before this one
  bool superseded = false;  ///< a newer sample is already queued: step it, do not answer it
};

/// How the link degrades when samples are lost or the estimator falls behind.
struct EstimatorLinkOptions {
  int bridge_max_samples = 5;  ///< a seq gap of at most this many samples is kSample (bridged)
  /// A longer queue of unhandled samples is stale: dropped, [1, 100]. The DDS reader keeps
  /// max(this + 1, 64) samples, so of a longer backlog the oldest are overwritten before they
  /// are taken: they are counted with the dropped ones.
  int backlog_max_samples = 20;
  double outage_log_s = 0.1;  ///< no sample for longer than this is logged as an outage, s
};

/// Counters of the estimator side (monotonic over the process lifetime).
struct EstimatorLinkCounters {
  uint64_t samples_received = 0;    ///< every sample taken from DDS (any robot id)
  uint64_t samples_accepted = 0;    ///< handed to the caller
  uint64_t samples_foreign = 0;     ///< other robot id, ignored
  uint64_t samples_rejected = 0;    ///< NaN/inf/out of range, answered with kEstimateBadInput
  uint64_t seq_gaps = 0;            ///< kGap events (observer reset)
  uint64_t samples_missing = 0;     ///< sum of forward jumps (seq - expected), bridged or not
  uint64_t gaps_bridged = 0;        ///< short gaps handed on as kSample with SampleInfo::missing
  uint64_t samples_superseded = 0;  ///< handed on with SampleInfo::superseded (not answered)
  uint64_t backlog_drops = 0;       ///< times a stale backlog was dropped
  uint64_t samples_dropped = 0;     ///< samples in those backlogs (never handed on)
  uint64_t duplicates = 0;          ///< kDuplicate events and late copies of older seqs
  uint64_t copies_merged = 0;       ///< resent copies of a sample still queued or being stepped:
                                    ///< not queued again (its first copy gets the answer)
  uint64_t restarts = 0;            ///< seq went backwards (simulator restarted)
  uint64_t outages = 0;             ///< silences longer than outage_log_s that ended
  uint64_t estimates_published = 0;
  uint64_t publish_failures = 0;
};

class EstimatorLink {
 public:
  /// Creates the participant, the sample reader and the estimate writer. Throws TransportError.
  EstimatorLink(const TransportOptions& options, const SampleLimits& limits,
                const EstimatorLinkOptions& link_options = EstimatorLinkOptions{});
  ~EstimatorLink();
  EstimatorLink(const EstimatorLink&) = delete;
  EstimatorLink& operator=(const EstimatorLink&) = delete;

  /// Waits up to `timeout_s` for the next valid sample of this robot id (see SampleEvent);
  /// *info (if given) says how many samples were lost before it and whether a newer one is
  /// queued. Never allocates on the sample path (the rare log lines aside).
  SampleEvent NextSample(double timeout_s, SensorSample* out, SampleInfo* info = nullptr);
  /// Publishes an estimate (robot_id overwritten with the link's) with the DDS source
  /// timestamp of the sample copy last handed on (the one it answers), so the simulator can
  /// tell a lost-and-resent sample from a slow answer. False if the write failed.
  bool Publish(const ContactEstimate& estimate);
  /// Forgets the last seq, so the next sample is not reported as a gap (after a deliberate
  /// reset of the estimator).
  void ForgetSequence();

  /// Snapshot of the counters.
  EstimatorLinkCounters counters() const;
  /// Per accepted sample: the simulator's write (DDS source timestamp, wall clock) to this
  /// link handing it on, us. Comparable across processes of one machine (network namespaces
  /// included); across hosts only with synchronised clocks.
  LatencySummary ReceiveDelayStats() const;
  /// Number of simulators currently publishing samples to us.
  int MatchedSampleWriters() const;
  /// The options in use (namespace normalised).
  const TransportOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace legwheel::transport
