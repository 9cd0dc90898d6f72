// Test helper: a stand-in estimator on EstimatorLink in its own thread, answering every sample
// with a deterministic estimate (test::MakeEstimate) and counting gaps.
#pragma once

#include <atomic>
#include <thread>

#include "legwheel/transport/estimator_link.hpp"
#include "test_samples.hpp"

namespace legwheel::test {

using transport::EstimatorLink;
using transport::EstimatorLinkCounters;
using transport::SampleEvent;
using transport::SampleLimits;
using transport::TransportOptions;

/// Answers every sample with Answer(sample) until destroyed; counts kGap events.
class EchoEstimator {
 public:
  explicit EchoEstimator(const TransportOptions& options) : link_(options, SampleLimits{}) {
    thread_ = std::thread([this] { Run(); });
  }
  ~EchoEstimator() {
    stop_ = true;
    thread_.join();
  }
  EstimatorLinkCounters counters() const { return link_.counters(); }
  int gaps_seen() const { return gaps_seen_; }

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
      link_.Publish(Answer(s));
    }
  }
  EstimatorLink link_;
  std::atomic<bool> stop_{false};
  std::atomic<int> gaps_seen_{0};
  std::thread thread_;
};

}  // namespace legwheel::test
