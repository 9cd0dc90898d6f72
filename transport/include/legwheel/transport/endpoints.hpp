// Typed DDS writers and readers of the project's plain types (types.hpp). They convert to and
// from the generated legwheel_msgs types internally; callers never see generated code.
// Instantiated for SensorSample, GroundTruth and ContactEstimate.
//
// Real-time contract: constructors allocate and may throw TransportError; Write(), Take() and
// Wait() use a preallocated DDS sample (Cyclone deserialises into it) and never throw.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "legwheel/transport/participant.hpp"
#include "legwheel/transport/transport_options.hpp"
#include "legwheel/types.hpp"

namespace legwheel::transport {

/// Writes plain T on one topic. T: SensorSample, GroundTruth, ContactEstimate.
template <class T>
class Writer {
 public:
  /// Creates the topic `topic_name` (full DDS name, e.g. participant.TopicName(topic::kImu))
  /// with the ROS 2 type name of T and a writer with `qos`. Throws TransportError.
  Writer(const Participant& participant, const std::string& topic_name, const QosProfile& qos);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Converts and writes one sample; `robot_id` fills the wire field where T has none
  /// (GroundTruth). Returns false (and never blocks beyond the reliability max-blocking time)
  /// if Cyclone refused the write.
  bool Write(const T& sample, uint32_t robot_id = 0);
  /// As Write(), with the DDS source timestamp set to `source_time_ns` (wall clock, ns) instead
  /// of now: the estimator stamps an estimate with the write time of the sample copy it
  /// answers, so the simulator can tell which of its copies (first or resent) got through.
  bool WriteStamped(const T& sample, int64_t source_time_ns, uint32_t robot_id = 0);
  /// Number of readers currently matched (publication matched status).
  int MatchedReaders() const;
  /// Full DDS topic name.
  const std::string& topic_name() const { return topic_name_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string topic_name_;
};

/// Extra wire fields that the plain struct may not hold.
struct SampleMeta {
  uint32_t robot_id = 0;       ///< robot id on the wire (GroundTruth has none in the plain type)
  int64_t source_time_ns = 0;  ///< writer's source timestamp (wall clock), ns
};

/// Reads plain T from one topic. Keep one thread per Reader.
template <class T>
class Reader {
 public:
  /// Creates the topic and a reader with `qos`. Throws TransportError.
  Reader(const Participant& participant, const std::string& topic_name, const QosProfile& qos);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes the oldest available valid sample into *out (and *meta if given). Returns false if
  /// none is available. Skips lifecycle-only notifications (writer gone).
  bool Take(T* out, SampleMeta* meta = nullptr);
  /// Blocks until data is available or `timeout_s` has passed; true if data is available.
  bool Wait(double timeout_s);
  /// Number of writers currently matched (subscription matched status).
  int MatchedWriters() const;
  /// Full DDS topic name.
  const std::string& topic_name() const { return topic_name_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string topic_name_;
};

}  // namespace legwheel::transport
