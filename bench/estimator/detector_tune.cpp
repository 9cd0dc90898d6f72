// detector_tune: offline tuning of the contact-state detectors over several recordings.
// Loads every recording once (sensors.csv, truth.csv), then reads estimator config paths from
// stdin, one per line, and prints per recording the single-leg / overall accuracy of the paper
// and final detectors (localisation off: detection only), plus the worst margin of the final
// detector over max(paper detector, paper Table II).
//   detector_tune [--robot config/robot.yaml] DIR:PERIOD [DIR:PERIOD ...] < configs.txt
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "legwheel/estimator/estimator.hpp"
#include "legwheel/evaluation/metrics.hpp"
#include "legwheel/recording.hpp"

int main(int argc, char** argv) {
  std::string robot_path = legwheel::DefaultConfigPath("robot.yaml");
  struct Rec {
    std::string dir, name;
    double period = 0.0;
    std::vector<legwheel::SensorSample> s;
    std::vector<legwheel::GroundTruth> t;
    double paper_single = 0.0, paper_overall = 0.0;  // Table II, 0 = none
  };
  std::vector<Rec> recs;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--robot" && i + 1 < argc) {
      robot_path = argv[++i];
      continue;
    }
    Rec r;
    const auto c = a.rfind(':');
    r.dir = a.substr(0, c);
    r.period = c == std::string::npos ? 0.0 : std::stod(a.substr(c + 1));
    r.name = r.dir.substr(r.dir.find_last_of('/') + 1);
    if (r.name == "walk") {
      r.paper_single = 0.9916;
      r.paper_overall = 0.9676;
    }
    if (r.name == "hybrid") {
      r.paper_single = 0.9504;
      r.paper_overall = 0.8028;
    }
    if (r.name == "trot") {
      r.paper_single = 0.9730;
      r.paper_overall = 0.8920;
    }
    if (r.name == "climb") {
      r.paper_single = 0.9260;
      r.paper_overall = 0.7924;
    }
    r.s = legwheel::ReadCsv<legwheel::SensorSample>(r.dir + "/" + legwheel::kSensorsCsv);
    r.t = legwheel::ReadCsv<legwheel::GroundTruth>(r.dir + "/" + legwheel::kTruthCsv);
    recs.push_back(std::move(r));
  }
  const legwheel::RobotDescription robot = legwheel::LoadRobotDescription(robot_path);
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
    cfg.localisation.enabled = false;
    double worst = 1e9, sum = 0.0;
    std::string out;
    for (auto& r : recs) {
      legwheel::EvaluationOptions opt;
      opt.settle_time_s = 2.0;
      opt.cycle_period_s = r.period;
      legwheel::EvaluationResult m[2];
      for (int mode = 0; mode < 2; ++mode) {
        cfg.detector.mode =
            mode == 0 ? legwheel::DetectorMode::kPaper : legwheel::DetectorMode::kFinal;
        legwheel::Estimator est(robot, cfg);
        std::vector<legwheel::ContactEstimate> e(r.s.size());
        for (size_t k = 0; k < r.s.size(); ++k) est.Step(r.s[k], &e[k]);
        if (std::getenv("DT_DEBUG")) {
          long n = 0;
          for (auto& x : e) n += x.legs[0].state == legwheel::ContactState::kStance;
          std::printf("q %g %g tq %g acc %g\n", r.s[5000].motor_angle_rad[0], r.s[5000].q_WB[0],
                      r.s[5000].motor_torque_nm[0], r.s[5000].accel_B[2]);
          std::printf("debug %s stance %ld status %u tb %g\n", r.name.c_str(), n, e[5000].status,
                      e[5000].legs[0].f_theta_nm);
        }
        m[mode] = legwheel::Evaluate(r.t, e, opt);
      }
      char buf[256];
      std::snprintf(buf, sizeof buf, " %s P %.2f/%.2f F %.2f/%.2f", r.name.c_str(),
                    100 * m[0].single_leg_accuracy, 100 * m[0].overall_accuracy,
                    100 * m[1].single_leg_accuracy, 100 * m[1].overall_accuracy);
      out += buf;
      if (r.name != "wheel") {
        const double ms =
            m[1].single_leg_accuracy - std::max(m[0].single_leg_accuracy, r.paper_single);
        const double mo = m[1].overall_accuracy - std::max(m[0].overall_accuracy, r.paper_overall);
        worst = std::min(worst, std::min(ms, mo));
        sum += m[1].overall_accuracy;
      }
    }
    std::printf("%s | worst %+.2f sumO %.2f |%s\n", line.c_str(), 100 * worst, 100 * sum,
                out.c_str());
    std::fflush(stdout);
  }
  return 0;
}
