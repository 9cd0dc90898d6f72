// Contact point localisation: candidate wrenches, exact grid searches, refinement.
#include "legwheel/estimator/localisation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace legwheel {
namespace {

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

}  // namespace

void GridRimPoints(const RimGeometry& geom, const RimGrid& grid, double beta_rad, double step_rad,
                   RimPoint* out) {
  const double cb = std::cos(beta_rad), sb = std::sin(beta_rad);
  const double cs = std::cos(step_rad), ss = std::sin(step_rad);
  double c_psi = 0.0, s_psi = 0.0, prev_alpha = 0.0;
  RimSegment prev_seg = RimSegment::kNone;
  for (int i = 0; i < grid.size; ++i) {
    const RimCandidate& g = grid.c[i];
    const SegmentFrame& f = geom[g.segment];
    if (g.segment == prev_seg && std::abs(g.alpha_rad - prev_alpha - step_rad) < 1e-12) {
      const double c2 = c_psi * cs - s_psi * ss, s2 = s_psi * cs + c_psi * ss;
      c_psi = c2;
      s_psi = s2;
    } else {
      const double psi = g.alpha_rad + f.ref_angle;
      c_psi = std::cos(psi);
      s_psi = std::sin(psi);
    }
    prev_seg = g.segment;
    prev_alpha = g.alpha_rad;
    // Same formulas as EvaluateRimPoint (rim.cpp), with the trigonometry shared.
    const double nx = s_psi, nz = -c_psi;  // DirectionFromDown(psi)
    const double px = f.center.x() + f.radius * nx, pz = f.center.y() + f.radius * nz;
    const double k = f.radius * f.dref_dtheta;
    const double dx = f.dcenter_dtheta.x() + k * c_psi, dz = f.dcenter_dtheta.y() + k * s_psi;
    RimPoint& r = out[i];
    r.p_H = {cb * px - sb * pz, sb * px + cb * pz};
    r.n_H = {cb * nx - sb * nz, sb * nx + cb * nz};
    r.J_eta(0, 0) = cb * dx - sb * dz;
    r.J_eta(1, 0) = sb * dx + cb * dz;
    r.J_eta(0, 1) = -r.p_H.y();
    r.J_eta(1, 1) = r.p_H.x();
    // J_phi = J_eta * d(theta, beta)/d(phi_R, phi_L) = J_eta * [0.5 -0.5; 0.5 0.5].
    r.J_phi(0, 0) = 0.5 * (r.J_eta(0, 0) + r.J_eta(0, 1));
    r.J_phi(1, 0) = 0.5 * (r.J_eta(1, 0) + r.J_eta(1, 1));
    r.J_phi(0, 1) = 0.5 * (r.J_eta(0, 1) - r.J_eta(0, 0));
    r.J_phi(1, 1) = 0.5 * (r.J_eta(1, 1) - r.J_eta(1, 0));
  }
}

double BruteForceSearch(const CandidateSet* const* sets, int n, const Vec4& t,
                        std::array<int, kNumLegs>* best) {
  double best_cost = kInf;
  best->fill(-1);
  const Vec4 zero = Vec4::Zero();
  const CandidateSet& s0 = *sets[0];
  for (int a = 0; a < s0.size; ++a) {
    const Vec4 p1 = zero + s0.w[a];
    const double q1 = 0.0 + s0.penalty[a];
    if (n == 1) {
      const double c = SearchCost(t, p1) + q1;
      if (c < best_cost) {
        best_cost = c;
        *best = {a, -1, -1, -1};
      }
      continue;
    }
    const CandidateSet& s1 = *sets[1];
    for (int b = 0; b < s1.size; ++b) {
      const Vec4 p2 = p1 + s1.w[b];
      const double q2 = q1 + s1.penalty[b];
      if (n == 2) {
        const double c = SearchCost(t, p2) + q2;
        if (c < best_cost) {
          best_cost = c;
          *best = {a, b, -1, -1};
        }
        continue;
      }
      const CandidateSet& s2 = *sets[2];
      for (int c2 = 0; c2 < s2.size; ++c2) {
        const Vec4 p3 = p2 + s2.w[c2];
        const double q3 = q2 + s2.penalty[c2];
        if (n == 3) {
          const double c = SearchCost(t, p3) + q3;
          if (c < best_cost) {
            best_cost = c;
            *best = {a, b, c2, -1};
          }
          continue;
        }
        const CandidateSet& s3 = *sets[3];
        for (int d = 0; d < s3.size; ++d) {
          const Vec4 p4 = p3 + s3.w[d];
          const double c = SearchCost(t, p4) + (q3 + s3.penalty[d]);
          if (c < best_cost) {
            best_cost = c;
            *best = {a, b, c2, d};
          }
        }
      }
    }
  }
  return best_cost;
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

double FastSearch(const CandidateSet* const* sets_in, int n, const Vec4& t, SearchScratch* sc,
                  std::array<int, kNumLegs>* best, const std::array<int, kNumLegs>* incumbent) {
  // The incumbent's cost in the canonical summation order (the same as `consider` and the
  // brute force), so that the incumbent itself is reproduced exactly if it is the optimum.
  double U = kInf;
  if (incumbent != nullptr) {
    Vec4 s = Vec4::Zero();
    double q = 0.0;
    for (int i = 0; i < n; ++i) {
      s = s + sets_in[i]->w[(*incumbent)[i]];
      q = q + sets_in[i]->penalty[(*incumbent)[i]];
    }
    U = SearchCost(t, s) + q;
  }
  auto prune = [&](double lb) { return lb > U * (1.0 + 1e-9) + 1e-12; };
  // Bounds are computed in the rotated frame (filtered sets and t_box); leaf costs in the
  // original rows (sets_in), so both searches sum exactly the same numbers.
  const Vec4 t_box = sc->rotation * t;
  // Pre-pass (only with a finite incumbent): drop candidates that cannot reach U.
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
  if (std::isfinite(U) && n > 1) {
    bool pairs_done = n < 3;
    for (int pass = 0; pass < 6; ++pass) {
      Vec4 lo[kNumLegs], hi[kNumLegs];
      double pmin[kNumLegs];
      for (int i = 0; i < n; ++i) {
        const CandidateSet& f = sc->filtered[i];
        lo[i] = hi[i] = f.w[0];
        pmin[i] = f.penalty[0];
        for (int c = 1; c < f.size; ++c) {
          lo[i] = lo[i].cwiseMin(f.w[c]);
          hi[i] = hi[i].cwiseMax(f.w[c]);
          pmin[i] = std::min(pmin[i], f.penalty[c]);
        }
      }
      bool changed = false;
      for (int i = 0; i < n; ++i) {
        Vec4 olo = Vec4::Zero(), ohi = Vec4::Zero();
        double open = 0.0;
        for (int j = 0; j < n; ++j)
          if (j != i) {
            olo += lo[j];
            ohi += hi[j];
            open += pmin[j];
          }
        CandidateSet& f = sc->filtered[i];
        changed = Compact(&f, &sc->original[i],
                          [&](int c) {
                            return !prune(BoxGap(olo, ohi, t_box - f.w[c]) + f.penalty[c] + open);
                          }) > 0 ||
                  changed;
        if (f.size == 0) {  // nothing reaches U: only possible if U was not feasible
          best->fill(-1);
          return kInf;
        }
      }
      if (!changed && !pairs_done) {
        // Pairwise pass: a candidate c of leg i survives only if some candidate d of one
        // partner leg j (the widest box) gives dist^2(t - W_i(c) - W_j(d), sum of the other
        // boxes) + penalties <= U. Costs N_i N_j, so only run while the product is large.
        double combos = 1.0;
        for (int i = 0; i < n; ++i) combos *= sc->filtered[i].size;
        pairs_done = true;
        if (combos > kPairPassMinCombos) {
          for (int i = 0; i < n; ++i) {
            int j = -1;
            double wj = -1.0;
            for (int k = 0; k < n; ++k) {
              const double wk = (hi[k] - lo[k]).maxCoeff();
              if (k != i && wk > wj) {
                wj = wk;
                j = k;
              }
            }
            Vec4 olo = Vec4::Zero(), ohi = Vec4::Zero();
            double open = 0.0;
            for (int k = 0; k < n; ++k)
              if (k != i && k != j) {
                olo += lo[k];
                ohi += hi[k];
                open += pmin[k];
              }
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
            if (f.size == 0) {
              best->fill(-1);
              return kInf;
            }
          }
        }
      }
      if (!changed) break;
    }
  }
  sc->kept = 0;
  long combos = 1;
  for (int i = 0; i < n; ++i) {
    combos *= sets[i]->size;
    sc->kept += sets[i]->size;
  }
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
    Vec4 s = Vec4::Zero();
    double q = 0.0;
    for (int i = 0; i < n; ++i) {
      const int c = sc->original[i][idx[i]];
      s = s + sets_in[i]->w[c];
      q = q + sets_in[i]->penalty[c];
    }
    const double c = SearchCost(t, s) + q;
    if (c < U || (c == U && (!have_best || TupleLess(idx, best_local, n)))) {
      U = c;
      best_local = idx;
      have_best = true;
    }
  };
  // Scans every combination of the positions [lo, hi) of each leg, leg n-1 fastest.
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

Localiser::Localiser(const RobotDescription& robot, const DynamicsModel& model,
                     const LocalisationConfig& config)
    : linkage_(robot.linkage), model_(model), config_(config) {
  step_rad_ = config.grid_step_rad;
  upper_max_rad_ = config.upper_rim_max_rad;
  sqrt_w_roll_ = std::sqrt(config.roll_torque_weight);
  sqrt_w_pitch_ = std::sqrt(config.pitch_torque_weight);
  const double c = config.min_jacobian_cond;
  cond_ratio_ = c / (1.0 + c * c);
  sqrt_kt_ = std::sqrt(config.tangential_force_weight);
  sqrt_kh_ = std::sqrt(config.height_weight);
  sqrt_kp_ = std::sqrt(config.continuity_weight);
  prev_valid_.fill(false);
  cone_cos_ = config.friction_cone_mu > 0.0
                  ? 1.0 / std::sqrt(1.0 + config.friction_cone_mu * config.friction_cone_mu)
                  : 0.0;
  cone_cos2_ = cone_cos_ * cone_cos_;
  // Box frame of the fast search: a leg's candidates spread mostly along its vertical force,
  // which moves the scaled F_z row (1) and the pitch row (3) together, about (1, -s_p x_hip)
  // (s_p = sqrt(w_pitch)); front and hind legs thus spread along two diagonals of the (1, 3)
  // plane. Rotating that plane so the two directions sit symmetric about 45 deg puts both
  // near the axes, where axis-aligned boxes are tight.
  const double sp = std::sqrt(config.pitch_torque_weight);
  const double a_front = std::atan2(-sp * model_.p_BoH_B[kLF].x(), 1.0);
  const double a_hind = std::atan2(-sp * model_.p_BoH_B[kLH].x(), 1.0);
  const double rot = M_PI / 4.0 - 0.5 * (a_front + a_hind);
  Eigen::Matrix4d R = Eigen::Matrix4d::Identity();
  R(1, 1) = std::cos(rot);
  R(1, 3) = -std::sin(rot);
  R(3, 1) = std::sin(rot);
  R(3, 3) = std::cos(rot);
  scratch_.rotation = R;
}

Vec4 Localiser::LegWrench(int leg, const Eigen::Vector2d& p_H, const Eigen::Vector2d& f_H) const {
  const Eigen::Vector3d& h = model_.p_BoH_B[leg];
  const double x = h.x() + p_H.x(), y = h.y(), z = h.z() + p_H.y();
  const double Fx = f_H.x(), Fz = f_H.y();
  Vec4 w;
  w[0] = cp_ * Fx + sp_ * cr_ * Fz;
  w[1] = -sp_ * Fx + cp_ * cr_ * Fz;
  w[2] = y * Fz;
  w[3] = cr_ * (z * Fx - x * Fz) + sr_ * y * Fx;
  return w;
}

bool Localiser::Candidate(int k, RimSegment seg, double alpha, Vec4* w_scaled, Eigen::Vector2d* f_H,
                          RimPoint* rp, Vec4* prior) const {
  *rp = EvaluateRimPoint(geom_[k], seg, alpha, in_[k].beta_rad);
  return CandidateAt(k, *rp, w_scaled, f_H, prior);
}

double Localiser::HeightW(int k, const Eigen::Vector2d& p_H) const {
  const Eigen::Vector3d& h = model_.p_BoH_B[in_[k].leg];
  const double cx = h.x() + p_H.x(), cy = h.y(), cz = h.z() + p_H.y();
  return -sp_ * cx + cp_ * (sr_ * cy + cr_ * cz);
}

bool Localiser::CandidateAt(int k, const RimPoint& rp, Vec4* w_scaled, Eigen::Vector2d* f_H,
                            Vec4* prior) const {
  const Mat2& J = rp.J_phi;
  const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
  const double fro2 = J.squaredNorm();
  if (!(std::abs(det) > cond_ratio_ * fro2) || det == 0.0) return false;
  // eq. 13: tau_Phi = J_Phi^T tau_eta, J_Phi = d(theta, beta)/d(phi_R, phi_L).
  const double t0 = 0.5 * (in_[k].tau_theta + in_[k].tau_beta);
  const double t1 = 0.5 * (in_[k].tau_beta - in_[k].tau_theta);
  // eq. 14: F = J_p^-T tau_Phi.
  f_H->x() = (J(1, 1) * t0 - J(1, 0) * t1) / det;
  f_H->y() = (-J(0, 1) * t0 + J(0, 0) * t1) / det;
  if (cone_cos_ > 0.0) {
    // The ground pushes: -F . n >= cos(atan mu) |F| (n: outward surface normal).
    const double push = -(f_H->x() * rp.n_H.x() + f_H->y() * rp.n_H.y());
    if (!(push >= 0.0) || push * push < cone_cos2_ * f_H->squaredNorm()) return false;
  }
  // Prior rows (each squared into the cost): tangential force, height above the leg's lowest
  // grid point (world z), and the jump from the previous sample's contact point.
  Vec4 r = Vec4::Zero();
  r[0] = sqrt_kt_ * (f_H->x() * -rp.n_H.y() + f_H->y() * rp.n_H.x());
  if (sqrt_kh_ > 0.0) r[1] = sqrt_kh_ * std::max(0.0, HeightW(k, rp.p_H) - zmin_[k]);
  if (sqrt_kp_ > 0.0 && prev_valid_[in_[k].leg]) {
    // Truncated quadratic: a jump beyond continuity_cap_m costs a fixed kappa_p cap^2, so a
    // clearly better point elsewhere still wins (no lock-in on an early wrong solution).
    double dx = rp.p_H.x() - prev_p_[in_[k].leg].x(), dz = rp.p_H.y() - prev_p_[in_[k].leg].y();
    const double d2 = dx * dx + dz * dz, cap = config_.continuity_cap_m;
    if (d2 > cap * cap) {
      const double scale = cap / std::sqrt(d2);
      dx *= scale;
      dz *= scale;
    }
    r[2] = sqrt_kp_ * dx;
    r[3] = sqrt_kp_ * dz;
  }
  *prior = r;
  Vec4 w = LegWrench(in_[k].leg, rp.p_H, *f_H);
  w[2] *= sqrt_w_roll_;
  w[3] *= sqrt_w_pitch_;
  *w_scaled = w;
  return true;
}

double Localiser::Refine(int n, const Vec4& t, std::array<Vec4, kNumLegs>* w,
                         std::array<Vec4, kNumLegs>* ft, double cost) {
  // Levenberg-Marquardt over the n alphas jointly. Residual (4 + n): the scaled base rows
  // t - sum_k w_k(alpha_k) and the weighted tangential forces -ft_k(alpha_k); derivatives by
  // forward differences; each alpha boxed to [alpha* - step, alpha* + step] within its segment.
  using Vec8 = Eigen::Matrix<double, 4 + 4 * kNumLegs, 1>;
  double lo[kNumLegs], hi[kNumLegs];
  for (int k = 0; k < n; ++k) {
    const SegmentFrame& f = geom_[k][seg_[k]];
    lo[k] = std::max(f.alpha_min, alpha_[k] - step_rad_);
    hi[k] = std::min(f.alpha_max, alpha_[k] + step_rad_);
  }
  auto residual = [&](const std::array<Vec4, kNumLegs>& ww, const std::array<Vec4, kNumLegs>& ff) {
    Vec8 r = Vec8::Zero();
    Vec4 sum = Vec4::Zero();
    for (int k = 0; k < n; ++k) sum += ww[k];
    r.head<4>() = t - sum;
    for (int k = 0; k < n; ++k) r.segment<4>(4 + 4 * k) = -ff[k];
    return r;
  };
  double mu = 1e-3;
  const double h = 1e-6;
  for (int it = 0; it < config_.refine_iterations; ++it) {
    const Vec8 r = residual(*w, *ft);
    Eigen::Matrix<double, 4 + 4 * kNumLegs, kNumLegs> J =
        Eigen::Matrix<double, 4 + 4 * kNumLegs, kNumLegs>::Zero();
    for (int k = 0; k < n; ++k) {
      const double hk = alpha_[k] + h <= hi[k] ? h : -h;
      Vec4 wk, fk;
      Eigen::Vector2d fH;
      RimPoint rp;
      if (!Candidate(k, seg_[k], alpha_[k] + hk, &wk, &fH, &rp, &fk)) return cost;
      J.col(k).head<4>() = (wk - (*w)[k]) / hk;  // = -dr/dalpha_k
      J.col(k).segment<4>(4 + 4 * k) = (fk - (*ft)[k]) / hk;
    }
    // Linearised r(alpha + d) = r - J d; normal equations (J^T J + mu diag) d = J^T r.
    const Eigen::Matrix<double, kNumLegs, kNumLegs> A = J.transpose().lazyProduct(J);
    const Eigen::Matrix<double, kNumLegs, 1> g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 6 && !improved; ++tries) {
      Eigen::Matrix<double, kNumLegs, kNumLegs> Am = A;
      for (int k = 0; k < n; ++k) Am(k, k) += mu * (A(k, k) + 1e-9);
      for (int k = n; k < kNumLegs; ++k) Am(k, k) = 1.0;
      const Eigen::Matrix<double, kNumLegs, 1> d = Am.ldlt().solve(g);
      std::array<double, kNumLegs> a_new = alpha_;
      std::array<Vec4, kNumLegs> w_new = *w;
      std::array<Vec4, kNumLegs> f_new = *ft;
      bool ok = true;
      for (int k = 0; k < n && ok; ++k) {
        a_new[k] = std::min(hi[k], std::max(lo[k], alpha_[k] + d[k]));
        Eigen::Vector2d fH;
        RimPoint rp;
        ok = Candidate(k, seg_[k], a_new[k], &w_new[k], &fH, &rp, &f_new[k]);
      }
      const double c2 = ok ? residual(w_new, f_new).squaredNorm() : kInf;
      if (c2 < cost) {
        double step = 0.0;
        for (int k = 0; k < n; ++k) step = std::max(step, std::abs(a_new[k] - alpha_[k]));
        alpha_ = a_new;
        *w = w_new;
        *ft = f_new;
        mu = std::max(1e-9, mu * 0.1);
        improved = true;
        const bool converged = step < 1e-9 || cost - c2 < 1e-9 * (1.0 + cost);
        cost = c2;
        if (converged) return cost;
      } else {
        mu *= 10.0;
      }
    }
    if (!improved) break;
  }
  return cost;
}

bool Localiser::SeedIncumbent(int num, const Vec4& t, bool warm_ok) {
  // A feasible combination bounds the optimum from above (only speeds the search up): per
  // leg the grid candidate nearest its previous contact point (same segment) if it was in
  // stance at the last Solve, else its lowest candidate (where a touchdown happens).
  Vec4 sum = Vec4::Zero();
  double pen = 0.0;
  bool ok = true;
  for (int k = 0; k < num && ok; ++k) {
    const int leg = in_[k].leg;
    const bool warm = warm_ok && prev_valid_[leg];
    const RimSegment warm_seg = prev_seg_leg_[leg];
    const double warm_alpha = prev_alpha_leg_[leg];
    int pick = -1;
    double best_key = kInf;
    for (int c = 0; c < sets_[k].size; ++c) {
      const int gi = sets_[k].grid_index[c];
      const RimCandidate& g = grids_[k].c[gi];
      double key;
      if (warm) {
        if (g.segment != warm_seg) continue;
        key = std::abs(g.alpha_rad - warm_alpha);
      } else {
        key = HeightW(k, points_[k][gi].p_H);
      }
      if (key < best_key) {
        best_key = key;
        pick = c;
      }
    }
    ok = pick >= 0;
    pick_[k] = pick;
    if (ok) {
      sum += sets_[k].w[pick];
      pen += sets_[k].penalty[pick];
    }
  }
  if (!ok) return false;
  // Coordinate descent from the seed: each leg in turn takes its best candidate given the
  // others, until no leg changes (a few sweeps). A tight incumbent lets the pre-pass drop
  // most candidates, which bounds the tail of the search time on cold starts.
  for (int sweep = 0; sweep < 4; ++sweep) {
    bool changed = false;
    for (int k = 0; k < num; ++k) {
      const Vec4 rest = sum - sets_[k].w[pick_[k]];
      const double rest_pen = pen - sets_[k].penalty[pick_[k]];
      int arg = pick_[k];
      double best_c = SearchCost(t, rest + sets_[k].w[arg]) + sets_[k].penalty[arg];
      for (int c = 0; c < sets_[k].size; ++c) {
        const double v = SearchCost(t, rest + sets_[k].w[c]) + sets_[k].penalty[c];
        if (v < best_c) {
          best_c = v;
          arg = c;
        }
      }
      if (arg != pick_[k]) {
        changed = true;
        pick_[k] = arg;
        sum = rest + sets_[k].w[arg];
        pen = rest_pen + sets_[k].penalty[arg];
      }
    }
    if (!changed) break;
  }
  return true;
}

bool Localiser::Solve(const StanceLegInput* legs, int num, const Vec4& w_body, double roll,
                      double pitch, SearchMode mode, LocalisationResult* result) {
  for (auto& l : result->legs) l.valid = false;
  result->ok = false;
  const int prev_num = prev_num_;
  prev_num_ = 0;  // set again on success
  result->grid_cost = result->cost = 0.0;
  if (num <= 0) {
    prev_valid_.fill(false);
    result->ok = true;
    return true;
  }
  cr_ = std::cos(roll);
  sr_ = std::sin(roll);
  cp_ = std::cos(pitch);
  sp_ = std::sin(pitch);
  Vec4 t = w_body;
  t[2] *= sqrt_w_roll_;
  t[3] *= sqrt_w_pitch_;
  const CandidateSet* sets[kNumLegs];
  for (int k = 0; k < num; ++k) {
    in_[k] = legs[k];
    const double th = std::min(std::max(legs[k].theta_rad, model_.theta_min), model_.theta_max);
    geom_[k] = ComputeRimGeometry(linkage_, th);
    MakeRimGrid(geom_[k], step_rad_, upper_max_rad_, &grids_[k]);
    CandidateSet& s = sets_[k];
    s.size = 0;
    zmin_[k] = kInf;
    GridRimPoints(geom_[k], grids_[k], in_[k].beta_rad, step_rad_, points_[k].data());
    for (int c = 0; c < grids_[k].size; ++c)
      zmin_[k] = std::min(zmin_[k], HeightW(k, points_[k][c].p_H));
    for (int c = 0; c < grids_[k].size; ++c) {
      Eigen::Vector2d fH;
      Vec4 prior;
      if (CandidateAt(k, points_[k][c], &s.w[s.size], &fH, &prior)) {
        s.penalty[s.size] = prior.squaredNorm();
        s.grid_index[s.size++] = static_cast<int16_t>(c);
      }
    }
    if (s.size == 0) return false;
    sets[k] = &s;
  }
  std::array<int, kNumLegs> best;
  const bool have_incumbent = mode == SearchMode::kFast && SeedIncumbent(num, t, prev_num > 0);
  const double grid_cost =
      mode == SearchMode::kBruteForce
          ? BruteForceSearch(sets, num, t, &best)
          : FastSearch(sets, num, t, &scratch_, &best, have_incumbent ? &pick_ : nullptr);
  if (!std::isfinite(grid_cost)) return false;
  std::array<Vec4, kNumLegs> w;
  std::array<Vec4, kNumLegs> ft;
  for (int k = 0; k < num; ++k) {
    const RimCandidate& c = grids_[k].c[sets_[k].grid_index[best[k]]];
    seg_[k] = c.segment;
    alpha_[k] = c.alpha_rad;
    w[k] = sets_[k].w[best[k]];
    Eigen::Vector2d fH;
    RimPoint rp;
    Vec4 wk;
    Candidate(k, seg_[k], alpha_[k], &wk, &fH, &rp, &ft[k]);
  }
  double cost = grid_cost;
  if (config_.refine) {
    cost = Refine(num, t, &w, &ft, cost);
  }
  for (int k = 0; k < num; ++k) {
    LegContactPoint& out = result->legs[legs[k].leg];
    Vec4 ws, prior;
    RimPoint rp;
    Eigen::Vector2d fH;
    Candidate(k, seg_[k], alpha_[k], &ws, &fH, &rp, &prior);
    out.segment = seg_[k];
    out.alpha_rad = alpha_[k];
    out.p_HoC_H = rp.p_H;
    out.p_BoC_B = model_.p_BoH_B[legs[k].leg] + Eigen::Vector3d(rp.p_H.x(), 0.0, rp.p_H.y());
    out.f_contact_H = fH;
    out.valid = true;
  }
  prev_num_ = num;
  prev_valid_.fill(false);
  for (int k = 0; k < num; ++k) {
    prev_valid_[legs[k].leg] = true;
    prev_seg_leg_[legs[k].leg] = seg_[k];
    prev_alpha_leg_[legs[k].leg] = alpha_[k];
    prev_p_[legs[k].leg] = result->legs[legs[k].leg].p_HoC_H;
  }
  result->grid_cost = grid_cost;
  result->cost = cost;
  result->ok = true;
  return true;
}

}  // namespace legwheel
