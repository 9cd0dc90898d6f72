// Contact point localisation on synthetic wrenches made from known contact points, and the
// exactness of the fast search against the paper's brute force.
#include "legwheel/estimator/localisation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "grid_search.hpp"  // internal: the searches on the Localiser's candidate sets
#include "model_sim.hpp"
#include "rim_grid_points.hpp"  // internal
#include "test_common.hpp"

namespace legwheel {
namespace {

struct TrueContact {
  int leg;
  RimSegment segment;
  double alpha;
  Eigen::Vector2d p_H, f_H;
};

struct Case {
  VecQ q;
  int n = 0;
  std::array<TrueContact, kNumLegs> c;
  std::array<StanceLegInput, kNumLegs> in;
  Vec4 w_body = Vec4::Zero();
};

class LocalisationTest : public ::testing::Test {
 protected:
  RobotDescription robot = test::TestRobot();
  DynamicsModel model = MakeDynamicsModel(robot);
  EstimatorConfig config = test::TestConfig();
  double friction_ = 0.8;  // |F_t| <= friction_ * N in the synthetic forces

  // A random case with n stance legs. on_grid: alphas are grid candidates.
  Case MakeCase(std::mt19937& rng, int n, bool on_grid, const LocalisationConfig& lc) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Case cs;
    cs.q = VecQ::Zero();
    cs.q[kIdxRoll] = 0.1 * (u(rng) - 0.5);
    cs.q[kIdxPitch] = 0.1 * (u(rng) - 0.5);
    std::array<int, kNumLegs> legs = {0, 1, 2, 3};
    std::shuffle(legs.begin(), legs.end(), rng);
    std::sort(legs.begin(), legs.begin() + n);
    cs.n = n;
    for (int k = 0; k < n; ++k) {
      const int leg = legs[k];
      const double theta = (40.0 + 100.0 * u(rng)) * M_PI / 180.0;
      const double beta = 1.2 * (u(rng) - 0.5);
      cs.q[ThetaIndex(leg)] = theta;
      cs.q[BetaIndex(leg)] = beta;
      const RimGeometry geom = ComputeRimGeometry(robot.linkage, theta);
      RimGrid grid;
      MakeRimGrid(geom, lc.grid_step_rad, lc.upper_rim_max_rad, &grid);
      TrueContact& c = cs.c[k];
      c.leg = leg;
      for (;;) {
        const RimCandidate& g = grid.c[static_cast<int>(u(rng) * grid.size) % grid.size];
        c.segment = g.segment;
        c.alpha = g.alpha_rad;
        if (!on_grid) {
          const SegmentFrame& f = geom[g.segment];
          double lo = f.alpha_min, hi = f.alpha_max;
          if (g.segment == RimSegment::kUpperL) hi = std::min(hi, lc.upper_rim_max_rad);
          if (g.segment == RimSegment::kUpperR) lo = std::max(lo, -lc.upper_rim_max_rad);
          c.alpha = lo + (hi - lo) * u(rng);
        }
        const RimPoint rp = EvaluateRimPoint(geom, c.segment, c.alpha, beta);
        const double det = rp.J_phi.determinant();
        if (std::abs(det) < 0.05 * rp.J_phi.squaredNorm()) continue;  // well away from singular
        c.p_H = rp.p_H;
        break;
      }
      const RimPoint rp = EvaluateRimPoint(geom, c.segment, c.alpha, beta);
      // A ground force: normal push N along -n plus friction |T| <= 0.8 N (inside the cone).
      const double N = 20.0 + 100.0 * u(rng), T = friction_ * N * (2.0 * u(rng) - 1.0);
      const Eigen::Vector2d tangent(-rp.n_H.y(), rp.n_H.x());
      c.f_H = -N * rp.n_H + T * tangent;
      const Eigen::Vector2d tau_eta = rp.J_eta.transpose() * c.f_H;  // (theta, beta) rows
      cs.in[k] = {leg, theta, beta, tau_eta.x(), tau_eta.y()};
      // Base rows from the full Jacobian (independent of eq. 17's implementation).
      const auto J = LegPointJacobianW(model, cs.q, leg, rp.p_H, rp.J_eta);
      const Eigen::Vector3d f_W =
          BaseRotation(cs.q[kIdxRoll], cs.q[kIdxPitch]) * Eigen::Vector3d(c.f_H.x(), 0, c.f_H.y());
      const VecQ gen = J.transpose() * f_W;
      cs.w_body += gen.head<4>();
    }
    return cs;
  }

  // Well posed: (1) the scaled base-wrench residual is locally identifiable in the alphas,
  // sigma_min of d(sum W_i)/d(alpha) (weighted rows, 4 x n) >= kMinSigma (N/rad), so one grid
  // step (5 deg) off the truth costs at least (kMinSigma * 0.087)^2.
  static constexpr double kMinSigma = 5.0;
  // Scaled base rows of leg k's estimated wrench if it acted at alpha on its true segment
  // (p_H: that rim point).
  Vec4 ScaledLegWrench(const Case& cs, int k, const RimGeometry& geom, double alpha,
                       const LocalisationConfig& lc, Eigen::Vector2d* p_H = nullptr) const {
    const TrueContact& c = cs.c[k];
    const RimPoint rp = EvaluateRimPoint(geom, c.segment, alpha, cs.in[k].beta_rad);
    if (p_H != nullptr) *p_H = rp.p_H;
    const Eigen::Vector2d tau_eta(cs.in[k].tau_theta, cs.in[k].tau_beta);
    const Eigen::Vector2d f = rp.J_eta.transpose().inverse() * tau_eta;
    const auto Jp = LegPointJacobianW(model, cs.q, c.leg, rp.p_H, rp.J_eta);
    const Eigen::Vector3d f_W =
        BaseRotation(cs.q[kIdxRoll], cs.q[kIdxPitch]) * Eigen::Vector3d(f.x(), 0, f.y());
    Vec4 w = (Jp.transpose() * f_W).head<4>();
    w[2] *= std::sqrt(lc.roll_torque_weight);
    w[3] *= std::sqrt(lc.pitch_torque_weight);
    return w;
  }
  bool WellPosed(const Case& cs, const LocalisationConfig& lc) {
    Eigen::Matrix<double, 4, Eigen::Dynamic> J(4, cs.n);
    const double sr = std::sqrt(lc.roll_torque_weight), sp = std::sqrt(lc.pitch_torque_weight);
    for (int k = 0; k < cs.n; ++k) {
      const TrueContact& c = cs.c[k];
      const RimGeometry geom = ComputeRimGeometry(robot.linkage, cs.in[k].theta_rad);
      auto w_of = [&](double a) { return ScaledLegWrench(cs, k, geom, a, lc); };
      const double h = 1e-6;
      J.col(k) = (w_of(c.alpha + h) - w_of(c.alpha - h)) / (2 * h);
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
    if (svd.singularValues()(cs.n - 1) < kMinSigma) return false;
    // Globally: no second exact solution along any leg's own segment with the others at the
    // truth (e.g. one leg: two rim points on the force's line of action can explain the same
    // wrench). Scan each segment at 0.05 deg for near-zero local minima > 1 mm from the truth.
    Vec4 total = cs.w_body;
    total[2] *= sr;
    total[3] *= sp;
    for (int k = 0; k < cs.n; ++k) {
      const TrueContact& c = cs.c[k];
      const RimGeometry geom = ComputeRimGeometry(robot.linkage, cs.in[k].theta_rad);
      const SegmentFrame& f = geom[c.segment];
      auto wk = [&](double a, Eigen::Vector2d* p) {
        return ScaledLegWrench(cs, k, geom, a, lc, p);
      };
      Eigen::Vector2d p;
      const Vec4 others = total - wk(c.alpha, &p);
      const double da = 0.05 * M_PI / 180.0;
      double prev2 = 1e300, prev1 = 1e300;
      Eigen::Vector2d p1 = Eigen::Vector2d::Zero();
      for (double a = f.alpha_min; a <= f.alpha_max; a += da) {
        const double cost = (total - others - wk(a, &p)).squaredNorm();
        if (prev1 < prev2 && prev1 <= cost && prev1 < 1e-2 && (p1 - c.p_H).norm() > 1e-3)
          return false;
        prev2 = prev1;
        prev1 = cost;
        p1 = p;
      }
    }
    return true;
  }
};

TEST_F(LocalisationTest, GridSearchFindsTrueGridPoint) {
  std::mt19937 rng(11);
  LocalisationConfig lc = config.localisation;
  lc.refine = false;
  // The paper's cost: the forces here have friction, contacts lie anywhere on the rim and
  // the cases are independent, so none of the priors applies.
  lc.tangential_force_weight = 0.0;
  lc.height_weight = 0.0;
  lc.continuity_weight = 0.0;
  Localiser loc(robot, model, lc);
  for (int n = 1; n <= 4; ++n) {
    int posed = 0, found = 0;
    for (int trial = 0; trial < (n == 4 ? 300 : 200); ++trial) {
      const Case cs = MakeCase(rng, n, true, lc);
      if (!WellPosed(cs, lc)) continue;
      ++posed;
      LocalisationResult res;
      ASSERT_TRUE(loc.Solve(cs.in.data(), n, cs.w_body, cs.q[kIdxRoll], cs.q[kIdxPitch],
                            SearchMode::kFast, &res));
      bool all = true;
      for (int k = 0; k < n; ++k) {
        const LegContactPoint& r = res.legs[cs.c[k].leg];
        all = all && (r.p_HoC_H - cs.c[k].p_H).norm() < 1e-6;
      }
      found += all;
      EXPECT_TRUE(all) << "n=" << n << " trial " << trial << " cost " << res.grid_cost;
      EXPECT_LT(res.grid_cost, 1e-12);
    }
    EXPECT_GT(posed, 10) << "n=" << n;
    std::printf("[ info ] %d stance legs: %d well-posed cases, %d found exactly\n", n, posed,
                found);
  }
}

TEST_F(LocalisationTest, RefinementKeepsGridSolutionWithinOneMillimetre) {
  // True alphas on the grid: the refined point stays within 1 mm of the truth.
  std::mt19937 rng(13);
  LocalisationConfig lc = config.localisation;
  lc.tangential_force_weight = 0.0;
  lc.height_weight = 0.0;
  lc.continuity_weight = 0.0;
  Localiser loc(robot, model, lc);
  for (int n = 1; n <= 4; ++n) {
    int posed = 0;
    for (int trial = 0; trial < (n == 4 ? 600 : 100); ++trial) {
      const Case cs = MakeCase(rng, n, true, lc);
      if (!WellPosed(cs, lc)) continue;
      ++posed;
      LocalisationResult res;
      ASSERT_TRUE(loc.Solve(cs.in.data(), n, cs.w_body, cs.q[kIdxRoll], cs.q[kIdxPitch],
                            SearchMode::kFast, &res));
      for (int k = 0; k < n; ++k)
        EXPECT_LT((res.legs[cs.c[k].leg].p_HoC_H - cs.c[k].p_H).norm(), 1e-3);
    }
    EXPECT_GT(posed, 5);
  }
}

TEST_F(LocalisationTest, RefinementOffGridWithinOneMillimetre) {
  // True alphas anywhere on the segments. Where the grid minimiser lies in the true point's
  // grid cells (every leg within one grid step of its truth, same segment), the refinement
  // must bring every point within 1 mm. Cases where the 5 deg grid picks a far combination
  // (the grid cannot resolve them) are counted and reported, not failed.
  std::mt19937 rng(12);
  LocalisationConfig lc = config.localisation;
  lc.tangential_force_weight = 0.0;
  lc.height_weight = 0.0;
  lc.continuity_weight = 0.0;
  LocalisationConfig lc_grid = lc;
  lc_grid.refine = false;
  Localiser loc(robot, model, lc), loc_grid(robot, model, lc_grid);
  const double step = lc.grid_step_rad;
  for (int n = 1; n <= 4; ++n) {
    int posed = 0, resolved = 0, within = 0;
    double worst = 0.0;
    for (int trial = 0; trial < (n == 4 ? 1200 : 200); ++trial) {
      const Case cs = MakeCase(rng, n, false, lc);
      if (!WellPosed(cs, lc)) continue;
      ++posed;
      LocalisationResult res, grid;
      ASSERT_TRUE(loc.Solve(cs.in.data(), n, cs.w_body, cs.q[kIdxRoll], cs.q[kIdxPitch],
                            SearchMode::kFast, &res));
      ASSERT_TRUE(loc_grid.Solve(cs.in.data(), n, cs.w_body, cs.q[kIdxRoll], cs.q[kIdxPitch],
                                 SearchMode::kFast, &grid));
      bool in_cell = true;
      double e = 0.0;
      for (int k = 0; k < n; ++k) {
        const LegContactPoint& g = grid.legs[cs.c[k].leg];
        in_cell = in_cell && g.segment == cs.c[k].segment &&
                  std::abs(g.alpha_rad - cs.c[k].alpha) <= step * (1 + 1e-9);
        e = std::max(e, (res.legs[cs.c[k].leg].p_HoC_H - cs.c[k].p_H).norm());
      }
      within += e < 1e-3;
      if (!in_cell) continue;
      ++resolved;
      worst = std::max(worst, e);
      EXPECT_LT(e, 1e-3) << "n=" << n << " trial " << trial;
      if (e >= 1e-3 && getenv("LOC_DEBUG")) {
        for (int k = 0; k < n; ++k)
          std::printf(
              "  leg %d seg %d true %.5f grid %.5f refined %.5f (seg %d) grid cost %.3g cost %.3g "
              "theta %.3f\n",
              cs.c[k].leg, int(cs.c[k].segment), cs.c[k].alpha, grid.legs[cs.c[k].leg].alpha_rad,
              res.legs[cs.c[k].leg].alpha_rad, int(res.legs[cs.c[k].leg].segment), grid.grid_cost,
              res.cost, cs.in[k].theta_rad);
      }
    }
    EXPECT_GT(resolved, 3) << "n=" << n;
    std::printf(
        "[ info ] %d stance legs: %d well-posed, %d resolved by the grid (worst %.3g mm "
        "after refinement); %d of all well-posed within 1 mm\n",
        n, posed, resolved, worst * 1e3, within);
  }
}

TEST_F(LocalisationTest, TangentialPriorExactForNormalForces) {
  // With the default tangential-force prior (kappa > 0) and forces along the normal (no
  // friction) the truth still has zero cost: grid truth found, refined within 1 mm.
  std::mt19937 rng(14);
  LocalisationConfig lc = config.localisation;
  ASSERT_GT(lc.tangential_force_weight, 0.0);
  lc.height_weight = 0.0;  // contacts anywhere on the rim here, independent cases
  lc.continuity_weight = 0.0;
  Localiser loc(robot, model, lc);
  friction_ = 0.0;
  for (int n = 1; n <= 4; ++n) {
    int posed = 0;
    for (int trial = 0; trial < (n == 4 ? 400 : 100); ++trial) {
      const Case cs = MakeCase(rng, n, true, lc);
      if (!WellPosed(cs, lc)) continue;
      ++posed;
      LocalisationResult res;
      ASSERT_TRUE(loc.Solve(cs.in.data(), n, cs.w_body, cs.q[kIdxRoll], cs.q[kIdxPitch],
                            SearchMode::kFast, &res));
      EXPECT_LT(res.grid_cost, 1e-12);
      for (int k = 0; k < n; ++k)
        EXPECT_LT((res.legs[cs.c[k].leg].p_HoC_H - cs.c[k].p_H).norm(), 1e-3);
    }
    EXPECT_GT(posed, 5);
  }
  friction_ = 0.8;
}

TEST_F(LocalisationTest, GridRimPointsEqualsEvaluateRimPoint) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const double theta = robot.theta_min + (robot.theta_max - robot.theta_min) * u(rng);
    const double beta = 6.0 * (u(rng) - 0.5);
    const RimGeometry g = ComputeRimGeometry(robot.linkage, theta);
    RimGrid grid;
    MakeRimGrid(g, 5.0 * M_PI / 180, 135.0 * M_PI / 180, &grid);
    std::vector<RimPoint> pts(grid.size);
    GridRimPoints(g, grid, beta, 5.0 * M_PI / 180, pts.data());
    for (int c = 0; c < grid.size; ++c) {
      const RimPoint r = EvaluateRimPoint(g, grid.c[c].segment, grid.c[c].alpha_rad, beta);
      EXPECT_LT((r.p_H - pts[c].p_H).norm(), 1e-12);
      EXPECT_LT((r.n_H - pts[c].n_H).norm(), 1e-12);
      EXPECT_LT((r.J_eta - pts[c].J_eta).norm(), 1e-12);
      EXPECT_LT((r.J_phi - pts[c].J_phi).norm(), 1e-12);
    }
  }
}

TEST_F(LocalisationTest, ZeroStanceLegsIsTrivial) {
  Localiser loc(robot, model, config.localisation);
  LocalisationResult res;
  EXPECT_TRUE(loc.Solve(nullptr, 0, Vec4::Zero(), 0, 0, SearchMode::kFast, &res));
  for (const auto& l : res.legs) EXPECT_FALSE(l.valid);
}

TEST_F(LocalisationTest, HeightPriorIsTruncatedAtItsCap) {
  // Only the height prior: candidates far above the lowest grid point all cost kappa cap^2.
  std::mt19937 rng(31);
  LocalisationConfig lc = config.localisation;
  lc.tangential_force_weight = 0.0;
  lc.continuity_weight = 0.0;
  lc.friction_cone_mu = 0.0;
  lc.height_weight = 1e6;
  lc.height_cap_m = 0.01;
  Localiser loc(robot, model, lc);
  const Case cs = MakeCase(rng, 1, true, lc);
  LocalisationResult res;
  ASSERT_TRUE(loc.Solve(cs.in.data(), 1, cs.w_body, cs.q[kIdxRoll], cs.q[kIdxPitch],
                        SearchMode::kFast, &res));
  const CandidateSet& set = loc.candidates(0);
  double lo = 1e300, hi = 0.0;
  for (int c = 0; c < set.size; ++c) {
    lo = std::min(lo, set.penalty[c]);
    hi = std::max(hi, set.penalty[c]);
  }
  EXPECT_NEAR(lo, 0.0, 1e-12);   // the lowest point itself
  EXPECT_NEAR(hi, 100.0, 1e-9);  // 1e6 * 0.01^2: the rim reaches far higher than 1 cm
}

// Only the stillness prior, with the displacements of a leg pivoting about its true contact
// point (the hip moved so that this material point stayed put): the pivot costs nothing, the
// other candidates cost their material points' displacement, at most kappa cap^2.
TEST_F(LocalisationTest, StillPriorIsZeroAtThePivotAndGrowsAwayFromIt) {
  std::mt19937 rng(33);
  LocalisationConfig lc = config.localisation;
  lc.tangential_force_weight = 0.0;
  lc.continuity_weight = 0.0;
  lc.height_weight = 0.0;
  lc.friction_cone_mu = 0.0;
  lc.still_weight = 1e8;
  lc.still_cap_m = 0.005;
  Localiser loc(robot, model, lc);
  Case cs = MakeCase(rng, 1, true, lc);
  const TrueContact& c = cs.c[0];
  StanceLegInput& in = cs.in[0];
  const RimGeometry geom = ComputeRimGeometry(robot.linkage, in.theta_rad);
  const RimPoint rp = EvaluateRimPoint(geom, c.segment, c.alpha, in.beta_rad);
  in.still_gain = 1.0;
  in.dtheta_rad = 0.01;
  in.dbeta_rad = 0.02;
  in.dpitch_rad = 0.005;
  const Eigen::Vector2d joint = rp.J_eta * Eigen::Vector2d(in.dtheta_rad, in.dbeta_rad);
  in.d_hip_B = -joint - in.dpitch_rad * Eigen::Vector2d(rp.p_H.y(), -rp.p_H.x());
  LocalisationResult res;
  ASSERT_TRUE(loc.Solve(cs.in.data(), 1, cs.w_body, cs.q[kIdxRoll], cs.q[kIdxPitch],
                        SearchMode::kFast, &res));
  const CandidateSet& set = loc.candidates(0);
  RimGrid grid;
  MakeRimGrid(geom, lc.grid_step_rad, lc.upper_rim_max_rad, &grid);
  double at_pivot = -1.0, far_max = 0.0, far_min = 1e300;
  for (int k = 0; k < set.size; ++k) {
    const RimCandidate& g = grid.c[set.grid_index[k]];
    const RimPoint p = EvaluateRimPoint(geom, g.segment, g.alpha_rad, in.beta_rad);
    const double d = (p.p_H - c.p_H).norm();
    if (d < 1e-9) at_pivot = set.penalty[k];
    if (d > 0.05) {
      far_max = std::max(far_max, set.penalty[k]);
      far_min = std::min(far_min, set.penalty[k]);
    }
  }
  EXPECT_NEAR(at_pivot, 0.0, 1e-9);
  // The leg turned by 0.02 - 0.005 rad about the pivot (and opened by 0.01 rad): a point 5 cm
  // away moved by roughly a millimetre at least; none beyond the cap.
  EXPECT_GT(far_min, 1e8 * 0.0002 * 0.0002);
  EXPECT_LE(far_max, 1e8 * 0.005 * 0.005 + 1e-6);
}

TEST_F(LocalisationTest, HeightIsMeasuredAlongTheGroundNormal) {
  // A ground normal tilted 8 deg about y moves the zero-cost (lowest) candidate round the rim.
  std::mt19937 rng(32);
  LocalisationConfig lc = config.localisation;
  lc.tangential_force_weight = 0.0;
  lc.continuity_weight = 0.0;
  lc.friction_cone_mu = 0.0;
  lc.height_weight = 1e6;
  Localiser loc(robot, model, lc);
  Case cs = MakeCase(rng, 1, true, lc);
  cs.q[kIdxRoll] = cs.q[kIdxPitch] = 0.0;
  auto lowest = [&](const Eigen::Vector3d& n_W) {
    loc.SetGroundNormal(n_W);
    LocalisationResult res;
    EXPECT_TRUE(loc.Solve(cs.in.data(), 1, cs.w_body, 0.0, 0.0, SearchMode::kFast, &res));
    const CandidateSet& set = loc.candidates(0);
    int arg = 0;
    for (int c = 0; c < set.size; ++c)
      if (set.penalty[c] < set.penalty[arg]) arg = c;
    return set.grid_index[arg];
  };
  const int flat = lowest(Eigen::Vector3d::UnitZ());
  const double s = DegToRad(8.0);
  const int tilted = lowest(Eigen::Vector3d(-std::sin(s), 0.0, std::cos(s)));
  EXPECT_NE(flat, tilted);
  EXPECT_EQ(flat, lowest(Eigen::Vector3d::UnitZ()));
}

// The fast search returns exactly the brute-force minimiser (same indices, same cost) on the
// real candidate sets of random cases, with noise on the target so the minimum is not zero.
class SearchEquivalenceTest : public LocalisationTest {
 protected:
  void Compare(int n, double step_deg, int cases, uint32_t seed) {
    std::mt19937 rng(seed);
    LocalisationConfig lc = config.localisation;
    lc.grid_step_rad = DegToRad(step_deg);
    lc.refine = false;
    Localiser loc(robot, model, lc);
    SearchScratch scratch;
    std::normal_distribution<double> noise(0.0, 3.0);
    long visits = 0, visits_opt = 0;
    for (int i = 0; i < cases; ++i) {
      Case cs = MakeCase(rng, n, false, lc);
      for (int d = 0; d < 4; ++d) cs.w_body[d] += noise(rng);
      LocalisationResult res;
      ASSERT_TRUE(loc.Solve(cs.in.data(), n, cs.w_body, cs.q[kIdxRoll], cs.q[kIdxPitch],
                            SearchMode::kFast, &res));
      const CandidateSet* sets[kNumLegs];
      for (int k = 0; k < n; ++k) sets[k] = &loc.candidates(k);
      Vec4 target = cs.w_body;
      target[2] *= std::sqrt(lc.roll_torque_weight);
      target[3] *= std::sqrt(lc.pitch_torque_weight);
      std::array<int, kNumLegs> a, b;
      const double ca = BruteForceSearch(sets, n, target, &a);
      // Odd cases: boxes in a random orthogonal frame (the result must not depend on it).
      scratch.rotation = Eigen::Matrix4d::Identity();
      if (i % 2 == 1) {
        Eigen::Matrix4d m;
        for (int r = 0; r < 16; ++r) m(r / 4, r % 4) = noise(rng);
        scratch.rotation = Eigen::HouseholderQR<Eigen::Matrix4d>(m).householderQ();
      }
      const double cb = FastSearch(sets, n, target, &scratch, &b, nullptr);
      visits += scratch.visits;
      std::array<int, kNumLegs> c3;
      const double c3_cost =
          FastSearch(sets, n, target, &scratch, &c3, &a);  // optimum as incumbent
      ASSERT_EQ(a, c3);
      ASSERT_EQ(ca, c3_cost);
      visits_opt += scratch.visits;
      ASSERT_EQ(a, b) << "n=" << n << " case " << i;
      ASSERT_EQ(ca, cb);
      ASSERT_EQ(ca, res.grid_cost);
    }
    long full = 1;
    for (int k = 0; k < n; ++k) full *= loc.candidates(k).size;
    std::printf(
        "[ info ] %d legs, %.0f deg grid: mean %.0f node visits, %.0f with the optimum as "
        "incumbent (brute force ~%ld)\n",
        n, step_deg, double(visits) / cases, double(visits_opt) / cases, full);
  }
};

TEST_F(SearchEquivalenceTest, TwoLegs) { Compare(2, 5.0, 1000, 21); }
TEST_F(SearchEquivalenceTest, ThreeLegs) { Compare(3, 5.0, 1000, 22); }
// Four legs: 1000 cases on a 10 deg grid (~30^4 brute-force evaluations each) plus 20 on the
// 5 deg grid of the estimator (~55^4 each), to keep the test time small.
TEST_F(SearchEquivalenceTest, FourLegsCoarse) { Compare(4, 10.0, 1000, 23); }
TEST_F(SearchEquivalenceTest, FourLegsFullGrid) { Compare(4, 5.0, 20, 24); }

// A repeated solve of the same case starts from the optimum (warm seed + coordinate descent);
// the fast search must then still return it (regression: an incumbent cost summed in another
// order than the search's own made the optimum look worse than itself and Solve failed).
TEST_F(SearchEquivalenceTest, FastSolveSucceedsWhenTheIncumbentIsTheOptimum) {
  std::mt19937 rng(26);
  LocalisationConfig lc = config.localisation;
  lc.refine = false;
  Localiser fast(robot, model, lc), brute(robot, model, lc);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    const int n = 1 + i % 4;
    Case cs = MakeCase(rng, n, false, lc);
    for (int d = 0; d < 4; ++d) cs.w_body[d] += noise(rng);
    LocalisationResult a, b;
    for (int rep = 0; rep < 2; ++rep) {
      ASSERT_TRUE(fast.Solve(cs.in.data(), n, cs.w_body, 0, 0, SearchMode::kFast, &a))
          << "case " << i << " repeat " << rep;
      ASSERT_TRUE(brute.Solve(cs.in.data(), n, cs.w_body, 0, 0, SearchMode::kBruteForce, &b));
      ASSERT_EQ(a.grid_cost, b.grid_cost);
    }
  }
}

// The Localiser's two modes give identical outputs (refinement included).
TEST_F(SearchEquivalenceTest, SolveModesAgree) {
  // Two localisers fed the same sequence (the continuity prior carries state between solves).
  std::mt19937 rng(25);
  Localiser fast(robot, model, config.localisation), brute(robot, model, config.localisation);
  for (int i = 0; i < 20; ++i) {
    const int n = 1 + (i / 4) % 3;
    const Case cs = MakeCase(rng, n, false, config.localisation);
    LocalisationResult a, b;
    ASSERT_TRUE(fast.Solve(cs.in.data(), n, cs.w_body, 0, 0, SearchMode::kFast, &a));
    ASSERT_TRUE(brute.Solve(cs.in.data(), n, cs.w_body, 0, 0, SearchMode::kBruteForce, &b));
    EXPECT_EQ(a.cost, b.cost);
    for (int k = 0; k < n; ++k)
      EXPECT_EQ(a.legs[cs.c[k].leg].alpha_rad, b.legs[cs.c[k].leg].alpha_rad);
  }
}

}  // namespace
}  // namespace legwheel
