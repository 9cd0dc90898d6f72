// detector_tune: offline tuning of the contact-state detectors over several recordings.
// Loads every recording once (sensors.csv, truth.csv; the gait is the first path component
// named walk|hybrid|trot|climb|wheel or starting with "<gait>__", as the robustness cells).
//   detector_tune [--robot FILE] DIR:PERIOD [DIR:PERIOD ...] < configs.txt
//     reads estimator config paths from stdin, one per line, and prints per recording the
//     single-leg / overall accuracy of the paper and final detectors (localisation off:
//     detection only), plus the worst margin of the final detector over Table II.
//   detector_tune --search N [--start FILE] [--seed S] [--robot FILE] DIR:PERIOD ...
//     searches the final detector's parameters (thresholds, HMM slope, exit score, transition
//     probabilities, the noise-threshold exponent of the adaptation) over the given recordings
//     (the tuning set: scripts/robustness run --matrix tuning --keep-recordings), N random +
//     local steps from --start (default config/estimator.yaml), objective: the worst margin
//     of the final overall accuracy over Table II plus a tenth of the mean margin, and prints
//     what it chose as estimator.yaml lines.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "legwheel/cli_checks.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "legwheel/evaluation/metrics.hpp"
#include "legwheel/recording.hpp"

namespace {

struct Rec {
  std::string dir, gait;
  double period = 0.0;
  std::vector<legwheel::SensorSample> s;
  std::vector<legwheel::GroundTruth> t;
  double paper_single = 0.0, paper_overall = 0.0;  // Table II, 0 = none
};

std::string GaitOf(const std::string& dir) {
  for (const char* g : {"walk", "hybrid", "trot", "climb_toe", "wheel"}) {
    const std::string name(g);
    size_t pos = 0;
    while ((pos = dir.find(name, pos)) != std::string::npos) {
      const bool start = pos == 0 || dir[pos - 1] == '/';
      const size_t end = pos + name.size();
      const bool stop = end == dir.size() || dir[end] == '/' || dir.compare(end, 2, "__") == 0;
      if (start && stop) return name;
      pos = end;
    }
  }
  return "";
}

Rec LoadRec(const std::string& arg) {
  Rec r;
  const auto c = arg.rfind(':');
  r.dir = arg.substr(0, c);
  r.period = c == std::string::npos ? 0.0 : std::stod(arg.substr(c + 1));  // checked: RecordingArg
  r.gait = GaitOf(r.dir);
  const struct {
    const char* gait;
    double single, overall;
  } table_ii[] = {{"walk", 0.9916, 0.9676},
                  {"hybrid", 0.9504, 0.8028},
                  {"trot", 0.9730, 0.8920},
                  {"climb_toe", 0.9260, 0.7924}};
  for (const auto& t : table_ii) {
    if (r.gait == t.gait) {
      r.paper_single = t.single;
      r.paper_overall = t.overall;
    }
  }
  r.s = legwheel::ReadCsv<legwheel::SensorSample>(r.dir + "/" + legwheel::kSensorsCsv);
  r.t = legwheel::ReadCsv<legwheel::GroundTruth>(r.dir + "/" + legwheel::kTruthCsv);
  return r;
}

legwheel::EvaluationResult Detect(const legwheel::RobotDescription& robot,
                                  legwheel::EstimatorConfig cfg, legwheel::DetectorMode mode,
                                  const Rec& r) {
  cfg.localisation.enabled = false;
  cfg.detector.mode = mode;
  legwheel::Estimator est(robot, cfg);
  std::vector<legwheel::ContactEstimate> e(r.s.size());
  for (size_t k = 0; k < r.s.size(); ++k) est.Step(r.s[k], &e[k]);
  legwheel::EvaluationOptions opt;
  opt.settle_time_s = 2.0;
  opt.cycle_period_s = r.period;
  return legwheel::Evaluate(r.t, e, opt);
}

// The search's objective: worst margin of the final detector's single-leg and overall
// accuracy over Table II, plus a tenth of the mean overall margin (fractions). Recordings of
// nominal conditions (a "__nominal__" cell) must not lose more than 0.2 points against
// `nominal_floor` (the start config's figures, filled on the first call): -1e9 otherwise.
double Objective(const legwheel::RobotDescription& robot, const legwheel::EstimatorConfig& cfg,
                 const std::vector<Rec>& recs, std::string* detail,
                 std::vector<std::pair<double, double>>* nominal_floor) {
  double worst = 1e9, sum = 0.0;
  int n = 0;
  const bool fill = nominal_floor->empty();
  if (fill) nominal_floor->assign(recs.size(), {0.0, 0.0});
  for (size_t i = 0; i < recs.size(); ++i) {
    const Rec& r = recs[i];
    if (r.paper_overall == 0.0) continue;
    const auto m = Detect(robot, cfg, legwheel::DetectorMode::kFinal, r);
    if (fill) (*nominal_floor)[i] = {m.single_leg_accuracy, m.overall_accuracy};
    if (r.dir.find("__nominal__") != std::string::npos &&
        (m.single_leg_accuracy < (*nominal_floor)[i].first - 0.002 ||
         m.overall_accuracy < (*nominal_floor)[i].second - 0.002))
      return -1e9;
    const double ms = m.single_leg_accuracy - r.paper_single;
    const double mo = m.overall_accuracy - r.paper_overall;
    worst = std::min(worst, std::min(ms, mo));
    sum += mo;
    ++n;
    if (detail) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "  %-60s final %.2f / %.2f %%\n", r.dir.c_str(),
                    100 * m.single_leg_accuracy, 100 * m.overall_accuracy);
      *detail += buf;
    }
  }
  return n ? worst + 0.1 * sum / n : 0.0;
}

struct Param {
  const char* key;
  double* value;
  double lo, hi;
  bool log_scale;
};

std::vector<Param> Params(legwheel::EstimatorConfig* c) {
  auto& d = c->detector;
  return {{"detector.final_eps_tau_beta_nm", &d.final_eps_tau_beta_nm, 0.8, 5.0, true},
          {"detector.final_eps_force_n", &d.final_eps_force_n, 4.0, 30.0, true},
          {"detector.score_slope", &d.score_slope, 1.0, 20.0, true},
          {"detector.exit_score", &d.exit_score, 0.5, 2.5, false},
          {"detector.p_touchdown", &d.p_touchdown, 0.005, 0.3, true},
          {"detector.p_liftoff", &d.p_liftoff, 0.005, 0.3, true},
          {"adaptation.threshold_exponent", &c->adaptation.threshold_exponent, 0.0, 1.5, false}};
}

int Search(const legwheel::RobotDescription& robot, const std::vector<Rec>& recs, int steps,
           const std::string& start, unsigned seed) {
  legwheel::EstimatorConfig best = legwheel::LoadEstimatorConfig(start);
  std::vector<std::pair<double, double>> floor;
  double best_obj = Objective(robot, best, recs, nullptr, &floor);
  std::printf("start %s: objective %+.3f %%\n", start.c_str(), 100 * best_obj);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> nrm(0.0, 1.0);
  for (int it = 0; it < steps; ++it) {
    legwheel::EstimatorConfig cand = best;
    auto ps = Params(&cand);
    // Every third step a random draw of one parameter over its range, otherwise a local
    // step of 1-3 parameters.
    const int changes = it % 3 == 0 ? 1 : 1 + static_cast<int>(u(rng) * 3);
    for (int k = 0; k < changes; ++k) {
      Param& p = ps[static_cast<size_t>(u(rng) * ps.size()) % ps.size()];
      double v;
      if (it % 3 == 0) {
        v = p.log_scale ? p.lo * std::pow(p.hi / p.lo, u(rng)) : p.lo + (p.hi - p.lo) * u(rng);
      } else {
        v = p.log_scale ? *p.value * std::exp(0.15 * nrm(rng))
                        : *p.value + 0.08 * (p.hi - p.lo) * nrm(rng);
      }
      *p.value = std::min(p.hi, std::max(p.lo, v));
    }
    if (cand.detector.p_exit >= cand.detector.p_enter) continue;
    const double obj = Objective(robot, cand, recs, nullptr, &floor);
    if (obj > best_obj) {
      best_obj = obj;
      best = cand;
      std::printf("step %d: objective %+.3f %%\n", it, 100 * obj);
      std::fflush(stdout);
    }
  }
  std::string detail;
  Objective(robot, best, recs, &detail, &floor);
  std::printf("chosen (objective %+.3f %% over %zu tuning recordings):\n%s", 100 * best_obj,
              recs.size(), detail.c_str());
  for (const Param& p : Params(&best)) std::printf("%s: %.4g\n", p.key, *p.value);
  return 0;
}

// The largest --search: about a day of steps on the tuning set.
constexpr int kMaxSearchSteps = 1000000;

// A recording argument: DIR or DIR:PERIOD, PERIOD a finite number of seconds in [0, 1e6] (the
// range of estimator_replay --period), DIR an existing folder.
CLI::Validator RecordingArg() {
  return CLI::Validator(
      [](std::string& in) -> std::string {
        const auto c = in.rfind(':');
        const std::string dir = in.substr(0, c);
        if (c != std::string::npos) {
          std::string period = in.substr(c + 1);
          const std::string err = legwheel::cli::FiniteRange(0.0, 1e6)(period);
          if (!err.empty()) return "'" + in + "': period " + err;
        }
        if (!CLI::ExistingDirectory(dir).empty()) return "'" + in + "': no folder " + dir;
        return std::string();
      },
      "DIR[:PERIOD]");
}

// Evaluates every estimator config named on stdin (one path per line) over `recs`: both
// detectors per recording, the worst margin of the final one over Table II.
void EvaluateStdinConfigs(const legwheel::RobotDescription& robot, const std::vector<Rec>& recs) {
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    legwheel::EstimatorConfig cfg;
    try {
      cfg = legwheel::LoadEstimatorConfig(line);
    } catch (const std::exception& e) {
      std::printf("%s: %s\n", line.c_str(), e.what());
      continue;
    }
    double worst = 1e9, sum = 0.0;
    std::string out;
    for (auto& r : recs) {
      const auto mp = Detect(robot, cfg, legwheel::DetectorMode::kPaper, r);
      const auto mf = Detect(robot, cfg, legwheel::DetectorMode::kFinal, r);
      char buf[512];
      std::snprintf(buf, sizeof buf, "\n  %s (%s) P %.2f/%.2f F %.2f/%.2f", r.dir.c_str(),
                    r.gait.c_str(), 100 * mp.single_leg_accuracy, 100 * mp.overall_accuracy,
                    100 * mf.single_leg_accuracy, 100 * mf.overall_accuracy);
      out += buf;
      if (r.paper_overall > 0.0) {
        const double ms = mf.single_leg_accuracy - r.paper_single;
        const double mo = mf.overall_accuracy - r.paper_overall;
        worst = std::min(worst, std::min(ms, mo));
        sum += mf.overall_accuracy;
      }
    }
    std::printf("%s | worst margin over Table II %+.2f | sum overall %.2f |%s\n", line.c_str(),
                100 * worst, 100 * sum, out.c_str());
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Offline tuning of the contact-state detectors over recordings"};
  std::string robot_path = legwheel::DefaultConfigPath("robot.yaml");
  std::string start = legwheel::DefaultConfigPath("estimator.yaml");
  int search_steps = 0;
  long seed = 1;
  std::vector<std::string> rec_args;
  app.add_option("--robot", robot_path, "robot description")->check(CLI::ExistingFile);
  app.add_option("--search", search_steps, "search steps (0: evaluate the configs on stdin)")
      ->check(CLI::Range(0, kMaxSearchSteps));
  app.add_option("--start", start, "estimator config the search starts from")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", seed, "random seed of the search")->check(CLI::Range(0L, 2147483647L));
  app.add_option("recordings", rec_args, "recording folders, DIR or DIR:PERIOD (period in s)")
      ->required()
      ->check(RecordingArg());
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<Rec> recs;
    for (const std::string& a : rec_args) recs.push_back(LoadRec(a));
    const legwheel::RobotDescription robot = legwheel::LoadRobotDescription(robot_path);
    if (search_steps > 0) {
      return Search(robot, recs, search_steps, start, static_cast<unsigned>(seed));
    }
    EvaluateStdinConfigs(robot, recs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "detector_tune: %s\n", e.what());
    return 1;
  }
  return 0;
}
