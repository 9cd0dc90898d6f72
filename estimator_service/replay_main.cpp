// estimator_replay: runs the estimator over a sim_server recording folder (sensors.csv, and
// truth.csv for the metrics), writes estimates.csv (default "final" detector) and
// estimates_paper.csv beside it, and the metrics of design/evaluation.md for both detectors
// to a JSON file.
//   estimator_replay DIR [--config config/estimator.yaml] [--robot config/robot.yaml]
//                        [--settle 1.0] [--period 0] [--json DIR/estimator_metrics.json]
//                        [--prefix P]   (writes P + estimates.csv and P + estimates_paper.csv)
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "legwheel/cli_checks.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "legwheel/evaluation/metrics.hpp"
#include "legwheel/logging.hpp"
#include "legwheel/recording.hpp"

namespace {

std::vector<legwheel::ContactEstimate> Run(const legwheel::RobotDescription& robot,
                                           legwheel::EstimatorConfig cfg,
                                           legwheel::DetectorMode mode,
                                           const std::vector<legwheel::SensorSample>& samples,
                                           const std::string& csv_path) {
  cfg.detector.mode = mode;
  legwheel::Estimator est(robot, cfg);
  std::vector<legwheel::ContactEstimate> out(samples.size());
  legwheel::CsvWriter<legwheel::ContactEstimate> writer(csv_path);
  for (size_t k = 0; k < samples.size(); ++k) {
    est.Step(samples[k], &out[k]);
    writer.Write(out[k]);
  }
  writer.Flush();
  if (mode == legwheel::DetectorMode::kFinal && cfg.adaptation.enabled) {
    const legwheel::AdaptationState a = est.adaptation_state();
    legwheel::GetLogger("estimator_replay")
        ->info(
            "adaptation at the end: encoder noise {:.5f} rad (scale {:.2f}), payload {:.2f} kg "
            "(raw {:.2f} kg)",
            a.encoder_sigma_rad, a.noise_scale, a.payload_kg, a.payload_raw_kg);
  }
  return out;
}

// `text` as the inside of a JSON string.
std::string JsonEscape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

// Reads one recording file; its warnings (a cut last row) go to the log.
template <class T>
std::vector<T> ReadRecording(const std::string& path) {
  std::vector<std::string> warnings;
  std::vector<T> rows = legwheel::ReadCsv<T>(path, &warnings);
  for (const std::string& w : warnings) legwheel::GetLogger("estimator_replay")->warn("{}", w);
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Replay the contact estimator over a recording folder"};
  std::string dir, config_path = legwheel::DefaultConfigPath("estimator.yaml"),
                   robot_path = legwheel::DefaultConfigPath("robot.yaml"), json_path;
  legwheel::EvaluationOptions opt;
  app.add_option("dir", dir, "recording folder (sensors.csv, truth.csv)")->required();
  app.add_option("--config", config_path, "estimator config");
  app.add_option("--robot", robot_path, "robot description");
  app.add_option("--settle", opt.settle_time_s, "settling time excluded from the metrics, s")
      ->check(legwheel::cli::FiniteRange(0.0, 1e6));
  app.add_option("--period", opt.cycle_period_s, "gait period: evaluate whole cycles only, s")
      ->check(legwheel::cli::FiniteRange(0.0, 1e6));
  app.add_option("--json", json_path, "metrics output (default DIR/estimator_metrics.json)");
  std::string prefix;
  app.add_option("--prefix", prefix,
                 "prefix of the estimate files written, e.g. 'replay_' to keep a DDS run's "
                 "estimates.csv");
  CLI11_PARSE(app, argc, argv);
  auto log = legwheel::GetLogger("estimator_replay");
  try {
    if (json_path.empty()) json_path = dir + "/estimator_metrics.json";
    const legwheel::RobotDescription robot = legwheel::LoadRobotDescription(robot_path);
    const legwheel::EstimatorConfig cfg = legwheel::LoadEstimatorConfig(config_path);
    const bool have_truth = static_cast<bool>(std::ifstream(dir + "/" + legwheel::kTruthCsv));
    // The metrics file is opened before the run, so a bad --json fails at once.
    std::ofstream js;
    if (have_truth) {
      js.open(json_path);
      if (!js) {
        throw std::runtime_error("--json " + json_path +
                                 ": cannot open for writing: " + std::strerror(errno));
      }
    }
    const auto samples = ReadRecording<legwheel::SensorSample>(dir + "/" + legwheel::kSensorsCsv);
    log->info("{} samples from {}", samples.size(), dir);
    const auto final_est = Run(robot, cfg, legwheel::DetectorMode::kFinal, samples,
                               dir + "/" + prefix + legwheel::kEstimatesCsv);
    const auto paper_est = Run(robot, cfg, legwheel::DetectorMode::kPaper, samples,
                               dir + "/" + prefix + "estimates_paper.csv");
    if (!have_truth) {
      log->warn("no truth.csv: estimates written, no metrics");
      return 0;
    }
    const std::string truth_path = dir + "/" + legwheel::kTruthCsv;
    const auto truth = ReadRecording<legwheel::GroundTruth>(truth_path);
    if (truth.size() < samples.size()) {
      log->warn(
          "{} has {} rows, {} has {}: truth ends at seq {} (line {}); the metrics cover only the "
          "samples with truth",
          truth_path, truth.size(), legwheel::kSensorsCsv, samples.size(),
          truth.empty() ? 0 : truth.back().seq, truth.size() + 1);
    }
    const auto m_final = legwheel::Evaluate(truth, final_est, opt);
    const auto m_paper = legwheel::Evaluate(truth, paper_est, opt);
    js << "{\n  \"recording\": \"" << JsonEscape(dir) << "\",\n  \"config\": \""
       << JsonEscape(config_path) << "\",\n  \"settle_time_s\": " << opt.settle_time_s
       << ",\n  \"cycle_period_s\": " << opt.cycle_period_s
       << ",\n  \"sensor_rows\": " << samples.size() << ",\n  \"truth_rows\": " << truth.size()
       << ",\n  \"truth_contact_threshold\": \"as recorded by sim_server (truth.csv contact flag)\""
       << ",\n  \"paper\": " << legwheel::ToJson(m_paper, 4)
       << ",\n  \"final\": " << legwheel::ToJson(m_final, 4) << "\n}\n";
    js.close();
    if (!js) throw std::runtime_error("--json " + json_path + ": write failed");
    for (const auto* m : {&m_paper, &m_final}) {
      log->info(
          "{}: single-leg {:.2f} %, overall {:.2f} %, P {:.3f} R {:.3f}, point RMS {:.1f} mm "
          "(coverage {:.1f} %), TD delay {:.1f} ms, LO delay {:.1f} ms, step p99 {:.1f} us",
          m == &m_paper ? "paper" : "final", 100 * m->single_leg_accuracy,
          100 * m->overall_accuracy, m->precision, m->recall, 1e3 * m->point_error_m.rms,
          100 * m->point_coverage, m->touchdown.delay_ms.mean, m->liftoff.delay_ms.mean,
          m->compute_time_us.p99);
    }
    log->info("metrics written to {}", json_path);
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
  return 0;
}
