// Benchmarks of the estimator (one core): full Step() and Localiser::Solve() alone, for 1-4
// stance legs, fast (branch and bound) and brute-force grid search. The inputs come from the
// simplified model's own simulation with sensor noise (paper Table III) and forces on the
// first n legs; the paper detector with thresholds that put exactly those legs in stance.
// Step reports p50/p99/max of the per-sample time as counters (us).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "legwheel/estimator/estimator.hpp"
#include "legwheel/estimator/localisation.hpp"
#include "legwheel/recording.hpp"
#include "model_sim.hpp"
#include "test_common.hpp"

namespace legwheel {
namespace {

struct Inputs {
  std::vector<SensorSample> samples;
};

// 400 samples (0.4 s) of the simplified model standing on stiff spring-damper ground contacts
// at the toes of its n stance legs (1: LF; 2: LF, RH; 3: LF, RH, RF; 4: all), the other legs
// shortened by 15 deg so they swing free (with n < 4 a soft harness on the body keeps it from
// toppling). The stance legs' theta follows +-4 deg at 2 Hz under
// PD control: the body bobs and the load moves between the legs. Sensor noise of paper
// Table III. The ground forces are computed from the state (penetration and velocity of each
// toe point from where it touched at t = 0), so the robot is supported as on real ground.
const Inputs& MakeInputs(int n) {
  static std::array<Inputs, 5> cache;
  Inputs& in = cache[n];
  if (!in.samples.empty()) return in;
  static const RobotDescription robot = test::TestRobot();
  static const DynamicsModel model = MakeDynamicsModel(robot);
  test::ModelSim sim(robot, model);
  static const std::array<std::array<int, 4>, 5> kLegs = {
      {{0, 0, 0, 0}, {kLF, 0, 0, 0}, {kLF, kRH, 0, 0}, {kLF, kRH, kRF, 0}, {kLF, kRH, kRF, kLH}}};
  std::array<bool, kNumLegs> stance{};
  for (int k = 0; k < n; ++k) stance[kLegs[n][k]] = true;
  VecQ q0 = test::NominalPose();
  q0[kIdxRoll] = q0[kIdxPitch] = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    q0[ThetaIndex(leg)] = 90.0 * M_PI / 180.0 - (stance[leg] ? 0.0 : 15.0 * M_PI / 180.0);
    q0[BetaIndex(leg)] = 0.0;
  }
  sim.q = q0;
  auto toe = [&](const VecQ& q, int leg) {
    return ComputeRimPoint(robot.linkage, RimSegment::kToe, 0.0, q[ThetaIndex(leg)],
                           q[BetaIndex(leg)]);
  };
  std::array<Eigen::Vector3d, kNumLegs> anchor_W;
  for (int leg = 0; leg < kNumLegs; ++leg)
    anchor_W[leg] = LegPointPositionW(model, q0, leg, toe(q0, leg).p_H);
  const double K = 2.0e4, C = 300.0;  // N/m, N s/m per contact
  auto tau_ext = [&](const VecQ& q, const VecQ& qd) {
    VecQ te = VecQ::Zero();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!stance[leg]) continue;
      const RimPoint rp = toe(q, leg);
      const auto J = LegPointJacobianW(model, q, leg, rp.p_H, rp.J_eta);
      const Eigen::Vector3d p = LegPointPositionW(model, q, leg, rp.p_H);
      Eigen::Vector3d f = K * (anchor_W[leg] - p) - C * (J * qd);
      f.y() = 0.0;
      f.z() = std::max(0.0, f.z());  // the ground only pushes
      te += J.transpose() * f;
    }
    if (n < 4) {
      // Fewer than four legs cannot hold the body up by themselves: a soft harness (PD on the
      // base coordinates about the start pose) keeps it from toppling within the 0.4 s. The
      // estimator sees it as a body wrench the legs do not explain, as a real residual.
      for (int i = 0; i < 4; ++i) {
        const double kp = i < 2 ? 3000.0 : 300.0, kd = i < 2 ? 100.0 : 10.0;
        te[i] += kp * (q0[i] - q[i]) - kd * qd[i];
      }
    }
    return te;
  };
  const test::TorqueFn torques = [&](double t, const VecQ& q, const VecQ& qd) {
    VecQ tau = VecQ::Zero();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const double bob = stance[leg] ? 4.0 * M_PI / 180.0 * std::sin(2.0 * M_PI * 2.0 * t) : 0.0;
      const int it = ThetaIndex(leg), ib = BetaIndex(leg);
      tau[it] = 200.0 * (q0[it] + bob - q[it]) - 2.0 * qd[it];
      tau[ib] = 200.0 * (q0[ib] - q[ib]) - 2.0 * qd[ib];
    }
    return tau;
  };
  const test::TorqueFn with_ext = [&](double t, const VecQ& q, const VecQ& qd) {
    return VecQ(torques(t, q, qd) + tau_ext(q, qd));
  };
  std::mt19937 rng(3);
  for (int k = 0; k < 400; ++k) {
    const double t = k * 1e-3;
    // Sample with the motor torques only (the ground force is not a motor torque); the
    // accelerometer must see the ground forces: recompute it from the full acceleration.
    const VecQ tau = torques(t, sim.q, sim.qd);
    SensorSample s = sim.Sample(k, t, tau, nullptr, &rng, 1.0);
    const VecQ qdd = sim.Acceleration(sim.q, sim.qd, tau, tau_ext(sim.q, sim.qd));
    const Eigen::Matrix3d R = BaseRotation(sim.q[kIdxRoll], sim.q[kIdxPitch]);
    const Eigen::Vector3d f_B =
        R.transpose() * Eigen::Vector3d(qdd[kIdxX], 0, qdd[kIdxZ] + model.gravity);
    std::normal_distribution<double> accel_noise(0.0, 0.008);  // m/s^2 (Table III)
    for (int i = 0; i < 3; ++i) s.accel_B[i] = f_B[i] + accel_noise(rng);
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
      const Eigen::Vector2d f =
          -N * rp.n_H + 0.5 * N * (u(rng) - 0.5) * Eigen::Vector2d(-rp.n_H.y(), rp.n_H.x());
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

// Full Step() over a sim_server recording (sensors.csv of the Bullet co-simulation), with the
// shipped estimator config: the per-sample time of every sample and of the samples whose
// estimate has 4 (3) legs in stance, as p50/p99/max counters (us). The stream is replayed in a
// loop; the estimator is reset (untimed) at each wrap.
void BM_StepRecording(benchmark::State& state, const std::string& dir) {
  const RobotDescription robot = test::TestRobot();
  const std::vector<SensorSample> samples = ReadCsv<SensorSample>(dir + "/" + kSensorsCsv);
  if (samples.empty()) {
    state.SkipWithError(("no samples in " + dir).c_str());
    return;
  }
  Estimator est(robot, test::TestConfig());
  ContactEstimate out;
  std::array<std::vector<double>, kNumLegs + 1> by_stance;
  std::vector<double> all;
  all.reserve(1 << 20);
  size_t k = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    est.Step(samples[k], &out);
    const auto t1 = std::chrono::steady_clock::now();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    int stance = 0;
    for (const auto& l : out.legs) stance += l.state == ContactState::kStance;
    all.push_back(us);
    by_stance[stance].push_back(us);
    benchmark::DoNotOptimize(out);
    if (++k == samples.size()) {
      state.PauseTiming();
      est.Reset();
      k = 0;
      state.ResumeTiming();
    }
  }
  auto put = [&](std::vector<double>& v, const std::string& tag) {
    if (v.empty()) return;
    std::sort(v.begin(), v.end());
    auto pct = [&](double p) { return v[std::min(v.size() - 1, size_t(p * v.size()))]; };
    state.counters["p50_us" + tag] = pct(0.5);
    state.counters["p99_us" + tag] = pct(0.99);
    state.counters["max_us" + tag] = v.back();
    state.counters["share" + tag] = double(v.size()) / double(all.size());
  };
  put(by_stance[3], "_3st");
  put(by_stance[4], "_4st");
  put(all, "");
}

}  // namespace
}  // namespace legwheel

BENCHMARK(legwheel::BM_Step)->Apply(legwheel::StepArgs);
BENCHMARK(legwheel::BM_Localise)->Apply(legwheel::StepArgs);

// Recording benchmarks are registered for each folder in $LEGWHEEL_BENCH_RECORDINGS
// (colon-separated; scripts/bench.sh records walk, trot and wheel and sets it).
int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (const char* env = std::getenv("LEGWHEEL_BENCH_RECORDINGS")) {
    std::string list = env;
    size_t start = 0;
    while (start <= list.size()) {
      const size_t end = std::min(list.find(':', start), list.size());
      const std::string dir = list.substr(start, end - start);
      if (!dir.empty()) {
        const std::string name = dir.substr(dir.find_last_of('/') + 1);
        benchmark::RegisterBenchmark(("legwheel::BM_StepRecording/" + name).c_str(),
                                     legwheel::BM_StepRecording, dir)
            ->Unit(benchmark::kMicrosecond);
      }
      start = end + 1;
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
