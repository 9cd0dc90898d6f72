// The simulator's side of the DDS link: publishes every SensorSample (+ GroundTruth, and the
// standard sensor_msgs/Imu, sensor_msgs/JointState and rosgraph_msgs/Clock for ROS 2 tools),
// receives the ContactEstimates and measures, per sample, the time from publishing it to
// receiving its estimate.
//
// Clock modes (driven by sim_server/main.cpp):
//  - lockstep: WaitForEstimator() once, then per step Publish(k) and WaitForEstimate(k, timeout);
//    a false return is fatal (DescribeLink() says why).
//  - realtime: Publish(k) every 1 ms, PollEstimates() whenever convenient; never waits.
//  - fast: like realtime without the wall clock.
//
// Threading: Publish/WaitForEstimate/PollEstimates from one (the simulation) thread. Estimates
// are taken by a Cyclone listener thread, time-stamped on arrival and queued in a fixed ring, so
// the latency measured does not depend on how often the simulation polls.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "legwheel/transport/latency_stats.hpp"
#include "legwheel/transport/transport_options.hpp"
#include "legwheel/types.hpp"

namespace legwheel::transport {

/// Counters of the sim side (monotonic over a run).
struct SimBridgeCounters {
  uint64_t samples_published = 0;
  uint64_t publish_failures = 0;     ///< dds_write refused (any of the topics)
  uint64_t estimates_received = 0;   ///< estimates of this robot id
  uint64_t estimates_foreign = 0;    ///< estimates of another robot id, ignored
  uint64_t estimates_unmatched = 0;  ///< no publish record for that seq (too old / not ours)
  uint64_t estimates_duplicate =
      0;                         ///< a second answer to an answered seq (sample resent): dropped
  uint64_t estimates_stale = 0;  ///< arrived later than the max estimate age: kEstimateStale set
  uint64_t estimates_bad_input = 0;  ///< answers with kEstimateBadInput (sample rejected)
  uint64_t estimates_dropped = 0;    ///< arrival ring full (poll more often)
  uint64_t wait_timeouts = 0;        ///< WaitForEstimate calls that timed out
  uint64_t samples_resent = 0;       ///< Resend() calls
  uint64_t last_seq_received = 0;    ///< seq of the latest estimate received (if any)
  uint32_t last_status = 0;          ///< its status bits
  int64_t last_arrival_ns = 0;       ///< its arrival, steady clock ns (0: none yet)
};

/// Where the time of one lockstep round trip goes, as seen by the simulator (us).
struct LatencyBreakdown {
  LatencySummary sample_write_us;  ///< Publish(): the sensor_sample write itself
  /// The write of the sample copy an estimate answers (the estimator stamps its estimate with
  /// that copy's source timestamp) -> the estimate's arrival here: transit both ways plus the
  /// estimator's work, wall clock (one machine, or synchronised clocks).
  LatencySummary answered_round_trip_us;
  /// The first write of a sample -> the write of the copy that was answered: time lost to lost
  /// packets (0 unless resent), including any lateness of the simulator's own resend timer.
  LatencySummary resend_recovery_us;
  LatencySummary wake_us;  ///< arrival -> WaitForEstimate() returning it
};

/// When the estimate WaitForEstimate() returned was sent for, and when it came (wall clock ns).
struct AnswerTiming {
  int64_t first_write_ns = 0;     ///< first write of the sample
  int64_t answered_write_ns = 0;  ///< write of the copy that was answered (first or resent)
  int64_t arrival_ns = 0;         ///< arrival of the estimate
};

class SimBridge {
 public:
  /// Creates the participant on options.domain_id and every writer/reader in namespace
  /// options.ns. Throws TransportError naming what could not be created.
  explicit SimBridge(const TransportOptions& options);
  ~SimBridge();
  SimBridge(const SimBridge&) = delete;
  SimBridge& operator=(const SimBridge&) = delete;

  /// Waits until an estimator is connected both ways (its sample reader matches our writer and
  /// its estimate writer matches our reader). Call before the first lockstep Publish. True if
  /// connected within `timeout_s`.
  bool WaitForEstimator(double timeout_s);
  /// True if at least one estimator is currently connected both ways.
  bool EstimatorConnected() const;

  /// Publishes `sample` (robot_id overwritten with options.robot_id) on sensor_sample, `truth`
  /// on ground_truth, and, if enabled, Imu, JointState and Clock derived from the sample.
  /// Records the publish time of sample.seq for the latency statistics. Never blocks (KEEP_LAST
  /// writers); returns false if any write failed (counted).
  bool Publish(const SensorSample& sample, const GroundTruth& truth);
  /// The two halves of Publish(): the sample alone (the latency-critical write; records the
  /// publish time), then ground truth, Imu, JointState and Clock for the sample last given to
  /// PublishSample(). Lockstep writes the second half while it would otherwise wait.
  bool PublishSample(const SensorSample& sample);
  bool PublishSecondary(const GroundTruth& truth);

  /// Publishes the last sensor sample again (same seq; only sensor_sample), for the start
  /// handshake. The estimator answers a repeated seq with the same estimate.
  bool Resend();

  /// An estimate arriving more than `age_s` after its sample was published is marked
  /// kEstimateStale and counted (estimates_stale). Default: never (infinity).
  void SetMaxEstimateAge(double age_s);

  /// Waits up to `timeout_s` for the estimate answering sample `seq`; estimates of older seqs
  /// that arrive meanwhile are consumed (they count for latency). True and *out filled if it
  /// came; false on timeout (counted).
  bool WaitForEstimate(uint64_t seq, double timeout_s, ContactEstimate* out,
                       AnswerTiming* timing = nullptr);
  /// Wall-clock write time (the DDS source timestamp) of the last sample written by
  /// PublishSample() or Resend(), ns.
  int64_t last_write_ns() const;

  /// Moves every estimate that has arrived into out[0..capacity); returns how many. Never
  /// blocks, never allocates. Estimates beyond `capacity` stay queued for the next call.
  int PollEstimates(ContactEstimate* out, int capacity);

  /// Forgets the latency, compute and per-hop statistics so far (after the start handshake,
  /// whose resends every 50 ms say nothing about the link). Allocates nothing.
  void ClearLatencyStats();
  /// Publish -> receive latency over every estimate received so far, us.
  LatencySummary LatencyStats() const;
  /// The estimator's own compute time (ContactEstimate::compute_time_us) over the same estimates.
  LatencySummary ComputeTimeStats() const;
  /// The per-hop timing (see LatencyBreakdown).
  LatencyBreakdown BreakdownStats() const;
  /// Snapshot of the counters (thread-safe).
  SimBridgeCounters counters() const;

  /// One line for error messages: topics, matched readers/writers, last seq published and
  /// received, e.g. "rt/corgi/sensor_sample: 0 readers; rt/corgi/contact_estimate: 0 writers; ...".
  std::string DescribeLink() const;
  /// The options in use (namespace normalised).
  const TransportOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace legwheel::transport
