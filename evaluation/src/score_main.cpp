// estimate_score: scores the estimates a simulator received over DDS against the truth of the
// same recording, matched by seq, two ways (controller_view.hpp): the answered samples only,
// and every sample against the newest estimate received before it (the controller's view).
// Warm-up samples are scored too (a controller gets them); coverage says which fraction of the
// samples in the evaluated span each way scores. The controller's view uses no estimate older
// than the run's stale limit (summary.json's dds.max_estimate_age_s in realtime and fast runs,
// none in lockstep, where the clock waits for every estimate), or --max-age.
//   estimate_score DIR [--estimates FILE] [--arrivals FILE] [--settle 2] [--period 0]
//                      [--max-age S] [--json DIR/dds_metrics.json]
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "legwheel/evaluation/controller_view.hpp"
#include "legwheel/evaluation/metrics.hpp"
#include "legwheel/recording.hpp"

namespace {

// Truth samples inside the evaluated span of `r`.
long SamplesInSpan(const std::vector<legwheel::GroundTruth>& truth,
                   const legwheel::EvaluationResult& r) {
  long n = 0;
  for (const auto& t : truth) n += t.stamp_s >= r.t_begin_s && t.stamp_s <= r.t_end_s;
  return n;
}

std::string Way(const legwheel::EvaluationResult& r, long span, const char* note) {
  char head[256];
  std::snprintf(head, sizeof(head), "{\n    \"note\": \"%s\",\n    \"coverage\": %.6f,\n", note,
                span > 0 ? static_cast<double>(r.samples) / span : 0.0);
  std::string metrics = legwheel::ToJson(r, 4);
  // Merge: drop the metrics object's opening brace, keep the rest.
  return std::string(head) + metrics.substr(metrics.find('{') + 2);
}

// The stale limit the simulator of recording `dir` applied, s (0: none): dds.max_estimate_age_s
// of its summary.json in realtime and fast runs; 0 for lockstep or without a summary. Throws
// std::runtime_error naming the file when it cannot be parsed.
double RunStaleLimit(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "summary.json";
  std::ifstream f(path);
  if (!f) return 0.0;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
  if (!j.contains("clock_mode") || j["clock_mode"] == "lockstep") return 0.0;
  const auto& dds = j.value("dds", nlohmann::json::object());
  return dds.value("max_estimate_age_s", 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Score DDS estimates (estimates.csv) against truth.csv by seq"};
  std::string dir, estimates_path, arrivals_path, json_path;
  legwheel::EvaluationOptions opt;
  opt.settle_time_s = 2.0;
  opt.skip_warm_up = false;
  app.add_option("dir", dir, "recording folder (truth.csv, estimates.csv)")->required();
  app.add_option("--estimates", estimates_path, "estimates received (default DIR/estimates.csv)");
  app.add_option("--arrivals", arrivals_path,
                 "arrival record (default DIR/estimate_arrivals.csv if present; without one, "
                 "each estimate counts as received at its own seq, as in lockstep)");
  app.add_option("--settle", opt.settle_time_s, "settling time excluded, s")->capture_default_str();
  app.add_option("--period", opt.cycle_period_s, "gait period: whole cycles only, s");
  double max_age_s = -1.0;
  app.add_option("--max-age", max_age_s,
                 "controller's view: estimates older than this are not used, s (0: no limit; "
                 "default: the run's max_estimate_age_s from DIR/summary.json, none in lockstep)")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--json", json_path, "output (default DIR/dds_metrics.json)");
  CLI11_PARSE(app, argc, argv);
  try {
    namespace fs = std::filesystem;
    if (estimates_path.empty()) estimates_path = (fs::path(dir) / legwheel::kEstimatesCsv).string();
    if (json_path.empty()) json_path = (fs::path(dir) / "dds_metrics.json").string();
    if (arrivals_path.empty() && fs::exists(fs::path(dir) / "estimate_arrivals.csv")) {
      arrivals_path = (fs::path(dir) / "estimate_arrivals.csv").string();
    }
    const auto truth =
        legwheel::ReadCsv<legwheel::GroundTruth>((fs::path(dir) / legwheel::kTruthCsv).string());
    const auto received = legwheel::ReadCsv<legwheel::ContactEstimate>(estimates_path);
    const std::vector<legwheel::EstimateArrival> arrivals =
        arrivals_path.empty() ? std::vector<legwheel::EstimateArrival>{}
                              : legwheel::ReadArrivals(arrivals_path);
    const auto answered = legwheel::AnsweredBySeq(received);
    if (max_age_s < 0.0) max_age_s = RunStaleLimit(dir);
    legwheel::ControllerViewGaps gaps;
    const auto view = legwheel::ControllerView(truth, received, arrivals, max_age_s, &gaps);
    const auto r_view = legwheel::Evaluate(truth, view, opt);
    const auto r_answered = legwheel::Evaluate(truth, answered, opt);
    long stale = 0;
    for (const auto& e : received) stale += (e.status & legwheel::kEstimateStale) != 0;
    // Age on arrival in samples (the sample being published then, minus the one answered).
    std::vector<double> age_samples;
    for (const auto& a : arrivals) {
      age_samples.push_back(static_cast<double>(a.received_at_seq - a.seq));
    }
    const legwheel::Stats age = legwheel::ComputeStats(age_samples);
    std::ofstream js(json_path);
    js << "{\n  \"recording\": \"" << dir << "\",\n  \"samples\": " << truth.size()
       << ",\n  \"estimates_received\": " << received.size()
       << ",\n  \"seqs_answered\": " << answered.size() << ",\n  \"estimates_stale\": " << stale
       << ",\n  \"arrival_record\": " << (arrivals.empty() ? "false" : "true")
       << ",\n  \"controller_max_age_s\": " << max_age_s
       << ",\n  \"controller_stale_skipped\": " << gaps.estimates_stale_skipped
       << ",\n  \"controller_samples_too_old\": " << gaps.samples_too_old
       << ",\n  \"arrival_age_samples\": {\"p50\": " << age.p50 << ", \"p99\": " << age.p99
       << ", \"max\": " << age.max << "}"
       << ",\n  \"answered\": "
       << Way(r_answered, SamplesInSpan(truth, r_answered),
              "answered samples only, each scored with its own estimate")
       << ",\n  \"controller_view\": "
       << Way(r_view, SamplesInSpan(truth, r_view),
              "every sample scored with the newest estimate received before it")
       << "\n}\n";
    std::printf(
        "answered: single-leg %.2f %%, overall %.2f %%, coverage %.2f %%; controller view: "
        "single-leg %.2f %%, overall %.2f %%, coverage %.2f %% (stale limit %.3f s: %llu "
        "samples with only an older estimate); %zu estimates, %ld stale\n",
        100 * r_answered.single_leg_accuracy, 100 * r_answered.overall_accuracy,
        100.0 * r_answered.samples / std::max(1L, SamplesInSpan(truth, r_answered)),
        100 * r_view.single_leg_accuracy, 100 * r_view.overall_accuracy,
        100.0 * r_view.samples / std::max(1L, SamplesInSpan(truth, r_view)), max_age_s,
        static_cast<unsigned long long>(gaps.samples_too_old), received.size(), stale);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "estimate_score: %s\n", e.what());
    return 1;
  }
  return 0;
}
