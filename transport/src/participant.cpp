#include "legwheel/transport/participant.hpp"

#include <dds/dds.h>

#include "dds_util.hpp"

namespace legwheel::transport {

Participant::Participant(const TransportOptions& options) : options_(options) {
  options_.ns = NormalizeNamespace(options.ns);
  if (options_.domain_id > 232) {
    throw TransportError("DDS domain id " + std::to_string(options_.domain_id) +
                         " out of range [0, 232]");
  }
  handle_ =
      dds_create_participant(static_cast<dds_domainid_t>(options_.domain_id), nullptr, nullptr);
  detail::Check(handle_, "cannot create DDS participant on domain",
                std::to_string(options_.domain_id) + "' (check CYCLONEDDS_URI");
}

Participant::~Participant() { dds_delete(handle_); }

}  // namespace legwheel::transport
