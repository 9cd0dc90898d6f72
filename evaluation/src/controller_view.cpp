#include "legwheel/evaluation/controller_view.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

namespace legwheel {

std::vector<EstimateArrival> ReadArrivals(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  std::string line;
  std::getline(f, line);
  if (line.rfind("seq,received_at_seq", 0) != 0) {
    throw std::runtime_error(path + ": header must be seq,received_at_seq, got '" + line + "'");
  }
  std::vector<EstimateArrival> out;
  long row = 1;
  while (std::getline(f, line)) {
    ++row;
    if (line.empty()) continue;
    std::istringstream ss(line);
    EstimateArrival a;
    char c1 = 0;
    if (!(ss >> a.seq >> c1 >> a.received_at_seq) || c1 != ',' || a.received_at_seq < a.seq) {
      throw std::runtime_error(path + ":" + std::to_string(row) + ": malformed row '" + line + "'");
    }
    out.push_back(a);
  }
  return out;
}

std::vector<ContactEstimate> AnsweredBySeq(const std::vector<ContactEstimate>& received) {
  std::vector<ContactEstimate> out;
  std::unordered_set<uint64_t> seen;
  for (const ContactEstimate& e : received) {
    if (seen.insert(e.seq).second) out.push_back(e);
  }
  std::sort(out.begin(), out.end(),
            [](const ContactEstimate& a, const ContactEstimate& b) { return a.seq < b.seq; });
  return out;
}

std::vector<ContactEstimate> ControllerView(const std::vector<GroundTruth>& truth,
                                            const std::vector<ContactEstimate>& received,
                                            const std::vector<EstimateArrival>& arrivals,
                                            double max_age_s, ControllerViewGaps* gaps) {
  if (!arrivals.empty() && arrivals.size() != received.size()) {
    throw std::invalid_argument("ControllerView: " + std::to_string(arrivals.size()) +
                                " arrivals for " + std::to_string(received.size()) +
                                " estimates (estimate_arrivals.csv and estimates.csv differ)");
  }
  if (!(max_age_s >= 0.0)) {
    throw std::invalid_argument("ControllerView: max_age_s must be >= 0 (0: no limit)");
  }
  ControllerViewGaps counted;
  // Estimates in the order they became available to the controller.
  std::vector<size_t> order(received.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto at = [&](size_t i) {
    return arrivals.empty() ? received[i].seq : arrivals[i].received_at_seq;
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return at(a) < at(b); });
  std::vector<ContactEstimate> view;
  view.reserve(truth.size());
  const ContactEstimate* newest = nullptr;
  size_t next = 0;
  for (const GroundTruth& t : truth) {
    for (; next < order.size() && at(order[next]) <= t.seq; ++next) {
      const ContactEstimate& e = received[order[next]];
      if ((e.status & kEstimateStale) != 0) {
        ++counted.estimates_stale_skipped;
      } else if (newest == nullptr || e.seq > newest->seq) {
        newest = &e;
      }
    }
    if (newest == nullptr) continue;
    if (max_age_s > 0.0 && t.stamp_s - newest->stamp_s > max_age_s + 1e-9) {  // stamps round
      ++counted.samples_too_old;
      continue;
    }
    ContactEstimate e = *newest;
    e.seq = t.seq;
    e.stamp_s = t.stamp_s;
    view.push_back(e);
  }
  if (gaps != nullptr) *gaps = counted;
  return view;
}

}  // namespace legwheel
