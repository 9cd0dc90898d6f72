// The estimator's side of the DDS link: takes SensorSamples, filters other robot ids, checks
// every field (ValidateSample), detects seq gaps, and publishes ContactEstimates.
//
// Per sample the service does:
//   switch (link.NextSample(0.1, &sample)) {
//     case SampleEvent::kGap:    estimator.Reset(); [[fallthrough]];
//     case SampleEvent::kSample: estimator.Step(sample, &est); link.Publish(est); break;
//     case SampleEvent::kTimeout: break;  // check for shutdown, loop
//   }
// Rejected samples never reach the caller: the link answers them itself with an estimate
// carrying kEstimateBadInput (so a lockstep simulator is not left waiting), counts them and
// logs them rate-limited (logger "transport").
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "legwheel/transport/sample_validation.hpp"
#include "legwheel/transport/transport_options.hpp"
#include "legwheel/types.hpp"

namespace legwheel::transport {

/// What NextSample() produced.
enum class SampleEvent {
  kTimeout,  ///< nothing valid arrived within the timeout
  kSample,   ///< *out holds the next valid sample, in sequence
  kGap,      ///< *out holds a valid sample whose seq does not follow the previous one (samples
             ///< lost, or the simulator restarted): reset the observer before using it
};

/// Counters of the estimator side (monotonic over the process lifetime).
struct EstimatorLinkCounters {
  uint64_t samples_received = 0;  ///< every sample taken from DDS (any robot id)
  uint64_t samples_accepted = 0;  ///< handed to the caller
  uint64_t samples_foreign = 0;   ///< other robot id, ignored
  uint64_t samples_rejected = 0;  ///< NaN/inf/out of range, answered with kEstimateBadInput
  uint64_t seq_gaps = 0;          ///< kGap events
  uint64_t samples_missing = 0;   ///< sum of forward jumps (seq - expected) over the gaps
  uint64_t estimates_published = 0;
  uint64_t publish_failures = 0;
};

class EstimatorLink {
 public:
  /// Creates the participant, the sample reader and the estimate writer. Throws TransportError.
  EstimatorLink(const TransportOptions& options, const SampleLimits& limits);
  ~EstimatorLink();
  EstimatorLink(const EstimatorLink&) = delete;
  EstimatorLink& operator=(const EstimatorLink&) = delete;

  /// Waits up to `timeout_s` for the next valid sample of this robot id (see SampleEvent).
  /// Never allocates on the sample path (the rejection log line aside).
  SampleEvent NextSample(double timeout_s, SensorSample* out);
  /// Publishes an estimate (robot_id overwritten with the link's). False if the write failed.
  bool Publish(const ContactEstimate& estimate);
  /// Forgets the last seq, so the next sample is not reported as a gap (after a deliberate
  /// reset of the estimator).
  void ForgetSequence();

  /// Snapshot of the counters.
  EstimatorLinkCounters counters() const;
  /// Number of simulators currently publishing samples to us.
  int MatchedSampleWriters() const;
  /// The options in use (namespace normalised).
  const TransportOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace legwheel::transport
