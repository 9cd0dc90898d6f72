#include "legwheel/transport/sim_bridge.hpp"

#include <array>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <thread>

#include "convert.hpp"
#include "dds_util.hpp"
#include "legwheel/transport/endpoints.hpp"
#include "legwheel/transport/participant.hpp"

namespace legwheel::transport {
namespace {

using Clock = std::chrono::steady_clock;

int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

constexpr size_t kPublishRing = 1u << 14;  // publish times of the last 16.4 s at 1 kHz
constexpr size_t kArrivalRing = 1024;      // estimates received, not yet consumed
constexpr int kTakeBatch = 16;

}  // namespace

struct SimBridge::Impl {
  explicit Impl(const TransportOptions& options)
      : participant(options),
        samples(participant, participant.TopicName(topic::kSensorSample), qos::kSensorSample),
        truth(participant, participant.TopicName(topic::kGroundTruth), qos::kGroundTruth) {
    const TransportOptions& o = participant.options();
    const std::string frame = o.ns.empty() ? "base_link" : o.ns + "/base_link";
    std::strncpy(imu_frame.data(), frame.c_str(), imu_frame.size() - 1);
    if (o.publish_ros_std) {
      imu =
          std::make_unique<detail::RawWriter>(participant.handle(), &sensor_msgs_msg_dds__Imu__desc,
                                              participant.TopicName(topic::kImu), qos::kRosSensor);
      joints = std::make_unique<detail::RawWriter>(
          participant.handle(), &sensor_msgs_msg_dds__JointState__desc,
          participant.TopicName(topic::kJointStates), qos::kRosSensor);
      std::memset(&imu_msg, 0, sizeof(imu_msg));
      detail::InitJointState(&joint_storage, empty_frame.data(), &joint_msg);
    }
    if (o.publish_clock) {
      clock = std::make_unique<detail::RawWriter>(participant.handle(),
                                                  &rosgraph_msgs_msg_dds__Clock__desc,
                                                  topic::kClockTopic, qos::kClock);
    }
    for (auto& b : take_samples) std::memset(&b, 0, sizeof(b));
    // The reader last: its listener may fire as soon as it exists.
    listener = dds_create_listener(this);
    dds_lset_data_available(listener, &Impl::OnDataAvailable);
    estimates = std::make_unique<detail::RawReader>(
        participant.handle(), &legwheel_msgs_msg_dds__ContactEstimate__desc,
        participant.TopicName(topic::kContactEstimate), qos::kContactEstimateReader, listener);
  }

  ~Impl() {
    estimates.reset();  // waits for a running listener callback, then no more callbacks
    dds_delete_listener(listener);
  }

  // Cyclone listener thread: take every estimate, stamp its arrival, queue it.
  static void OnDataAvailable(dds_entity_t reader, void* arg) {
    static_cast<Impl*>(arg)->Drain(reader);
  }

  void Drain(dds_entity_t reader) {
    for (;;) {
      void* buf[kTakeBatch];
      dds_sample_info_t info[kTakeBatch];
      for (int i = 0; i < kTakeBatch; ++i) buf[i] = &take_samples[i];
      const dds_return_t n = dds_take(reader, buf, info, kTakeBatch, kTakeBatch);
      if (n <= 0) return;
      const int64_t arrival_ns = NowNs();
      const int64_t arrival_wall_ns = WallNs();
      // Convert outside the lock: the simulation thread only ever waits for the queue push.
      int valid = 0;
      for (int i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        written_ns[valid] = info[i].source_timestamp;
        detail::FromDds(take_samples[i], &batch[valid++]);
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        for (int i = 0; i < valid; ++i) {
          ContactEstimate& e = batch[i];
          if (e.robot_id != participant.options().robot_id) {
            ++counters.estimates_foreign;
            continue;
          }
          PublishRecord& rec = publish_ring[e.seq % kPublishRing];
          AnswerTiming timing{rec.t_wall_ns, written_ns[i], arrival_wall_ns};
          if (!rec.valid && rec.seq == e.seq && rec.t_ns != 0) {
            ++counters.estimates_duplicate;  // answer to a resent sample, already answered
            continue;
          }
          ++counters.estimates_received;
          last_seq_received = e.seq;
          counters.last_seq_received = e.seq;
          counters.last_status = e.status;
          counters.last_arrival_ns = arrival_ns;
          if (e.status & kEstimateBadInput) ++counters.estimates_bad_input;
          if (rec.valid && rec.seq == e.seq) {
            const int64_t age_ns = arrival_ns - rec.t_ns;
            recovery.Add(1e-3 * static_cast<double>(written_ns[i] - rec.t_wall_ns));
            latency.Add(1e-3 * static_cast<double>(age_ns));
            compute.Add(e.compute_time_us);
            rec.valid = false;
            if (age_ns > max_age_ns) {
              e.status |= kEstimateStale;
              ++counters.estimates_stale;
            }
          } else {
            ++counters.estimates_unmatched;
            timing = AnswerTiming{};
          }
          round_trip.Add(1e-3 * static_cast<double>(arrival_wall_ns - written_ns[i]));
          if (arrival_count == kArrivalRing) {
            ++counters.estimates_dropped;
            continue;
          }
          arrival_at_ns[(arrival_head + arrival_count) % kArrivalRing] = arrival_ns;
          arrival_ring[(arrival_head + arrival_count) % kArrivalRing] = e;
          arrival_timing[(arrival_head + arrival_count) % kArrivalRing] = timing;
          ++arrival_count;
        }
      }
      arrived.notify_all();
      if (n < kTakeBatch) return;
    }
  }

  // Pops the oldest arrived estimate; mutex held by the caller.
  bool PopLocked(ContactEstimate* out) {
    if (arrival_count == 0) return false;
    *out = arrival_ring[arrival_head];
    popped_arrival_ns = arrival_at_ns[arrival_head];
    popped_timing = arrival_timing[arrival_head];
    arrival_head = (arrival_head + 1) % kArrivalRing;
    --arrival_count;
    return true;
  }

  struct PublishRecord {
    uint64_t seq = 0;
    int64_t t_ns = 0;       // first write, steady clock
    int64_t t_wall_ns = 0;  // ... its source timestamp (wall clock)
    bool valid = false;
  };

  // Writes the sample with a source timestamp taken here (the estimator echoes it).
  bool WriteSample() {
    const int64_t wall_ns = WallNs();
    const bool ok = samples.WriteStamped(sample_out, wall_ns);
    std::lock_guard<std::mutex> lock(mutex);
    last_write_ns = wall_ns;
    return ok;
  }

  Participant participant;
  Writer<SensorSample> samples;
  Writer<GroundTruth> truth;
  std::unique_ptr<detail::RawWriter> imu, joints, clock;
  std::array<char, 128> imu_frame{};
  std::array<char, 1> empty_frame{};
  detail::DdsImu imu_msg;
  detail::DdsJointState joint_msg;
  detail::JointStateStorage joint_storage;
  detail::DdsClock clock_msg{};
  SensorSample sample_out;

  mutable std::mutex mutex;  // guards everything below
  std::condition_variable arrived;
  std::array<PublishRecord, kPublishRing> publish_ring{};
  std::array<ContactEstimate, kArrivalRing> arrival_ring{};
  std::array<int64_t, kArrivalRing> arrival_at_ns{};  // steady clock, per queued estimate
  std::array<AnswerTiming, kArrivalRing> arrival_timing{};
  int64_t popped_arrival_ns = 0;
  AnswerTiming popped_timing;
  int64_t last_write_ns = 0;
  LatencyHistogram sample_write, round_trip, recovery, wake;
  size_t arrival_head = 0, arrival_count = 0;
  LatencyHistogram latency, compute;
  SimBridgeCounters counters;
  uint64_t last_seq_published = 0, last_seq_received = 0;
  int64_t max_age_ns = INT64_MAX;
  std::array<detail::DdsContactEstimate, kTakeBatch> take_samples;  // listener thread only
  std::array<ContactEstimate, kTakeBatch> batch;                    // listener thread only
  std::array<int64_t, kTakeBatch> written_ns{};                     // listener thread only

  dds_listener_t* listener = nullptr;
  std::unique_ptr<detail::RawReader> estimates;
};

SimBridge::SimBridge(const TransportOptions& options) : impl_(std::make_unique<Impl>(options)) {}

SimBridge::~SimBridge() = default;

bool SimBridge::EstimatorConnected() const {
  return impl_->samples.MatchedReaders() > 0 && impl_->estimates->MatchedWriters() > 0;
}

bool SimBridge::WaitForEstimator(double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  while (!EstimatorConnected()) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Both matches are seen from our side; give the peer a moment to finish matching our writer,
  // so the first sample is not sent before its reader knows it.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return true;
}

bool SimBridge::Publish(const SensorSample& sample, const GroundTruth& truth) {
  const bool ok = PublishSample(sample);
  return PublishSecondary(truth) && ok;
}

bool SimBridge::PublishSample(const SensorSample& sample) {
  Impl& m = *impl_;
  m.sample_out = sample;
  m.sample_out.robot_id = m.participant.options().robot_id;
  const int64_t w0 = NowNs();
  const int64_t wall_ns = WallNs();
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    Impl::PublishRecord& rec = m.publish_ring[sample.seq % kPublishRing];
    rec.seq = sample.seq;
    rec.t_ns = w0;
    rec.t_wall_ns = wall_ns;
    rec.valid = true;
    m.last_seq_published = sample.seq;
    m.last_write_ns = wall_ns;
  }
  const bool ok = m.samples.WriteStamped(m.sample_out, wall_ns);
  const int64_t w1 = NowNs();
  std::lock_guard<std::mutex> lock(m.mutex);
  m.sample_write.Add(1e-3 * static_cast<double>(w1 - w0));
  ++m.counters.samples_published;
  if (!ok) ++m.counters.publish_failures;
  return ok;
}

bool SimBridge::PublishSecondary(const GroundTruth& truth) {
  Impl& m = *impl_;
  const TransportOptions& o = m.participant.options();
  bool ok = m.truth.Write(truth, o.robot_id);
  if (m.imu) {
    detail::ToImu(m.sample_out, detail::ImuCovariance{}, m.imu_frame.data(), &m.imu_msg);
    ok = dds_write(m.imu->writer, &m.imu_msg) == DDS_RETCODE_OK && ok;
    detail::ToJointState(m.sample_out, &m.joint_storage, &m.joint_msg);
    ok = dds_write(m.joints->writer, &m.joint_msg) == DDS_RETCODE_OK && ok;
  }
  if (m.clock) {
    m.clock_msg.clock = detail::ToRosTime(m.sample_out.stamp_s);
    ok = dds_write(m.clock->writer, &m.clock_msg) == DDS_RETCODE_OK && ok;
  }
  if (!ok) {
    std::lock_guard<std::mutex> lock(m.mutex);
    ++m.counters.publish_failures;
  }
  return ok;
}

bool SimBridge::Resend() {
  Impl& m = *impl_;
  const bool ok = m.WriteSample();
  std::lock_guard<std::mutex> lock(m.mutex);
  ++m.counters.samples_resent;
  if (!ok) ++m.counters.publish_failures;
  return ok;
}

void SimBridge::SetMaxEstimateAge(double age_s) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->max_age_ns = age_s > 0.0 && age_s < 1e9 ? static_cast<int64_t>(age_s * 1e9) : INT64_MAX;
}

bool SimBridge::WaitForEstimate(uint64_t seq, double timeout_s, ContactEstimate* out,
                                AnswerTiming* timing) {
  Impl& m = *impl_;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  std::unique_lock<std::mutex> lock(m.mutex);
  for (;;) {
    while (m.PopLocked(out)) {
      if (out->seq == seq) {  // older (or stray) answers are consumed and dropped
        m.wake.Add(1e-3 * static_cast<double>(NowNs() - m.popped_arrival_ns));
        if (timing != nullptr) *timing = m.popped_timing;
        return true;
      }
    }
    if (m.arrived.wait_until(lock, deadline) == std::cv_status::timeout && m.arrival_count == 0) {
      ++m.counters.wait_timeouts;
      return false;
    }
  }
}

int SimBridge::PollEstimates(ContactEstimate* out, int capacity) {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mutex);
  int n = 0;
  while (n < capacity && m.PopLocked(&out[n])) ++n;
  return n;
}

void SimBridge::ClearLatencyStats() {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mutex);
  for (LatencyHistogram* h :
       {&m.latency, &m.compute, &m.sample_write, &m.round_trip, &m.recovery, &m.wake}) {
    h->Clear();
  }
}

LatencySummary SimBridge::LatencyStats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->latency.Summary();
}

LatencySummary SimBridge::ComputeTimeStats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->compute.Summary();
}

LatencyBreakdown SimBridge::BreakdownStats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return {impl_->sample_write.Summary(), impl_->round_trip.Summary(), impl_->recovery.Summary(),
          impl_->wake.Summary()};
}

int64_t SimBridge::last_write_ns() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->last_write_ns;
}

SimBridgeCounters SimBridge::counters() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->counters;
}

std::string SimBridge::DescribeLink() const {
  const Impl& m = *impl_;
  uint64_t pub = 0, rec = 0, received = 0;
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    pub = m.last_seq_published;
    rec = m.last_seq_received;
    received = m.counters.estimates_received;
  }
  return "domain " + std::to_string(m.participant.options().domain_id) + ", robot id " +
         std::to_string(m.participant.options().robot_id) + ": " + m.samples.topic_name() +
         " has " + std::to_string(m.samples.MatchedReaders()) + " reader(s); " +
         m.participant.TopicName(topic::kContactEstimate) + " has " +
         std::to_string(m.estimates->MatchedWriters()) + " writer(s); last seq published " +
         std::to_string(pub) + ", " + std::to_string(received) + " estimate(s) received" +
         (received ? ", last for seq " + std::to_string(rec) : std::string());
}

const TransportOptions& SimBridge::options() const { return impl_->participant.options(); }

}  // namespace legwheel::transport
