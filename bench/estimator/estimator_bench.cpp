// Benchmarks of the estimator (one core): full Step() and Localiser::Solve() alone, for 1-4
// stance legs, fast (branch and bound) and brute-force grid search. The inputs come from the
// simplified model's own simulation with sensor noise (paper Table III) and forces on the
// first n legs; the paper detector with thresholds that put exactly those legs in stance.
// Step reports p50/p99/max of the per-sample time as counters (us).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "legwheel/estimator/estimator.hpp"
#include "legwheel/estimator/localisation.hpp"
#include "model_sim.hpp"
#include "test_common.hpp"

namespace legwheel {
namespace {

struct Inputs {
  std::vector<SensorSample> samples;
};

// 400 samples (0.4 s) of a robot with legs held by PD and toe forces on n legs that carry its
// weight.
const Inputs& MakeInputs(int n) {
  static std::array<Inputs, 5> cache;
  Inputs& in = cache[n];
  if (!in.samples.empty()) return in;
  static const RobotDescription robot = test::TestRobot();
  static const DynamicsModel model = MakeDynamicsModel(robot);
  test::ModelSim sim(robot, model);
  const VecQ q0 = test::NominalPose();
  sim.q = q0;
  // One generalized external force: sum over the n legs, applied through a combined torque.
  // Legs in stance and their share of the weight, chosen so the robot stays nearly balanced
  // (free-floating model: no ground), n = 1: LF; 2: LF, RH; 3: LF, RH, RF; 4: all.
  static const std::array<std::array<int, 4>, 5> kLegs = {{{0, 0, 0, 0}, {kLF, 0, 0, 0},
                                                           {kLF, kRH, 0, 0}, {kLF, kRH, kRF, 0},
                                                           {kLF, kRH, kRF, kLH}}};
  static const std::array<std::array<double, 4>, 5> kShare = {{{0, 0, 0, 0}, {0.25, 0, 0, 0},
                                                            {0.5, 0.5, 0, 0}, {0.4, 0.4, 0.2, 0},
                                                            {0.25, 0.25, 0.25, 0.25}}};
  std::array<test::ExternalForce, kNumLegs> ext;
  for (int k = 0; k < n; ++k) {
    ext[k].leg = kLegs[n][k];
    ext[k].segment = RimSegment::kToe;
    ext[k].alpha_rad = 0.0;
    ext[k].f_W = {2.0, 0.0, kShare[n][k] * robot.TotalMass() * robot.gravity_mps2};
  }
  auto tau_ext = [&, n](const VecQ& q) {
    VecQ te = VecQ::Zero();
    for (int k = 0; k < n; ++k) te += sim.ExternalGeneralized(q, ext[k]);
    return te;
  };
  // The simulation applies the forces as a generalized force (the helper takes one force, so
  // the sum goes in through the torque function: tau_motor + tau_ext on all rows).
  const test::TorqueFn torques = [&](double t, const VecQ& q, const VecQ& qd) {
    VecQ tau = VecQ::Zero();
    for (int j = 4; j < kNumDof; ++j) tau[j] = 20.0 * (q0[j] - q[j]) - 0.5 * qd[j];
    return tau;
  };
  const test::TorqueFn with_ext = [&](double t, const VecQ& q, const VecQ& qd) {
    return VecQ(torques(t, q, qd) + tau_ext(q));
  };
  std::mt19937 rng(3);
  for (int k = 0; k < 400; ++k) {
    const double t = k * 1e-3;
    // Sample with the motor torques only (the external part is not a motor torque).
    SensorSample s = sim.Sample(k, t, torques(t, sim.q, sim.qd), nullptr, &rng, 1.0);
    // The accelerometer must see the external forces: recompute from the full acceleration.
    const VecQ qdd = sim.Acceleration(sim.q, sim.qd, torques(t, sim.q, sim.qd), tau_ext(sim.q));
    const Eigen::Matrix3d R = BaseRotation(sim.q[kIdxRoll], sim.q[kIdxPitch]);
    const Eigen::Vector3d f_B = R.transpose() * Eigen::Vector3d(qdd[0], 0, qdd[1] + 9.81);
    for (int i = 0; i < 3; ++i) s.accel_B[i] = f_B[i];
    in.samples.push_back(s);
    sim.Advance(t, 1e-3, 5, with_ext, nullptr);
  }
  return in;
}

EstimatorConfig BenchConfig(SearchMode mode) {
  EstimatorConfig c = test::TestConfig();
  c.detector.mode = DetectorMode::kPaper;
  c.detector.eps_force_n = 20.0;
  c.detector.eps_tau_beta_nm = 2.0;
  c.localisation.search = mode;
  return c;
}

void BM_Step(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const SearchMode mode = state.range(1) ? SearchMode::kFast : SearchMode::kBruteForce;
  const RobotDescription robot = test::TestRobot();
  Estimator est(robot, BenchConfig(mode));
  const Inputs& in = MakeInputs(n);
  ContactEstimate out;
  for (size_t k = 0; k < 100; ++k) est.Step(in.samples[k], &out);  // warm-up
  std::vector<double> times;
  times.reserve(1 << 20);
  size_t k = 100;
  long stance = 0, steps = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    est.Step(in.samples[k], &out);
    const auto t1 = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    benchmark::DoNotOptimize(out);
    for (const auto& l : out.legs) stance += l.state == ContactState::kStance;
    ++steps;
    if (++k == in.samples.size()) {
      // Restart the stream (a reset keeps the state consistent with the replayed samples).
      state.PauseTiming();
      est.Reset();
      for (k = 0; k < 100; ++k) est.Step(in.samples[k], &out);
      state.ResumeTiming();
    }
  }
  std::sort(times.begin(), times.end());
  auto pct = [&](double p) { return times[std::min(times.size() - 1, size_t(p * times.size()))]; };
  state.counters["p50_us"] = pct(0.5);
  state.counters["p99_us"] = pct(0.99);
  state.counters["max_us"] = times.back();
  state.counters["stance_legs"] = double(stance) / double(std::max(1L, steps));
}

void BM_Localise(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const SearchMode mode = state.range(1) ? SearchMode::kFast : SearchMode::kBruteForce;
  const RobotDescription robot = test::TestRobot();
  const DynamicsModel model = MakeDynamicsModel(robot);
  const EstimatorConfig cfg = BenchConfig(mode);
  Localiser loc(robot, model, cfg.localisation);
  // Synthetic noisy wrenches from known toe/lower-rim contacts (fixed seed, 64 cases).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 2.0);
  struct Case {
    std::array<StanceLegInput, kNumLegs> in;
    Vec4 w;
  };
  std::vector<Case> cases(64);
  for (auto& c : cases) {
    c.w.setZero();
    for (int k = 0; k < n; ++k) {
      const double theta = (60 + 60 * u(rng)) * M_PI / 180, beta = 0.6 * (u(rng) - 0.5);
      const RimSegment seg = static_cast<RimSegment>(1 + static_cast<int>(3 * u(rng)) % 3);
      const RimGeometry g = ComputeRimGeometry(robot.linkage, theta);
      const double a = g[seg].alpha_min + (g[seg].alpha_max - g[seg].alpha_min) * u(rng);
      const RimPoint rp = EvaluateRimPoint(g, seg, a, beta);
      const double N = 30 + 60 * u(rng);
      const Eigen::Vector2d f = -N * rp.n_H + 0.5 * N * (u(rng) - 0.5) *
                                                 Eigen::Vector2d(-rp.n_H.y(), rp.n_H.x());
      const Eigen::Vector2d te = rp.J_eta.transpose() * f;
      c.in[k] = {k, theta, beta, te.x(), te.y()};
      c.w += loc.LegWrench(k, rp.p_H, f);
    }
    for (int d = 0; d < 4; ++d) c.w[d] += noise(rng);
  }
  LocalisationResult res;
  size_t i = 0;
  for (auto _ : state) {
    const Case& c = cases[i++ % cases.size()];
    loc.Solve(c.in.data(), n, c.w, 0.0, 0.0, mode, &res);
    benchmark::DoNotOptimize(res);
  }
}

void StepArgs(benchmark::internal::Benchmark* b) {
  for (int n = 1; n <= 4; ++n) b->Args({n, 1});
  for (int n = 1; n <= 4; ++n) b->Args({n, 0});
  b->ArgNames({"stance", "fast"});
  b->Unit(benchmark::kMicrosecond);
}

}  // namespace
}  // namespace legwheel

BENCHMARK(legwheel::BM_Step)->Apply(legwheel::StepArgs);
BENCHMARK(legwheel::BM_Localise)->Apply(legwheel::StepArgs);
BENCHMARK_MAIN();
