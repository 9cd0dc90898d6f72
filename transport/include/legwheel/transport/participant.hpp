// A DDS domain participant (Cyclone DDS) owned by one process, plus the options it was made
// with. Every writer and reader of the transport is created from one of these.
#pragma once

#include <cstdint>
#include <string>

#include "legwheel/transport/transport_options.hpp"

namespace legwheel::transport {

/// RAII owner of a Cyclone DDS participant on options.domain_id. Not copyable; deleting it
/// deletes every entity created from it. Network interfaces, discovery peers etc. come from
/// the CYCLONEDDS_URI environment variable as usual.
class Participant {
 public:
  /// Creates the participant; normalises options.ns. Throws TransportError naming the domain
  /// and the Cyclone error if it cannot be created (e.g. a bad CYCLONEDDS_URI).
  explicit Participant(const TransportOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// Cyclone entity handle (dds_entity_t), for the transport's own endpoints.
  int32_t handle() const { return handle_; }
  /// The options, with the namespace normalised.
  const TransportOptions& options() const { return options_; }
  /// DDS topic name "rt/<ns>/<leaf>" for this participant's namespace.
  std::string TopicName(const char* leaf) const { return MakeTopicName(options_.ns, leaf); }

 private:
  TransportOptions options_;
  int32_t handle_ = 0;
};

}  // namespace legwheel::transport
