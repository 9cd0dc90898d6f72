// sim_server: the Bullet simulation of the leg-wheel robot, headless. Parses options, loads
// the robot description and sim config, runs a scenario, records, writes summary.json.
// Every flag is range-checked (NaN / inf refused; gait and stair flags: gaits/cli_options.hpp).
// SIGINT / SIGTERM: the current row is finished, the recording flushed and summary.json written
// with "interrupted": true; the exit status is then 128 + the signal number. Recordings are
// flushed at least once per second of wall time, so a SIGKILL loses at most that much.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "legwheel/cli_checks.hpp"
#include "legwheel/config_reader.hpp"
#include "legwheel/gaits/cli_options.hpp"
#include "legwheel/leg_points_recording.hpp"
#include "legwheel/logging.hpp"
#include "legwheel/recording.hpp"
#include "legwheel/sim/command_variation.hpp"
#include "legwheel/sim/run_summary.hpp"
#include "legwheel/sim/simulation.hpp"
#ifdef LEGWHEEL_WITH_DDS
#include "legwheel/transport/heap_settings.hpp"
#include "legwheel/transport/realtime_priority.hpp"
#include "legwheel/transport/sim_loop.hpp"
#endif

namespace {

volatile std::sig_atomic_t g_signal = 0;  // the signal that asked to stop, 0: none
void OnStopSignal(int sig) { g_signal = sig; }

// What a viewer needs besides legs.csv to draw the robot and the terrain (scene.json).
legwheel::SceneInfo SceneInfoOf(const legwheel::RobotDescription& robot,
                                const legwheel::sim::SimConfig& config) {
  legwheel::SceneInfo info;
  for (int leg = 0; leg < legwheel::kNumLegs; ++leg) {
    for (int i = 0; i < 3; ++i) info.p_BoH_B[leg][i] = robot.p_BoH_B[leg][i];
  }
  info.rim_radius_m = robot.linkage.R;
  info.tyre_radius_m = robot.linkage.r;
  info.rim_width_m = robot.linkage.rim_width;
  for (int i = 0; i < 3; ++i) info.body_size_m[i] = robot.body.size_m[i];
  const legwheel::sim::StairsConfig& s = config.terrain.stairs;
  info.terrain = {config.terrain.type == legwheel::sim::TerrainType::kStairs, s.count, s.height_m,
                  s.depth_m, s.start_x_m};
  return info;
}

// The simulator's joint points of every leg at the end of this tick, hip frame (no allocation).
void RecordLegPoints(const legwheel::sim::Simulation& sim, const legwheel::GroundTruth& truth,
                     legwheel::LegPointsSample* row) {
  row->seq = truth.seq;
  row->stamp_s = truth.stamp_s;
  for (int leg = 0; leg < legwheel::kNumLegs; ++leg) {
    const legwheel::LegPoints p = sim.SimulatedLegPointsH(leg);
    for (int side = 0; side < legwheel::kNumLegSides; ++side) {
      const legwheel::SidePoints& s = p.side[side];
      const std::array<const legwheel::Vec2*, legwheel::kNumJointPoints> pts = {
          &s.A, &s.B, &s.C, &s.D, &s.E, &s.F, &s.G, &s.H, &s.U, &s.L};
      for (int i = 0; i < legwheel::kNumJointPoints; ++i) {
        row->p_H[leg][side][i] = {pts[i]->x(), pts[i]->y()};
      }
    }
  }
}

// The simulator's condition flags: each sets one sim.yaml key and takes its range; the rules
// between keys (and the payload against the robot) are checked after all are applied, an error
// naming the flag beside the key.
struct ConditionFlag {
  const char* flag;
  const char* key;
  double value = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
};

std::array<ConditionFlag, 8> ConditionFlags() {
  return {{{"--friction", "terrain.friction"},
           {"--slope", "terrain.slope_deg"},
           {"--rough-rms", "terrain.rough.rms_m"},
           {"--rough-correlation", "terrain.rough.correlation_m"},
           {"--payload-mass", "payload.mass_kg"},
           {"--joint-coulomb", "motor.joint_friction.coulomb_nm"},
           {"--joint-viscous", "motor.joint_friction.viscous_nms"},
           {"--rate-variation", "motion_variation.rate_amplitude"}}};
}

// Writes the given flags into `c` (the slope in degrees, as in the file).
void ApplyConditionFlags(const std::array<ConditionFlag, 8>& flags,
                         const std::vector<double>& payload_com_m, legwheel::sim::SimConfig* c) {
  double* fields[] = {&c->terrain.friction,        &c->terrain.slope_rad,
                      &c->terrain.rough.rms_m,     &c->terrain.rough.correlation_m,
                      &c->payload.mass_kg,         &c->motor.joint_coulomb_nm,
                      &c->motor.joint_viscous_nms, &c->motion_variation.rate_amplitude};
  for (size_t i = 0; i < flags.size(); ++i) {
    if (std::isnan(flags[i].value)) continue;
    *fields[i] =
        fields[i] == &c->terrain.slope_rad ? legwheel::DegToRad(flags[i].value) : flags[i].value;
  }
  for (size_t i = 0; i < payload_com_m.size() && i < 3; ++i) {
    c->payload.com_offset_m[i] = payload_com_m[i];
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace legwheel;
  CLI::App app{"sim_server: full-robot Bullet simulation"};
  std::string scenario = "stand", record_dir, robot_path = DefaultConfigPath("robot.yaml");
  std::string sim_path = DefaultConfigPath("sim.yaml"), terrain, log_level = "info";
  double duration_s = 5.0;
  long seed = 0;
  app.add_option("--scenario", scenario,
                 "stand, walk, hybrid, trot, climb (rims on the nosings), climb_toe (toe "
                 "footholds), wheel, "
                 "wheel_obstacles, transform, "
                 "wheel_lift")
      ->check(CLI::IsMember({"stand", "walk", "hybrid", "trot", "climb_toe", "climb", "wheel",
                             "wheel_obstacles", "transform", "wheel_lift"}));
  app.add_option("--duration", duration_s, "sim seconds to run")
      ->check(cli::FiniteRange(0.001, 1e6));
  const std::vector<ConfigFieldInfo> sim_fields =
      DescribeFields(sim::SimConfig{}, sim::VisitSimConfig);
  CLI::Option* seed_option =
      app.add_option("--seed", seed, "sensor noise seed (default: sim.yaml sensors.seed)")
          ->check(gaits::KeyRangeCheck(sim_fields, "sensors.seed"));
  app.add_option(
      "--record", record_dir,
      "folder for sensors.csv, truth.csv, commands.csv, legs.csv, scene.json, summary.json");
  app.add_option("--config", robot_path, "robot description YAML");
  app.add_option("--sim-config", sim_path, "simulation YAML");
  app.add_option("--terrain", terrain, "override terrain.type")
      ->check(CLI::IsMember({"flat", "stairs", "obstacles"}));
  app.add_option("--log-level", log_level, "trace..off");
  gaits::GaitOptions gait_options;  // --speed, --stand-height, ... (NaN: the gait file's value)
  gaits::AddGaitOptions(app, &gait_options, sim_fields);
  // Conditions (robustness tests): each takes the range of its sim.yaml key.
  std::array<ConditionFlag, 8> condition_flags = ConditionFlags();
  for (ConditionFlag& f : condition_flags) {
    app.add_option(f.flag, f.value, std::string("override ") + f.key)
        ->check(gaits::KeyRangeCheck(sim_fields, f.key));
  }
  std::vector<double> payload_com_m;
  app.add_option("--payload-com", payload_com_m, "override payload.com_offset_m: X Y Z in {B}, m")
      ->expected(3)
      ->check(gaits::KeyRangeCheck(sim_fields, "payload.com_offset_m"));
  double progress_s = 0.0;
  app.add_option("--progress", progress_s,
                 "log progress every this many simulated seconds (0: off)")
      ->check(cli::FiniteRange(0.0, 1e6));
#ifdef LEGWHEEL_WITH_DDS
  // DDS: clock mode and where to talk; "offline" runs without DDS.
  std::string mode = "offline";
  transport::TransportOptions dds;
  dds.domain_id = transport::DefaultDomainId();
  transport::SimLoopOptions loop_options;
  bool no_clock = false;
  app.add_option("--mode", mode, "offline (no DDS), lockstep, realtime or fast")
      ->check(CLI::IsMember({"offline", "lockstep", "realtime", "fast"}));
  app.add_option("--domain", dds.domain_id, "DDS domain id (default: ROS_DOMAIN_ID or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--namespace", dds.ns, "ROS 2 namespace of the topics (rt/<ns>/...)");
  app.add_option("--robot-id", dds.robot_id, "robot id written into every sample");
  app.add_option("--estimate-timeout", loop_options.estimate_timeout_s,
                 "lockstep: longest wait for one estimate, s")
      ->check(cli::FinitePositive(3600.0));
  app.add_option(
         "--resend-after", loop_options.resend_min_s,
         "lockstep: resend a sample unanswered for max(this, round trip mean + 4 deviations), s")
      ->check(cli::FiniteRange(1e-4, 10.0));
  app.add_option("--connect-timeout", loop_options.connect_timeout_s,
                 "lockstep: longest wait for estimator_service at start, s")
      ->check(cli::FinitePositive(3600.0));
  app.add_flag("--no-clock", no_clock, "do not publish rosgraph_msgs/Clock on rt/clock");
  // As on a robot: the realtime clock and the DDS threads do not wait behind other work.
  loop_options.realtime_priority = 20;
  app.add_option("--rt-priority", loop_options.realtime_priority,
                 "realtime mode: SCHED_FIFO priority of the simulation and its DDS threads (0: "
                 "normal scheduling); falls back to normal scheduling, with a warning, where "
                 "not allowed")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  bool no_handshake = false;
  app.add_flag("--no-start-handshake", no_handshake,
               "realtime/fast: start the clock without waiting for the estimator's first answer");
  app.add_option("--max-estimate-age", loop_options.max_estimate_age_s,
                 "an estimate arriving later than this after its sample is stale, s")
      ->check(cli::FiniteRange(1e-4, 60.0));
  app.add_option("--outage-log", loop_options.outage_log_s,
                 "log a silence of the estimator longer than this, s")
      ->check(cli::FiniteRange(1e-3, 60.0));
  app.add_option("--max-catchup", loop_options.max_catchup_s,
                 "realtime: catch up when late by at most this, else re-synchronise, s")
      ->check(CLI::Range(0.0, 60.0));
#endif
  try {
    app.parse(argc, argv);
    const bool stairs = terrain == "stairs" || (terrain.empty() && scenario.rfind("climb", 0) == 0);
    const std::string not_applied = gaits::CheckGaitOptionsApply(scenario, gait_options, stairs);
    if (!not_applied.empty()) throw CLI::ValidationError(not_applied);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  auto log = GetLogger("sim_server");
  try {
    SetLogLevel(log_level);
    const RobotDescription robot = LoadRobotDescription(robot_path);
    sim::SimConfig config = sim::LoadSimConfig(sim_path);
    if (seed_option->count() > 0) config.noise.seed = static_cast<uint64_t>(seed);
    ApplyConditionFlags(condition_flags, payload_com_m, &config);
    if (!terrain.empty()) {
      config.terrain.type = terrain == "stairs"      ? sim::TerrainType::kStairs
                            : terrain == "obstacles" ? sim::TerrainType::kObstacles
                                                     : sim::TerrainType::kFlat;
    } else if (scenario.rfind("climb", 0) == 0) {
      config.terrain.type = sim::TerrainType::kStairs;  // the climb needs its stair
    } else if (scenario == "wheel_obstacles") {
      config.terrain.type = sim::TerrainType::kObstacles;
    }
    // Stair flags change the simulated stair itself; the gait then plans on that stair.
    auto& stairs = config.terrain.stairs;
    if (!std::isnan(gait_options.stair_height_m)) stairs.height_m = gait_options.stair_height_m;
    if (!std::isnan(gait_options.stair_depth_m)) stairs.depth_m = gait_options.stair_depth_m;
    if (!std::isnan(gait_options.stair_start_x_m)) stairs.start_x_m = gait_options.stair_start_x_m;
    if (config.terrain.type == sim::TerrainType::kStairs) {
      gait_options.stair_height_m = stairs.height_m;
      gait_options.stair_depth_m = stairs.depth_m;
      gait_options.stair_start_x_m = stairs.start_x_m;
    }
    try {
      sim::ValidateSimConfig(config);
      sim::CheckPayloadAgainstRobot(config.payload, robot.TotalMass());
    } catch (const ConfigError& e) {
      std::string msg = e.what();
      for (const ConditionFlag& f : condition_flags) {
        if (!std::isnan(f.value) && msg.find(f.key) != std::string::npos) {
          msg += std::string(" (set by ") + f.flag + ")";
        }
      }
      if (!payload_com_m.empty() && msg.find("payload.com_offset_m") != std::string::npos) {
        msg += " (set by --payload-com)";
      }
      throw ConfigError(msg);
    }
    // The motion varies with the seed when motion_variation.rate_amplitude > 0.
    auto source =
        sim::WithMotionVariation(gaits::CreateCommandSource(scenario, robot, gait_options),
                                 config.motion_variation, config.noise.seed);
    const double commanded_speed = source->CommandedSpeed();
    sim::SimRunner runner(robot, config, std::move(source));
    sim::RunSummary summary(config, runner.simulation().TotalWeightN(), commanded_speed);

    std::optional<CsvWriter<SensorSample>> sensors_csv;
    std::optional<CsvWriter<GroundTruth>> truth_csv;
    std::optional<CsvWriter<MotorCommand>> commands_csv;
    std::optional<CsvWriter<ContactEstimate>> estimates_csv;
    std::ofstream arrivals_csv;
    std::ofstream timing_csv;                    // lockstep: where each sample's time went
    std::optional<LegPointsCsvWriter> legs_csv;  // the simulated joint points, for viewers
    LegPointsSample leg_points;
#ifdef LEGWHEEL_WITH_DDS
    std::unique_ptr<transport::SimLoop> loop;
    if (mode != "offline") {
      transport::KeepLargeBlocksOutOfTheHeap();  // memory flat over hours (before any DDS entity)
      loop_options.mode = transport::ParseClockMode(mode);
      dds.publish_clock = !no_clock;
      loop_options.start_handshake = !no_handshake;
      if (loop_options.mode == transport::ClockMode::kRealtime &&
          loop_options.realtime_priority > 0) {
        // Before the DDS participant: its receive threads (which stamp the estimates'
        // arrival) inherit the priority.
        const transport::PriorityResult rt =
            transport::SetThreadRealtimePriority(loop_options.realtime_priority);
        if (rt.applied) {
          log->info("realtime priority: SCHED_FIFO {}", loop_options.realtime_priority);
        } else {
          log->warn(
              "realtime priority: SCHED_FIFO {} not applied ({}); running with normal "
              "scheduling, so deadline misses and late estimates depend on this machine's "
              "other load (--rt-priority 0 silences this)",
              loop_options.realtime_priority, rt.reason);
          loop_options.realtime_priority = 0;
        }
      }
      loop = std::make_unique<transport::SimLoop>(dds, loop_options);
    }
    constexpr int kMaxEstimatesPerTick = 64;
    std::array<ContactEstimate, kMaxEstimatesPerTick> estimates;
#endif
    if (!record_dir.empty()) {
      std::filesystem::create_directories(record_dir);
      const std::filesystem::path dir(record_dir);
      sensors_csv.emplace((dir / kSensorsCsv).string());
      truth_csv.emplace((dir / kTruthCsv).string());
      commands_csv.emplace((dir / kCommandsCsv).string());
      legs_csv.emplace((dir / kLegsCsv).string());
      WriteSceneJson((dir / kSceneJson).string(), SceneInfoOf(robot, config));
#ifdef LEGWHEEL_WITH_DDS
      if (loop) {
        estimates_csv.emplace((dir / kEstimatesCsv).string());
        // When each estimate arrived (the seq just published), for scoring the controller's view.
        arrivals_csv.open((dir / "estimate_arrivals.csv").string());
        arrivals_csv << "seq,received_at_seq\n";
        if (loop_options.mode == transport::ClockMode::kLockstep) {
          timing_csv.open((dir / "lockstep_timing.csv").string());
          timing_csv << "seq,total_us,loss_recovery_us,own_delay_us,round_trip_us,compute_us,"
                        "resends\n";
        }
      }
#endif
    }
    log->info("scenario {} for {} s, dt {} s, {} solver iterations, seed {}", scenario, duration_s,
              config.physics.PhysicsDt(), config.physics.solver_iterations, config.noise.seed);
    const long ticks = std::lround(duration_s * config.physics.control_rate_hz);
    double wall_s = 0.0;
    double next_progress_s = progress_s;
    const auto run_start = std::chrono::steady_clock::now();
#ifdef LEGWHEEL_WITH_DDS
    if (loop) {
      log->info("DDS {} mode: domain {}, namespace '{}', robot id {}", mode,
                loop->bridge().options().domain_id, loop->bridge().options().ns,
                loop->bridge().options().robot_id);
      loop->Start();  // lockstep: waits for estimator_service (throws with a clear message)
    }
#endif
    // Rows reach the disk at least once per wall second (a SIGKILL loses at most that much;
    // the readers skip a cut last row). fflush does not allocate; it runs here, not in Tick().
    auto flush_all = [&] {
      if (sensors_csv) {
        sensors_csv->Flush();
        truth_csv->Flush();
        commands_csv->Flush();
      }
      if (estimates_csv) estimates_csv->Flush();
      if (legs_csv) legs_csv->Flush();
    };
    auto last_flush = run_start;
#ifdef LEGWHEEL_WITH_DDS
    long flushes = 0;
#endif
    std::signal(SIGINT, OnStopSignal);
    std::signal(SIGTERM, OnStopSignal);
    for (long k = 0; k < ticks && g_signal == 0; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const sim::TickOutput& out = runner.Tick();
      const auto t1 = std::chrono::steady_clock::now();
      wall_s += std::chrono::duration<double>(t1 - t0).count();
      summary.Add(out, runner.simulation().ClosureErrorM());
      if (sensors_csv) {
        sensors_csv->Write(out.sensors);
        truth_csv->Write(out.truth);
        commands_csv->Write(out.command);
        RecordLegPoints(runner.simulation(), out.truth, &leg_points);
        legs_csv->Write(leg_points);
      }
      if (t1 - last_flush >= std::chrono::seconds(1)) {
        flush_all();
        last_flush = t1;
#ifdef LEGWHEEL_WITH_DDS
        if (loop && ++flushes % 10 == 0) transport::ReturnFreeHeap();  // every 10 s
#endif
      }
#ifdef LEGWHEEL_WITH_DDS
      if (loop) {
        const int n = loop->Tick(out.sensors, out.truth, estimates.data(), kMaxEstimatesPerTick);
        if (estimates_csv) {
          for (int i = 0; i < n; ++i) {
            estimates_csv->Write(estimates[i]);
            arrivals_csv << estimates[i].seq << ',' << out.sensors.seq << '\n';
          }
          if (timing_csv.is_open() && n > 0) {
            const transport::LockstepTiming& t = loop->last_lockstep_timing();
            timing_csv << t.seq << ',' << t.total_us << ',' << t.loss_recovery_us << ','
                       << t.own_delay_us << ',' << t.round_trip_us << ','
                       << estimates[0].compute_time_us << ',' << t.resends << '\n';
          }
        }
      }
#endif
      if (progress_s > 0.0 && out.truth.stamp_s >= next_progress_s) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
        log->info("{}: {:.1f} / {:.1f} s simulated, {:.0f} samples/s", scenario, out.truth.stamp_s,
                  duration_s, (k + 1) / std::max(elapsed, 1e-9));
        next_progress_s += progress_s;
      }
      if (runner.source().Done(out.truth.stamp_s)) break;
    }
    const int stop_signal = g_signal;
    if (stop_signal != 0) {
      log->warn("{} received at {:.3f} s simulated: stopping; the recording ends there",
                stop_signal == SIGINT ? "SIGINT" : "SIGTERM", summary.DurationS());
    }
    summary.SetWallTimeS(wall_s);
    {
      // The plan the run is checked against: planned stance fraction over the simulated ticks,
      // without (min) and with (max) the soft-loading part of each stance.
      std::array<double, kNumLegs> planned_min{}, planned_max{};
      const long n = std::max(1L, std::lround(summary.DurationS() * 100.0));
      for (int leg = 0; leg < kNumLegs; ++leg) {
        long in = 0, loading = 0;
        for (long i = 0; i < n; ++i) {
          const double t_s = (i + 0.5) * 0.01;
          const bool stance = runner.source().PlannedStance(leg, t_s);
          in += stance;
          loading += stance && runner.source().PlannedLoading(leg, t_s);
        }
        planned_min[leg] = static_cast<double>(in - loading) / n;
        planned_max[leg] = static_cast<double>(in) / n;
      }
      summary.SetPlan(planned_min, planned_max, runner.source().Windows());
      for (const std::string& w : summary.Warnings()) log->warn("{}: {}", scenario, w);
    }
#ifdef LEGWHEEL_WITH_DDS
    if (loop) {
      const int n = loop->Finish(0.5, estimates.data(), kMaxEstimatesPerTick);
      if (estimates_csv) {
        const uint64_t after_last = loop->bridge().counters().samples_published;
        for (int i = 0; i < n; ++i) {
          estimates_csv->Write(estimates[i]);
          arrivals_csv << estimates[i].seq << ',' << after_last << '\n';
        }
      }
      const transport::LatencySummary lat = loop->bridge().LatencyStats();
      const transport::SimLoopStats st = loop->stats();
      const transport::SimBridgeCounters bc = loop->bridge().counters();
      log->info(
          "DDS: {} estimates for {} samples ({} stale); e2e latency p50 {:.1f} us, p99 {:.1f} "
          "us, max {:.1f} us; deadline misses {} (re-syncs {}, {:.3f} s lost), bridge-blocked "
          "ticks {}; estimator outages {} ({:.3f} s in all)",
          bc.estimates_received, st.ticks, bc.estimates_stale, lat.p50_us, lat.p99_us, lat.max_us,
          st.deadline_misses, st.resyncs, st.wall_lost_s, st.bridge_blocked_ticks, st.outages,
          st.outage_total_s);
    }
#endif
    flush_all();  // throws naming the file if a write failed (e.g. a full disk)
    if (!record_dir.empty()) {
      const std::string summary_path =
          (std::filesystem::path(record_dir) / "summary.json").string();
      std::string extra = std::string("\"interrupted\": ") + (stop_signal ? "true" : "false");
      if (stop_signal) {
        extra += std::string(",\n  \"interrupted_by\": \"") +
                 (stop_signal == SIGINT ? "SIGINT" : "SIGTERM") + "\"";
      }
#ifdef LEGWHEEL_WITH_DDS
      if (loop) extra += ",\n  " + loop->SummaryJsonMembers();
#endif
      summary.WriteJson(summary_path, scenario, config.noise.seed, extra);
    }
    log->info(
        "done: {:.3f} s simulated, real-time factor {:.1f}, max closure error {:.4f} mm, "
        "mean normal force / weight {:.4f}, fell {}",
        summary.DurationS(), summary.RealtimeFactor(), summary.MaxClosureErrorM() * 1e3,
        summary.MeanTotalNormalForceN() / runner.simulation().TotalWeightN(), summary.Fell());
    if (stop_signal != 0) return 128 + stop_signal;
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
  return 0;
}
