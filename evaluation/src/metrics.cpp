#include "legwheel/evaluation/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace legwheel {

Stats ComputeStats(std::vector<double> v) {
  Stats s;
  s.count = static_cast<long>(v.size());
  if (v.empty()) return s;
  if (std::any_of(v.begin(), v.end(), [](double x) { return std::isnan(x); })) {
    // NaN has no order (sorting it is undefined): every statistic is NaN, written as null.
    s.mean = s.rms = s.p50 = s.p90 = s.p99 = s.max = std::nan("");
    return s;
  }
  std::sort(v.begin(), v.end());
  double sum = 0.0, sq = 0.0;
  for (double x : v) {
    sum += x;
    sq += x * x;
  }
  auto pct = [&](double p) {
    const size_t i =
        std::min(v.size() - 1, static_cast<size_t>(std::floor(p * (v.size() - 1) + 0.5)));
    return v[i];
  };
  s.mean = sum / v.size();
  s.rms = std::sqrt(sq / v.size());
  s.p50 = pct(0.5);
  s.p90 = pct(0.9);
  s.p99 = pct(0.99);
  s.max = v.back();
  return s;
}

namespace {

struct Pair {
  const GroundTruth* t;
  const ContactEstimate* e;
};

// Edges (index of the first sample of the new state) of a boolean sequence.
void Edges(const std::vector<char>& x, std::vector<long>* rising, std::vector<long>* falling) {
  for (size_t k = 1; k < x.size(); ++k) {
    if (x[k] && !x[k - 1]) rising->push_back(static_cast<long>(k));
    if (!x[k] && x[k - 1]) falling->push_back(static_cast<long>(k));
  }
}

void MatchEvents(const std::vector<long>& truth_edges, const std::vector<long>& est_edges,
                 const std::vector<double>& time, double window, EventDelays* out,
                 std::vector<double>* delays) {
  for (long k : truth_edges) {
    ++out->true_events;
    double best = 1e300;
    for (long j : est_edges) {
      const double d = time[j] - time[k];
      if (std::abs(d) <= window && std::abs(d) < std::abs(best)) best = d;
    }
    if (best < 1e299) {
      ++out->matched;
      delays->push_back(best * 1e3);
    }
  }
}

// JSON numbers: a non-finite value (NaN in the inputs, e.g. a recording with NaN contact
// points) is written as null and its key listed, so the output always parses.
struct JsonNumbers {
  std::vector<std::string> non_finite;  ///< keys (path/name) whose value was not finite

  std::string Put(const std::string& key, double v, const char* fmt) {
    if (!std::isfinite(v)) {
      non_finite.push_back(key);
      return "null";
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
  }
  std::string G(const std::string& key, double v) { return Put(key, v, "%.6g"); }
  std::string F(const std::string& key, double v) { return Put(key, v, "%.6f"); }
};

void StatsJson(std::ostringstream& o, JsonNumbers& num, const std::string& pad,
               const std::string& path, const char* name, const Stats& s, bool last = false) {
  const std::string k = path + name + ".";
  o << pad << "\"" << name << "\": {\"count\": " << s.count
    << ", \"mean\": " << num.G(k + "mean", s.mean) << ", \"rms\": " << num.G(k + "rms", s.rms)
    << ", \"p50\": " << num.G(k + "p50", s.p50) << ", \"p90\": " << num.G(k + "p90", s.p90)
    << ", \"p99\": " << num.G(k + "p99", s.p99) << ", \"max\": " << num.G(k + "max", s.max) << "}"
    << (last ? "" : ",") << "\n";
}

}  // namespace

EvaluationResult Evaluate(const std::vector<GroundTruth>& truth,
                          const std::vector<ContactEstimate>& estimates,
                          const EvaluationOptions& opt) {
  std::unordered_map<uint64_t, const GroundTruth*> by_seq;
  by_seq.reserve(truth.size());
  for (const auto& t : truth) by_seq[t.seq] = &t;
  std::vector<Pair> pairs;
  for (const auto& e : estimates) {
    auto it = by_seq.find(e.seq);
    if (it == by_seq.end()) continue;
    if (it->second->stamp_s < opt.settle_time_s) continue;
    if (opt.skip_warm_up && (e.status & kEstimateWarmUp)) continue;
    pairs.push_back({it->second, &e});
  }
  if (pairs.empty()) throw std::invalid_argument("Evaluate: no samples after the settling time");
  if (opt.cycle_period_s > 0.0) {
    const double t0 = pairs.front().t->stamp_s;
    const double span = pairs.back().t->stamp_s - t0;
    const double whole = std::floor(span / opt.cycle_period_s) * opt.cycle_period_s;
    if (whole > 0.0) {
      while (!pairs.empty() && pairs.back().t->stamp_s > t0 + whole + 1e-9) pairs.pop_back();
    }
  }
  EvaluationResult r;
  const long n = static_cast<long>(pairs.size());
  r.samples = n;
  r.t_begin_s = pairs.front().t->stamp_s;
  r.t_end_s = pairs.back().t->stamp_s;
  std::vector<double> time(n);
  for (long k = 0; k < n; ++k) time[k] = pairs[k].t->stamp_s;
  long all_right = 0, tp = 0, fp = 0, fn = 0, true_stance = 0, same_segment = 0;
  std::array<long, kNumLegs> right{};
  std::vector<double> err, err_ok, err_bad, ct;
  std::array<std::vector<double>, kNumLegs> err_leg;
  std::array<std::vector<char>, kNumLegs> ts, es;
  for (int l = 0; l < kNumLegs; ++l) {
    ts[l].resize(n);
    es[l].resize(n);
  }
  for (long k = 0; k < n; ++k) {
    const GroundTruth& t = *pairs[k].t;
    const ContactEstimate& e = *pairs[k].e;
    ct.push_back(e.compute_time_us);
    bool all = true;
    std::array<bool, kNumLegs> ok{};
    for (int l = 0; l < kNumLegs; ++l) {
      const bool tr = t.legs[l].contact;
      const bool es_l = e.legs[l].state == ContactState::kStance;
      ts[l][k] = tr;
      es[l][k] = es_l;
      ok[l] = tr == es_l;
      right[l] += ok[l];
      all = all && ok[l];
      tp += tr && es_l;
      fp += !tr && es_l;
      fn += tr && !es_l;
      true_stance += tr;
    }
    all_right += all;
    for (int l = 0; l < kNumLegs; ++l) {
      if (!(ts[l][k] && es[l][k])) continue;
      const double dx = e.legs[l].p_contact_H[0] - t.legs[l].p_contact_H[0];
      const double dz = e.legs[l].p_contact_H[1] - t.legs[l].p_contact_H[1];
      const double d = std::sqrt(dx * dx + dz * dz);
      err.push_back(d);
      err_leg[l].push_back(d);
      same_segment += e.legs[l].segment == t.legs[l].segment;
      bool others_ok = true;
      for (int j = 0; j < kNumLegs; ++j)
        if (j != l) others_ok = others_ok && ok[j];
      (others_ok ? err_ok : err_bad).push_back(d);
    }
  }
  double acc_sum = 0.0;
  for (int l = 0; l < kNumLegs; ++l) {
    r.leg_accuracy[l] = double(right[l]) / n;
    acc_sum += r.leg_accuracy[l];
  }
  r.single_leg_accuracy = acc_sum / kNumLegs;
  r.overall_accuracy = double(all_right) / n;
  r.precision = tp + fp > 0 ? double(tp) / (tp + fp) : 0.0;
  r.recall = tp + fn > 0 ? double(tp) / (tp + fn) : 0.0;
  std::vector<double> td, lo;
  for (int l = 0; l < kNumLegs; ++l) {
    std::vector<long> tr, tf, er, ef;
    Edges(ts[l], &tr, &tf);
    Edges(es[l], &er, &ef);
    MatchEvents(tr, er, time, opt.event_window_s, &r.touchdown, &td);
    MatchEvents(tf, ef, time, opt.event_window_s, &r.liftoff, &lo);
  }
  r.touchdown.delay_ms = ComputeStats(td);
  r.liftoff.delay_ms = ComputeStats(lo);
  r.point_coverage = true_stance > 0 ? double(err.size()) / true_stance : 0.0;
  r.segment_agreement = err.empty() ? 0.0 : double(same_segment) / err.size();
  r.point_error_m = ComputeStats(err);
  r.point_error_all_correct_m = ComputeStats(err_ok);
  r.point_error_misdetected_m = ComputeStats(err_bad);
  for (int l = 0; l < kNumLegs; ++l) r.point_error_leg_m[l] = ComputeStats(err_leg[l]);
  r.compute_time_us = ComputeStats(ct);
  return r;
}

std::string ToJson(const EvaluationResult& r, int indent) {
  const std::string p1(indent, ' ');
  JsonNumbers num;
  std::ostringstream o;
  o << "{\n";
  o << p1 << "\"samples\": " << r.samples << ",\n";
  o << p1 << "\"t_begin_s\": " << num.F("t_begin_s", r.t_begin_s) << ",\n";
  o << p1 << "\"t_end_s\": " << num.F("t_end_s", r.t_end_s) << ",\n";
  o << p1 << "\"leg_accuracy\": {";
  for (int l = 0; l < kNumLegs; ++l) {
    o << "\"" << kLegNames[l]
      << "\": " << num.F(std::string("leg_accuracy.") + kLegNames[l], r.leg_accuracy[l])
      << (l + 1 < kNumLegs ? ", " : "");
  }
  o << "},\n";
  o << p1 << "\"single_leg_accuracy\": " << num.F("single_leg_accuracy", r.single_leg_accuracy)
    << ",\n";
  o << p1 << "\"overall_accuracy\": " << num.F("overall_accuracy", r.overall_accuracy) << ",\n";
  o << p1 << "\"precision\": " << num.F("precision", r.precision) << ",\n";
  o << p1 << "\"recall\": " << num.F("recall", r.recall) << ",\n";
  for (int which = 0; which < 2; ++which) {
    const EventDelays& ev = which == 0 ? r.touchdown : r.liftoff;
    const std::string name = which == 0 ? "touchdown" : "liftoff";
    o << p1 << "\"" << name << "\": {\n";
    o << p1 << p1 << "\"true_events\": " << ev.true_events << ",\n";
    o << p1 << p1 << "\"matched\": " << ev.matched << ",\n";
    StatsJson(o, num, p1 + p1, name + ".", "delay_ms", ev.delay_ms, true);
    o << p1 << "},\n";
  }
  StatsJson(o, num, p1, "", "point_error_m", r.point_error_m);
  o << p1 << "\"point_rms_m\": " << num.G("point_rms_m", r.point_error_m.rms) << ",\n";
  o << p1 << "\"point_coverage\": " << num.F("point_coverage", r.point_coverage) << ",\n";
  o << p1 << "\"segment_agreement\": " << num.F("segment_agreement", r.segment_agreement) << ",\n";
  StatsJson(o, num, p1, "", "point_error_all_correct_m", r.point_error_all_correct_m);
  StatsJson(o, num, p1, "", "point_error_misdetected_m", r.point_error_misdetected_m);
  o << p1 << "\"point_error_leg_m\": {\n";
  for (int l = 0; l < kNumLegs; ++l) {
    StatsJson(o, num, p1 + p1, "point_error_leg_m.", kLegNames[l], r.point_error_leg_m[l],
              l + 1 == kNumLegs);
  }
  o << p1 << "},\n";
  StatsJson(o, num, p1, "", "compute_time_us", r.compute_time_us);
  // Always present: the keys written as null because their value was not finite, and why.
  o << p1 << "\"non_finite\": [";
  for (size_t i = 0; i < num.non_finite.size(); ++i) {
    o << (i ? ", " : "") << "\"" << num.non_finite[i] << "\"";
  }
  o << "],\n";
  o << p1 << "\"non_finite_reason\": "
    << (num.non_finite.empty()
            ? std::string("null")
            : std::string("\"NaN or infinite values in the inputs (estimates or truth); these "
                          "keys are null\""))
    << "\n";
  o << "}";
  return o.str();
}

}  // namespace legwheel
