// A Foxglove WebSocket server (foxglove.websocket.v1) over websocketpp + standalone asio: sends
// serverInfo and the advertised channels to each client, keeps each client's subscriptions,
// and forwards published payloads as binary messageData frames. One thread (Run) owns every
// connection; Publish may be called from any thread. A client that sends garbage gets a status
// message; one that disconnects abruptly or cannot keep up (more than max_buffered_bytes queued)
// is dropped or skipped, never stopping the server.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "protocol.hpp"

namespace legwheel::foxglove {

struct ServerCounters {
  std::atomic<uint64_t> connections{0};       ///< clients accepted so far
  std::atomic<uint64_t> frames_sent{0};       ///< messageData frames queued to clients
  std::atomic<uint64_t> frames_skipped{0};    ///< skipped: the client's send buffer was full
  std::atomic<uint64_t> invalid_requests{0};  ///< client messages answered with an error status
};

class FoxgloveServer {
 public:
  /// `channels` are advertised to every client on connect.
  FoxgloveServer(std::string name, std::vector<ChannelInfo> channels,
                 size_t max_buffered_bytes = 32u << 20);
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// Binds and listens on address:port. Throws std::runtime_error naming them on failure.
  void Listen(const std::string& address, uint16_t port);
  /// Serves until Stop() or SIGINT / SIGTERM. Call once, after Listen.
  void Run();
  /// Thread-safe: closes every connection and makes Run return.
  void Stop();
  /// Thread-safe: sends the payload to every client subscribed to `channel_id`.
  void Publish(uint32_t channel_id, uint64_t receive_time_ns, const uint8_t* payload, size_t size);

  const ServerCounters& counters() const { return counters_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ServerCounters counters_;
};

}  // namespace legwheel::foxglove
