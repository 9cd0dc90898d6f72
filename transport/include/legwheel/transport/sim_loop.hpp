// The simulator's clock modes on top of SimBridge, so sim_server's main() only calls
// Start() once, Tick() after every simulation step and Finish() at the end:
//  - lockstep: Start() waits for the estimator; Tick() publishes sample k and waits for its
//    estimate, resending the sample when the answer is late (a lost packet), up to
//    estimate_timeout_s (then TransportError with a clear message). Deterministic, nothing lost.
//  - realtime: Tick() publishes, takes whatever estimates have arrived, then sleeps until the
//    next 1 ms boundary of the wall clock. Never waits for the estimator; a late tick is
//    counted and the following ticks catch up (no sleep) until back on the wall clock; beyond
//    max_catchup_s the clock is re-synchronised and the wall time lost is reported.
//  - fast: like realtime without the sleep.
// With start_handshake (every mode), Start() waits for the estimator and the first Tick()
// waits for the answer to its sample, resending it until answered, so no sample is lost to
// discovery. Estimates older than max_estimate_age_s are marked kEstimateStale and counted; a
// silence of the estimator longer than outage_log_s and its end are logged once, with length.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "legwheel/transport/latency_stats.hpp"
#include "legwheel/transport/sample_validation.hpp"
#include "legwheel/transport/sim_bridge.hpp"
#include "legwheel/transport/transport_options.hpp"
#include "legwheel/types.hpp"

namespace legwheel::transport {

enum class ClockMode { kLockstep, kRealtime, kFast };

/// "lockstep" | "realtime" | "fast"; throws TransportError naming the bad value otherwise.
ClockMode ParseClockMode(const std::string& name);
/// The name ParseClockMode accepts.
const char* ClockModeName(ClockMode mode);

struct SimLoopOptions {
  ClockMode mode = ClockMode::kLockstep;
  double period_s = 0.001;          ///< realtime tick period (1 kHz), s
  double estimate_timeout_s = 1.0;  ///< lockstep: longest wait for one estimate, s
  /// lockstep: a sample unanswered for max(this, mean + 4 x mean deviation of the undisturbed
  /// round trips, at most 3 x mean + this and the cap below) is resent, s
  double resend_min_s = 0.0005;
  /// lockstep: each further resend of the same sample waits this factor longer (a stalled
  /// estimator is not flooded with copies) ...
  double resend_backoff = 1.5;
  /// ... up to twice the link's own round trip (the minimum of the recent undisturbed round
  /// trips, slowly rising) + this; the first resend time is capped there too, so a load spike
  /// cannot stretch the loss recovery, s
  double resend_max_s = 0.004;
  /// lockstep: a sample whose estimate takes longer than this is counted as slow, by cause
  /// (loss recovery or a stall of a process), s
  double slow_sample_s = 0.05;
  double connect_timeout_s = 30.0;  ///< lockstep: longest wait for the estimator at Start(), s
  /// realtime: SCHED_FIFO priority (1..99) of the thread calling Start()/Tick(); 0 = leave the
  /// scheduling alone. On a loaded machine this is what keeps the 1 kHz deadline (measured,
  /// 4000 ticks at load 4 on 2 cores: 113 -> 11 misses; `chrt -f 20` on the whole process: 2).
  /// Needs CAP_SYS_NICE (root or `ulimit -r`); a warning otherwise.
  int realtime_priority = 0;
  /// realtime/fast: Start() waits for the estimator (throws after connect_timeout_s) and the
  /// first Tick() waits for its answer, resending every handshake_resend_s. Lockstep always
  /// handshakes its first sample this way.
  bool start_handshake = false;
  double handshake_resend_s = 0.05;  ///< resend period of the first sample, s
  double max_estimate_age_s = 0.02;  ///< realtime/fast: older estimates are stale, s
  double outage_log_s = 0.1;         ///< no estimate for longer than this: an outage, s
  double max_catchup_s = 0.1;        ///< realtime: further behind the wall clock re-syncs, s
};

/// Timing of the loop itself (realtime mode: was the 1 kHz deadline kept, and was the bridge
/// ever the reason it was not).
struct SimLoopStats {
  uint64_t ticks = 0;
  uint64_t deadline_misses = 0;       ///< realtime: ticks that ended after their deadline
  uint64_t bridge_blocked_ticks = 0;  ///< ticks whose bridge work blocked (voluntary context
                                      ///< switch) for more than a period: would be the estimator's
                                      ///< fault; expected 0
  LatencySummary bridge_work_us;      ///< per-tick publish + poll time, us
  bool realtime_priority_applied = false;  ///< SCHED_FIFO was granted
  LatencySummary lateness_us;              ///< realtime: how late the late ticks ended, us
  uint64_t resyncs = 0;                    ///< realtime: clock re-synchronised (too far behind)
  double wall_lost_s = 0.0;                ///< realtime: wall time given up by those re-syncs
  uint64_t outages = 0;                    ///< estimator silences longer than outage_log_s
  double outage_total_s = 0.0, outage_max_s = 0.0;  ///< their lengths (ended ones), s
  double handshake_s = 0.0;                         ///< first sample published -> answered, s
  /// lockstep: per sample, first write -> write of the answered copy, less the time this
  /// process added before that copy (its writes, its resend timer's lateness: a stall here,
  /// not of the link), us
  LatencySummary loss_recovery_us;
  LatencySummary own_delay_us;         ///< lockstep: that added time, per resent sample, us
  uint64_t resent_samples = 0;         ///< lockstep: samples resent at least once
  uint64_t max_resends = 0;            ///< lockstep: most resends of one sample
  uint64_t slow_samples = 0;           ///< lockstep: samples slower than slow_sample_s ...
  uint64_t slow_by_loss_recovery = 0;  ///< ... of which loss recovery alone took that long
};

/// Timing of the last lockstep sample, for sim_server's lockstep_timing.csv (us, wall clock).
struct LockstepTiming {
  uint64_t seq = 0;
  double total_us = 0.0;          ///< first write -> estimate arrived
  double loss_recovery_us = 0.0;  ///< first write -> answered copy written, less own_delay_us
  double own_delay_us = 0.0;   ///< time this process added before that copy: writes, timer lateness
  double round_trip_us = 0.0;  ///< answered copy written -> estimate arrived
  uint32_t resends = 0;
};

class SimLoop {
 public:
  /// Creates the SimBridge. Throws TransportError.
  SimLoop(const TransportOptions& transport, const SimLoopOptions& options);
  ~SimLoop();
  SimLoop(const SimLoop&) = delete;
  SimLoop& operator=(const SimLoop&) = delete;

  /// lockstep: waits up to connect_timeout_s for an estimator; throws TransportError ("no
  /// estimator_service answered within 30 s: <link>") if none. Other modes: starts the clock.
  void Start();

  /// Call after each simulation step with its sample and truth. Publishes them; lockstep: waits
  /// for the estimate of sample.seq and returns it in out[0] (returns 1), throwing
  /// TransportError ("no estimate for sample seq 1234 within 1 s: <link>") on timeout;
  /// realtime/fast: moves the estimates that have arrived into out[0..capacity) and returns how
  /// many; realtime then sleeps until the next period boundary. No allocation.
  int Tick(const SensorSample& sample, const GroundTruth& truth, ContactEstimate* out,
           int capacity);

  /// realtime/fast: waits up to `grace_s` for estimates still in flight and returns them (same
  /// contract as Tick). lockstep: returns 0.
  int Finish(double grace_s, ContactEstimate* out, int capacity);

  /// Loop timing so far (ticks, deadline misses, bridge work percentiles).
  SimLoopStats stats() const;
  /// JSON members for summary.json, without braces:
  /// "clock_mode": "...", "e2e_latency_us": {...}, "estimator_compute_us": {...},
  /// "dds": {samples_published, estimates_received, ..., deadline_misses, ...}
  std::string SummaryJsonMembers() const;

  /// lockstep: the timing of the sample of the last Tick().
  const LockstepTiming& last_lockstep_timing() const { return lockstep_timing_; }
  /// The bridge underneath (latency statistics, counters, DescribeLink()).
  SimBridge& bridge() { return bridge_; }
  /// The loop options in use.
  const SimLoopOptions& options() const { return options_; }

 private:
  void Handshake(const SensorSample& sample, ContactEstimate* out);
  void Pace(std::chrono::steady_clock::time_point t1);
  void WatchOutage(std::chrono::steady_clock::time_point now);

  SimLoopOptions options_;
  SimBridge bridge_;
  std::chrono::steady_clock::time_point next_deadline_{};
  std::chrono::steady_clock::time_point started_{}, last_tick_{};  // Start() .. last Tick()
  void RecordLockstepTiming(uint64_t seq, uint32_t resends, const AnswerTiming& answer);
  LatencyHistogram work_us_, lateness_us_, loss_recovery_us_, own_delay_us_;
  LockstepTiming lockstep_timing_;
  // lockstep: the copies of the current sample: write time and the time this process had
  // added before it, ns
  struct Copy {
    int64_t write_ns = 0;
    int64_t own_ns = 0;
  };
  std::array<Copy, 64> copies_{};
  size_t num_copies_ = 0;
  SimLoopStats stats_;
  RateLimiter resync_log_{1.0};
  bool handshaken_ = false;
  bool in_outage_ = false;
  uint64_t last_seq_ = 0;
  double rtt_mean_s_ = 0.0005;   // lockstep round trips without resend: smoothed mean, s
  double rtt_dev_s_ = 0.0;       // ... and smoothed mean deviation, s
  double rtt_floor_s_ = 0.0005;  // ... and their slowly rising minimum, s
  int64_t outage_from_ns_ = 0;   // arrival of the last estimate before the outage
  uint64_t received_before_outage_ = 0;
};

}  // namespace legwheel::transport
