#include "legwheel/transport/estimator_link.hpp"

#include <chrono>

#include "legwheel/logging.hpp"
#include "legwheel/transport/endpoints.hpp"
#include "legwheel/transport/participant.hpp"

namespace legwheel::transport {

struct EstimatorLink::Impl {
  Impl(const TransportOptions& options, const SampleLimits& lim)
      : participant(options),
        limits(lim),
        samples(participant, participant.TopicName(topic::kSensorSample), qos::kSensorSampleReader),
        estimates(participant, participant.TopicName(topic::kContactEstimate),
                  qos::kContactEstimateWriter),
        log(GetLogger("transport")) {}

  // Answers a rejected sample so a lockstep simulator is not left waiting.
  void PublishRejected(const SensorSample& s) {
    rejected.seq = s.seq;
    rejected.stamp_s = s.stamp_s;
    rejected.robot_id = participant.options().robot_id;
    rejected.status = kEstimateBadInput;
    for (LegEstimate& leg : rejected.legs) leg = LegEstimate{ContactState::kInvalid};
    if (estimates.Write(rejected)) {
      ++counters.estimates_published;
    } else {
      ++counters.publish_failures;
    }
  }

  Participant participant;
  SampleLimits limits;
  Reader<SensorSample> samples;
  Writer<ContactEstimate> estimates;
  std::shared_ptr<spdlog::logger> log;
  EstimatorLinkCounters counters;
  bool have_seq = false;
  uint64_t expected_seq = 0;
  ContactEstimate rejected;
  ContactEstimate out;
  RateLimiter reject_log{1.0};
  RateLimiter gap_log{1.0};
  RateLimiter foreign_log{5.0};
};

EstimatorLink::EstimatorLink(const TransportOptions& options, const SampleLimits& limits)
    : impl_(std::make_unique<Impl>(options, limits)) {}

EstimatorLink::~EstimatorLink() = default;

SampleEvent EstimatorLink::NextSample(double timeout_s, SensorSample* out) {
  Impl& m = *impl_;
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  for (;;) {
    if (!m.samples.Take(out)) {
      const double left_s = std::chrono::duration<double>(deadline - Clock::now()).count();
      if (left_s <= 0.0 || !m.samples.Wait(left_s)) return SampleEvent::kTimeout;
      continue;
    }
    ++m.counters.samples_received;
    const auto now = Clock::now();
    uint64_t suppressed = 0;
    if (out->robot_id != m.participant.options().robot_id) {
      ++m.counters.samples_foreign;
      if (m.foreign_log.Allow(now, &suppressed)) {
        m.log->warn(
            "ignoring sample seq {} of robot id {} on {} (this service is robot id {}); "
            "{} more ignored since the last report",
            out->seq, out->robot_id, m.samples.topic_name(), m.participant.options().robot_id,
            suppressed);
      }
      continue;
    }
    const SampleCheck check = ValidateSample(*out, m.limits);
    if (!check.ok) {
      ++m.counters.samples_rejected;
      if (m.reject_log.Allow(now, &suppressed)) {
        if (check.index >= 0) {
          m.log->warn(
              "rejected sample seq {}: {}[{}] = {} ({}); answered with bad-input status; "
              "{} more rejected since the last report",
              out->seq, check.field, check.index, check.value, check.reason, suppressed);
        } else {
          m.log->warn(
              "rejected sample seq {}: {} = {} ({}); answered with bad-input status; "
              "{} more rejected since the last report",
              out->seq, check.field, check.value, check.reason, suppressed);
        }
      }
      m.PublishRejected(*out);
      m.have_seq = true;
      m.expected_seq = out->seq + 1;
      continue;
    }
    SampleEvent event = SampleEvent::kSample;
    if (m.have_seq && out->seq != m.expected_seq) {
      event = SampleEvent::kGap;
      ++m.counters.seq_gaps;
      if (out->seq > m.expected_seq) m.counters.samples_missing += out->seq - m.expected_seq;
      if (m.gap_log.Allow(now, &suppressed)) {
        m.log->warn(
            "sequence gap: expected seq {}, got {}; resetting the observer "
            "({} more gaps since the last report)",
            m.expected_seq, out->seq, suppressed);
      }
    }
    m.have_seq = true;
    m.expected_seq = out->seq + 1;
    ++m.counters.samples_accepted;
    return event;
  }
}

bool EstimatorLink::Publish(const ContactEstimate& estimate) {
  Impl& m = *impl_;
  m.out = estimate;
  m.out.robot_id = m.participant.options().robot_id;
  if (m.estimates.Write(m.out)) {
    ++m.counters.estimates_published;
    return true;
  }
  ++m.counters.publish_failures;
  return false;
}

void EstimatorLink::ForgetSequence() { impl_->have_seq = false; }

EstimatorLinkCounters EstimatorLink::counters() const { return impl_->counters; }

int EstimatorLink::MatchedSampleWriters() const { return impl_->samples.MatchedWriters(); }

const TransportOptions& EstimatorLink::options() const { return impl_->participant.options(); }

}  // namespace legwheel::transport
