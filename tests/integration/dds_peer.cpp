// dds_peer: a stand-alone end of the link for tests and measurements.
//   --role sim:  publishes a 1 kHz realtime stream through SimBridge for --seconds (does not
//                wait for answers), then prints counters and the latency summary as JSON.
//   --role echo: an estimator stand-in on EstimatorLink that answers every sample with a
//                trivial estimate (no estimator library needed), until SIGINT/SIGTERM.
// Used by wire_check.sh (tshark) and for latency baselines.
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include "convert.hpp"  // transport-internal: generated types, for the standard-type readers
#include "dds_util.hpp"
#include "legwheel/transport/estimator_link.hpp"
#include "legwheel/transport/participant.hpp"
#include "legwheel/transport/sim_bridge.hpp"
#include "trot_samples.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  using namespace legwheel;
  CLI::App app{"dds_peer: sim or echo end of the legwheel DDS link"};
  std::string role = "sim";
  transport::TransportOptions options;
  double seconds = 3.0, connect_timeout_s = 10.0;
  app.add_option("--role", role)->check(CLI::IsMember({"sim", "echo"}));
  app.add_option("--domain", options.domain_id)->check(CLI::Range(0, 232));
  app.add_option("--namespace", options.ns);
  app.add_option("--robot-id", options.robot_id);
  app.add_option("--seconds", seconds);
  app.add_option("--connect-timeout", connect_timeout_s);
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  if (role == "echo") {
    transport::EstimatorLink link(options, transport::SampleLimits{});
    // Readers of the standard ROS 2 types too (sensor_data-like QoS: best effort, depth 5), so
    // their data goes on the wire and can be decoded independently (wire_check.sh).
    transport::Participant ros(options);
    const transport::QosProfile sensor_data{false, 5};
    transport::detail::RawReader imu(ros.handle(), &sensor_msgs_msg_dds__Imu__desc,
                                     ros.TopicName(transport::topic::kImu), sensor_data);
    transport::detail::RawReader joints(ros.handle(), &sensor_msgs_msg_dds__JointState__desc,
                                        ros.TopicName(transport::topic::kJointStates), sensor_data);
    transport::detail::RawReader clock(ros.handle(), &rosgraph_msgs_msg_dds__Clock__desc,
                                       transport::topic::kClockTopic, sensor_data);
    uint64_t counts[3] = {0, 0, 0};
    auto drain = [&counts](const transport::detail::RawReader& r, int i) {
      void* buf[8] = {};
      dds_sample_info_t info[8];
      for (;;) {
        const dds_return_t n = dds_take(r.reader, buf, info, 8, 8);  // loaned samples
        if (n <= 0) return;
        for (int k = 0; k < n; ++k) counts[i] += info[k].valid_data;
        dds_return_loan(r.reader, buf, n);
      }
    };
    SensorSample s;
    ContactEstimate e;
    while (!g_stop) {
      const bool got = link.NextSample(0.1, &s) != transport::SampleEvent::kTimeout;
      drain(imu, 0);
      drain(joints, 1);
      drain(clock, 2);
      if (!got) continue;
      e.seq = s.seq;
      e.stamp_s = s.stamp_s;
      e.compute_time_us = 1.0;
      link.Publish(e);
    }
    const auto c = link.counters();
    std::printf(
        "{\"received\": %llu, \"published\": %llu, \"imu\": %llu, \"joint_states\": %llu, "
        "\"clock\": %llu}\n",
        static_cast<unsigned long long>(c.samples_received),
        static_cast<unsigned long long>(c.estimates_published),
        static_cast<unsigned long long>(counts[0]), static_cast<unsigned long long>(counts[1]),
        static_cast<unsigned long long>(counts[2]));
    return 0;
  }

  transport::SimBridge bridge(options);
  if (!bridge.WaitForEstimator(connect_timeout_s)) {
    std::fprintf(stderr, "no estimator within %.1f s: %s\n", connect_timeout_s,
                 bridge.DescribeLink().c_str());
  }
  const int n = static_cast<int>(seconds * 1000.0);
  const std::vector<SensorSample> samples = test::MakeTrotSamples(n, options.robot_id);
  GroundTruth truth;
  ContactEstimate got[64];
  auto next = std::chrono::steady_clock::now();
  for (int k = 0; k < n && !g_stop; ++k) {
    truth.seq = samples[k].seq;
    truth.stamp_s = samples[k].stamp_s;
    bridge.Publish(samples[k], truth);
    bridge.PollEstimates(got, 64);
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  bridge.PollEstimates(got, 64);
  const auto c = bridge.counters();
  std::printf("{\"published\": %llu, \"received\": %llu, \"e2e_latency_us\": %s}\n",
              static_cast<unsigned long long>(c.samples_published),
              static_cast<unsigned long long>(c.estimates_received),
              transport::LatencyJson(bridge.LatencyStats()).c_str());
  return 0;
}
