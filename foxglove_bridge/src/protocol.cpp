#include "protocol.hpp"

#include <nlohmann/json.hpp>

namespace legwheel::foxglove {
namespace {

using nlohmann::json;

// An unsigned 32-bit id from a JSON value; false if it is not an integer in range.
bool GetU32(const json& v, uint32_t* out) {
  if (!v.is_number_integer()) return false;
  if (v.is_number_unsigned()) {
    const auto u = v.get<uint64_t>();
    if (u > 0xffffffffull) return false;
    *out = static_cast<uint32_t>(u);
    return true;
  }
  const auto i = v.get<int64_t>();
  if (i < 0 || i > 0xffffffffll) return false;
  *out = static_cast<uint32_t>(i);
  return true;
}

ClientOp Invalid(const std::string& op, const std::string& why) {
  ClientOp r;
  r.kind = ClientOp::Kind::kInvalid;
  r.op = op;
  r.error = why;
  return r;
}

}  // namespace

std::string ServerInfoJson(const std::string& name, const std::string& session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", json::object()},
              {"sessionId", session_id}}
      .dump();
}

std::string AdvertiseJson(const std::vector<ChannelInfo>& channels) {
  json list = json::array();
  for (const ChannelInfo& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "cdr"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "ros2msg"}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string StatusJson(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

void WriteMessageData(uint32_t subscription_id, uint64_t receive_time_ns, const uint8_t* payload,
                      size_t size, uint8_t* out) {
  out[0] = kOpMessageData;
  for (int i = 0; i < 4; ++i) out[1 + i] = static_cast<uint8_t>(subscription_id >> (8 * i));
  for (int i = 0; i < 8; ++i) out[5 + i] = static_cast<uint8_t>(receive_time_ns >> (8 * i));
  for (size_t i = 0; i < size; ++i) out[13 + i] = payload[i];
}

ClientOp ParseClientOp(const std::string& text) {
  const json msg = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (msg.is_discarded()) return Invalid("", "not valid JSON");
  if (!msg.is_object() || !msg.contains("op") || !msg["op"].is_string()) {
    return Invalid("", "not a JSON object with a string \"op\"");
  }
  const std::string op = msg["op"].get<std::string>();
  ClientOp r;
  r.op = op;
  if (op == "subscribe") {
    if (!msg.contains("subscriptions") || !msg["subscriptions"].is_array()) {
      return Invalid(op, "\"subscriptions\" must be an array");
    }
    for (const json& s : msg["subscriptions"]) {
      uint32_t id = 0, channel = 0;
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") ||
          !GetU32(s["id"], &id) || !GetU32(s["channelId"], &channel)) {
        return Invalid(op, "each subscription needs integer \"id\" and \"channelId\" in [0, 2^32)");
      }
      r.subscribe.emplace_back(id, channel);
    }
    r.kind = ClientOp::Kind::kSubscribe;
    return r;
  }
  if (op == "unsubscribe") {
    if (!msg.contains("subscriptionIds") || !msg["subscriptionIds"].is_array()) {
      return Invalid(op, "\"subscriptionIds\" must be an array");
    }
    for (const json& s : msg["subscriptionIds"]) {
      uint32_t id = 0;
      if (!GetU32(s, &id)) return Invalid(op, "subscription ids must be integers in [0, 2^32)");
      r.unsubscribe.push_back(id);
    }
    r.kind = ClientOp::Kind::kUnsubscribe;
    return r;
  }
  r.kind = ClientOp::Kind::kIgnored;
  return r;
}

}  // namespace legwheel::foxglove
