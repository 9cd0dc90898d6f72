// estimator_service: the contact estimator as its own process. Needs only the robot description
// and the estimator config; subscribes to rt/<ns>/sensor_sample, runs the estimator per sample,
// publishes rt/<ns>/contact_estimate. Degrades as EstimatorLink says: a short seq gap (at most
// --bridge-gap lost samples) is bridged with interpolated samples (no observer reset); a
// longer one resets the observer; when behind, it answers only the newest sample and drops a
// stale backlog (--max-backlog); a resent sample is answered again with the same estimate.
// Runs with SCHED_FIFO priority --rt-priority (20; 0 = off) where the system allows it, as an
// estimator on a robot does, so its latency does not depend on the other load of the machine;
// where it is not allowed (not root, no CAP_SYS_NICE) it says so once and runs normally.
// SIGINT/SIGTERM: clean shutdown, counters printed.
//
//   estimator_service --robot config/robot.yaml --config config/estimator.yaml
//       --domain 0 --namespace corgi --robot-id 0
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <exception>
#include <string>

#include "legwheel/cli_checks.hpp"
#include "legwheel/config_reader.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "legwheel/logging.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/transport/estimator_link.hpp"
#include "legwheel/transport/gap_bridge.hpp"
#include "legwheel/transport/heap_settings.hpp"
#include "legwheel/transport/memory_lock.hpp"
#include "legwheel/transport/realtime_priority.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

}  // namespace

int main(int argc, char** argv) {
  legwheel::transport::KeepLargeBlocksOutOfTheHeap();  // memory flat over hours
  CLI::App app{"Contact estimator service (DDS): sensor samples in, contact estimates out"};
  std::string robot_path = legwheel::DefaultConfigPath("robot.yaml");
  std::string config_path = legwheel::DefaultConfigPath("estimator.yaml");
  legwheel::transport::TransportOptions options;
  options.domain_id = legwheel::transport::DefaultDomainId();
  std::string log_level = "info";
  double stats_period_s = 10.0;
  legwheel::transport::EstimatorLinkOptions link_options;
  int rt_priority = 20;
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
  // Bounded: the period becomes a std::chrono duration in nanoseconds (int64), where 1e300 s
  // would overflow.
  app.add_option("--stats-period", stats_period_s, "seconds between counter log lines (0: off)")
      ->capture_default_str()
      ->check(legwheel::cli::FiniteRange(0.0, 1e6));
  app.add_option("--bridge-gap", link_options.bridge_max_samples,
                 "bridge a seq gap of at most this many lost samples without resetting")
      ->capture_default_str()
      ->check(CLI::Range(0, 50));
  app.add_option("--max-backlog", link_options.backlog_max_samples,
                 "a longer queue of unanswered samples is stale: dropped but for the newest")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  app.add_option("--outage-log", link_options.outage_log_s,
                 "log a silence of the simulator longer than this, s")
      ->capture_default_str()
      ->check(legwheel::cli::FiniteRange(0.001, 60.0));
  app.add_option("--rt-priority", rt_priority,
                 "SCHED_FIFO priority of the estimator and its DDS threads (0: normal "
                 "scheduling); falls back to normal scheduling, with a warning, where not allowed")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  bool lock_memory = true;
  app.add_option("--lock-memory", lock_memory,
                 "lock all memory in RAM (mlockall), as a realtime process on a robot: no page "
                 "faults on the sample path, a resident size that does not creep; falls back, "
                 "with a warning, where not allowed")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  auto log = legwheel::GetLogger("estimator_service");
  try {
    legwheel::SetLogLevel(log_level);
    // Before any thread exists: Cyclone's threads get the locked-memory stack size.
    if (lock_memory) {
      const legwheel::transport::MemoryLockResult locked = legwheel::transport::LockProcessMemory();
      if (locked.applied) {
        log->info("memory locked in RAM (thread stacks {} KiB)",
                  legwheel::transport::kLockedThreadStackBytes / 1024);
      } else {
        log->warn(
            "memory not locked ({}); pages may fault on the sample path "
            "(--lock-memory false silences this)",
            locked.reason);
      }
    }
    const legwheel::RobotDescription robot = legwheel::LoadRobotDescription(robot_path);
    const legwheel::EstimatorConfig config = legwheel::LoadEstimatorConfig(config_path);
    legwheel::Estimator estimator(robot, config);
    // Before the DDS participant: its receive and delivery threads inherit the priority.
    if (rt_priority > 0) {
      const legwheel::transport::PriorityResult rt =
          legwheel::transport::SetThreadRealtimePriority(rt_priority);
      if (rt.applied) {
        log->info("realtime priority: SCHED_FIFO {}", rt_priority);
      } else {
        log->warn(
            "realtime priority: SCHED_FIFO {} not applied ({}); running with normal "
            "scheduling, so the estimates' latency depends on this machine's other load "
            "(--rt-priority 0 silences this)",
            rt_priority, rt.reason);
      }
    }
    // The estimator's own sample limits, so that both reject the same samples.
    legwheel::transport::EstimatorLink link(options, estimator.sample_limits(), link_options);

    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    log->info("ready: domain {}, namespace '{}', robot id {}; robot {}, config {}",
              link.options().domain_id, link.options().ns, link.options().robot_id, robot_path,
              config_path);

    using Clock = std::chrono::steady_clock;
    auto next_stats = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(stats_period_s));
    legwheel::SensorSample sample, previous, bridged;
    legwheel::ContactEstimate estimate, scratch;
    legwheel::transport::SampleInfo info;
    bool have_previous = false;
    auto next_trim = Clock::now() + std::chrono::seconds(10);
    uint64_t resets = 0, bridged_samples = 0;
    while (!g_stop) {
      using legwheel::transport::SampleEvent;
      const SampleEvent event = link.NextSample(0.1, &sample, &info);
      if (event == SampleEvent::kDuplicate) {
        link.Publish(estimate);  // the simulator resent a sample: same answer
      } else if (event != SampleEvent::kTimeout) {
        const auto t0 = Clock::now();
        if (event == SampleEvent::kGap) {
          estimator.Reset();
          ++resets;
        } else if (info.missing > 0 && have_previous) {
          // Short gap: step over interpolated samples so the observer keeps its time base.
          const double n = static_cast<double>(info.missing + 1);
          for (uint64_t i = 1; i <= info.missing; ++i) {
            legwheel::transport::InterpolateSample(previous, sample, i / n, &bridged);
            estimator.Step(bridged, &scratch);
          }
          bridged_samples += info.missing;
        }
        estimator.Step(sample, &estimate);
        if (!(estimate.compute_time_us > 0.0) || info.missing > 0) {
          estimate.compute_time_us =
              std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
        }
        if (event == SampleEvent::kGap) estimate.status |= legwheel::kEstimateReset;
        if (!info.superseded) link.Publish(estimate);
        previous = sample;
        have_previous = true;
      }
      if (Clock::now() >= next_trim) {  // free pages back to the system, between samples
        legwheel::transport::ReturnFreeHeap();
        next_trim += std::chrono::seconds(10);
      }
      if (stats_period_s > 0.0 && Clock::now() >= next_stats) {
        const auto c = link.counters();
        log->info(
            "samples received {}, accepted {}, rejected {}, other robot {}, seq gaps {}, "
            "bridged {}, superseded {}, dropped {}; estimates published {}",
            c.samples_received, c.samples_accepted, c.samples_rejected, c.samples_foreign,
            c.seq_gaps, c.gaps_bridged, c.samples_superseded, c.samples_dropped,
            c.estimates_published);
        next_stats += std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(stats_period_s));
      }
    }
    const auto c = link.counters();
    log->info(
        "shutting down: samples received {}, accepted {}, rejected {}, other robot id {}, "
        "seq gaps {} (samples missing {}), observer resets {}, gaps bridged {} ({} samples "
        "interpolated), superseded (stepped, not answered) {}, stale backlogs dropped {} ({} "
        "samples), resent samples answered again {}, resent copies merged {}, simulator "
        "restarts {}, outages {}, estimates published {}, publish failures {}",
        c.samples_received, c.samples_accepted, c.samples_rejected, c.samples_foreign, c.seq_gaps,
        c.samples_missing, resets, c.gaps_bridged, bridged_samples, c.samples_superseded,
        c.backlog_drops, c.samples_dropped, c.duplicates, c.copies_merged, c.restarts, c.outages,
        c.estimates_published, c.publish_failures);
    const legwheel::transport::LatencySummary rx = link.ReceiveDelayStats();
    log->info(
        "latency breakdown: sample written by the simulator -> taken here p50 {:.1f} us, p99 "
        "{:.1f} us, max {:.1f} us ({} samples)",
        rx.p50_us, rx.p99_us, rx.max_us, rx.count);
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
