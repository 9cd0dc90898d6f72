// Test helper: a stand-in estimator on EstimatorLink in its own thread, answering every sample
// with a deterministic estimate (test::MakeEstimate) and counting gaps; optionally it sleeps
// once, before taking a given seq (a process the machine did not run for a while).
#pragma once

#include <atomic>
#include <chrono>
#include <thread>

#include "legwheel/transport/estimator_link.hpp"
#include "test_samples.hpp"

namespace legwheel::test {

using transport::EstimatorLink;
using transport::EstimatorLinkCounters;
using transport::SampleEvent;
using transport::SampleLimits;
using transport::TransportOptions;

/// Answers every sample with Answer(sample) until destroyed; counts kGap events. With `stall`,
/// sleeps that long once, after answering seq stall_seq - 1 (the next sample and its resent
/// copies queue up meanwhile).
class EchoEstimator {
 public:
  explicit EchoEstimator(const TransportOptions& options, uint64_t stall_seq = 0,
                         std::chrono::milliseconds stall = std::chrono::milliseconds(0))
      : link_(options, SampleLimits{}), stall_seq_(stall_seq), stall_(stall) {
    thread_ = std::thread([this] { Run(); });
  }
  ~EchoEstimator() { Stop(); }
  /// Stops answering (joins the answering thread); idempotent.
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  /// Stops answering, then returns the link's counters: the link is single-threaded, so they
  /// are read only once its thread has ended.
  EstimatorLinkCounters counters() {
    Stop();
    return link_.counters();
  }
  int gaps_seen() const { return gaps_seen_; }
  /// The seq of the first sample handed on (UINT64_MAX before any).
  uint64_t first_seq() const { return first_seq_; }

  static ContactEstimate Answer(const SensorSample& s) {
    ContactEstimate e = MakeEstimate(s.seq);
    e.stamp_s = s.stamp_s;
    e.w_body[0] = s.motor_torque_nm[0] * 2.0;
    return e;
  }

 private:
  void Run() {
    SensorSample s;
    while (!stop_) {
      const SampleEvent ev = link_.NextSample(0.05, &s);
      if (ev == SampleEvent::kTimeout) continue;
      if (ev == SampleEvent::kGap) ++gaps_seen_;
      if (first_seq_ == UINT64_MAX) first_seq_ = s.seq;
      link_.Publish(Answer(s));
      if (stall_.count() > 0 && s.seq + 1 == stall_seq_ && !stalled_) {
        stalled_ = true;
        std::this_thread::sleep_for(stall_);
      }
    }
  }
  EstimatorLink link_;
  uint64_t stall_seq_;
  std::chrono::milliseconds stall_;
  bool stalled_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<int> gaps_seen_{0};
  std::atomic<uint64_t> first_seq_{UINT64_MAX};
  std::thread thread_;
};

}  // namespace legwheel::test
