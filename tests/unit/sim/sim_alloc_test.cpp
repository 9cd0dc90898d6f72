// The 1 kHz step allocates nothing after start-up: malloc is counted while the simulation ticks
// (Bullet allocates through malloc, C++ through operator new -> malloc), through
// tests/unit/alloc_counter.hpp (a malloc replacement, or the sanitizers' allocation hook).
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "../alloc_counter.hpp"
#include "legwheel/sim/command_variation.hpp"
#include "legwheel/sim/simulation.hpp"
#include "sim_test_util.hpp"

namespace legwheel::sim {
namespace {

// Where the allocations go, so that no compiler may elide them (clang drops an unused new).
void* volatile g_sink = nullptr;

TEST(SimAllocation, CounterSeesAllocations) {
  legwheel::test::AllocCount counting;
  std::vector<int>* v = new std::vector<int>(100);
  g_sink = v;
  g_sink = v->data();
  void* p = std::malloc(64);
  g_sink = p;
  const long n = counting.Stop();
  std::free(p);
  delete v;
  EXPECT_GE(n, 3) << "counted by " << legwheel::test::AllocCounterMethod();
}

TEST(SimAllocation, TickAllocatesNothingAfterWarmUp) {
  const RobotDescription& robot = test::Robot();
  for (const char* scenario : {"stand", "trot", "wheel"}) {
    SimRunner runner(robot, test::Config(), gaits::CreateCommandSource(scenario, robot));
    for (int k = 0; k < 1000; ++k) runner.Tick();  // contacts made, arrays at full size
    legwheel::test::AllocCount counting;
    for (int k = 0; k < 2000; ++k) runner.Tick();
    EXPECT_EQ(counting.Stop(), 0) << scenario << ", counted by "
                                  << legwheel::test::AllocCounterMethod();
  }
}

TEST(SimAllocation, TickWithEveryConditionAllocatesNothingAfterWarmUp) {
  // Rough ground, a payload, joint friction and the motion variation on the trot.
  const RobotDescription& robot = test::Robot();
  SimConfig cfg = test::Config();
  cfg.terrain.rough.rms_m = 0.02;
  cfg.payload.mass_kg = 4.0;
  cfg.motor.joint_coulomb_nm = 0.2;
  cfg.motor.joint_viscous_nms = 0.02;
  cfg.motion_variation.rate_amplitude = 0.1;
  SimRunner runner(robot, cfg,
                   WithMotionVariation(gaits::CreateCommandSource("trot", robot),
                                       cfg.motion_variation, cfg.noise.seed));
  for (int k = 0; k < 3000; ++k) runner.Tick();  // onto the rough ground
  legwheel::test::AllocCount counting;
  for (int k = 0; k < 2000; ++k) runner.Tick();
  EXPECT_EQ(counting.Stop(), 0) << "counted by " << legwheel::test::AllocCounterMethod();
}

}  // namespace
}  // namespace legwheel::sim
