// Contact point localisation (localisation.hpp): candidate wrenches of each stance leg, the
// incumbent of the fast search, refinement. The search itself: grid_search.hpp.
#include "legwheel/estimator/localisation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "grid_search.hpp"
#include "legwheel/rim.hpp"
#include "rim_grid_points.hpp"

namespace legwheel {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kPriorRows = 6;  // tangential, height, continuity (2), stillness (2)
using PriorVec = Eigen::Matrix<double, kPriorRows, 1>;

}  // namespace

struct Localiser::Impl {
  Impl(const RobotDescription& robot, const DynamicsModel& model, const LocalisationConfig& config);
  bool Solve(const StanceLegInput* legs, int num, const Vec4& w_body, double roll_rad,
             double pitch_rad, SearchMode mode, LocalisationResult* result);
  /// Unscaled W_i of a force f_H at hip-frame point p_H of `leg` (eq. 17 with attitude).
  Vec4 LegWrench(int leg, const Eigen::Vector2d& p_H, const Eigen::Vector2d& f_H) const;
  /// Force and scaled wrench of one candidate; false if J_p is near singular.
  bool Candidate(int k, RimSegment seg, double alpha, Vec4* w_scaled, Eigen::Vector2d* f_H,
                 RimPoint* rp, PriorVec* prior) const;
  bool CandidateAt(int k, RimSegment seg, const RimPoint& rp, Vec4* w_scaled, Eigen::Vector2d* f_H,
                   PriorVec* prior) const;
  /// Height of a candidate above the body COM along the ground normal (n_B_), m.
  double HeightW(int k, const Eigen::Vector2d& p_H) const;
  /// Incumbent of the fast search in pick_ (candidate per stance slot): a seed per leg (the
  /// candidate nearest the previous contact point when warm_ok and the leg was in stance,
  /// else the lowest), improved by coordinate descent. False if a leg has no seed.
  bool SeedIncumbent(int num, const Vec4& t, bool warm_ok);
  double Refine(int n, const Vec4& t, std::array<Vec4, kNumLegs>* w,
                std::array<PriorVec, kNumLegs>* prior, double cost);

  LinkageGeometry linkage_;
  DynamicsModel model_;
  LocalisationConfig config_;
  double step_rad_ = 0.0, upper_max_rad_ = 0.0;
  double sqrt_w_roll_ = 1.0, sqrt_w_pitch_ = 1.0;  // sqrt of W's torque entries
  double cond_ratio_ = 0.0;                        // threshold on |det J| / |J|_F^2
  double cone_cos_ = 0.0;                   // cos of the friction cone half-angle (0: no cone test)
  double cone_cos2_ = 0.0;                  // its square
  double sqrt_kt_ = 0.0;                    // sqrt of the tangential-force weight
  double sqrt_kh_ = 0.0;                    // sqrt of the height weight
  double sqrt_kp_ = 0.0;                    // sqrt of the continuity weight
  double sqrt_ks_ = 0.0;                    // sqrt of the stillness weight
  std::array<double, kNumLegs> still_g_{};  // per stance slot: sqrt(weight gain), 0 = off
  std::array<double, kNumLegs> zmin_{};     // lowest grid point of each stance slot, world z
  std::array<std::array<RimPoint, kMaxRimCandidates>, kNumLegs> points_;
  std::array<bool, kNumLegs> prev_valid_{};          // by leg: in stance at the last Solve
  std::array<Eigen::Vector2d, kNumLegs> prev_p_;     // by leg: last contact point, hip frame
  std::array<RimSegment, kNumLegs> prev_seg_leg_{};  // by leg: last segment
  std::array<double, kNumLegs> prev_alpha_leg_{};    // by leg: last alpha
  double cr_ = 1, sr_ = 0, cp_ = 1, sp_ = 0;         // attitude of the current Solve
  Eigen::Vector3d n_W_ = Eigen::Vector3d::UnitZ();   // upward ground normal, {W'}
  Eigen::Vector3d n_B_ = Eigen::Vector3d::UnitZ();   // the same in {B}, current Solve
  std::array<StanceLegInput, kNumLegs> in_;
  std::array<RimGeometry, kNumLegs> geom_;
  std::array<RimGrid, kNumLegs> grids_;
  std::array<CandidateSet, kNumLegs> sets_;
  std::array<double, kNumLegs> alpha_;  // current alpha per stance slot
  std::array<RimSegment, kNumLegs> seg_;
  SearchScratch scratch_;
  std::array<int, kNumLegs> pick_{};  // incumbent candidate per stance slot (fast search)
  // Warm start: the last Solve succeeded with this many legs (0: seed from the lowest points).
  int prev_num_ = 0;
};

Localiser::Impl::Impl(const RobotDescription& robot, const DynamicsModel& model,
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
  sqrt_ks_ = std::sqrt(config.still_weight);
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

Vec4 Localiser::Impl::LegWrench(int leg, const Eigen::Vector2d& p_H,
                                const Eigen::Vector2d& f_H) const {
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

bool Localiser::Impl::Candidate(int k, RimSegment seg, double alpha, Vec4* w_scaled,
                                Eigen::Vector2d* f_H, RimPoint* rp, PriorVec* prior) const {
  *rp = EvaluateRimPoint(geom_[k], seg, alpha, in_[k].beta_rad);
  return CandidateAt(k, seg, *rp, w_scaled, f_H, prior);
}

double Localiser::Impl::HeightW(int k, const Eigen::Vector2d& p_H) const {
  const Eigen::Vector3d& h = model_.p_BoH_B[in_[k].leg];
  const double cx = h.x() + p_H.x(), cy = h.y(), cz = h.z() + p_H.y();
  return n_B_.x() * cx + n_B_.y() * cy + n_B_.z() * cz;
}

bool Localiser::Impl::CandidateAt(int k, RimSegment seg, const RimPoint& rp, Vec4* w_scaled,
                                  Eigen::Vector2d* f_H, PriorVec* prior) const {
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
  // grid point (world z), the jump from the previous sample's contact point, and the
  // displacement of the candidate's material point over the stillness window.
  PriorVec r = PriorVec::Zero();
  r[0] = sqrt_kt_ * (f_H->x() * -rp.n_H.y() + f_H->y() * rp.n_H.x());
  if (sqrt_kh_ > 0.0) {
    // Truncated like the continuity prior: a point far above the lowest (a stair edge) costs
    // a fixed kappa_h cap^2, so a clear wrench can still place the contact there.
    const double dz = std::max(0.0, HeightW(k, rp.p_H) - zmin_[k]);
    r[1] = sqrt_kh_ * std::min(dz, config_.height_cap_m);
  }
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
  const StanceLegInput& in = in_[k];
  if (still_g_[k] > 0.0) {
    // The material point at p_H moved by the hip's displacement, its own through the joints
    // (J_eta at fixed alpha) and the body's pitch (dpitch e_y x p), in the body axes.
    const Mat2& Je = rp.J_eta;
    double ex = in.d_hip_B.x() + Je(0, 0) * in.dtheta_rad + Je(0, 1) * in.dbeta_rad +
                in.dpitch_rad * rp.p_H.y();
    double ez = in.d_hip_B.y() + Je(1, 0) * in.dtheta_rad + Je(1, 1) * in.dbeta_rad -
                in.dpitch_rad * rp.p_H.x();
    if (seg == RimSegment::kToe) {
      // The toe's tyre turns with one of the two lower rims, whose orientations differ from
      // the mean (beta) by +-dref/dtheta dtheta: along the surface its point is known to
      // r |dref/dtheta dtheta| only, which is not counted.
      const SegmentFrame& lower = geom_[k][RimSegment::kLowerL];
      const double slack =
          geom_[k][RimSegment::kToe].radius * std::abs(lower.dref_dtheta * in.dtheta_rad);
      const double tx = -rp.n_H.y(), tz = rp.n_H.x();
      const double et = ex * tx + ez * tz;
      const double shrink = et > slack ? et - slack : (et < -slack ? et + slack : 0.0);
      ex += (shrink - et) * tx;
      ez += (shrink - et) * tz;
    }
    const double e2 = ex * ex + ez * ez, cap = config_.still_cap_m;
    if (e2 > cap * cap) {
      const double scale = cap / std::sqrt(e2);
      ex *= scale;
      ez *= scale;
    }
    const double g = still_g_[k];
    r[4] = g * ex;
    r[5] = g * ez;
  }
  *prior = r;
  Vec4 w = LegWrench(in_[k].leg, rp.p_H, *f_H);
  w[2] *= sqrt_w_roll_;
  w[3] *= sqrt_w_pitch_;
  *w_scaled = w;
  return true;
}

double Localiser::Impl::Refine(int n, const Vec4& t, std::array<Vec4, kNumLegs>* w,
                               std::array<PriorVec, kNumLegs>* ft, double cost) {
  // Levenberg-Marquardt over the n alphas jointly. Residual (4 + n): the scaled base rows
  // t - sum_k w_k(alpha_k) and the weighted tangential forces -ft_k(alpha_k); derivatives by
  // forward differences; each alpha boxed to [alpha* - step, alpha* + step] within its segment.
  constexpr int kRows = 4 + kPriorRows * kNumLegs;
  using Vec8 = Eigen::Matrix<double, kRows, 1>;
  double lo[kNumLegs], hi[kNumLegs];
  for (int k = 0; k < n; ++k) {
    const SegmentFrame& f = geom_[k][seg_[k]];
    lo[k] = std::max(f.alpha_min, alpha_[k] - step_rad_);
    hi[k] = std::min(f.alpha_max, alpha_[k] + step_rad_);
  }
  auto residual = [&](const std::array<Vec4, kNumLegs>& ww,
                      const std::array<PriorVec, kNumLegs>& ff) {
    Vec8 r = Vec8::Zero();
    Vec4 sum = Vec4::Zero();
    for (int k = 0; k < n; ++k) sum += ww[k];
    r.head<4>() = t - sum;
    for (int k = 0; k < n; ++k) r.segment<kPriorRows>(4 + kPriorRows * k) = -ff[k];
    return r;
  };
  double mu = 1e-3;
  const double h = 1e-6;
  for (int it = 0; it < config_.refine_iterations; ++it) {
    const Vec8 r = residual(*w, *ft);
    Eigen::Matrix<double, kRows, kNumLegs> J = Eigen::Matrix<double, kRows, kNumLegs>::Zero();
    for (int k = 0; k < n; ++k) {
      const double hk = alpha_[k] + h <= hi[k] ? h : -h;
      Vec4 wk;
      PriorVec fk;
      Eigen::Vector2d fH;
      RimPoint rp;
      if (!Candidate(k, seg_[k], alpha_[k] + hk, &wk, &fH, &rp, &fk)) return cost;
      J.col(k).head<4>() = (wk - (*w)[k]) / hk;  // = -dr/dalpha_k
      J.col(k).segment<kPriorRows>(4 + kPriorRows * k) = (fk - (*ft)[k]) / hk;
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
      std::array<PriorVec, kNumLegs> f_new = *ft;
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

bool Localiser::Impl::SeedIncumbent(int num, const Vec4& t, bool warm_ok) {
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

bool Localiser::Impl::Solve(const StanceLegInput* legs, int num, const Vec4& w_body, double roll,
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
  // n_B = R_W'B^T n_W; for the world vertical this is R's third row (-sp, cp sr, cp cr).
  n_B_ = BaseRotation(roll, pitch).transpose() * n_W_;
  Vec4 t = w_body;
  t[2] *= sqrt_w_roll_;
  t[3] *= sqrt_w_pitch_;
  const CandidateSet* sets[kNumLegs];
  for (int k = 0; k < num; ++k) {
    in_[k] = legs[k];
    still_g_[k] = legs[k].still_gain > 0.0 ? sqrt_ks_ * std::sqrt(legs[k].still_gain) : 0.0;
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
      PriorVec prior;
      if (CandidateAt(k, grids_[k].c[c].segment, points_[k][c], &s.w[s.size], &fH, &prior)) {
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
  std::array<PriorVec, kNumLegs> ft;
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
    Vec4 ws;
    PriorVec prior;
    RimPoint rp;
    Eigen::Vector2d fH;
    Candidate(k, seg_[k], alpha_[k], &ws, &fH, &rp, &prior);
    out.segment = seg_[k];
    out.alpha_rad = alpha_[k];
    out.p_HoC_H = rp.p_H;
    out.p_BoC_B = model_.p_BoH_B[legs[k].leg] + Eigen::Vector3d(rp.p_H.x(), 0.0, rp.p_H.y());
    out.f_contact_H = fH;
    out.J_eta = rp.J_eta;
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

Localiser::Localiser(const RobotDescription& robot, const DynamicsModel& model,
                     const LocalisationConfig& config)
    : impl_(std::make_unique<Impl>(robot, model, config)) {}
Localiser::~Localiser() = default;
Localiser::Localiser(Localiser&&) noexcept = default;
Localiser& Localiser::operator=(Localiser&&) noexcept = default;

bool Localiser::Solve(const StanceLegInput* legs, int num, const Vec4& w_body, double roll_rad,
                      double pitch_rad, SearchMode mode, LocalisationResult* result) {
  return impl_->Solve(legs, num, w_body, roll_rad, pitch_rad, mode, result);
}
Vec4 Localiser::LegWrench(int leg, const Eigen::Vector2d& p_H, const Eigen::Vector2d& f_H) const {
  return impl_->LegWrench(leg, p_H, f_H);
}
void Localiser::SetGroundNormal(const Eigen::Vector3d& n_W) { impl_->n_W_ = n_W; }
const LocalisationConfig& Localiser::config() const { return impl_->config_; }
const CandidateSet& Localiser::candidates(int k) const { return impl_->sets_[k]; }

}  // namespace legwheel
