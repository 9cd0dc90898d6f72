// The estimator step allocates no heap memory after initialisation: this binary counts every
// malloc / calloc / realloc (operator new included) through tests/unit/alloc_counter.hpp.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "../alloc_counter.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "model_sim.hpp"
#include "test_common.hpp"

using legwheel::test::AllocCount;

namespace legwheel {
namespace {

TEST(EstimatorAlloc, CounterWorks) {
  AllocCount counting;
  auto* v = new std::vector<int>(100);
  const long n = counting.Stop();
  delete v;
  EXPECT_GE(n, 2) << "counted by " << test::AllocCounterMethod();
}

void RunSteps(SearchMode mode, DetectorMode det) {
  const RobotDescription robot = test::TestRobot();
  EstimatorConfig cfg = test::TestConfig();
  cfg.localisation.search = mode;
  cfg.detector.mode = det;
  cfg.detector.eps_force_n = 1e-3;  // every leg in stance: the 4-leg localisation path
  cfg.detector.eps_tau_beta_nm = 1e-4;
  cfg.detector.final_eps_force_n = 1e-3;  // the final detector has its own thresholds
  cfg.detector.final_eps_tau_beta_nm = 1e-4;
  const DynamicsModel model = MakeDynamicsModel(robot);
  test::ModelSim sim(robot, model);
  sim.q = test::NominalPose();
  test::ExternalForce ext;
  ext.f_W = {3.0, 0.0, 40.0};
  std::vector<SensorSample> samples;
  std::mt19937 rng(7);
  for (int k = 0; k < 60; ++k) {
    VecQ tau = VecQ::Zero();
    samples.push_back(sim.Sample(k, k * 1e-3, tau, &ext, &rng, 1.0));
    sim.Advance(
        k * 1e-3, 1e-3, 10, [](double, const VecQ&, const VecQ&) { return VecQ::Zero().eval(); },
        &ext);
  }
  samples[30].motor_torque_nm[3] = std::nan("");  // the bad-input path too
  Estimator est(robot, cfg);
  ContactEstimate out;
  est.Step(samples[0], &out);  // first sample outside the counted region (initialisation)
  AllocCount counting;
  int stance4 = 0;
  for (size_t k = 1; k < samples.size(); ++k) {
    est.Step(samples[k], &out);
    int n = 0;
    for (const auto& l : out.legs) n += l.state == ContactState::kStance;
    stance4 += n == 4;
  }
  est.Reset();
  est.Step(samples[1], &out);
  EXPECT_EQ(counting.Stop(), 0) << "counted by " << test::AllocCounterMethod();
  EXPECT_GT(stance4, 10);
}

TEST(EstimatorAlloc, StepDoesNotAllocateFast) { RunSteps(SearchMode::kFast, DetectorMode::kFinal); }
TEST(EstimatorAlloc, StepDoesNotAllocatePaper) {
  RunSteps(SearchMode::kFast, DetectorMode::kPaper);
}

// Wheel-mode fallback path (every linkage at the theta0 stop, body carrying the weight).
TEST(EstimatorAlloc, StepDoesNotAllocateWheelStopFallback) {
  const RobotDescription robot = test::TestRobot();
  EstimatorConfig cfg = test::TestConfig();
  cfg.detector.mode = DetectorMode::kFinal;
  cfg.detector.stop_weight_fraction = 0.5;
  Estimator est(robot, cfg);
  ContactEstimate out;
  SensorSample s{};
  s.q_WB = {1.0, 0.0, 0.0, 0.0};
  s.accel_B = {0.0, 0.0, 9.81};
  est.Step(s, &out);
  AllocCount counting;
  for (int k = 1; k < 100; ++k) {
    s.seq = k;
    s.stamp_s = k * 1e-3;
    est.Step(s, &out);
  }
  EXPECT_EQ(counting.Stop(), 0) << "counted by " << test::AllocCounterMethod();
  int n = 0;
  for (const auto& l : out.legs) n += l.state == ContactState::kStance;
  EXPECT_EQ(n, 4);  // the fallback path ran
}

}  // namespace
}  // namespace legwheel
