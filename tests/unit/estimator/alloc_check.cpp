// The estimator step allocates no heap memory after initialisation: this binary replaces the
// global operator new/delete and malloc/calloc/realloc with counting versions.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "legwheel/estimator/estimator.hpp"
#include "model_sim.hpp"
#include "test_common.hpp"

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace {
std::atomic<long> g_allocs{0};
std::atomic<bool> g_counting{false};
inline void Count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocs.fetch_add(1);
}
}  // namespace

extern "C" void* malloc(size_t n) {
  Count();
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t a, size_t b) {
  Count();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
  Count();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }

void* operator new(size_t n) {
  Count();
  void* p = __libc_malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](size_t n) { return operator new(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  Count();
  return __libc_malloc(n ? n : 1);
}
void* operator new[](size_t n, const std::nothrow_t&) noexcept {
  Count();
  return __libc_malloc(n ? n : 1);
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t) noexcept { __libc_free(p); }

namespace legwheel {
namespace {

TEST(EstimatorAlloc, CounterWorks) {
  g_allocs = 0;
  g_counting = true;
  auto* v = new std::vector<int>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocs.load(), 2);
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
  g_allocs = 0;
  g_counting = true;
  int stance4 = 0;
  for (size_t k = 1; k < samples.size(); ++k) {
    est.Step(samples[k], &out);
    int n = 0;
    for (const auto& l : out.legs) n += l.state == ContactState::kStance;
    stance4 += n == 4;
  }
  est.Reset();
  est.Step(samples[1], &out);
  g_counting = false;
  EXPECT_EQ(g_allocs.load(), 0);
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
  g_allocs = 0;
  g_counting = true;
  for (int k = 1; k < 100; ++k) {
    s.seq = k;
    s.stamp_s = k * 1e-3;
    est.Step(s, &out);
  }
  g_counting = false;
  EXPECT_EQ(g_allocs.load(), 0);
  int n = 0;
  for (const auto& l : out.legs) n += l.state == ContactState::kStance;
  EXPECT_EQ(n, 4);  // the fallback path ran
}

}  // namespace
}  // namespace legwheel
