// The 1 kHz paths of the transport do no C++ heap allocation per sample: SimBridge::Publish,
// PollEstimates, WaitForEstimate, EstimatorLink::NextSample / Publish, the conversions, the
// validation and the statistics. (Cyclone itself, a C library, mallocs a serialised sample per
// write inside dds_write; that is not counted here and is outside our control.)
// Global operator new is replaced in this executable only, counting while armed. Under TSan
// the sanitizer runtime owns operator new (a second definition does not link), so there the
// paths still run (for the race checks) and each test ends skipped with the reason; the counts
// are checked in the normal and ASan builds.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>

#include "../dds_test_env.hpp"
#include "../test_samples.hpp"
#include "legwheel/transport/estimator_link.hpp"
#include "legwheel/transport/latency_stats.hpp"
#include "legwheel/transport/sample_validation.hpp"
#include "legwheel/transport/sim_bridge.hpp"

#if defined(__SANITIZE_THREAD__)
#define LEGWHEEL_NEW_OWNED_BY_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define LEGWHEEL_NEW_OWNED_BY_SANITIZER 1
#endif
#endif

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_news{0};
}  // namespace

#ifdef LEGWHEEL_NEW_OWNED_BY_SANITIZER
// Ends a test whose path has run but whose count cannot be taken in this build.
#define LEGWHEEL_SKIP_COUNT_UNDER_SANITIZER() \
  GTEST_SKIP() << "operator new belongs to the TSan runtime here; counted in the normal build"
#else
#define LEGWHEEL_SKIP_COUNT_UNDER_SANITIZER() (void)0
void* operator new(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace legwheel::transport {
namespace {

struct Armed {
  Armed() {
    g_news = 0;
    g_armed = true;
  }
  ~Armed() { g_armed = false; }
  long count() const { return g_news.load(); }
};

TEST(NoAlloc, TheGuardCounts) {
  Armed armed;
  void* p = ::operator new(sizeof(int));  // a direct call: not elided like a new-expression
  ::operator delete(p);
  LEGWHEEL_SKIP_COUNT_UNDER_SANITIZER();
  EXPECT_EQ(armed.count(), 1);
}

TEST(NoAlloc, ValidationAndStatistics) {
  const SensorSample s = test::MakeSample(1);
  LatencyHistogram h;
  RateLimiter limiter(1.0);
  uint64_t suppressed = 0;
  Armed armed;
  for (int i = 0; i < 1000; ++i) {
    EXPECT_TRUE(ValidateSample(s, SampleLimits{}).ok);
    h.Add(i * 0.7);
    limiter.Allow(std::chrono::steady_clock::now(), &suppressed);
  }
  (void)h.Summary();
  LEGWHEEL_SKIP_COUNT_UNDER_SANITIZER();
  EXPECT_EQ(armed.count(), 0);
}

TEST(NoAlloc, LockstepRoundTripsOverDds) {
  test::UseLoopbackDds();
  TransportOptions options;
  options.domain_id = test::UniqueDomainId(400);
  options.ns = "unit_no_alloc";
  SimBridge bridge(options);
  EstimatorLink link(options, SampleLimits{});
  ASSERT_TRUE(bridge.WaitForEstimator(5.0));
  std::vector<SensorSample> samples;
  for (uint64_t k = 0; k < 300; ++k) samples.push_back(test::MakeSample(k));
  const GroundTruth truth = test::MakeTruth(0);
  ContactEstimate answer = test::MakeEstimate(0);
  ContactEstimate got[8];
  SensorSample in;
  // Warm up (first-use allocations of Cyclone's C++-free internals, spdlog, etc.).
  for (uint64_t k = 0; k < 20; ++k) {
    bridge.Publish(samples[k], truth);
    ASSERT_NE(link.NextSample(1.0, &in), SampleEvent::kTimeout);
    answer.seq = in.seq;
    link.Publish(answer);
    ASSERT_TRUE(bridge.WaitForEstimate(k, 1.0, got));
  }
  Armed armed;
  for (uint64_t k = 20; k < 300; ++k) {
    bridge.Publish(samples[k], truth);
    ASSERT_EQ(link.NextSample(1.0, &in), SampleEvent::kSample);
    answer.seq = in.seq;
    link.Publish(answer);
    ASSERT_TRUE(bridge.WaitForEstimate(k, 1.0, got));
    bridge.PollEstimates(got, 8);
  }
  LEGWHEEL_SKIP_COUNT_UNDER_SANITIZER();
  EXPECT_EQ(armed.count(), 0) << "C++ heap allocations on the per-sample path";
}

}  // namespace
}  // namespace legwheel::transport
