// estimator_service: the contact estimator as its own process. Needs only the robot description
// and the estimator config; subscribes to rt/<ns>/sensor_sample, runs the estimator per sample,
// publishes rt/<ns>/contact_estimate. On a gap in sequence numbers the observer is reset.
// SIGINT/SIGTERM: clean shutdown, counters printed.
//
//   estimator_service --robot config/robot.yaml --config config/estimator.yaml
//       --domain 0 --namespace corgi --robot-id 0
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <exception>
#include <string>

#include "legwheel/config_reader.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "legwheel/logging.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/transport/estimator_link.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Contact estimator service (DDS): sensor samples in, contact estimates out"};
  std::string robot_path = legwheel::DefaultConfigPath("robot.yaml");
  std::string config_path = legwheel::DefaultConfigPath("estimator.yaml");
  legwheel::transport::TransportOptions options;
  options.domain_id = legwheel::transport::DefaultDomainId();
  std::string log_level = "info";
  double stats_period_s = 10.0;
  app.add_option("--robot", robot_path, "robot description YAML")->capture_default_str();
  app.add_option("--config", config_path, "estimator config YAML")->capture_default_str();
  app.add_option("--domain", options.domain_id, "DDS domain id (default: ROS_DOMAIN_ID or 0)")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  app.add_option("--namespace", options.ns, "ROS 2 namespace of the topics (rt/<ns>/...)")
      ->capture_default_str();
  app.add_option("--robot-id", options.robot_id, "robot id to answer; others are ignored")
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|critical|off")
      ->capture_default_str();
  app.add_option("--stats-period", stats_period_s, "seconds between counter log lines (0: off)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  auto log = legwheel::GetLogger("estimator_service");
  try {
    legwheel::SetLogLevel(log_level);
    const legwheel::RobotDescription robot = legwheel::LoadRobotDescription(robot_path);
    const legwheel::EstimatorConfig config = legwheel::LoadEstimatorConfig(config_path);
    legwheel::Estimator estimator(robot, config);
    // The estimator's own sample limits, so that both reject the same samples.
    legwheel::transport::EstimatorLink link(options, estimator.sample_limits());

    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    log->info("ready: domain {}, namespace '{}', robot id {}; robot {}, config {}",
              link.options().domain_id, link.options().ns, link.options().robot_id, robot_path,
              config_path);

    using Clock = std::chrono::steady_clock;
    auto next_stats = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(stats_period_s));
    legwheel::SensorSample sample;
    legwheel::ContactEstimate estimate;
    uint64_t resets = 0;
    while (!g_stop) {
      const legwheel::transport::SampleEvent event = link.NextSample(0.1, &sample);
      if (event != legwheel::transport::SampleEvent::kTimeout) {
        if (event == legwheel::transport::SampleEvent::kGap) {
          estimator.Reset();
          ++resets;
        }
        const auto t0 = Clock::now();
        estimator.Step(sample, &estimate);
        if (!(estimate.compute_time_us > 0.0)) {
          estimate.compute_time_us =
              std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
        }
        if (event == legwheel::transport::SampleEvent::kGap)
          estimate.status |= legwheel::kEstimateReset;
        link.Publish(estimate);
      }
      if (stats_period_s > 0.0 && Clock::now() >= next_stats) {
        const auto c = link.counters();
        log->info(
            "samples received {}, accepted {}, rejected {}, other robot {}, seq gaps {}; "
            "estimates published {}",
            c.samples_received, c.samples_accepted, c.samples_rejected, c.samples_foreign,
            c.seq_gaps, c.estimates_published);
        next_stats += std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(stats_period_s));
      }
    }
    const auto c = link.counters();
    log->info(
        "shutting down: samples received {}, accepted {}, rejected {}, other robot id {}, "
        "seq gaps {} (samples missing {}), observer resets {}, estimates published {}, "
        "publish failures {}",
        c.samples_received, c.samples_accepted, c.samples_rejected, c.samples_foreign, c.seq_gaps,
        c.samples_missing, resets, c.estimates_published, c.publish_failures);
    return 0;
  } catch (const legwheel::ConfigError& e) {
    log->critical("configuration error: {}", e.what());
    return 1;
  } catch (const legwheel::transport::TransportError& e) {
    log->critical("DDS error: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    log->critical("fatal: {}", e.what());
    return 3;
  }
}
