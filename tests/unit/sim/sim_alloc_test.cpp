// The 1 kHz step allocates nothing after start-up: malloc is interposed and counted while the
// simulation ticks (Bullet allocates through malloc, C++ through operator new -> malloc).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <vector>

#include "legwheel/sim/simulation.hpp"
#include "sim_test_util.hpp"

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* __libc_memalign(size_t, size_t);

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocs{0};
}  // namespace

extern "C" void* malloc(size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t a, size_t b) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_realloc(p, n);
}

namespace legwheel::sim {
namespace {

TEST(SimAllocation, CounterSeesAllocations) {
  g_allocs = 0;
  g_counting = true;
  std::vector<int>* v = new std::vector<int>(100);
  void* p = std::malloc(64);
  g_counting = false;
  std::free(p);
  delete v;
  EXPECT_GE(g_allocs.load(), 3);
}

TEST(SimAllocation, TickAllocatesNothingAfterWarmUp) {
  const RobotDescription& robot = test::Robot();
  for (const char* scenario : {"stand", "trot", "wheel"}) {
    SimRunner runner(robot, test::Config(), gaits::CreateCommandSource(scenario, robot));
    for (int k = 0; k < 1000; ++k) runner.Tick();  // contacts made, arrays at full size
    g_allocs = 0;
    g_counting = true;
    for (int k = 0; k < 2000; ++k) runner.Tick();
    g_counting = false;
    EXPECT_EQ(g_allocs.load(), 0) << scenario;
  }
}

}  // namespace
}  // namespace legwheel::sim
