#include "legwheel/transport/endpoints.hpp"

#include <cstring>

#include "convert.hpp"
#include "dds_util.hpp"

namespace legwheel::transport {
namespace {

template <class T>
struct Wire;

template <>
struct Wire<SensorSample> {
  using Dds = detail::DdsSensorSample;
  static const dds_topic_descriptor_t* Desc() { return &legwheel_msgs_msg_dds__SensorSample__desc; }
  static void To(const SensorSample& in, uint32_t, Dds* out) { detail::ToDds(in, out); }
  static uint32_t From(const Dds& in, SensorSample* out) {
    detail::FromDds(in, out);
    return in.robot_id;
  }
};

template <>
struct Wire<GroundTruth> {
  using Dds = detail::DdsGroundTruth;
  static const dds_topic_descriptor_t* Desc() { return &legwheel_msgs_msg_dds__GroundTruth__desc; }
  static void To(const GroundTruth& in, uint32_t robot_id, Dds* out) {
    detail::ToDds(in, robot_id, out);
  }
  static uint32_t From(const Dds& in, GroundTruth* out) {
    detail::FromDds(in, out);
    return in.robot_id;
  }
};

template <>
struct Wire<ContactEstimate> {
  using Dds = detail::DdsContactEstimate;
  static const dds_topic_descriptor_t* Desc() {
    return &legwheel_msgs_msg_dds__ContactEstimate__desc;
  }
  static void To(const ContactEstimate& in, uint32_t, Dds* out) { detail::ToDds(in, out); }
  static uint32_t From(const Dds& in, ContactEstimate* out) {
    detail::FromDds(in, out);
    return in.robot_id;
  }
};

}  // namespace

template <class T>
struct Writer<T>::Impl {
  Impl(const Participant& p, const std::string& name, const QosProfile& qos)
      : raw(p.handle(), Wire<T>::Desc(), name, qos) {
    std::memset(&sample, 0, sizeof(sample));
  }
  detail::RawWriter raw;
  typename Wire<T>::Dds sample;  // preallocated: fixed-size type, no pointers
};

template <class T>
Writer<T>::Writer(const Participant& participant, const std::string& topic_name,
                  const QosProfile& qos)
    : impl_(std::make_unique<Impl>(participant, topic_name, qos)), topic_name_(topic_name) {}

template <class T>
Writer<T>::~Writer() = default;

template <class T>
bool Writer<T>::Write(const T& sample, uint32_t robot_id) {
  Wire<T>::To(sample, robot_id, &impl_->sample);
  return dds_write(impl_->raw.writer, &impl_->sample) == DDS_RETCODE_OK;
}

template <class T>
bool Writer<T>::WriteStamped(const T& sample, int64_t source_time_ns, uint32_t robot_id) {
  Wire<T>::To(sample, robot_id, &impl_->sample);
  return dds_write_ts(impl_->raw.writer, &impl_->sample, source_time_ns) == DDS_RETCODE_OK;
}

template <class T>
int Writer<T>::MatchedReaders() const {
  return impl_->raw.MatchedReaders();
}

template <class T>
struct Reader<T>::Impl {
  Impl(const Participant& p, const std::string& name, const QosProfile& qos)
      : raw(p.handle(), Wire<T>::Desc(), name, qos) {
    std::memset(&sample, 0, sizeof(sample));
  }
  detail::RawReader raw;
  typename Wire<T>::Dds sample;  // Cyclone deserialises into it (fixed-size type: no allocation)
};

template <class T>
Reader<T>::Reader(const Participant& participant, const std::string& topic_name,
                  const QosProfile& qos)
    : impl_(std::make_unique<Impl>(participant, topic_name, qos)), topic_name_(topic_name) {}

template <class T>
Reader<T>::~Reader() = default;

template <class T>
bool Reader<T>::Take(T* out, SampleMeta* meta) {
  for (;;) {
    void* buf[1] = {&impl_->sample};
    dds_sample_info_t info;
    const dds_return_t n = dds_take(impl_->raw.reader, buf, &info, 1, 1);
    if (n <= 0) return false;
    if (!info.valid_data) continue;  // lifecycle notification only (e.g. writer deleted)
    const uint32_t robot_id = Wire<T>::From(impl_->sample, out);
    if (meta != nullptr) {
      meta->robot_id = robot_id;
      meta->source_time_ns = info.source_timestamp;
    }
    return true;
  }
}

template <class T>
bool Reader<T>::Wait(double timeout_s) {
  return impl_->raw.Wait(timeout_s);
}

template <class T>
int Reader<T>::MatchedWriters() const {
  return impl_->raw.MatchedWriters();
}

template class Writer<SensorSample>;
template class Writer<GroundTruth>;
template class Writer<ContactEstimate>;
template class Reader<SensorSample>;
template class Reader<GroundTruth>;
template class Reader<ContactEstimate>;

}  // namespace legwheel::transport
