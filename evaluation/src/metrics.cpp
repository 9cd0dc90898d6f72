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

void StatsJson(std::ostringstream& o, const std::string& pad, const char* name, const Stats& s,
               bool last = false) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s\"%s\": {\"count\": %ld, \"mean\": %.6g, \"rms\": %.6g, \"p50\": %.6g, "
                "\"p90\": %.6g, \"p99\": %.6g, \"max\": %.6g}%s\n",
                pad.c_str(), name, s.count, s.mean, s.rms, s.p50, s.p90, s.p99, s.max,
                last ? "" : ",");
  o << buf;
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
  std::ostringstream o;
  char buf[256];
  o << "{\n";
  std::snprintf(buf, sizeof buf,
                "%s\"samples\": %ld,\n%s\"t_begin_s\": %.6f,\n%s\"t_end_s\": %.6f,\n", p1.c_str(),
                r.samples, p1.c_str(), r.t_begin_s, p1.c_str(), r.t_end_s);
  o << buf;
  o << p1 << "\"leg_accuracy\": {";
  for (int l = 0; l < kNumLegs; ++l) {
    std::snprintf(buf, sizeof buf, "\"%s\": %.6f%s", kLegNames[l], r.leg_accuracy[l],
                  l + 1 < kNumLegs ? ", " : "");
    o << buf;
  }
  o << "},\n";
  std::snprintf(buf, sizeof buf,
                "%s\"single_leg_accuracy\": %.6f,\n%s\"overall_accuracy\": %.6f,\n%s\"precision\": "
                "%.6f,\n%s\"recall\": %.6f,\n",
                p1.c_str(), r.single_leg_accuracy, p1.c_str(), r.overall_accuracy, p1.c_str(),
                r.precision, p1.c_str(), r.recall);
  o << buf;
  for (int which = 0; which < 2; ++which) {
    const EventDelays& ev = which == 0 ? r.touchdown : r.liftoff;
    o << p1 << "\"" << (which == 0 ? "touchdown" : "liftoff") << "\": {\n";
    std::snprintf(buf, sizeof buf, "%s%s\"true_events\": %ld,\n%s%s\"matched\": %ld,\n", p1.c_str(),
                  p1.c_str(), ev.true_events, p1.c_str(), p1.c_str(), ev.matched);
    o << buf;
    StatsJson(o, p1 + p1, "delay_ms", ev.delay_ms, true);
    o << p1 << "},\n";
  }
  StatsJson(o, p1, "point_error_m", r.point_error_m);
  std::snprintf(
      buf, sizeof buf,
      "%s\"point_rms_m\": %.6g,\n%s\"point_coverage\": %.6f,\n%s\"segment_agreement\": %.6f,\n",
      p1.c_str(), r.point_error_m.rms, p1.c_str(), r.point_coverage, p1.c_str(),
      r.segment_agreement);
  o << buf;
  StatsJson(o, p1, "point_error_all_correct_m", r.point_error_all_correct_m);
  StatsJson(o, p1, "point_error_misdetected_m", r.point_error_misdetected_m);
  o << p1 << "\"point_error_leg_m\": {\n";
  for (int l = 0; l < kNumLegs; ++l)
    StatsJson(o, p1 + p1, kLegNames[l], r.point_error_leg_m[l], l + 1 == kNumLegs);
  o << p1 << "},\n";
  StatsJson(o, p1, "compute_time_us", r.compute_time_us, true);
  o << "}";
  return o.str();
}

}  // namespace legwheel
