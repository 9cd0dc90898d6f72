// sim_bench: real-time factor and loop-closure error of the full-robot simulation for a few
// solver settings side by side: standing (theta = 100 deg, 4 legs on flat ground) and a fast
// theta sweep 17 -> 160 deg in 0.3 s on every leg with the body held in the air, and the trot
// gait on flat ground.
#include <CLI/CLI.hpp>

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "legwheel/sim/scripted_source.hpp"
#include "legwheel/sim/sim_config.hpp"
#include "legwheel/sim/simulation.hpp"

namespace {

using namespace legwheel;

struct Variant {
  std::string name;
  int iterations;
  int substeps;
  double erp_closure;
  double warmstart;
  bool two_friction;
  double erp_friction = 0.2;
  double erp_contact = 0.2;
  double residual = 0.0;
  double friction_warm = 0.0;
  int min_iterations = 0;  // 0: = iterations (fixed count)
};

// CPU time of this thread: the machine is shared, wall time would measure the neighbours.
double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Result {
  double us_per_tick = 0, rtf = 0, closure_max = 0, closure_mean = 0, force_ratio = 0, drift = 0;
};

enum class Case { kStand, kSweep, kTrot };

Result Run(const RobotDescription& robot, sim::SimConfig cfg, Case c, double duration_s) {
  std::unique_ptr<gaits::CommandSource> src;
  if (c == Case::kSweep) {
    cfg.physics.fixed_body = true;
    gaits::InitialPose pose;
    for (auto& l : pose.legs) l = {robot.theta_min + 0.02, 0.0};
    pose.body_height_m = 1.0;
    const double t0 = robot.theta_min + 0.02, t1 = robot.theta_max;
    src = std::make_unique<sim::ScriptedSource>(
        "sweep", robot, pose, [t0, t1](double t, std::array<LegAngles, kNumLegs>* legs) {
          // 0.3 s up, 0.3 s down, repeated (smooth cosine profile).
          const double ph = std::fmod(t, 0.6) / 0.3;
          const double s = ph < 1.0 ? 0.5 - 0.5 * std::cos(M_PI * ph) : 0.5 + 0.5 * std::cos(M_PI * (ph - 1.0));
          for (auto& l : *legs) l = {t0 + (t1 - t0) * s, 0.0};
        });
  } else {
    src = gaits::CreateCommandSource(c == Case::kTrot ? "trot" : "stand", robot);
  }
  sim::SimRunner runner(robot, cfg, std::move(src));
  const long ticks = std::lround(duration_s * cfg.physics.control_rate_hz);
  Result r;
  double fn = 0, ce = 0, x0 = 0, z0 = 0;
  double wall = 0;
  for (long k = 0; k < ticks; ++k) {
    const double a = CpuSeconds();
    const sim::TickOutput& out = runner.Tick();
    wall += CpuSeconds() - a;
    double f = 0;
    for (const auto& l : out.truth.legs) f += l.normal_force_n;
    fn += f;
    const double e = runner.simulation().ClosureErrorM();
    ce += e;
    r.closure_max = std::max(r.closure_max, e);
    if (k == ticks / 5) { x0 = out.truth.p_WB[0]; z0 = out.truth.p_WB[2]; }
    if (k == ticks - 1) r.drift = std::hypot(out.truth.p_WB[0] - x0, out.truth.p_WB[2] - z0);
  }
  r.us_per_tick = wall / ticks * 1e6;
  r.rtf = duration_s / wall;
  r.closure_mean = ce / ticks;
  r.force_ratio = fn / ticks / runner.simulation().TotalWeightN();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sim_bench: solver settings side by side"};
  double duration = 3.0;
  std::string sim_path = DefaultConfigPath("sim.yaml");
  app.add_option("--duration", duration, "sim seconds per case");
  app.add_option("--sim-config", sim_path, "base simulation YAML");
  CLI11_PARSE(app, argc, argv);
  const RobotDescription robot = LoadRobotDescription(DefaultConfigPath("robot.yaml"));
  const sim::SimConfig base = sim::LoadSimConfig(sim_path);
  const std::vector<Variant> variants = {
      {"it10", 10, 1, 0.9, 0.85, true},
      {"it20", 20, 1, 0.9, 0.85, true},
      {"it50", 50, 1, 0.9, 0.85, true},
      {"it20 no-warm", 20, 1, 0.9, 0.0, true},
      {"it20 warm1", 20, 1, 0.9, 1.0, true},
      {"it20 erp0.5", 20, 1, 0.5, 0.85, true},
      {"it20 1fric", 20, 1, 0.9, 0.85, false},
      {"it10 2sub", 10, 2, 0.9, 0.85, true},
      {"it10 fwarm.85", 10, 1, 0.9, 0.85, true, 0.2, 0.2, 0.0, 0.85},
      {"adapt 10..20 *", 20, 1, 0.9, 0.85, true, 0.2, 0.2, 0.0, 0.0, 10},
      {"adapt 8..20", 20, 1, 0.9, 0.85, true, 0.2, 0.2, 0.0, 0.0, 8},
      {"adapt 10..30", 30, 1, 0.9, 0.85, true, 0.2, 0.2, 0.0, 0.0, 10},
  };
  std::printf("%-15s| %-35s| %-27s| %-27s\n", "", "stand (flat, theta 100 deg)",
              "sweep 17-160 deg/0.3 s, air", "trot (flat)");
  std::printf("%-15s| %7s %5s %8s %8s %6s| %7s %5s %12s| %7s %5s %12s\n", "variant", "us/tick",
              "RTF", "clos.max", "clos.avg", "Fn/W", "us/tick", "RTF", "clos.max/avg", "us/tick",
              "RTF", "clos.max/avg");
  std::printf("(* = config/sim.yaml default; us/tick and RTF from this thread's CPU time; dt = 1 ms / substeps; closure"
              " errors in um)\n");
  for (const Variant& v : variants) {
    sim::SimConfig cfg = base;
    cfg.physics.solver_iterations = v.iterations;
    cfg.physics.substeps = v.substeps;
    cfg.physics.erp_closure = v.erp_closure;
    cfg.physics.warmstart = v.warmstart;
    cfg.physics.two_friction_directions = v.two_friction;
    cfg.physics.erp_friction = v.erp_friction;
    cfg.physics.erp_contact = v.erp_contact;
    cfg.physics.residual_threshold_ns = v.residual;
    cfg.physics.friction_warmstart = v.friction_warm;
    cfg.physics.min_solver_iterations = v.min_iterations > 0 ? v.min_iterations : v.iterations;
    const Result s = Run(robot, cfg, Case::kStand, duration);
    const Result w = Run(robot, cfg, Case::kSweep, std::min(duration, 1.2));
    const Result t = Run(robot, cfg, Case::kTrot, duration);
    std::printf("%-15s| %7.1f %5.1f %8.1f %8.1f %6.4f| %7.1f %5.1f %5.0f / %4.1f| %7.1f %5.1f %5.0f / %4.1f\n",
                v.name.c_str(), s.us_per_tick, s.rtf, s.closure_max * 1e6, s.closure_mean * 1e6,
                s.force_ratio, w.us_per_tick, w.rtf, w.closure_max * 1e6, w.closure_mean * 1e6,
                t.us_per_tick, t.rtf, t.closure_max * 1e6, t.closure_mean * 1e6);
  }
  return 0;
}
