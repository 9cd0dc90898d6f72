#include "legwheel/transport/sim_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "legwheel/logging.hpp"

namespace legwheel::transport {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

int64_t NanosBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(b - a).count();
}

long VoluntarySwitches() {
  rusage ru{};
  getrusage(RUSAGE_THREAD, &ru);
  return ru.ru_nvcsw;
}

std::string Trim(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// "lockstep": {...}, for summary.json (lockstep only; empty otherwise).
std::string LockstepJson(const SimLoopOptions& o, const SimLoopStats& s) {
  if (o.mode != ClockMode::kLockstep) return "";
  return "\"lockstep\": {\"loss_recovery_us\": " + LatencyJson(s.loss_recovery_us) +
         ", \"own_delay_us\": " + LatencyJson(s.own_delay_us) +
         ", \"resent_samples\": " + std::to_string(s.resent_samples) +
         ", \"max_resends\": " + std::to_string(s.max_resends) +
         ", \"slow_sample_s\": " + Trim(o.slow_sample_s) +
         ", \"slow_samples\": " + std::to_string(s.slow_samples) +
         ", \"slow_by_loss_recovery\": " + std::to_string(s.slow_by_loss_recovery) + "}, ";
}

}  // namespace

ClockMode ParseClockMode(const std::string& name) {
  if (name == "lockstep") return ClockMode::kLockstep;
  if (name == "realtime") return ClockMode::kRealtime;
  if (name == "fast") return ClockMode::kFast;
  throw TransportError("unknown clock mode '" + name + "': expected lockstep, realtime or fast");
}

const char* ClockModeName(ClockMode mode) {
  switch (mode) {
    case ClockMode::kLockstep:
      return "lockstep";
    case ClockMode::kRealtime:
      return "realtime";
    case ClockMode::kFast:
      return "fast";
  }
  return "?";
}

SimLoop::SimLoop(const TransportOptions& transport, const SimLoopOptions& options)
    : options_(options), bridge_(transport) {
  if (!(options_.period_s > 0.0)) throw TransportError("SimLoop period_s must be > 0");
  if (!(options_.handshake_resend_s > 0.0) || !(options_.outage_log_s > 0.0) ||
      !(options_.max_estimate_age_s > 0.0) || !(options_.max_catchup_s >= 0.0)) {
    throw TransportError(
        "SimLoopOptions: handshake_resend_s, outage_log_s and max_estimate_age_s must be > 0, "
        "max_catchup_s >= 0 (got " +
        Trim(options_.handshake_resend_s) + ", " + Trim(options_.outage_log_s) + ", " +
        Trim(options_.max_estimate_age_s) + ", " + Trim(options_.max_catchup_s) + ")");
  }
  if (!(options_.resend_backoff >= 1.0 && options_.resend_backoff <= 10.0) ||
      !(options_.resend_max_s > 0.0) || !(options_.slow_sample_s > 0.0)) {
    throw TransportError(
        "SimLoopOptions: resend_backoff must be in [1, 10], resend_max_s and slow_sample_s > 0 "
        "(got " +
        Trim(options_.resend_backoff) + ", " + Trim(options_.resend_max_s) + ", " +
        Trim(options_.slow_sample_s) + ")");
  }
  // Lockstep: the simulated clock waits for every estimate, so none is ever stale.
  bridge_.SetMaxEstimateAge(options_.mode == ClockMode::kLockstep ? 0.0
                                                                  : options_.max_estimate_age_s);
}

SimLoop::~SimLoop() = default;

void SimLoop::Start() {
  const bool handshake = options_.mode == ClockMode::kLockstep || options_.start_handshake;
  if (handshake && !bridge_.WaitForEstimator(options_.connect_timeout_s)) {
    throw TransportError(std::string(ClockModeName(options_.mode)) +
                         ": no estimator_service connected within " +
                         Trim(options_.connect_timeout_s) + " s (" + bridge_.DescribeLink() +
                         "); start estimator_service with the same --domain and --namespace");
  }
  if (options_.mode == ClockMode::kRealtime && options_.realtime_priority > 0) {
    sched_param param{};
    param.sched_priority = options_.realtime_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    stats_.realtime_priority_applied = rc == 0;
    if (rc != 0) {
      GetLogger("transport")
          ->warn(
              "realtime: cannot set SCHED_FIFO priority {} ({}); running with normal "
              "scheduling, deadline misses are likely on a loaded machine",
              options_.realtime_priority, std::strerror(rc));
    }
  }
  next_deadline_ = Clock::now() + Seconds(options_.period_s);
  started_ = Clock::now();
}

// The first sample of a handshaken run: published, then resent until its estimate comes back
// (a sample written before the estimator's reader has matched our writer is never delivered).
void SimLoop::Handshake(const SensorSample& sample, ContactEstimate* out) {
  const auto t0 = Clock::now();
  const auto deadline = t0 + Seconds(options_.connect_timeout_s);
  while (!bridge_.WaitForEstimate(sample.seq, options_.handshake_resend_s, out)) {
    if (Clock::now() >= deadline) {
      throw TransportError(std::string(ClockModeName(options_.mode)) +
                           ": start handshake: no estimate for the first sample (seq " +
                           std::to_string(sample.seq) + ") within " +
                           Trim(options_.connect_timeout_s) + " s (" + bridge_.DescribeLink() +
                           "); is estimator_service still running?");
    }
    bridge_.Resend();
  }
  handshaken_ = true;
  stats_.handshake_s = std::chrono::duration<double>(Clock::now() - t0).count();
  bridge_.ClearLatencyStats();  // the handshake is timed apart (handshake_s)
  if (bridge_.counters().samples_resent > 0) {
    GetLogger("transport")
        ->info("start handshake: first sample seq {} answered after {:.3f} s ({} resends)",
               sample.seq, stats_.handshake_s, bridge_.counters().samples_resent);
  }
}

// realtime: sleep to the next deadline; a late tick does not sleep, so the ticks after it
// catch up; further behind than max_catchup_s the clock is re-synchronised (reported).
void SimLoop::Pace(Clock::time_point t1) {
  if (t1 > next_deadline_) {
    ++stats_.deadline_misses;
    const auto late = t1 - next_deadline_;
    lateness_us_.Add(std::chrono::duration<double, std::micro>(late).count());
    if (late > Seconds(options_.max_catchup_s)) {
      const double late_s = std::chrono::duration<double>(late).count();
      ++stats_.resyncs;
      stats_.wall_lost_s += late_s;
      uint64_t suppressed = 0;
      if (resync_log_.Allow(t1, &suppressed)) {
        GetLogger("transport")
            ->warn(
                "realtime: {:.3f} s behind the wall clock at tick {}; re-synchronised (the "
                "simulation is slower than real time here); {:.3f} s lost so far in {} "
                "re-syncs",
                late_s, stats_.ticks, stats_.wall_lost_s, stats_.resyncs);
      }
      next_deadline_ = t1;
    }
  } else {
    std::this_thread::sleep_until(next_deadline_);
  }
  next_deadline_ += Seconds(options_.period_s);
}

// Logs once when the estimates stop for longer than outage_log_s, and once when they resume.
void SimLoop::WatchOutage(Clock::time_point now) {
  const SimBridgeCounters c = bridge_.counters();
  if (c.last_arrival_ns == 0) return;
  const int64_t now_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
  if (!in_outage_) {
    if (now_ns - c.last_arrival_ns > static_cast<int64_t>(options_.outage_log_s * 1e9)) {
      in_outage_ = true;
      outage_from_ns_ = c.last_arrival_ns;
      received_before_outage_ = c.estimates_received;
      GetLogger("transport")
          ->warn("no estimate for {:.3f} s (last for seq {}); estimator stopped or link down",
                 1e-9 * static_cast<double>(now_ns - c.last_arrival_ns), c.last_seq_received);
    }
    return;
  }
  if (c.estimates_received == received_before_outage_) return;
  in_outage_ = false;
  const double length_s = 1e-9 * static_cast<double>(c.last_arrival_ns - outage_from_ns_);
  ++stats_.outages;
  stats_.outage_total_s += length_s;
  stats_.outage_max_s = std::max(stats_.outage_max_s, length_s);
  GetLogger("transport")
      ->warn("estimates resumed after a {:.3f} s outage (now seq {}){}", length_s,
             c.last_seq_received,
             (c.last_status & kEstimateReset) ? "; the estimator restarted its observer" : "");
}

int SimLoop::Tick(const SensorSample& sample, const GroundTruth& truth, ContactEstimate* out,
                  int capacity) {
  const long switches0 = VoluntarySwitches();
  const auto t0 = Clock::now();
  // Lockstep: the secondary topics go out after the estimate is in, off the critical path.
  const bool lockstep = options_.mode == ClockMode::kLockstep && handshaken_;
  if (lockstep) {
    bridge_.PublishSample(sample);
  } else {
    bridge_.Publish(sample, truth);
  }
  const auto published = Clock::now();
  last_seq_ = sample.seq;
  ++stats_.ticks;
  const bool handshake = options_.mode == ClockMode::kLockstep || options_.start_handshake;
  if (handshake && !handshaken_) {
    if (capacity < 1) throw TransportError("SimLoop::Tick: capacity must be >= 1");
    Handshake(sample, out);
    next_deadline_ = Clock::now() + Seconds(options_.period_s);
    last_tick_ = Clock::now();
    return 1;
  }
  if (options_.mode == ClockMode::kLockstep) {
    if (capacity < 1) throw TransportError("SimLoop::Tick: capacity must be >= 1");
    // Best-effort samples and estimates: a round trip that takes much longer than usual lost a
    // packet; resend the sample (the estimator answers a repeated seq with the same estimate),
    // each further resend of it a little later (a stalled estimator is not flooded).
    const auto give_up = t0 + Seconds(options_.estimate_timeout_s);
    // A load spike inflates the mean and the deviation: never wait more than 3 mean round
    // trips, nor more than twice the link's own round trip (the floor) + resend_max_s.
    const double max_resend_s = 2.0 * rtt_floor_s_ + options_.resend_max_s;
    const double first_resend_s = std::clamp(
        std::min(rtt_mean_s_ + 4.0 * rtt_dev_s_, 3.0 * rtt_mean_s_ + options_.resend_min_s),
        options_.resend_min_s, std::max(options_.resend_min_s, max_resend_s));
    double resend_s = first_resend_s;
    uint32_t resends = 0;
    // Time this process added before each copy: its writes, its resend timer's lateness.
    int64_t own_ns = NanosBetween(t0, published);
    num_copies_ = 0;
    copies_[num_copies_++] = {bridge_.last_write_ns(), own_ns};
    AnswerTiming answer;
    for (;;) {
      const auto wait_from = Clock::now();
      const double left_s = std::chrono::duration<double>(give_up - wait_from).count();
      const double wait_s = std::min(resend_s, std::max(left_s, 0.0));
      if (bridge_.WaitForEstimate(sample.seq, wait_s, out, &answer)) break;
      const auto now = Clock::now();
      if (now >= give_up) {
        throw TransportError("lockstep: no estimate for sample seq " + std::to_string(sample.seq) +
                             " within " + Trim(options_.estimate_timeout_s) + " s (" +
                             bridge_.DescribeLink() + "); is estimator_service still running?");
      }
      // A timer firing late: this process was not running (a machine stall, not the link).
      own_ns += std::max<int64_t>(0, NanosBetween(wait_from + Seconds(wait_s), now));
      bridge_.Resend();
      own_ns += NanosBetween(now, Clock::now());
      if (num_copies_ < copies_.size()) copies_[num_copies_++] = {bridge_.last_write_ns(), own_ns};
      ++resends;
      resend_s = std::min(resend_s * options_.resend_backoff, max_resend_s);
    }
    RecordLockstepTiming(sample.seq, resends, answer);
    if (resends == 0) {  // undisturbed round trips set the resend time (as TCP's RTO)
      // Clipped: a round trip that spanned a stall of the machine (both processes waiting,
      // seen here as one slow answer) must not set the resend time for the samples after it.
      const double rtt_s = std::min(std::chrono::duration<double>(Clock::now() - t0).count(),
                                    2.0 * rtt_mean_s_ + options_.resend_min_s);
      const double err_s = rtt_s - rtt_mean_s_;
      // The floor follows a faster round trip at once and a slower one only slowly (a longer
      // link delay), so it stays the link's own round trip under load.
      rtt_floor_s_ = rtt_s < rtt_floor_s_ ? rtt_s : rtt_floor_s_ + (rtt_s - rtt_floor_s_) / 256.0;
      rtt_mean_s_ += err_s / 8.0;
      rtt_dev_s_ += (std::abs(err_s) - rtt_dev_s_) / 4.0;
    }
    bridge_.PublishSecondary(truth);
    last_tick_ = Clock::now();
    work_us_.Add(std::chrono::duration<double, std::micro>(last_tick_ - t0).count());
    return 1;
  }
  const int n = bridge_.PollEstimates(out, capacity);
  const auto t1 = Clock::now();
  const double work_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  work_us_.Add(work_us);
  if (work_us > 1e6 * options_.period_s && VoluntarySwitches() > switches0) {
    ++stats_.bridge_blocked_ticks;
  }
  WatchOutage(t1);
  if (options_.mode == ClockMode::kRealtime) Pace(t1);
  last_tick_ = Clock::now();
  return n;
}

int SimLoop::Finish(double grace_s, ContactEstimate* out, int capacity) {
  if (options_.mode == ClockMode::kLockstep) return 0;
  const auto deadline = Clock::now() + Seconds(grace_s);
  int n = 0;
  const uint64_t wanted = bridge_.counters().samples_published;
  while (n < capacity) {
    // Counters first, then poll: whatever the counters saw has been queued before the poll.
    const SimBridgeCounters c = bridge_.counters();
    n += bridge_.PollEstimates(out + n, capacity - n);
    const bool newest_answered = c.last_arrival_ns != 0 && c.last_seq_received == last_seq_;
    if (c.estimates_received + c.estimates_unmatched >= wanted || newest_answered ||
        Clock::now() >= deadline) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (in_outage_) {
    const SimBridgeCounters c = bridge_.counters();
    GetLogger("transport")
        ->warn("run ended during an estimator outage: no estimate since seq {} ({} samples)",
               c.last_seq_received, last_seq_ - c.last_seq_received);
  }
  return n;
}

// Splits the lockstep sample's time into loss recovery (waiting for copies that were lost, less
// the time this process added: its writes, its timer's lateness) and the answered copy's round
// trip, and counts it.
void SimLoop::RecordLockstepTiming(uint64_t seq, uint32_t resends, const AnswerTiming& answer) {
  LockstepTiming& t = lockstep_timing_;
  t = LockstepTiming{};
  t.seq = seq;
  t.resends = resends;
  int64_t own_ns = copies_[num_copies_ - 1].own_ns;  // more than 64 copies: all of it
  for (size_t i = 0; i < num_copies_; ++i) {
    if (copies_[i].write_ns == answer.answered_write_ns) own_ns = copies_[i].own_ns;
  }
  if (answer.first_write_ns != 0) {
    t.total_us = 1e-3 * static_cast<double>(answer.arrival_ns - answer.first_write_ns);
    t.round_trip_us = 1e-3 * static_cast<double>(answer.arrival_ns - answer.answered_write_ns);
    t.own_delay_us = 1e-3 * static_cast<double>(own_ns);
    t.loss_recovery_us =
        std::max(0.0, 1e-3 * static_cast<double>(answer.answered_write_ns - answer.first_write_ns) -
                          t.own_delay_us);
  }
  loss_recovery_us_.Add(t.loss_recovery_us);
  if (t.resends > 0) {
    ++stats_.resent_samples;
    stats_.max_resends = std::max<uint64_t>(stats_.max_resends, t.resends);
    own_delay_us_.Add(t.own_delay_us);
  }
  if (t.total_us > 1e6 * options_.slow_sample_s) {
    ++stats_.slow_samples;
    if (t.loss_recovery_us > 1e6 * options_.slow_sample_s) ++stats_.slow_by_loss_recovery;
  }
}

SimLoopStats SimLoop::stats() const {
  SimLoopStats s = stats_;
  s.bridge_work_us = work_us_.Summary();
  s.lateness_us = lateness_us_.Summary();
  s.loss_recovery_us = loss_recovery_us_.Summary();
  s.own_delay_us = own_delay_us_.Summary();
  return s;
}

std::string SimLoop::SummaryJsonMembers() const {
  const SimBridgeCounters c = bridge_.counters();
  const SimLoopStats s = stats();
  const LatencyBreakdown b = bridge_.BreakdownStats();
  auto u = [](uint64_t v) { return std::to_string(v); };
  auto d = [](double v) { return Trim(v); };
  return std::string("\"clock_mode\": \"") + ClockModeName(options_.mode) + "\", " +
         "\"e2e_latency_us\": " + LatencyJson(bridge_.LatencyStats()) + ", " +
         "\"estimator_compute_us\": " + LatencyJson(bridge_.ComputeTimeStats()) + ", " +
         "\"latency_breakdown_us\": {\"sample_write\": " + LatencyJson(b.sample_write_us) +
         ", \"answered_round_trip\": " + LatencyJson(b.answered_round_trip_us) +
         ", \"resend_recovery\": " + LatencyJson(b.resend_recovery_us) +
         ", \"sim_wake\": " + LatencyJson(b.wake_us) + "}, " + LockstepJson(options_, s) +
         "\"dds\": {\"domain\": " + u(bridge_.options().domain_id) + ", \"namespace\": \"" +
         bridge_.options().ns + "\", \"robot_id\": " + u(bridge_.options().robot_id) +
         ", \"samples_published\": " + u(c.samples_published) +
         ", \"publish_failures\": " + u(c.publish_failures) +
         ", \"estimates_received\": " + u(c.estimates_received) +
         ", \"estimates_bad_input\": " + u(c.estimates_bad_input) +
         ", \"estimates_foreign\": " + u(c.estimates_foreign) +
         ", \"estimates_unmatched\": " + u(c.estimates_unmatched) +
         ", \"estimates_dropped\": " + u(c.estimates_dropped) +
         ", \"estimates_duplicate\": " + u(c.estimates_duplicate) +
         ", \"estimates_stale\": " + u(c.estimates_stale) +
         ", \"max_estimate_age_s\": " + d(options_.max_estimate_age_s) +
         ", \"samples_resent\": " + u(c.samples_resent) + ", \"handshake_s\": " + d(s.handshake_s) +
         ", \"outages\": " + u(s.outages) + ", \"outage_total_s\": " + d(s.outage_total_s) +
         ", \"outage_max_s\": " + d(s.outage_max_s) + ", \"ticks\": " + u(s.ticks) +
         ", \"deadline_misses\": " + u(s.deadline_misses) +
         ", \"bridge_blocked_ticks\": " + u(s.bridge_blocked_ticks) +
         ", \"realtime_priority_applied\": " + (s.realtime_priority_applied ? "true" : "false") +
         ", \"lateness_us\": " + LatencyJson(s.lateness_us) +
         ", \"run_wall_s\": " + d(std::chrono::duration<double>(last_tick_ - started_).count()) +
         ", \"resyncs\": " + u(s.resyncs) + ", \"wall_lost_s\": " + d(s.wall_lost_s) +
         ", \"bridge_work_us\": " + LatencyJson(s.bridge_work_us) + "}";
}

}  // namespace legwheel::transport
