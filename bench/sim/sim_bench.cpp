// sim_bench: real-time factor and loop-closure error of the full-robot simulation for a few
// solver settings side by side. Cases: standing (theta = 100 deg, 4 legs on flat ground), a
// fast theta sweep 17 -> 160 deg in 0.3 s on every leg with the body held in the air, the
// gaits walk, hybrid, trot, climb (stairs) and wheel (on the theta0 stop, rolling), "roll"
// (the rolling unit test's scripted wheel-mode roll at 2 rad/s, with its normal-force ripple)
// and "energy" (the energy test's suspended leg, motors off, released at --energy-amplitude).
// Real-time factors come from this thread's CPU time (the machine is shared, wall time would
// measure the neighbours); --repeat N keeps the fastest of N runs per case.
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "legwheel/cli_checks.hpp"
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
  int min_iterations = 0;     // 0: = iterations (fixed count)
  int wheel_iterations = -1;  // -1: keep the config's
  double wheel_warm = -1.0;   // -1: keep the config's
  int stop_solver = -1;       // -1: keep the config's, 0: PGS, 1: Dantzig
  int solver = -1;            // -1: keep the config's, 0: PGS, 1: Dantzig, 2: adaptive
};

double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double g_energy_amplitude_rad = 70.0 * M_PI / 180.0;

struct Result {
  double us_per_tick = 0, rtf = 0, closure_max = 0, closure_mean = 0, force_ratio = 0, drift = 0;
  double ripple = 0;  // wheel/roll: worst leg max |Fn - mean| / mean after the start-up
  int lost = 0;       // wheel/roll: leg-ticks without contact after the start-up
  double points = 0;  // mean contact points per leg in contact
  double energy_band = 0, theta_lo = 10, theta_hi = 0;  // energy: (max - min) / swing scale
  double energy_drift = 0;                              // energy: (E(end) - E(0)) / swing scale
  bool fell = false;
};

// Source of one case; the sweep and roll cases are scripted, the others the shipped gaits.
std::unique_ptr<gaits::CommandSource> MakeSource(const RobotDescription& robot, sim::SimConfig* cfg,
                                                 const std::string& c) {
  if (c == "sweep") {
    cfg->physics.fixed_body = true;
    gaits::InitialPose pose;
    for (auto& l : pose.legs) l = {robot.theta_min + 0.02, 0.0};
    pose.body_height_m = 1.0;
    const double t0 = robot.theta_min + 0.02, t1 = robot.theta_max;
    return std::make_unique<sim::ScriptedSource>(
        "sweep", robot, pose, [t0, t1](double t, std::array<LegAngles, kNumLegs>* legs) {
          // 0.3 s up, 0.3 s down, repeated (smooth cosine profile).
          const double ph = std::fmod(t, 0.6) / 0.3;
          const double s =
              ph < 1.0 ? 0.5 - 0.5 * std::cos(M_PI * ph) : 0.5 + 0.5 * std::cos(M_PI * (ph - 1.0));
          for (auto& l : *legs) l = {t0 + (t1 - t0) * s, 0.0};
        });
  }
  if (c == "energy") {  // SimEnergy: motors off, body fixed, leg released at beta = amplitude
    cfg->physics.fixed_body = true;
    cfg->motor.enabled = false;
    gaits::InitialPose pose;
    for (auto& l : pose.legs) l = {robot.theta_max, g_energy_amplitude_rad};
    pose.body_height_m = 1.0;
    return std::make_unique<sim::ScriptedSource>("energy", robot, pose,
                                                 [](double, std::array<LegAngles, kNumLegs>*) {});
  }
  if (c == "roll") {  // the same roll as SimRolling.WheelModeRollsWithSmoothForceAndContact
    const double rho = robot.linkage.R + robot.linkage.r, omega = 2.0, t_ramp = 0.5;
    gaits::InitialPose pose;
    for (auto& l : pose.legs) l = {robot.theta_min, 0.0};
    pose.body_height_m = rho;
    const double th = robot.theta_min;
    return std::make_unique<sim::ScriptedSource>(
        "roll", robot, pose,
        [th, omega, t_ramp](double t, std::array<LegAngles, kNumLegs>* legs) {
          const double b = t < t_ramp ? -omega * t * t / (2 * t_ramp) : -omega * (t - 0.5 * t_ramp);
          for (auto& l : *legs) l = {th, b};
        },
        omega * rho);
  }
  gaits::GaitOptions opt;
  if (c == "climb_toe") {
    cfg->terrain.type = sim::TerrainType::kStairs;
    opt.stair_height_m = cfg->terrain.stairs.height_m;
    opt.stair_depth_m = cfg->terrain.stairs.depth_m;
    opt.stair_start_x_m = cfg->terrain.stairs.start_x_m;
  }
  return gaits::CreateCommandSource(c, robot, opt);
}

Result Run(const RobotDescription& robot, sim::SimConfig cfg, const std::string& c,
           double duration_s) {
  std::unique_ptr<gaits::CommandSource> src = MakeSource(robot, &cfg, c);
  sim::SimRunner runner(robot, cfg, std::move(src));
  const long ticks = std::lround(duration_s * cfg.physics.control_rate_hz);
  // Force statistics after the start-up (roll: the unit test's 1.5 s; gaits: 2 s).
  const long settle = c == "roll" ? 1500 : c == "stand" ? ticks / 5 : 2000;
  Result r;
  double fn = 0, ce = 0, x0 = 0, z0 = 0, cpu = 0, points_sum = 0;
  long points_n = 0;
  std::array<std::vector<double>, kNumLegs> fn_leg;
  for (auto& v : fn_leg) v.reserve(ticks);
  const double e0 = runner.simulation().LegEnergyJ(0);
  double e_min = e0, e_max = e0, e_last = e0;
  for (long k = 0; k < ticks; ++k) {
    const double a = CpuSeconds();
    const sim::TickOutput& out = runner.Tick();
    cpu += CpuSeconds() - a;
    double f = 0;
    for (const auto& l : out.truth.legs) {
      f += l.normal_force_n;
      if (l.num_points > 0) {
        points_sum += l.num_points;
        ++points_n;
      }
    }
    fn += f;
    const double e = runner.simulation().ClosureErrorM();
    ce += e;
    r.closure_max = std::max(r.closure_max, e);
    if (k == ticks / 5) {
      x0 = out.truth.p_WB[0];
      z0 = out.truth.p_WB[2];
    }
    if (k == ticks - 1) r.drift = std::hypot(out.truth.p_WB[0] - x0, out.truth.p_WB[2] - z0);
    if (k >= settle && (c == "wheel" || c == "roll")) {
      for (int leg = 0; leg < kNumLegs; ++leg) {
        if (out.truth.legs[leg].contact)
          fn_leg[leg].push_back(out.truth.legs[leg].normal_force_n);
        else
          ++r.lost;
      }
    }
    if (c != "sweep" && c != "energy" && out.truth.p_WB[2] < cfg.truth.fall_height_m) r.fell = true;
    if (c == "energy") {
      const double e = runner.simulation().LegEnergyJ(0);
      e_min = std::min(e_min, e);
      e_max = std::max(e_max, e);
      e_last = e;
      r.theta_lo = std::min(r.theta_lo, out.truth.theta_rad[0]);
      r.theta_hi = std::max(r.theta_hi, out.truth.theta_rad[0]);
    }
  }
  for (const auto& v : fn_leg) {
    if (v.empty()) continue;
    double mean = 0;
    for (double f : v) mean += f;
    mean /= v.size();
    double dev = 0;
    for (double f : v) dev = std::max(dev, std::abs(f - mean));
    r.ripple = std::max(r.ripple, dev / mean);
  }
  // The unit test's scale: m g 0.18 m (1 - cos amplitude), the energy the swing converts.
  const double swing =
      robot.LegMass() * robot.gravity_mps2 * 0.18 * (1 - std::cos(g_energy_amplitude_rad));
  r.energy_band = (e_max - e_min) / swing;
  r.energy_drift = (e_last - e0) / swing;
  r.points = points_n ? points_sum / points_n : 0.0;
  r.us_per_tick = cpu / ticks * 1e6;
  r.rtf = duration_s / cpu;
  r.closure_mean = ce / ticks;
  r.force_ratio = fn / ticks / runner.simulation().TotalWeightN();
  return r;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sim_bench: solver settings side by side"};
  double duration = 3.0;
  int repeat = 1;
  std::string sim_path = DefaultConfigPath("sim.yaml");
  std::string cases_arg = "stand,sweep,walk,hybrid,trot,climb_toe,wheel,roll,energy";
  std::string variants_arg = "default";
  app.add_option("--duration", duration,
                 "sim seconds per case (sweep: at most 1.2 s; roll: at least 5.5 s; climb: at "
                 "least 30 s, the stairs start at ~10 s; energy: 2 s)")
      ->check(cli::FiniteRange(0.001, 1e4));
  app.add_option("--sim-config", sim_path, "base simulation YAML");
  app.add_option("--cases", cases_arg,
                 "comma list of stand,sweep,walk,hybrid,trot,climb_toe,wheel,roll,energy");
  app.add_option("--variants", variants_arg, "comma list of variant names, 'default' or 'all'");
  double amp_deg = 70.0;
  app.add_option("--energy-amplitude", amp_deg, "energy case: release angle beta, deg")
      ->check(cli::FiniteRange(1.0, 120.0));
  app.add_option("--repeat", repeat, "runs per case; the fastest CPU time is shown")
      ->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);
  g_energy_amplitude_rad = amp_deg * M_PI / 180.0;
  const RobotDescription robot = LoadRobotDescription(DefaultConfigPath("robot.yaml"));
  const sim::SimConfig base = sim::LoadSimConfig(sim_path);
  const sim::PhysicsConfig& p = base.physics;
  const std::vector<Variant> all = {
      {"default", p.solver_iterations, p.substeps, p.erp_closure, p.warmstart,
       p.two_friction_directions, p.erp_friction, p.erp_contact, p.residual_threshold_ns,
       p.friction_warmstart, p.min_solver_iterations},
      {"it10", 10, 1, 0.9, 0.85, true},
      {"it20", 20, 1, 0.9, 0.85, true},
      {"it50", 50, 1, 0.9, 0.85, true},
      {"it20-no-warm", 20, 1, 0.9, 0.0, true},
      {"it20-warm1", 20, 1, 0.9, 1.0, true},
      {"it20-erp0.5", 20, 1, 0.5, 0.85, true},
      {"it20-1fric", 20, 1, 0.9, 0.85, false},
      {"it10-2sub", 10, 1 * 2, 0.9, 0.85, true},
      {"it10-fwarm.85", 10, 1, 0.9, 0.85, true, 0.2, 0.2, 0.0, 0.85},
      {"adapt10..20", 20, 1, 0.9, 0.85, true, 0.2, 0.2, 0.0, 0.0, 10},
      {"adapt8..20", 20, 1, 0.9, 0.85, true, 0.2, 0.2, 0.0, 0.0, 8},
      {"adapt10..30", 30, 1, 0.9, 0.85, true, 0.2, 0.2, 0.0, 0.0, 10},
      {"wheel-pgs80", p.solver_iterations, 1, p.erp_closure, p.warmstart, p.two_friction_directions,
       p.erp_friction, p.erp_contact, 0.0, p.friction_warmstart, p.min_solver_iterations, 80, 0.2,
       0},
      {"wheel-pgs40", p.solver_iterations, 1, p.erp_closure, p.warmstart, p.two_friction_directions,
       p.erp_friction, p.erp_contact, 0.0, p.friction_warmstart, p.min_solver_iterations, 40, 0.2,
       0},
      {"wheel-dantzig", p.solver_iterations, 1, p.erp_closure, p.warmstart,
       p.two_friction_directions, p.erp_friction, p.erp_contact, 0.0, p.friction_warmstart,
       p.min_solver_iterations, -1, -1.0, 1},
      {"dantzig", p.solver_iterations, 1, p.erp_closure, p.warmstart, p.two_friction_directions,
       p.erp_friction, p.erp_contact, 0.0, p.friction_warmstart, p.min_solver_iterations, -1, -1.0,
       1, 1},
      {"adaptive-dz", p.solver_iterations, 1, p.erp_closure, p.warmstart, p.two_friction_directions,
       p.erp_friction, p.erp_contact, 0.0, p.friction_warmstart, p.min_solver_iterations, -1, -1.0,
       1, 2},
      {"pgs", p.solver_iterations, 1, p.erp_closure, p.warmstart, p.two_friction_directions,
       p.erp_friction, p.erp_contact, 0.0, p.friction_warmstart, p.min_solver_iterations, -1, -1.0,
       1, 0},
  };
  std::vector<const Variant*> variants;
  for (const std::string& name : Split(variants_arg)) {
    bool found = false;
    for (const Variant& v : all) {
      if (name == "all" || v.name == name) {
        variants.push_back(&v);
        found = true;
      }
    }
    if (!found) {
      std::fprintf(stderr, "sim_bench: unknown variant '%s'; known:", name.c_str());
      for (const Variant& v : all) std::fprintf(stderr, " %s", v.name.c_str());
      std::fprintf(stderr, "\n");
      return 2;
    }
  }
  const std::vector<std::string> cases = Split(cases_arg);
  for (const std::string& c : cases) {
    static const std::vector<std::string> known = {"stand",     "sweep", "walk", "hybrid", "trot",
                                                   "climb_toe", "wheel", "roll", "energy"};
    if (std::find(known.begin(), known.end(), c) == known.end()) {
      std::fprintf(stderr, "sim_bench: unknown case '%s'\n", c.c_str());
      return 2;
    }
  }
  std::printf(
      "sim_bench: %s, %.1f s per case (sweep <= 1.2 s, roll >= 5.5 s, climb_toe >= 30 s, energy 2 "
      "s), "
      "fastest of %d; "
      "us/tick and RTF from this thread's CPU time; closure errors in um; pts: mean contact points "
      "per touching leg\n",
      sim_path.c_str(), duration, repeat);
  std::printf("%-14s %-7s %8s %6s %9s %9s %5s %s\n", "variant", "case", "us/tick", "RTF",
              "clos.max", "clos.avg", "pts", "extra");
  for (const Variant* v : variants) {
    sim::SimConfig cfg = base;
    cfg.physics.solver_iterations = v->iterations;
    cfg.physics.substeps = v->substeps;
    cfg.physics.erp_closure = v->erp_closure;
    cfg.physics.warmstart = v->warmstart;
    cfg.physics.two_friction_directions = v->two_friction;
    cfg.physics.erp_friction = v->erp_friction;
    cfg.physics.erp_contact = v->erp_contact;
    cfg.physics.residual_threshold_ns = v->residual;
    cfg.physics.friction_warmstart = v->friction_warm;
    cfg.physics.min_solver_iterations = v->min_iterations > 0 ? v->min_iterations : v->iterations;
    if (v->wheel_iterations >= 0) cfg.physics.wheel_solver_iterations = v->wheel_iterations;
    if (v->wheel_warm >= 0.0) cfg.physics.wheel_warmstart = v->wheel_warm;
    if (v->solver >= 0) {
      cfg.physics.solver = v->solver == 1   ? sim::SolverKind::kDantzig
                           : v->solver == 2 ? sim::SolverKind::kAdaptive
                                            : sim::SolverKind::kPgs;
    }
    if (v->stop_solver >= 0)
      cfg.physics.stop_solver = v->stop_solver ? sim::SolverKind::kDantzig : sim::SolverKind::kPgs;
    for (const std::string& c : cases) {
      const double d = c == "sweep"       ? std::min(duration, 1.2)
                       : c == "energy"    ? 2.0
                       : c == "climb_toe" ? std::max(duration, 30.0)
                       : c == "roll"      ? std::max(duration, 5.5)
                                          : duration;
      Result best;
      for (int k = 0; k < repeat; ++k) {
        const Result r = Run(robot, cfg, c, d);
        if (k == 0 || r.us_per_tick < best.us_per_tick) best = r;
      }
      char extra[128] = "";
      if (c == "stand") {
        std::snprintf(extra, sizeof extra, "Fn/W %.4f drift %.2f mm", best.force_ratio,
                      best.drift * 1e3);
      } else if (c == "wheel" || c == "roll") {
        std::snprintf(extra, sizeof extra, "ripple %.1f %% lost %d%s", best.ripple * 100, best.lost,
                      best.fell ? " FELL" : "");
      } else if (c == "energy") {
        std::snprintf(extra, sizeof extra,
                      "energy band %.2f %%, end-start %+.2f %% of swing, theta %.1f..%.1f deg",
                      best.energy_band * 100, best.energy_drift * 100, best.theta_lo * 180 / M_PI,
                      best.theta_hi * 180 / M_PI);
      } else if (best.fell) {
        std::snprintf(extra, sizeof extra, "FELL");
      }
      std::printf("%-14s %-7s %8.1f %6.2f %9.1f %9.1f %5.2f %s\n", v->name.c_str(), c.c_str(),
                  best.us_per_tick, best.rtf, best.closure_max * 1e6, best.closure_mean * 1e6,
                  best.points, extra);
      std::fflush(stdout);
    }
  }
  return 0;
}
