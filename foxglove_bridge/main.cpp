// foxglove_bridge: serves the robot's DDS topics (rt/<ns>/..., rt/clock) to Foxglove over the
// Foxglove WebSocket protocol on ws://ADDRESS:PORT: ROS 2 schemas (ros2msg), CDR payloads
// (the DDS wire bytes). Open it in Foxglove with "Open connection" > Foxglove WebSocket.
#include <CLI/CLI.hpp>

#include "dds_tap.hpp"
#include "legwheel/logging.hpp"
#include "legwheel/transport/transport_options.hpp"
#include "schemas.hpp"
#include "ws_server.hpp"

int main(int argc, char** argv) {
  using namespace legwheel;
  CLI::App app{"foxglove_bridge: the robot's DDS topics on a Foxglove WebSocket"};
  std::string address = "127.0.0.1", ns = "corgi", log_level = "info";
  int port = 8765;
  uint32_t domain = transport::DefaultDomainId();
  app.add_option("--address", address, "address to listen on (0.0.0.0: every interface)");
  app.add_option("--port", port, "TCP port")->check(CLI::Range(1, 65535));
  app.add_option("--domain", domain, "DDS domain id (default: ROS_DOMAIN_ID or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--namespace", ns, "ROS 2 namespace of the robot's topics (rt/<ns>/...)");
  app.add_option("--log-level", log_level, "trace..off");
  CLI11_PARSE(app, argc, argv);

  auto log = GetLogger("foxglove_bridge");
  try {
    SetLogLevel(log_level);
    ns = transport::NormalizeNamespace(ns);
    const std::vector<foxglove::TopicSpec> topics = foxglove::RobotTopics(ns);
    std::vector<foxglove::ChannelInfo> channels;
    for (size_t i = 0; i < topics.size(); ++i) {
      channels.push_back({static_cast<uint32_t>(i + 1), topics[i].ros_topic, topics[i].type,
                          foxglove::Ros2Definition(topics[i].type)});
    }
    foxglove::FoxgloveServer server("legwheel foxglove_bridge", channels);
    server.Listen(address, static_cast<uint16_t>(port));
    foxglove::DdsTap tap(domain, topics,
                         [&server](size_t topic, uint64_t t_ns, const uint8_t* cdr, size_t n) {
                           server.Publish(static_cast<uint32_t>(topic + 1), t_ns, cdr, n);
                         });
    log->info("serving {} topics of domain {} namespace '{}' on ws://{}:{} ({})", topics.size(),
              domain, ns, address, port, foxglove::kSubprotocol);
    server.Run();
    const auto& c = server.counters();
    log->info("stopped: {} DDS samples, {} clients, {} frames sent, {} skipped, {} bad requests",
              tap.samples(), c.connections.load(), c.frames_sent.load(), c.frames_skipped.load(),
              c.invalid_requests.load());
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
  return 0;
}
