#include "legwheel/transport/sim_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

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
}

SimLoop::~SimLoop() = default;

void SimLoop::Start() {
  if (options_.mode == ClockMode::kLockstep &&
      !bridge_.WaitForEstimator(options_.connect_timeout_s)) {
    throw TransportError("lockstep: no estimator_service connected within " +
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
}

int SimLoop::Tick(const SensorSample& sample, const GroundTruth& truth, ContactEstimate* out,
                  int capacity) {
  const long switches0 = VoluntarySwitches();
  const auto t0 = Clock::now();
  bridge_.Publish(sample, truth);
  ++stats_.ticks;
  if (options_.mode == ClockMode::kLockstep) {
    if (capacity < 1) throw TransportError("SimLoop::Tick: capacity must be >= 1");
    if (!bridge_.WaitForEstimate(sample.seq, options_.estimate_timeout_s, out)) {
      throw TransportError("lockstep: no estimate for sample seq " + std::to_string(sample.seq) +
                           " within " + Trim(options_.estimate_timeout_s) + " s (" +
                           bridge_.DescribeLink() + "); is estimator_service still running?");
    }
    work_us_.Add(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    return 1;
  }
  const int n = bridge_.PollEstimates(out, capacity);
  const auto t1 = Clock::now();
  const double work_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  work_us_.Add(work_us);
  if (work_us > 1e6 * options_.period_s && VoluntarySwitches() > switches0) {
    ++stats_.bridge_blocked_ticks;
  }
  if (options_.mode == ClockMode::kRealtime) {
    if (t1 > next_deadline_) {
      ++stats_.deadline_misses;
      // More than a whole period late: resynchronise instead of bursting to catch up.
      if (t1 - next_deadline_ > Seconds(options_.period_s)) next_deadline_ = t1;
    } else {
      std::this_thread::sleep_until(next_deadline_);
    }
    next_deadline_ += Seconds(options_.period_s);
  }
  return n;
}

int SimLoop::Finish(double grace_s, ContactEstimate* out, int capacity) {
  if (options_.mode == ClockMode::kLockstep) return 0;
  const auto deadline = Clock::now() + Seconds(grace_s);
  int n = 0;
  const uint64_t wanted = bridge_.counters().samples_published;
  while (n < capacity) {
    n += bridge_.PollEstimates(out + n, capacity - n);
    const SimBridgeCounters c = bridge_.counters();
    if (c.estimates_received + c.estimates_unmatched >= wanted || Clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return n;
}

SimLoopStats SimLoop::stats() const {
  SimLoopStats s = stats_;
  s.bridge_work_us = work_us_.Summary();
  return s;
}

std::string SimLoop::SummaryJsonMembers() const {
  const SimBridgeCounters c = bridge_.counters();
  const SimLoopStats s = stats();
  auto u = [](uint64_t v) { return std::to_string(v); };
  return std::string("\"clock_mode\": \"") + ClockModeName(options_.mode) + "\", " +
         "\"e2e_latency_us\": " + LatencyJson(bridge_.LatencyStats()) + ", " +
         "\"estimator_compute_us\": " + LatencyJson(bridge_.ComputeTimeStats()) + ", " +
         "\"dds\": {\"domain\": " + u(bridge_.options().domain_id) + ", \"namespace\": \"" +
         bridge_.options().ns + "\", \"robot_id\": " + u(bridge_.options().robot_id) +
         ", \"samples_published\": " + u(c.samples_published) +
         ", \"publish_failures\": " + u(c.publish_failures) +
         ", \"estimates_received\": " + u(c.estimates_received) +
         ", \"estimates_bad_input\": " + u(c.estimates_bad_input) +
         ", \"estimates_foreign\": " + u(c.estimates_foreign) +
         ", \"estimates_unmatched\": " + u(c.estimates_unmatched) +
         ", \"estimates_dropped\": " + u(c.estimates_dropped) + ", \"ticks\": " + u(s.ticks) +
         ", \"deadline_misses\": " + u(s.deadline_misses) +
         ", \"bridge_blocked_ticks\": " + u(s.bridge_blocked_ticks) +
         ", \"realtime_priority_applied\": " + (s.realtime_priority_applied ? "true" : "false") +
         ", \"bridge_work_us\": " + LatencyJson(s.bridge_work_us) + "}";
}

}  // namespace legwheel::transport
