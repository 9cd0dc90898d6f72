// sim_server: the Bullet simulation of the leg-wheel robot, headless. Parses options, loads
// the robot description and sim config, runs a scenario, records, writes summary.json.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>

#include "legwheel/config_reader.hpp"
#include "legwheel/gaits/cli_options.hpp"
#include "legwheel/leg_points_recording.hpp"
#include "legwheel/logging.hpp"
#include "legwheel/recording.hpp"
#include "legwheel/sim/run_summary.hpp"
#include "legwheel/sim/simulation.hpp"
#ifdef LEGWHEEL_WITH_DDS
#include "legwheel/transport/sim_loop.hpp"
#endif

namespace {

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

}  // namespace

int main(int argc, char** argv) {
  using namespace legwheel;
  CLI::App app{"sim_server: full-robot Bullet simulation"};
  std::string scenario = "stand", record_dir, robot_path = DefaultConfigPath("robot.yaml");
  std::string sim_path = DefaultConfigPath("sim.yaml"), terrain, log_level = "info";
  double duration_s = 5.0;
  long seed = -1;
  app.add_option("--scenario", scenario, "stand, walk, hybrid, trot, climb, wheel");
  app.add_option("--duration", duration_s, "sim seconds to run")->check(CLI::Range(0.001, 1e6));
  app.add_option("--seed", seed, "sensor noise seed (default: sim.yaml sensors.seed)");
  app.add_option(
      "--record", record_dir,
      "folder for sensors.csv, truth.csv, commands.csv, legs.csv, scene.json, summary.json");
  app.add_option("--config", robot_path, "robot description YAML");
  app.add_option("--sim-config", sim_path, "simulation YAML");
  app.add_option("--terrain", terrain, "override terrain.type")
      ->check(CLI::IsMember({"flat", "stairs"}));
  app.add_option("--log-level", log_level, "trace..off");
  gaits::GaitOptions gait_options;  // --speed, --stand-height, ... (NaN: the gait file's value)
  gaits::AddGaitOptions(app, &gait_options);
  double progress_s = 0.0;
  app.add_option("--progress", progress_s,
                 "log progress every this many simulated seconds (0: off)")
      ->check(CLI::Range(0.0, 1e6));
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
                 "lockstep: longest wait for one estimate, s");
  app.add_option("--connect-timeout", loop_options.connect_timeout_s,
                 "lockstep: longest wait for estimator_service at start, s");
  app.add_flag("--no-clock", no_clock, "do not publish rosgraph_msgs/Clock on rt/clock");
  app.add_option("--rt-priority", loop_options.realtime_priority,
                 "realtime: SCHED_FIFO priority of the simulation thread (0 = off)")
      ->check(CLI::Range(0, 99));
#endif
  CLI11_PARSE(app, argc, argv);

  auto log = GetLogger("sim_server");
  try {
    SetLogLevel(log_level);
    const RobotDescription robot = LoadRobotDescription(robot_path);
    sim::SimConfig config = sim::LoadSimConfig(sim_path);
    if (seed >= 0) config.noise.seed = static_cast<uint64_t>(seed);
    if (!terrain.empty()) {
      config.terrain.type =
          terrain == "stairs" ? sim::TerrainType::kStairs : sim::TerrainType::kFlat;
    } else if (scenario == "climb") {
      config.terrain.type = sim::TerrainType::kStairs;  // the climb needs its stair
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
    auto source = gaits::CreateCommandSource(scenario, robot, gait_options);
    const double commanded_speed = source->CommandedSpeed();
    sim::SimRunner runner(robot, config, std::move(source));
    sim::RunSummary summary(config, runner.simulation().TotalWeightN(), commanded_speed);

    std::optional<CsvWriter<SensorSample>> sensors_csv;
    std::optional<CsvWriter<GroundTruth>> truth_csv;
    std::optional<CsvWriter<MotorCommand>> commands_csv;
    std::optional<CsvWriter<ContactEstimate>> estimates_csv;
    std::optional<LegPointsCsvWriter> legs_csv;  // the simulated joint points, for viewers
    LegPointsSample leg_points;
#ifdef LEGWHEEL_WITH_DDS
    std::unique_ptr<transport::SimLoop> loop;
    if (mode != "offline") {
      loop_options.mode = transport::ParseClockMode(mode);
      dds.publish_clock = !no_clock;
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
      if (loop) estimates_csv.emplace((dir / kEstimatesCsv).string());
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
    for (long k = 0; k < ticks; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const sim::TickOutput& out = runner.Tick();
      wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      summary.Add(out, runner.simulation().ClosureErrorM());
      if (sensors_csv) {
        sensors_csv->Write(out.sensors);
        truth_csv->Write(out.truth);
        commands_csv->Write(out.command);
        RecordLegPoints(runner.simulation(), out.truth, &leg_points);
        legs_csv->Write(leg_points);
      }
#ifdef LEGWHEEL_WITH_DDS
      if (loop) {
        const int n = loop->Tick(out.sensors, out.truth, estimates.data(), kMaxEstimatesPerTick);
        if (estimates_csv) {
          for (int i = 0; i < n; ++i) estimates_csv->Write(estimates[i]);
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
    summary.SetWallTimeS(wall_s);
#ifdef LEGWHEEL_WITH_DDS
    if (loop) {
      const int n = loop->Finish(0.5, estimates.data(), kMaxEstimatesPerTick);
      if (estimates_csv) {
        for (int i = 0; i < n; ++i) estimates_csv->Write(estimates[i]);
      }
      const transport::LatencySummary lat = loop->bridge().LatencyStats();
      const transport::SimLoopStats st = loop->stats();
      log->info(
          "DDS: {} estimates for {} samples; e2e latency p50 {:.1f} us, p99 {:.1f} us, max "
          "{:.1f} us; deadline misses {}, bridge-blocked ticks {}",
          loop->bridge().counters().estimates_received, st.ticks, lat.p50_us, lat.p99_us,
          lat.max_us, st.deadline_misses, st.bridge_blocked_ticks);
    }
#endif
    if (!record_dir.empty()) {
      const std::string summary_path =
          (std::filesystem::path(record_dir) / "summary.json").string();
      std::string extra;
#ifdef LEGWHEEL_WITH_DDS
      if (loop) extra = loop->SummaryJsonMembers();
#endif
      summary.WriteJson(summary_path, scenario, config.noise.seed, extra);
    }
    log->info(
        "done: {:.3f} s simulated, real-time factor {:.1f}, max closure error {:.4f} mm, "
        "mean normal force / weight {:.4f}, fell {}",
        summary.DurationS(), summary.RealtimeFactor(), summary.MaxClosureErrorM() * 1e3,
        summary.MeanTotalNormalForceN() / runner.simulation().TotalWeightN(), summary.Fell());
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
  return 0;
}
