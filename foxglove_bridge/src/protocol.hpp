// The Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1), server side: the JSON
// messages the server sends, the binary messageData frame, and the client operations it reads
// (subscribe, unsubscribe). Pure functions: no sockets here.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace legwheel::foxglove {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr uint8_t kOpMessageData = 0x01;  ///< binary opcode of a server messageData frame

/// One advertised channel: a ROS 2 topic with its ros2msg schema, payloads in CDR.
struct ChannelInfo {
  uint32_t id = 0;
  std::string topic;        ///< ROS 2 name, e.g. /corgi/imu
  std::string schema_name;  ///< e.g. sensor_msgs/msg/Imu
  std::string schema;       ///< concatenated ros2msg definition
};

enum class StatusLevel : int { kInfo = 0, kWarning = 1, kError = 2 };

std::string ServerInfoJson(const std::string& name, const std::string& session_id);
std::string AdvertiseJson(const std::vector<ChannelInfo>& channels);
std::string StatusJson(StatusLevel level, const std::string& message);

/// Size of a messageData frame with a payload of `payload_size` bytes.
constexpr size_t MessageDataSize(size_t payload_size) { return 1 + 4 + 8 + payload_size; }
/// Writes opcode 0x01, subscription id (u32 LE), receive time (u64 LE, ns) and the payload
/// into out[0 .. MessageDataSize(size)).
void WriteMessageData(uint32_t subscription_id, uint64_t receive_time_ns, const uint8_t* payload,
                      size_t size, uint8_t* out);

/// A client text message, parsed.
struct ClientOp {
  enum class Kind { kSubscribe, kUnsubscribe, kIgnored, kInvalid } kind = Kind::kInvalid;
  std::vector<std::pair<uint32_t, uint32_t>> subscribe;  ///< (subscription id, channel id)
  std::vector<uint32_t> unsubscribe;                     ///< subscription ids
  std::string op;                                        ///< the "op" given
  std::string error;                                     ///< why kInvalid
};

/// Parses one client text message. Never throws: malformed JSON, a missing or ill-typed field
/// or an id out of u32 range gives kInvalid with the reason; a known op the server does not
/// implement (advertise, getParameters, ...) gives kIgnored.
ClientOp ParseClientOp(const std::string& text);

}  // namespace legwheel::foxglove
