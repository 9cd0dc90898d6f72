#include "legwheel/transport/estimator_link.hpp"

#include <algorithm>
#include <array>
#include <chrono>

#include "legwheel/logging.hpp"
#include "legwheel/transport/endpoints.hpp"
#include "legwheel/transport/participant.hpp"

namespace legwheel::transport {
namespace {

using Clock = std::chrono::steady_clock;

// Samples taken from DDS, not yet handed on; larger than the reader's history
// (qos::SensorSampleReader(backlog_max_samples), at most kMaxBacklog + 1).
constexpr size_t kQueue = 128;
constexpr int kMaxBacklog = 100;
static_assert(kQueue > static_cast<size_t>(qos::SensorSampleReader(kMaxBacklog).depth),
              "queue too small");
// A seq at most this far behind is a late copy of a resent sample; further back (or seq 0 / 1)
// the simulator restarted.
constexpr uint64_t kLateDuplicateWindow = 1000;

int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double SecondsBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

struct EstimatorLink::Impl {
  Impl(const TransportOptions& options, const SampleLimits& lim, const EstimatorLinkOptions& lo)
      : participant(options),
        limits(lim),
        link(lo),
        samples(participant, participant.TopicName(topic::kSensorSample),
                qos::SensorSampleReader(std::clamp(lo.backlog_max_samples, 1, kMaxBacklog))),
        estimates(participant, participant.TopicName(topic::kContactEstimate),
                  qos::kContactEstimateWriter),
        log(GetLogger("transport")) {
    if (link.bridge_max_samples < 0 || link.backlog_max_samples < 1 ||
        link.backlog_max_samples > kMaxBacklog || !(link.outage_log_s > 0.0)) {
      throw TransportError("EstimatorLinkOptions: bridge_max_samples must be >= 0 (got " +
                           std::to_string(link.bridge_max_samples) +
                           "), backlog_max_samples in [1, " + std::to_string(kMaxBacklog) +
                           "] (got " + std::to_string(link.backlog_max_samples) +
                           "), outage_log_s > 0 (got " + std::to_string(link.outage_log_s) + ")");
    }
  }

  // Answers a rejected sample so a lockstep simulator is not left waiting.
  void PublishRejected(const SensorSample& s) {
    rejected.seq = s.seq;
    rejected.stamp_s = s.stamp_s;
    rejected.robot_id = participant.options().robot_id;
    rejected.status = kEstimateBadInput;
    for (LegEstimate& leg : rejected.legs) leg = LegEstimate{ContactState::kInvalid};
    if (Write(rejected)) {
      ++counters.estimates_published;
    } else {
      ++counters.publish_failures;
    }
  }

  // Writes an estimate stamped with the write time of the sample copy it answers.
  bool Write(const ContactEstimate& e) {
    return head_written_ns > 0 ? estimates.WriteStamped(e, head_written_ns) : estimates.Write(e);
  }

  // True if `s` is a resent copy of a sample still waiting for its answer: the newest queued
  // one, or (nothing queued) the one handed on and not yet answered.
  bool IsPendingCopy(const SensorSample& s) const {
    if (count > 0) return queue[(head + count - 1) % kQueue].seq == s.seq;
    return handed_unanswered && handed_seq == s.seq;
  }

  // Moves every sample of our robot id that DDS holds into the queue (no wait); samples of
  // other robot ids are counted and logged here. Returns how many were queued.
  size_t Fill() {
    size_t n = 0;
    SampleMeta meta;
    const uint32_t own = participant.options().robot_id;
    while (count < kQueue) {
      SensorSample& slot = queue[(head + count) % kQueue];
      if (!samples.Take(&slot, &meta)) break;
      ++counters.samples_received;
      if (slot.robot_id != own) {
        ++counters.samples_foreign;
        uint64_t suppressed = 0;
        if (foreign_log.Allow(Clock::now(), &suppressed)) {
          log->warn(
              "ignoring sample seq {} of robot id {} on {} (this service is robot id {}); "
              "{} more ignored since the last report",
              slot.seq, slot.robot_id, samples.topic_name(), own, suppressed);
        }
        continue;
      }
      if (IsPendingCopy(slot)) {
        ++counters.copies_merged;
        continue;
      }
      written_ns[(head + count) % kQueue] = meta.source_time_ns;
      ++count;
      ++n;
    }
    return n;
  }

  // Drops all but the newest queued sample when the queue is a stale backlog.
  void DropStaleBacklog(Clock::time_point now) {
    if (count <= static_cast<size_t>(link.backlog_max_samples)) return;
    const size_t dropped = count - 1;
    const SensorSample& oldest = queue[head];
    const SensorSample& newest = queue[(head + count - 1) % kQueue];
    // The reader keeps max(backlog_max_samples + 1, 64): the older samples of a longer backlog were
    // overwritten there before they could be taken. They belong to the backlog dropped.
    const uint64_t overwritten =
        have_seq && oldest.seq > expected_seq && oldest.seq - expected_seq <= kLateDuplicateWindow
            ? oldest.seq - expected_seq
            : 0;
    ++counters.backlog_drops;
    counters.samples_dropped += dropped + overwritten;
    uint64_t suppressed = 0;
    if (backlog_log.Allow(now, &suppressed)) {
      log->warn(
          "estimator behind: {} samples queued (seq {}..{}, {:.3f} s of sensor time) and {} "
          "older ones overwritten in the reader; dropped {} stale ones, continuing with the "
          "newest ({} more backlog drops since the last report)",
          count, oldest.seq, newest.seq, newest.stamp_s - oldest.stamp_s, overwritten,
          dropped + overwritten, suppressed);
    }
    head = (head + dropped) % kQueue;
    count = 1;
    backlog_dropped = true;
  }

  // Logs the end of a silence (once) with its length.
  void NoteArrival(const SensorSample& s, Clock::time_point now) {
    if (have_arrival && in_outage) {
      ++counters.outages;
      log->warn("sensor samples resumed after {:.3f} s without any (last seq {}, now seq {})",
                SecondsBetween(last_arrival, now), expected_seq - 1, s.seq);
    }
    in_outage = false;
    have_arrival = true;
    last_arrival = now;
  }

  // Logs the start of a silence (once).
  void CheckSilence(Clock::time_point now) {
    if (!have_arrival || in_outage) return;
    if (SecondsBetween(last_arrival, now) > link.outage_log_s) {
      in_outage = true;
      log->warn("no sensor sample for {:.3f} s (last seq {}); simulator stopped or link down",
                SecondsBetween(last_arrival, now), expected_seq - 1);
    }
  }

  // Classifies a valid sample of our robot id against the previous one.
  SampleEvent Classify(const SensorSample& s, Clock::time_point now, SampleInfo* info) {
    if (!have_seq) return SampleEvent::kSample;
    if (s.seq == expected_seq) return SampleEvent::kSample;
    if (s.seq + 1 == expected_seq) {
      ++counters.duplicates;
      return SampleEvent::kDuplicate;
    }
    uint64_t suppressed = 0;
    if (s.seq < expected_seq && s.seq > 1 && expected_seq - s.seq <= kLateDuplicateWindow) {
      ++counters.duplicates;  // a late copy of an older resent sample: nothing to do
      return SampleEvent::kLateDuplicate;
    }
    if (s.seq < expected_seq) {
      ++counters.restarts;
      ++counters.seq_gaps;
      log->warn("simulator restarted: seq went back from {} to {}; resetting the observer",
                expected_seq - 1, s.seq);
      return SampleEvent::kGap;
    }
    info->missing = s.seq - expected_seq;
    counters.samples_missing += info->missing;
    if (!backlog_dropped && info->missing <= static_cast<uint64_t>(link.bridge_max_samples)) {
      ++counters.gaps_bridged;
      return SampleEvent::kSample;
    }
    ++counters.seq_gaps;
    if (gap_log.Allow(now, &suppressed)) {
      log->warn(
          "sequence gap: expected seq {}, got {} ({} samples missing); resetting the observer "
          "({} more gaps since the last report)",
          expected_seq, s.seq, info->missing, suppressed);
    }
    return SampleEvent::kGap;
  }

  Participant participant;
  SampleLimits limits;
  EstimatorLinkOptions link;
  Reader<SensorSample> samples;
  Writer<ContactEstimate> estimates;
  std::shared_ptr<spdlog::logger> log;
  EstimatorLinkCounters counters;
  bool have_seq = false;
  uint64_t expected_seq = 0;
  std::array<SensorSample, kQueue> queue{};
  std::array<int64_t, kQueue> written_ns{};  // DDS source timestamps of the queued samples
  int64_t head_written_ns = 0;               // ... of the sample just taken off the queue
  LatencyHistogram receive_delay;
  size_t head = 0, count = 0;
  bool backlog_dropped = false;    // the queue's head follows a dropped backlog
  bool handed_unanswered = false;  // the sample last handed on has not been answered yet
  uint64_t handed_seq = 0;         // ... its seq
  bool have_arrival = false, in_outage = false;
  Clock::time_point last_arrival{};
  ContactEstimate rejected;
  ContactEstimate out;
  RateLimiter reject_log{1.0};
  RateLimiter gap_log{1.0};
  RateLimiter backlog_log{1.0};
  RateLimiter foreign_log{5.0};
};

EstimatorLink::EstimatorLink(const TransportOptions& options, const SampleLimits& limits,
                             const EstimatorLinkOptions& link_options)
    : impl_(std::make_unique<Impl>(options, limits, link_options)) {}

EstimatorLink::~EstimatorLink() = default;

SampleEvent EstimatorLink::NextSample(double timeout_s, SensorSample* out, SampleInfo* info) {
  Impl& m = *impl_;
  SampleInfo scratch;
  if (info == nullptr) info = &scratch;
  *info = SampleInfo{};
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  for (;;) {
    if (m.count == 0) {
      if (m.Fill() == 0) {
        const auto now = Clock::now();
        m.CheckSilence(now);
        const double left_s = SecondsBetween(now, deadline);
        if (left_s <= 0.0 || !m.samples.Wait(std::min(left_s, m.link.outage_log_s))) {
          if (Clock::now() >= deadline) return SampleEvent::kTimeout;
        }
        continue;
      }
      m.DropStaleBacklog(Clock::now());
    }
    *out = m.queue[m.head];
    m.head_written_ns = m.written_ns[m.head];
    m.head = (m.head + 1) % kQueue;
    --m.count;
    const auto now = Clock::now();
    uint64_t suppressed = 0;
    m.NoteArrival(*out, now);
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
    const SampleEvent event = m.Classify(*out, now, info);
    if (event == SampleEvent::kLateDuplicate) continue;
    m.backlog_dropped = false;
    m.handed_unanswered = true;
    m.handed_seq = out->seq;
    if (event == SampleEvent::kDuplicate) return event;
    m.have_seq = true;
    m.expected_seq = out->seq + 1;
    ++m.counters.samples_accepted;
    m.receive_delay.Add(1e-3 * static_cast<double>(WallNs() - m.head_written_ns));
    if (m.count == 0 && m.Fill() > 0) m.DropStaleBacklog(now);
    info->superseded = m.count > 0;
    if (info->superseded) ++m.counters.samples_superseded;
    return event;
  }
}

bool EstimatorLink::Publish(const ContactEstimate& estimate) {
  Impl& m = *impl_;
  m.out = estimate;
  m.out.robot_id = m.participant.options().robot_id;
  m.handed_unanswered = false;
  if (m.Write(m.out)) {
    ++m.counters.estimates_published;
    return true;
  }
  ++m.counters.publish_failures;
  return false;
}

void EstimatorLink::ForgetSequence() { impl_->have_seq = false; }

EstimatorLinkCounters EstimatorLink::counters() const { return impl_->counters; }

LatencySummary EstimatorLink::ReceiveDelayStats() const { return impl_->receive_delay.Summary(); }

int EstimatorLink::MatchedSampleWriters() const { return impl_->samples.MatchedWriters(); }

const TransportOptions& EstimatorLink::options() const { return impl_->participant.options(); }

}  // namespace legwheel::transport
