#include "dds_util.hpp"

#include <cmath>

namespace legwheel::transport::detail {

dds_entity_t Check(dds_entity_t rc, const char* what, const std::string& name) {
  if (rc < 0) {
    throw TransportError(std::string(what) + " '" + name + "': " + dds_strretcode(rc) + " (" +
                         std::to_string(rc) + ")");
  }
  return rc;
}

dds_qos_t* MakeQos(const QosProfile& profile) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos,
                       profile.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, profile.depth < 1 ? 1 : profile.depth);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

dds_duration_t ToDuration(double seconds) {
  if (!(seconds > 0.0)) return 0;
  if (seconds > 1e9) return DDS_INFINITY;
  return static_cast<dds_duration_t>(std::llround(seconds * 1e9));
}

RawWriter::RawWriter(dds_entity_t participant, const dds_topic_descriptor_t* desc,
                     const std::string& name, const QosProfile& profile) {
  dds_qos_t* qos = MakeQos(profile);
  topic = dds_create_topic(participant, desc, name.c_str(), qos, nullptr);
  if (topic < 0) {
    dds_delete_qos(qos);
    Check(topic, "cannot create topic", name + "' of type '" + desc->m_typename);
  }
  writer = dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0) {
    dds_delete(topic);
    Check(writer, "cannot create writer on topic", name);
  }
}

RawWriter::~RawWriter() {
  dds_delete(writer);
  dds_delete(topic);
}

int RawWriter::MatchedReaders() const {
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(writer, &st) < 0) return 0;
  return static_cast<int>(st.current_count);
}

RawReader::RawReader(dds_entity_t participant, const dds_topic_descriptor_t* desc,
                     const std::string& name, const QosProfile& profile,
                     const dds_listener_t* listener) {
  dds_qos_t* qos = MakeQos(profile);
  topic = dds_create_topic(participant, desc, name.c_str(), qos, nullptr);
  if (topic < 0) {
    dds_delete_qos(qos);
    Check(topic, "cannot create topic", name + "' of type '" + desc->m_typename);
  }
  reader = dds_create_reader(participant, topic, qos, listener);
  dds_delete_qos(qos);
  if (reader < 0) {
    dds_delete(topic);
    Check(reader, "cannot create reader on topic", name);
  }
  readcond =
      Check(dds_create_readcondition(reader, DDS_ANY_STATE), "cannot create read condition", name);
  waitset = Check(dds_create_waitset(participant), "cannot create waitset for", name);
  Check(dds_waitset_attach(waitset, readcond, 0), "cannot attach waitset for", name);
}

RawReader::~RawReader() {
  dds_delete(waitset);
  dds_delete(readcond);
  dds_delete(reader);
  dds_delete(topic);
}

bool RawReader::Wait(double timeout_s) const {
  return dds_waitset_wait(waitset, nullptr, 0, ToDuration(timeout_s)) > 0;
}

int RawReader::MatchedWriters() const {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader, &st) < 0) return 0;
  return static_cast<int>(st.current_count);
}

}  // namespace legwheel::transport::detail
