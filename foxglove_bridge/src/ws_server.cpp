#include "ws_server.hpp"

#include <asio/signal_set.hpp>
#include <csignal>
#include <random>
#include <set>
#include <stdexcept>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace legwheel::foxglove {
namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;

std::string SessionId() {
  std::random_device rd;
  return std::to_string(rd()) + std::to_string(rd());
}

}  // namespace

struct FoxgloveServer::Impl {
  std::string name;
  std::vector<ChannelInfo> channels;
  std::set<uint32_t> channel_ids;
  size_t max_buffered_bytes = 0;
  std::string session_id = SessionId();
  Server server;
  std::unique_ptr<asio::signal_set> signals;
  // Per client: subscription id -> channel id. Touched on the server thread only.
  std::map<Hdl, std::map<uint32_t, uint32_t>, std::owner_less<Hdl>> clients;
  ServerCounters* counters = nullptr;

  void SendText(Hdl hdl, const std::string& text) {
    websocketpp::lib::error_code ec;
    server.send(hdl, text, websocketpp::frame::opcode::text, ec);
  }

  void Status(Hdl hdl, StatusLevel level, const std::string& message) {
    SendText(hdl, StatusJson(level, message));
  }

  // Answers the subprotocol negotiation: only foxglove.websocket.v1 is served.
  bool Validate(Hdl hdl) {
    Server::connection_ptr con = server.get_con_from_hdl(hdl);
    for (const std::string& p : con->get_requested_subprotocols()) {
      if (p == kSubprotocol) {
        con->select_subprotocol(p);
        return true;
      }
    }
    con->set_status(websocketpp::http::status_code::bad_request);
    con->set_body(std::string("this server speaks the WebSocket subprotocol ") + kSubprotocol +
                  "\n");
    return false;
  }

  void Open(Hdl hdl) {
    clients[hdl];
    ++counters->connections;
    SendText(hdl, ServerInfoJson(name, session_id));
    SendText(hdl, AdvertiseJson(channels));
  }

  void Message(Hdl hdl, Server::message_ptr msg) {
    auto it = clients.find(hdl);
    if (it == clients.end()) return;
    if (msg->get_opcode() != websocketpp::frame::opcode::text) {
      ++counters->invalid_requests;
      Status(hdl, StatusLevel::kError, "binary client messages (publishing) are not supported");
      return;
    }
    const ClientOp op = ParseClientOp(msg->get_payload());
    switch (op.kind) {
      case ClientOp::Kind::kSubscribe:
        for (const auto& [sub, channel] : op.subscribe) {
          if (!channel_ids.count(channel)) {
            ++counters->invalid_requests;
            Status(hdl, StatusLevel::kError,
                   "subscribe: no channel " + std::to_string(channel) + " is advertised");
          } else if (it->second.count(sub)) {
            ++counters->invalid_requests;
            Status(hdl, StatusLevel::kError,
                   "subscribe: subscription id " + std::to_string(sub) + " is already in use");
          } else {
            it->second[sub] = channel;
          }
        }
        break;
      case ClientOp::Kind::kUnsubscribe:
        for (uint32_t sub : op.unsubscribe) it->second.erase(sub);
        break;
      case ClientOp::Kind::kIgnored:
        Status(hdl, StatusLevel::kWarning, "operation '" + op.op + "' is not supported");
        break;
      case ClientOp::Kind::kInvalid:
        ++counters->invalid_requests;
        Status(hdl, StatusLevel::kError,
               "invalid message" + (op.op.empty() ? std::string() : " '" + op.op + "'") + ": " +
                   op.error);
        break;
    }
  }

  // On the server thread: one frame per subscription of the channel.
  void Forward(uint32_t channel, uint64_t receive_ns, const std::shared_ptr<std::string>& payload) {
    std::string frame;
    for (auto& [hdl, subs] : clients) {
      for (const auto& [sub, ch] : subs) {
        if (ch != channel) continue;
        websocketpp::lib::error_code ec;
        Server::connection_ptr con = server.get_con_from_hdl(hdl, ec);
        if (ec || !con) continue;
        if (con->get_buffered_amount() > max_buffered_bytes) {
          ++counters->frames_skipped;
          continue;
        }
        frame.resize(MessageDataSize(payload->size()));
        WriteMessageData(sub, receive_ns, reinterpret_cast<const uint8_t*>(payload->data()),
                         payload->size(), reinterpret_cast<uint8_t*>(frame.data()));
        con->send(frame, websocketpp::frame::opcode::binary);
        ++counters->frames_sent;
      }
    }
  }
};

FoxgloveServer::FoxgloveServer(std::string name, std::vector<ChannelInfo> channels,
                               size_t max_buffered_bytes)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.name = std::move(name);
  m.channels = std::move(channels);
  for (const ChannelInfo& c : m.channels) m.channel_ids.insert(c.id);
  m.max_buffered_bytes = max_buffered_bytes;
  m.counters = &counters_;
  m.server.clear_access_channels(websocketpp::log::alevel::all);
  // A client vanishing mid-write is routine here (websocketpp logs it as "fatal"): silent.
  m.server.clear_error_channels(websocketpp::log::elevel::all);
  m.server.init_asio();
  m.server.set_reuse_addr(true);
  m.server.set_validate_handler([&m](Hdl h) { return m.Validate(h); });
  m.server.set_open_handler([&m](Hdl h) { m.Open(h); });
  m.server.set_close_handler([&m](Hdl h) { m.clients.erase(h); });
  m.server.set_fail_handler([&m](Hdl h) { m.clients.erase(h); });
  m.server.set_message_handler([&m](Hdl h, Server::message_ptr msg) { m.Message(h, msg); });
}

FoxgloveServer::~FoxgloveServer() = default;

void FoxgloveServer::Listen(const std::string& address, uint16_t port) {
  websocketpp::lib::error_code ec;
  impl_->server.listen(address, std::to_string(port), ec);
  if (ec) {
    throw std::runtime_error("foxglove_bridge: cannot listen on " + address + ":" +
                             std::to_string(port) + ": " + ec.message());
  }
  impl_->server.start_accept(ec);
  if (ec) throw std::runtime_error("foxglove_bridge: cannot accept: " + ec.message());
}

void FoxgloveServer::Run() {
  Impl& m = *impl_;
  m.signals = std::make_unique<asio::signal_set>(m.server.get_io_service(), SIGINT, SIGTERM);
  m.signals->async_wait([this](const std::error_code& ec, int) {
    if (!ec) Stop();
  });
  std::signal(SIGPIPE, SIG_IGN);
  m.server.run();
}

void FoxgloveServer::Stop() {
  Impl* m = impl_.get();
  asio::post(m->server.get_io_service(), [m] {
    websocketpp::lib::error_code ec;
    m->server.stop_listening(ec);
    for (auto& [hdl, subs] : m->clients) {
      m->server.close(hdl, websocketpp::close::status::going_away, "server stopping", ec);
    }
    if (m->signals) m->signals->cancel();
    m->server.stop();
  });
}

void FoxgloveServer::Publish(uint32_t channel_id, uint64_t receive_time_ns, const uint8_t* payload,
                             size_t size) {
  auto data = std::make_shared<std::string>(reinterpret_cast<const char*>(payload), size);
  Impl* m = impl_.get();
  asio::post(m->server.get_io_service(), [m, channel_id, receive_time_ns, data] {
    m->Forward(channel_id, receive_time_ns, data);
  });
}

}  // namespace legwheel::foxglove
