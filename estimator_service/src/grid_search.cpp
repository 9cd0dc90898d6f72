// Exact grid searches (grid_search.hpp): brute force and branch and bound over box trees.
#include "grid_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace legwheel {
namespace {

using Vec4 = Eigen::Vector4d;

constexpr double kInf = std::numeric_limits<double>::infinity();
// After the pre-pass, at most this many combinations are scanned directly (no trees).
constexpr long kDirectScanCombos = 64;
// The pre-pass's pairwise filter runs while the product of the candidate counts exceeds this.
constexpr double kPairPassMinCombos = 1000.0;

bool TupleLess(const std::array<int, kNumLegs>& a, const std::array<int, kNumLegs>& b, int n) {
  for (int i = 0; i < n; ++i) {
    if (a[i] != b[i]) return a[i] < b[i];
  }
  return false;
}

int BuildTree(const CandidateSet& set, int lo, int hi, SearchScratch::Node* nodes, int* count) {
  const int id = (*count)++;
  nodes[id].lo = lo;
  nodes[id].hi = hi;
  if (hi - lo == 1) {
    nodes[id].left = nodes[id].right = -1;
    nodes[id].bmin = nodes[id].bmax = set.w[lo];
    nodes[id].pmin = set.penalty[lo];
    nodes[id].width = 0.0;
    return id;
  }
  const int mid = lo + (hi - lo) / 2;
  const int l = BuildTree(set, lo, mid, nodes, count);
  const int r = BuildTree(set, mid, hi, nodes, count);
  SearchScratch::Node& nd = nodes[id];
  nd.left = l;
  nd.right = r;
  nd.bmin = nodes[l].bmin.cwiseMin(nodes[r].bmin);
  nd.bmax = nodes[l].bmax.cwiseMax(nodes[r].bmax);
  nd.pmin = std::min(nodes[l].pmin, nodes[r].pmin);
  nd.width = (nd.bmax - nd.bmin).maxCoeff();
  return id;
}

inline double BoxGap(const Vec4& lo, const Vec4& hi, const Vec4& t) {
  double lb = 0.0;
  for (int d = 0; d < 4; ++d) {
    const double g = std::max(0.0, std::max(lo[d] - t[d], t[d] - hi[d]));
    lb += g * g;
  }
  return lb;
}

// Keeps, in order, the candidates c of *f (and their original indices) for which keep(c)
// holds; keep may read f at c (entries below c are already compacted). Returns how many
// were dropped.
template <class Keep>
int Compact(CandidateSet* f, std::array<int16_t, kMaxRimCandidates>* original, Keep&& keep) {
  int m = 0;
  for (int c = 0; c < f->size; ++c) {
    if (!keep(c)) continue;
    f->w[m] = f->w[c];
    f->penalty[m] = f->penalty[c];
    (*original)[m] = (*original)[c];
    ++m;
  }
  const int dropped = f->size - m;
  f->size = m;
  return dropped;
}

// Brute force over sets[kLevel..n-1] in lexicographic order (set n-1 fastest); p, q: the sums
// of the candidates chosen in sets[0..kLevel-1], in set order (the canonical order of every
// cost here). A strictly lower cost replaces *best, so ties keep the first tuple.
template <int kLevel>
void BruteForceLevel(const CandidateSet* const* sets, int n, const Vec4& t, const Vec4& p, double q,
                     std::array<int, kNumLegs>* idx, double* best_cost,
                     std::array<int, kNumLegs>* best) {
  const CandidateSet& s = *sets[kLevel];
  for (int c = 0; c < s.size; ++c) {
    (*idx)[kLevel] = c;
    const Vec4 p_next = p + s.w[c];
    const double q_next = q + s.penalty[c];
    if constexpr (kLevel + 1 < kNumLegs) {
      if (kLevel + 1 < n) {
        BruteForceLevel<kLevel + 1>(sets, n, t, p_next, q_next, idx, best_cost, best);
        continue;
      }
    }
    const double cost = SearchCost(t, p_next) + q_next;
    if (cost < *best_cost) {
      *best_cost = cost;
      *best = *idx;
    }
  }
}

// Depth-first branch and bound over the product of the legs' box trees (built on the
// filtered sets in sc); t: the target in the frame of the boxes. consider(idx) evaluates a
// leaf combination (positions in the filtered sets) and lowers the incumbent; prune(lb) says
// whether a lower bound cannot beat it.
template <class Prune, class Consider>
void TreeSearch(int n, const Vec4& t, SearchScratch* sc, const Prune& prune, Consider&& consider) {
  int top = 0;
  SearchScratch::Entry& root = sc->stack[top++];
  root.node.fill(0);
  root.sum_lo.setZero();
  root.sum_hi.setZero();
  root.pen = 0.0;
  for (int i = 0; i < n; ++i) {
    root.sum_lo += sc->tree[i][0].bmin;
    root.sum_hi += sc->tree[i][0].bmax;
    root.pen += sc->tree[i][0].pmin;
  }
  root.lb = BoxGap(root.sum_lo, root.sum_hi, t) + root.pen;
  while (top > 0) {
    const SearchScratch::Entry e = sc->stack[--top];
    ++sc->visits;
    if (prune(e.lb)) continue;
    int split = -1, open = 0;
    double widest = -1.0;
    for (int i = 0; i < n; ++i) {
      const SearchScratch::Node& nd = sc->tree[i][e.node[i]];
      if (nd.left < 0) continue;
      ++open;
      if (nd.width > widest) {
        widest = nd.width;
        split = i;
      }
    }
    std::array<int, kNumLegs> idx{-1, -1, -1, -1};
    for (int i = 0; i < n; ++i) idx[i] = sc->tree[i][e.node[i]].lo;
    if (split < 0) {
      consider(idx);
      continue;
    }
    const SearchScratch::Node& nd = sc->tree[split][e.node[split]];
    if (open == 1 && nd.hi - nd.lo <= 16) {
      for (int c = nd.lo; c < nd.hi; ++c) {
        idx[split] = c;
        consider(idx);
      }
      continue;
    }
    const SearchScratch::Node& L = sc->tree[split][nd.left];
    const SearchScratch::Node& R = sc->tree[split][nd.right];
    const Vec4 base_lo = e.sum_lo - nd.bmin, base_hi = e.sum_hi - nd.bmax;
    const Vec4 l_lo = base_lo + L.bmin, l_hi = base_hi + L.bmax;
    const Vec4 r_lo = base_lo + R.bmin, r_hi = base_hi + R.bmax;
    const double pen_base = e.pen - nd.pmin;
    const double pen_l = pen_base + L.pmin, pen_r = pen_base + R.pmin;
    const double lb_l = BoxGap(l_lo, l_hi, t) + pen_l, lb_r = BoxGap(r_lo, r_hi, t) + pen_r;
    // Push the worse child first; on equal bounds the left (lower indices) is visited first.
    const bool left_first = lb_l <= lb_r;
    for (int pass = 0; pass < 2; ++pass) {
      const bool push_left = (pass == 0) ? !left_first : left_first;
      const double lb = push_left ? lb_l : lb_r;
      if (prune(lb) || top >= SearchScratch::kMaxStack) continue;
      SearchScratch::Entry& c = sc->stack[top++];
      c.node = e.node;
      c.node[split] = static_cast<int16_t>(push_left ? nd.left : nd.right);
      c.sum_lo = push_left ? l_lo : r_lo;
      c.sum_hi = push_left ? l_hi : r_hi;
      c.pen = push_left ? pen_l : pen_r;
      c.lb = lb;
    }
  }
}

// True when a lower bound lb cannot beat the incumbent cost U (with slack, so that a leaf
// whose cost equals U is not pruned by its own rounded bound).
inline bool CannotBeat(double lb, double U) { return lb > U * (1.0 + 1e-9) + 1e-12; }

// Cost of the combination idx (original candidate indices) in the canonical summation order,
// the brute force's: equal combinations give equal costs, bit for bit.
double ComboCost(const CandidateSet* const* sets, int n, const Vec4& t,
                 const std::array<int, kNumLegs>& idx) {
  Vec4 s = Vec4::Zero();
  double q = 0.0;
  for (int i = 0; i < n; ++i) {
    s = s + sets[i]->w[idx[i]];
    q = q + sets[i]->penalty[idx[i]];
  }
  return SearchCost(t, s) + q;
}

// Bounding box and smallest penalty of each filtered set.
struct SetBounds {
  Vec4 lo[kNumLegs], hi[kNumLegs];
  double pmin[kNumLegs];
};

void ComputeBounds(const SearchScratch& sc, int n, SetBounds* b) {
  for (int i = 0; i < n; ++i) {
    const CandidateSet& f = sc.filtered[i];
    b->lo[i] = b->hi[i] = f.w[0];
    b->pmin[i] = f.penalty[0];
    for (int c = 1; c < f.size; ++c) {
      b->lo[i] = b->lo[i].cwiseMin(f.w[c]);
      b->hi[i] = b->hi[i].cwiseMax(f.w[c]);
      b->pmin[i] = std::min(b->pmin[i], f.penalty[c]);
    }
  }
}

// Minkowski sum of the boxes, and sum of the smallest penalties, of every set except skip_a
// and skip_b (-1: none): what a candidate's partners can contribute at best. Set order.
void PartnerSum(const SetBounds& b, int n, int skip_a, int skip_b, Vec4* lo, Vec4* hi,
                double* pen) {
  *lo = Vec4::Zero();
  *hi = Vec4::Zero();
  *pen = 0.0;
  for (int k = 0; k < n; ++k)
    if (k != skip_a && k != skip_b) {
      *lo += b.lo[k];
      *hi += b.hi[k];
      *pen += b.pmin[k];
    }
}

// Pre-pass of FastSearch on sc->filtered (t_box: target in the box frame, U: finite incumbent
// cost, n > 1): drops the candidates that cannot reach U, by boxes alone, then pairwise
// against the widest partner set while the product of the set sizes is large. Returns false
// if a set lost every candidate (only possible if U was not feasible).
bool PrePass(int n, const Vec4& t_box, double U, SearchScratch* sc) {
  auto prune = [U](double lb) { return CannotBeat(lb, U); };
  bool pairs_done = n < 3;
  for (int pass = 0; pass < 6; ++pass) {
    SetBounds b;
    ComputeBounds(*sc, n, &b);
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      Vec4 olo, ohi;
      double open;
      PartnerSum(b, n, i, -1, &olo, &ohi, &open);
      CandidateSet& f = sc->filtered[i];
      changed = Compact(&f, &sc->original[i],
                        [&](int c) {
                          return !prune(BoxGap(olo, ohi, t_box - f.w[c]) + f.penalty[c] + open);
                        }) > 0 ||
                changed;
      if (f.size == 0) return false;
    }
    if (!changed && !pairs_done) {
      // Pairwise pass: a candidate c of set i survives only if some candidate d of one
      // partner set j (the widest box) gives dist^2(t - W_i(c) - W_j(d), sum of the other
      // boxes) + penalties <= U. Costs N_i N_j, so only run while the product is large.
      double combos = 1.0;
      for (int i = 0; i < n; ++i) combos *= sc->filtered[i].size;
      pairs_done = true;
      if (combos > kPairPassMinCombos) {
        for (int i = 0; i < n; ++i) {
          int j = -1;
          double wj = -1.0;
          for (int k = 0; k < n; ++k) {
            const double wk = (b.hi[k] - b.lo[k]).maxCoeff();
            if (k != i && wk > wj) {
              wj = wk;
              j = k;
            }
          }
          Vec4 olo, ohi;
          double open;
          PartnerSum(b, n, i, j, &olo, &ohi, &open);
          CandidateSet& f = sc->filtered[i];
          const CandidateSet& g = sc->filtered[j];
          changed = Compact(&f, &sc->original[i],
                            [&](int c) {
                              const Vec4 r = t_box - f.w[c];
                              const double base = f.penalty[c] + open;
                              for (int d = 0; d < g.size; ++d)
                                if (!prune(BoxGap(olo, ohi, r - g.w[d]) + g.penalty[d] + base))
                                  return true;
                              return false;
                            }) > 0 ||
                    changed;
          if (f.size == 0) return false;
        }
      }
    }
    if (!changed) break;
  }
  return true;
}

}  // namespace

double BruteForceSearch(const CandidateSet* const* sets, int n, const Vec4& t,
                        std::array<int, kNumLegs>* best) {
  double best_cost = kInf;
  best->fill(-1);
  std::array<int, kNumLegs> idx{-1, -1, -1, -1};
  BruteForceLevel<0>(sets, n, t, Vec4::Zero(), 0.0, &idx, &best_cost, best);
  return best_cost;
}

double FastSearch(const CandidateSet* const* sets_in, int n, const Vec4& t, SearchScratch* sc,
                  std::array<int, kNumLegs>* best, const std::array<int, kNumLegs>* incumbent) {
  // The incumbent's cost in the canonical summation order (the same as `consider` and the
  // brute force), so that the incumbent itself is reproduced exactly if it is the optimum.
  double U = incumbent != nullptr ? ComboCost(sets_in, n, t, *incumbent) : kInf;
  auto prune = [&](double lb) { return CannotBeat(lb, U); };
  // Bounds are computed in the rotated frame (filtered sets and t_box); leaf costs in the
  // original rows (sets_in), so both searches sum exactly the same numbers.
  const Vec4 t_box = sc->rotation * t;
  const CandidateSet* sets[kNumLegs] = {};
  for (int i = 0; i < n; ++i) {
    CandidateSet& f = sc->filtered[i];
    f.size = sets_in[i]->size;
    for (int c = 0; c < f.size; ++c) {
      f.w[c].noalias() = sc->rotation * sets_in[i]->w[c];
      f.penalty[c] = sets_in[i]->penalty[c];
      sc->original[i][c] = static_cast<int16_t>(c);
    }
    sets[i] = &f;
  }
  // Pre-pass (only with a finite incumbent): drop candidates that cannot reach U.
  if (std::isfinite(U) && n > 1 && !PrePass(n, t_box, U, sc)) {
    best->fill(-1);
    return kInf;
  }
  long combos = 1;
  for (int i = 0; i < n; ++i) combos *= sets[i]->size;
  bool have_best = false;
  std::array<int, kNumLegs> best_local{-1, -1, -1, -1};
  best->fill(-1);
  if (incumbent != nullptr && std::isfinite(U)) {
    // The incumbent survives the pre-pass (its own bound is its cost); find its positions.
    have_best = true;
    for (int i = 0; i < n && have_best; ++i) {
      const auto& orig = sc->original[i];
      const auto* end = orig.data() + sets[i]->size;
      const auto* it = std::lower_bound(orig.data(), end, static_cast<int16_t>((*incumbent)[i]));
      have_best = it != end && *it == (*incumbent)[i];
      best_local[i] = static_cast<int>(it - orig.data());
    }
    if (!have_best) U = kInf;  // not expected; the survivors still hold the optimum
  }
  auto consider = [&](const std::array<int, kNumLegs>& idx) {
    std::array<int, kNumLegs> c{-1, -1, -1, -1};
    for (int i = 0; i < n; ++i) c[i] = sc->original[i][idx[i]];
    const double cost = ComboCost(sets_in, n, t, c);
    if (cost < U || (cost == U && (!have_best || TupleLess(idx, best_local, n)))) {
      U = cost;
      best_local = idx;
      have_best = true;
    }
  };
  // Scans every combination of the positions [lo, hi) of each set, set n-1 fastest.
  auto scan = [&](const std::array<int, kNumLegs>& lo, const std::array<int, kNumLegs>& hi) {
    std::array<int, kNumLegs> idx = lo;
    for (;;) {
      consider(idx);
      int i = n - 1;
      while (i >= 0 && ++idx[i] == hi[i]) {
        idx[i] = lo[i];
        --i;
      }
      if (i < 0) return;
    }
  };
  sc->visits = 0;
  if (combos <= kDirectScanCombos) {  // few combinations left: no trees
    std::array<int, kNumLegs> lo{}, hi{};
    for (int i = 0; i < n; ++i) hi[i] = sets[i]->size;
    scan(lo, hi);
  } else {
    for (int i = 0; i < n; ++i) {
      sc->num_nodes[i] = 0;
      BuildTree(*sets[i], 0, sets[i]->size, sc->tree[i].data(), &sc->num_nodes[i]);
    }
    TreeSearch(n, t_box, sc, prune, consider);
  }
  if (!have_best) return kInf;
  for (int i = 0; i < n; ++i) (*best)[i] = sc->original[i][best_local[i]];
  return U;
}

}  // namespace legwheel
