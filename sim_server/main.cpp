// sim_server: the Bullet simulation of the leg-wheel robot, headless. Parses options, loads
// the robot description and sim config, runs a scenario, records, writes summary.json.
#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include "legwheel/config_reader.hpp"
#include "legwheel/logging.hpp"
#include "legwheel/recording.hpp"
#include "legwheel/sim/run_summary.hpp"
#include "legwheel/sim/simulation.hpp"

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
  app.add_option("--record", record_dir, "folder for sensors.csv, truth.csv, commands.csv, summary.json");
  app.add_option("--config", robot_path, "robot description YAML");
  app.add_option("--sim-config", sim_path, "simulation YAML");
  app.add_option("--terrain", terrain, "override terrain.type")->check(CLI::IsMember({"flat", "stairs"}));
  app.add_option("--log-level", log_level, "trace..off");
  CLI11_PARSE(app, argc, argv);

  auto log = GetLogger("sim_server");
  try {
    SetLogLevel(log_level);
    const RobotDescription robot = LoadRobotDescription(robot_path);
    sim::SimConfig config = sim::LoadSimConfig(sim_path);
    if (seed >= 0) config.noise.seed = static_cast<uint64_t>(seed);
    if (!terrain.empty()) {
      config.terrain.type = terrain == "stairs" ? sim::TerrainType::kStairs : sim::TerrainType::kFlat;
    } else if (scenario == "climb") {
      config.terrain.type = sim::TerrainType::kStairs;  // the climb needs its stair
    }
    gaits::GaitOptions gait_options;
    if (config.terrain.type == sim::TerrainType::kStairs) {  // plan on the simulated stair
      gait_options.stair_height_m = config.terrain.stairs.height_m;
      gait_options.stair_depth_m = config.terrain.stairs.depth_m;
      gait_options.stair_start_x_m = config.terrain.stairs.start_x_m;
    }
    auto source = gaits::CreateCommandSource(scenario, robot, gait_options);
    const double commanded_speed = source->CommandedSpeed();
    sim::SimRunner runner(robot, config, std::move(source));
    sim::RunSummary summary(config, runner.simulation().TotalWeightN(), commanded_speed);

    std::optional<CsvWriter<SensorSample>> sensors_csv;
    std::optional<CsvWriter<GroundTruth>> truth_csv;
    std::optional<CsvWriter<MotorCommand>> commands_csv;
    if (!record_dir.empty()) {
      std::filesystem::create_directories(record_dir);
      const std::filesystem::path dir(record_dir);
      sensors_csv.emplace((dir / kSensorsCsv).string());
      truth_csv.emplace((dir / kTruthCsv).string());
      commands_csv.emplace((dir / kCommandsCsv).string());
    }
    log->info("scenario {} for {} s, dt {} s, {} solver iterations, seed {}", scenario, duration_s,
              config.physics.PhysicsDt(), config.physics.solver_iterations, config.noise.seed);
    const long ticks = std::lround(duration_s * config.physics.control_rate_hz);
    double wall_s = 0.0;
    for (long k = 0; k < ticks; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const sim::TickOutput& out = runner.Tick();
      wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      summary.Add(out, runner.simulation().ClosureErrorM());
      if (sensors_csv) {
        sensors_csv->Write(out.sensors);
        truth_csv->Write(out.truth);
        commands_csv->Write(out.command);
      }
      if (runner.source().Done(out.truth.stamp_s)) break;
    }
    summary.SetWallTimeS(wall_s);
    if (!record_dir.empty()) {
      summary.WriteJson((std::filesystem::path(record_dir) / "summary.json").string(), scenario,
                        config.noise.seed);
    }
    log->info("done: {:.3f} s simulated, real-time factor {:.1f}, max closure error {:.4f} mm, "
              "mean normal force / weight {:.4f}, fell {}",
              summary.DurationS(), summary.RealtimeFactor(), summary.MaxClosureErrorM() * 1e3,
              summary.MeanTotalNormalForceN() / runner.simulation().TotalWeightN(), summary.Fell());
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
  return 0;
}
