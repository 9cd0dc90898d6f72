// config_docs: writes the config reference (docs/config.md) from the visit functions of the
// config structs, checks that a file equals it, and times the config reader on large input.
//   config_docs                  print the reference (regenerate: config_docs > docs/config.md)
//   config_docs --check FILE     exit 1 naming FILE if it differs from the reference
//   config_docs --bench-load MB  time parsing MB megabytes of YAML and refusing an alias bomb
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "legwheel/config_reader.hpp"
#include "legwheel/config_schema.hpp"
#include "legwheel/estimator/estimator_config.hpp"
#include "legwheel/gaits/gait.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/sim/sim_config.hpp"

namespace {

using namespace legwheel;

// The keys of every kind of gait file (wheel, toe-stance legged, lower-rim legged, climb), each
// once, in visit order; defaults from Gait{}.
std::vector<ConfigFieldInfo> GaitFields() {
  std::vector<ConfigFieldInfo> all;
  gaits::Gait wheel, lower_rim, climb;
  wheel.kind = gaits::GaitKind::kWheel;
  lower_rim.stance_segment = lower_rim.stance_segment_hind = RimSegment::kLowerL;
  climb.kind = gaits::GaitKind::kClimb;
  for (const gaits::Gait& g : {gaits::Gait{}, lower_rim, climb, wheel}) {
    for (const ConfigFieldInfo& f : DescribeFields(g, gaits::VisitGait)) {
      bool seen = false;
      for (const ConfigFieldInfo& a : all) seen = seen || a.path == f.path;
      if (!seen) all.push_back(f);
    }
  }
  return all;
}

std::string Reference() {
  std::string md =
      "# Config reference\n\n"
      "Generated from the visit functions of the config structs (`VisitRobotDescription`,\n"
      "`VisitSimConfig`, `VisitEstimatorConfig`, `VisitGait`): the key, the default (the\n"
      "struct's member initialiser: for robot, sim and estimator equal to the shipped file, for\n"
      "gaits the value of an omitted optional key), the allowed range, the unit as written in\n"
      "the file and the meaning. Do not edit by hand: after changing a visit function run\n"
      "`build/tests/config_docs/config_docs > docs/config.md` (the `config_docs_up_to_date`\n"
      "test fails while this file is stale).\n\n"
      "Every file is YAML: nested maps, one key per field. Refused at load, naming the file and\n"
      "line: unknown keys, duplicate keys, keys containing '.', complex (non-scalar) keys, and\n"
      "documents whose alias expansion exceeds " +
      std::to_string(kMaxConfigNodes) +
      " nodes. Angles are degrees in the files (keys\n"
      "`*_deg`) and radians in the structs (fields `*_rad`), converted at load.\n\n";
  md +=
      "## config/robot.yaml\n\nThe robot description every process reads. Every key is required. "
      "At load the linkage\nmust close over the whole [theta_min, theta_max] and the leg's mass "
      "properties must be finite.\n\n";
  md += ConfigFieldTable(DescribeFields(RobotDescription{}, VisitRobotDescription));
  md +=
      "\n## config/sim.yaml\n\nsim_server's physics, motors, sensor noise, terrain and ground "
      "truth. Keys may be omitted\n(the default is used); the shipped file sets every key. "
      "Also checked: min_solver_iterations <=\nsolver_iterations, stairs edge_radius < height / "
      "2.\n\n";
  md += ConfigFieldTable(DescribeFields(sim::SimConfig{}, sim::VisitSimConfig));
  md +=
      "\n## config/estimator.yaml\n\nThe contact estimator. Keys may be omitted (the default "
      "is used); the shipped file sets every\nkey. Also checked: lambda dt < 2 for both "
      "observer cut-offs, p_exit < p_enter.\n\n";
  md += ConfigFieldTable(DescribeFields(EstimatorConfig{}, VisitEstimatorConfig));
  md +=
      "\n## gaits/data/*.yaml\n\nOne file per scenario. Which keys a file may hold depends on "
      "`kind` and `stance.segment`:\nwheel gaits have `wheel.theta_deg` and no timing, stance "
      "or swing; toe stance has `stance.foot_x_m`\nand `swing.*`; lower-rim stance (lower_L, "
      "lower_R) has `stance.theta_deg`; climb gaits add `stairs.*`\nand `climb.*`. Also checked: "
      "front and hind legs both on the toe or both on a lower rim,\nlift + land fractions <= 1, "
      "approach below land, hold fractions <= 0.5, stop_time after the ramp,\nsway only for "
      "four-beat walks, the climb on toe stance with a positive speed.\n\n";
  md += ConfigFieldTable(GaitFields(), false);
  return md;
}

int Check(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (in && text.str() == Reference()) return 0;
  std::fprintf(stderr,
               "%s is out of date with the config visit functions; regenerate it with\n"
               "  build/tests/config_docs/config_docs > docs/config.md\n",
               path.c_str());
  return 1;
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int BenchLoad(double megabytes) {
  std::string yaml;
  int sections = 0;
  while (yaml.size() < megabytes * (1 << 20)) {
    yaml += "s" + std::to_string(sections++) + ":\n";
    for (int k = 0; k < 1000; ++k) yaml += "  k" + std::to_string(k) + ": 1.5\n";
  }
  auto t0 = std::chrono::steady_clock::now();
  const ConfigReader r = ConfigReader::FromString(yaml, "bench.yaml");
  for (int s = 0; s < sections; ++s) r.Number("s" + std::to_string(s) + ".k999", 0.0, 2.0);
  std::printf("load %.1f MB (%d sections x 1000 keys) + %d look-ups: %.3f s\n",
              yaml.size() / 1048576.0, sections, sections, Seconds(t0));
  std::string bomb = "a0: &a0 {x: 1}\n";
  for (int k = 1; k <= 9; ++k) {
    bomb += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [";
    for (int i = 0; i < 9; ++i) bomb += std::string(i ? ", " : "") + "*a" + std::to_string(k - 1);
    bomb += "]\n";
  }
  t0 = std::chrono::steady_clock::now();
  try {
    ConfigReader::FromString(bomb, "bomb.yaml");
    std::printf("alias bomb (%zu bytes) NOT refused\n", bomb.size());
    return 1;
  } catch (const ConfigError& e) {
    std::printf("alias bomb (%zu bytes) refused in %.6f s: %s\n", bomb.size(), Seconds(t0),
                e.what());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "--check" && argc == 3) return Check(argv[2]);
  if (mode == "--bench-load" && argc == 3) return BenchLoad(std::atof(argv[2]));
  if (argc == 1) {
    std::fputs(Reference().c_str(), stdout);
    return 0;
  }
  std::fprintf(stderr, "usage: config_docs [--check FILE | --bench-load MB]\n");
  return 2;
}
