// Internal: small helpers over the Cyclone DDS C API shared by the transport's endpoints.
#pragma once

#include <dds/dds.h>

#include <string>

#include "legwheel/transport/transport_options.hpp"

namespace legwheel::transport::detail {

/// Throws TransportError "<what> '<name>': <cyclone error text> (<rc>)" if rc < 0; returns rc.
dds_entity_t Check(dds_entity_t rc, const char* what, const std::string& name);

/// A new QoS: reliability, KEEP_LAST depth, VOLATILE, XCDR1 data representation. Caller deletes
/// it with dds_delete_qos.
dds_qos_t* MakeQos(const QosProfile& profile);

/// A writer on topic `name` of type `desc` (topic created on `participant`). Deleting the writer
/// entity leaves the topic; both die with the participant.
struct RawWriter {
  RawWriter(dds_entity_t participant, const dds_topic_descriptor_t* desc, const std::string& name,
            const QosProfile& profile);
  ~RawWriter();
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;
  /// Publication matched status: current number of matched readers (0 on error).
  int MatchedReaders() const;
  dds_entity_t topic = 0;
  dds_entity_t writer = 0;
};

/// A reader on topic `name` of type `desc`, with a read condition and a waitset to block on.
/// `listener` (may be null) is attached to the reader.
struct RawReader {
  RawReader(dds_entity_t participant, const dds_topic_descriptor_t* desc, const std::string& name,
            const QosProfile& profile, const dds_listener_t* listener = nullptr);
  ~RawReader();
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;
  /// Blocks until the read condition triggers or timeout_s passes; true if data is there.
  bool Wait(double timeout_s) const;
  /// Subscription matched status: current number of matched writers (0 on error).
  int MatchedWriters() const;
  dds_entity_t topic = 0;
  dds_entity_t reader = 0;
  dds_entity_t readcond = 0;
  dds_entity_t waitset = 0;
};

/// Seconds to a dds_duration_t (negative -> 0, huge -> infinity).
dds_duration_t ToDuration(double seconds);

}  // namespace legwheel::transport::detail
