// Physical checks of the full-robot Bullet simulation. Each test runs the real
// simulation; none of them mocks the physics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "legwheel/rim.hpp"
#include "legwheel/sim/scripted_source.hpp"
#include "legwheel/sim/simulation.hpp"
#include "sim_test_util.hpp"

namespace legwheel::sim {
namespace {

using test::Config;
using test::kDeg;
using test::Robot;

gaits::InitialPose UniformPose(double theta, double beta, double height) {
  gaits::InitialPose pose;
  for (auto& l : pose.legs) l = {theta, beta};
  pose.body_height_m = height;
  return pose;
}

// The lowest tyre point of a leg at (theta, beta), hip frame: which segment truly touches flat
// ground, found by brute force over the rim parameterization.
struct Lowest {
  RimSegment segment = RimSegment::kNone;
  double alpha = 0.0, z = std::numeric_limits<double>::infinity();
  double z_other = std::numeric_limits<double>::infinity();  // lowest point of any other segment
};
Lowest LowestPoint(double theta, double beta) {
  const RimGeometry geom = ComputeRimGeometry(Robot().linkage, theta);
  std::array<double, kNumSegments> z_seg;
  std::array<double, kNumSegments> a_seg;
  z_seg.fill(std::numeric_limits<double>::infinity());
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentFrame& f = geom.seg[s];
    for (int k = 0; k <= 2000; ++k) {
      const double a = f.alpha_min + (f.alpha_max - f.alpha_min) * k / 2000.0;
      const double z = EvaluateRimPoint(geom, static_cast<RimSegment>(s), a, beta).p_H.y();
      if (z < z_seg[s]) {
        z_seg[s] = z;
        a_seg[s] = a;
      }
    }
  }
  Lowest out;
  for (int s = 0; s < kNumSegments; ++s) {
    if (z_seg[s] < out.z) {
      out.z = z_seg[s];
      out.segment = static_cast<RimSegment>(s);
      out.alpha = a_seg[s];
    }
  }
  for (int s = 0; s < kNumSegments; ++s) {
    if (s != static_cast<int>(out.segment)) out.z_other = std::min(out.z_other, z_seg[s]);
  }
  return out;
}

// Fast sweep 17 -> 160 deg in 0.3 s (cosine profile) and back, every leg, body held in the air.
TEST(SimLinkage, LoopClosuresHoldDuringFastThetaSweep) {
  SimConfig cfg = Config();
  cfg.physics.fixed_body = true;
  const RobotDescription& robot = Robot();
  const double t0 = robot.theta_min, t1 = robot.theta_max;
  auto src = std::make_unique<ScriptedSource>(
      "sweep", robot, UniformPose(t0, 0.0, 1.0),
      [t0, t1](double t, std::array<LegAngles, kNumLegs>* legs) {
        const double ph = std::min(std::fmod(t, 0.6) / 0.3, 2.0);
        const double s =
            ph < 1.0 ? 0.5 - 0.5 * std::cos(M_PI * ph) : 0.5 + 0.5 * std::cos(M_PI * (ph - 1.0));
        for (auto& l : *legs) l = {t0 + (t1 - t0) * s, 0.0};
      });
  SimRunner runner(robot, cfg, std::move(src));
  double theta_max_seen = 0.0, theta_min_seen = 10.0, worst_fk = 0.0;
  for (int k = 0; k < 1200; ++k) {
    const TickOutput& out = runner.Tick();
    theta_max_seen = std::max(theta_max_seen, out.truth.theta_rad[0]);
    theta_min_seen = std::min(theta_min_seen, out.truth.theta_rad[0]);
    // Joint points of the simulated bars vs the closed-form kinematics at the same motor angles.
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegPoints sim = runner.simulation().SimulatedLegPointsH(leg);
      const LegPoints fk =
          ComputeLegPoints(robot.linkage, out.truth.theta_rad[leg], out.truth.beta_rad[leg]);
      for (int side = 0; side < 2; ++side) {
        const SidePoints& a = sim.side[side];
        const SidePoints& b = fk.side[side];
        for (const auto& [p, q] : {std::pair{a.A, b.A},
                                   {a.B, b.B},
                                   {a.C, b.C},
                                   {a.D, b.D},
                                   {a.E, b.E},
                                   {a.F, b.F},
                                   {a.G, b.G},
                                   {a.H, b.H},
                                   {a.U, b.U},
                                   {a.L, b.L}}) {
          worst_fk = std::max(worst_fk, (p - q).norm());
        }
      }
    }
  }
  EXPECT_GT(theta_max_seen, 155.0 * kDeg) << "the sweep did not reach the top of the range";
  EXPECT_LT(theta_min_seen, 19.0 * kDeg) << "the sweep did not reach wheel mode";
  EXPECT_LT(runner.MaxClosureErrorM(), 1e-4);
  EXPECT_LT(worst_fk, 5e-4) << "simulated joint points disagree with ComputeLegPoints";
  RecordProperty("max_closure_error_um", static_cast<int>(runner.MaxClosureErrorM() * 1e6));
}

// Static poses reached through the motors: simulated joint points vs closed-form kinematics.
TEST(SimLinkage, JointPointsMatchModelKinematics) {
  SimConfig cfg = Config();
  cfg.physics.fixed_body = true;
  const RobotDescription& robot = Robot();
  const std::array<LegAngles, 4> targets = {
      {{30 * kDeg, 0.4}, {70 * kDeg, -0.8}, {120 * kDeg, 1.5}, {155 * kDeg, -2.5}}};
  auto src = std::make_unique<ScriptedSource>(
      "poses", robot, UniformPose(100 * kDeg, 0.0, 1.0),
      [targets](double t, std::array<LegAngles, kNumLegs>* legs) {
        const double s = std::min(t / 0.5, 1.0);
        for (int i = 0; i < kNumLegs; ++i) {
          (*legs)[i] = {100 * kDeg + s * (targets[i].theta_rad - 100 * kDeg),
                        s * targets[i].beta_rad};
        }
      });
  SimRunner runner(robot, cfg, std::move(src));
  for (int k = 0; k < 1000; ++k) runner.Tick();
  const GroundTruth& truth = runner.Tick().truth;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_NEAR(truth.theta_rad[leg], targets[leg].theta_rad, 1 * kDeg) << "leg " << leg;
    const LegPoints sim = runner.simulation().SimulatedLegPointsH(leg);
    const LegPoints fk = ComputeLegPoints(robot.linkage, truth.theta_rad[leg], truth.beta_rad[leg]);
    for (int side = 0; side < 2; ++side) {
      EXPECT_LT((sim.side[side].C - fk.side[side].C).norm(), 5e-4) << "leg " << leg;
      EXPECT_LT((sim.side[side].G - fk.side[side].G).norm(), 5e-4) << "leg " << leg;
      EXPECT_LT((sim.side[side].H - fk.side[side].H).norm(), 5e-4) << "leg " << leg;
      EXPECT_LT((sim.side[side].L - fk.side[side].L).norm(), 5e-4) << "leg " << leg;
      EXPECT_LT((sim.side[side].D - fk.side[side].D).norm(), 5e-4) << "leg " << leg;
    }
  }
}

// Four legs on the ground for 5 s: weight carried by the truth normal forces, no drift.
TEST(SimStanding, NormalForcesCarryTheWeightAndBodyStaysPut) {
  const RobotDescription& robot = Robot();
  SimRunner runner(robot, Config(), gaits::CreateCommandSource("stand", robot));
  const double weight = runner.simulation().TotalWeightN();
  for (int k = 0; k < 500; ++k) runner.Tick();  // settle
  const std::array<double, 3> p0 = runner.Tick().truth.p_WB;
  double worst_ratio = 0.0, worst_drift = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const TickOutput& out = runner.Tick();
    double fn = 0.0;
    for (const LegTruth& l : out.truth.legs) {
      fn += l.normal_force_n;
      ASSERT_TRUE(l.contact);
      ASSERT_EQ(l.segment, RimSegment::kToe);
    }
    worst_ratio = std::max(worst_ratio, std::abs(fn / weight - 1.0));
    const auto& p = out.truth.p_WB;
    worst_drift = std::max(worst_drift, std::hypot(p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]));
  }
  EXPECT_LT(worst_ratio, 0.01);
  EXPECT_LT(worst_drift, 1e-3);
  EXPECT_LT(runner.MaxClosureErrorM(), 1e-4);
}

// Wheel mode (theta commanded to theta0: the linkage rests on its mechanical stop, the rims
// form one circle), all four legs rolling at a constant rate: smooth normal force and a
// contact point that walks smoothly along the rim. Needs sim.yaml's wheel-mode solver settings
// (physics.wheel_warmstart, wheel_solver_iterations): with the normal ones the contact chatters.
TEST(SimRolling, WheelModeRollsWithSmoothForceAndContact) {
  const RobotDescription& robot = Robot();
  const double rho = robot.linkage.R + robot.linkage.r;
  const double omega = 2.0;  // rad/s -> 0.24 m/s
  const double t_ramp = 0.5;
  auto src = std::make_unique<ScriptedSource>(
      "roll", robot, UniformPose(robot.theta_min, 0.0, rho),
      [&robot, omega, t_ramp](double t, std::array<LegAngles, kNumLegs>* legs) {
        // beta = -omega t after a smooth ramp (negative beta rate rolls toward +x).
        const double b = t < t_ramp ? -omega * t * t / (2 * t_ramp) : -omega * (t - 0.5 * t_ramp);
        for (auto& l : *legs) l = {robot.theta_min, b};
      },
      omega * rho);
  SimRunner runner(robot, Config(), std::move(src));
  for (int k = 0; k < 1500; ++k) runner.Tick();  // ramp and settle
  std::array<std::vector<double>, kNumLegs> fn;
  std::array<double, kNumLegs> alpha_prev{};
  double worst_alpha_step = 0.0, worst_alpha_offset = 0.0;
  int segment_changes = 0;
  std::array<RimSegment, kNumLegs> seg_prev{};
  const double x0 = runner.Tick().truth.p_WB[0];
  const int n = 4000;  // 1.3 wheel turns
  int lost = 0;
  for (int k = 0; k < n; ++k) {
    const TickOutput& out = runner.Tick();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegTruth& l = out.truth.legs[leg];
      if (!l.contact) {
        ++lost;
        continue;
      }
      fn[leg].push_back(l.normal_force_n);
      // In wheel mode alpha is the polar angle of the wheel: the bottom point has alpha = -beta.
      const double offset = std::remainder(l.alpha_rad + out.truth.beta_rad[leg], 2 * M_PI);
      worst_alpha_offset = std::max(worst_alpha_offset, std::abs(offset));
      if (k > 0) {
        worst_alpha_step = std::max(
            worst_alpha_step, std::abs(std::remainder(l.alpha_rad - alpha_prev[leg], 2 * M_PI)));
        if (l.segment != seg_prev[leg]) ++segment_changes;
      }
      alpha_prev[leg] = l.alpha_rad;
      seg_prev[leg] = l.segment;
    }
  }
  EXPECT_EQ(lost, 0) << "leg-ticks without contact";
  const double dx = runner.Tick().truth.p_WB[0] - x0;
  EXPECT_NEAR(dx / (n * 1e-3), omega * rho, 0.05 * omega * rho) << "not rolling without slip";
  for (int leg = 0; leg < kNumLegs; ++leg) {
    double mean = 0.0;
    for (double f : fn[leg]) mean += f;
    mean /= fn[leg].size();
    double ripple = 0.0;
    for (double f : fn[leg]) ripple = std::max(ripple, std::abs(f - mean));
    EXPECT_LT(ripple / mean, 0.10) << "leg " << leg << " mean " << mean << " N";
    RecordProperty("ripple_permille_leg" + std::to_string(leg),
                   static_cast<int>(1000 * ripple / mean));
  }
  EXPECT_LT(worst_alpha_step, 4.0 * omega * 1e-3 + 1e-3) << "contact point jumps along the rim";
  EXPECT_LT(worst_alpha_offset, 2.0 * kDeg) << "contact is not at the bottom of the wheel";
  EXPECT_GT(segment_changes, 4) << "the rolling did not cross rim segments";
}

// Standing on a step top: the stair boxes (rounded edges) keep their nominal height and the
// truth sees the contacts there.
TEST(SimTerrain, RobotStandsOnAStepTop) {
  const RobotDescription& robot = Robot();
  SimConfig cfg = Config();
  cfg.terrain.type = TerrainType::kStairs;
  cfg.terrain.stairs.count = 2;
  cfg.terrain.stairs.height_m = 0.12;
  cfg.terrain.stairs.depth_m = 2.0;
  cfg.terrain.stairs.start_x_m = -1.0;  // the body (x = 0) stands mid-way on step 1
  auto stand = gaits::CreateCommandSource("stand", robot);
  gaits::InitialPose pose = stand->Initial();
  pose.body_height_m += 0.12;
  auto src = std::make_unique<ScriptedSource>(
      "stand_on_step", robot, pose,
      [pose](double, std::array<LegAngles, kNumLegs>* legs) { *legs = pose.legs; });
  SimRunner runner(robot, cfg, std::move(src));
  for (int k = 0; k < 500; ++k) runner.Tick();
  const GroundTruth& t = runner.Tick().truth;
  double fn = 0.0;
  for (const LegTruth& l : t.legs) {
    EXPECT_TRUE(l.contact);
    EXPECT_EQ(l.segment, RimSegment::kToe);
    EXPECT_NEAR(l.p_contact_W[2], 0.12, 1e-3);
    fn += l.normal_force_n;
  }
  EXPECT_NEAR(fn / runner.simulation().TotalWeightN(), 1.0, 0.01);
  EXPECT_NEAR(t.p_WB[2], pose.body_height_m, 2e-3);
}

// A leg swinging in the air reports no contact.
TEST(SimContact, SwingingLegInAirReportsNoContact) {
  SimConfig cfg = Config();
  cfg.physics.fixed_body = true;
  const RobotDescription& robot = Robot();
  auto src = std::make_unique<ScriptedSource>(
      "swing", robot, UniformPose(100 * kDeg, 0.0, 0.6),
      [](double t, std::array<LegAngles, kNumLegs>* legs) {
        for (auto& l : *legs) l = {(100 + 40 * std::sin(7 * t)) * kDeg, 0.8 * std::sin(5 * t)};
      });
  SimRunner runner(robot, cfg, std::move(src));
  for (int k = 0; k < 1500; ++k) {
    const TickOutput& out = runner.Tick();
    for (const LegTruth& l : out.truth.legs) {
      ASSERT_FALSE(l.contact);
      ASSERT_EQ(l.num_points, 0);
      ASSERT_EQ(l.segment, RimSegment::kNone);
    }
  }
}

// Legs pressed on the ground in different poses report the segment that truly touches (the
// lowest tyre point of the closed-form geometry) and its alpha.
TEST(SimContact, PressedLegReportsTheTouchingSegment) {
  const RobotDescription& robot = Robot();
  struct Case {
    double theta_deg, beta_deg;
  };
  for (const Case c : {Case{100, 0}, Case{60, 40}, Case{60, -40}, Case{130, 70}, Case{130, -70}}) {
    const Lowest lo = LowestPoint(c.theta_deg * kDeg, c.beta_deg * kDeg);
    ASSERT_GT(lo.z_other - lo.z, 2e-3)
        << "ambiguous test pose " << c.theta_deg << "/" << c.beta_deg;
    auto src = std::make_unique<ScriptedSource>(
        "press", robot, UniformPose(c.theta_deg * kDeg, c.beta_deg * kDeg, -lo.z + 0.002),
        [c](double, std::array<LegAngles, kNumLegs>* legs) {
          for (auto& l : *legs) l = {c.theta_deg * kDeg, c.beta_deg * kDeg};
        });
    SimRunner runner(robot, Config(), std::move(src));
    for (int k = 0; k < 400; ++k) runner.Tick();
    const GroundTruth& t = runner.Tick().truth;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegTruth& l = t.legs[leg];
      const Lowest now = LowestPoint(t.theta_rad[leg], t.beta_rad[leg]);
      EXPECT_TRUE(l.contact) << c.theta_deg << "/" << c.beta_deg << " leg " << leg;
      EXPECT_EQ(l.segment, now.segment) << c.theta_deg << "/" << c.beta_deg << " leg " << leg;
      EXPECT_NEAR(l.alpha_rad, now.alpha, 2 * kDeg)
          << c.theta_deg << "/" << c.beta_deg << " leg " << leg;
      // The contact point sits on the tyre's lowest point (hip frame), within 1 mm.
      const RimPoint p =
          ComputeRimPoint(robot.linkage, now.segment, now.alpha, t.theta_rad[leg], t.beta_rad[leg]);
      EXPECT_NEAR(l.p_contact_H[0], p.p_H.x(), 1e-3);
      EXPECT_NEAR(l.p_contact_H[1], p.p_H.y(), 1e-3);
    }
  }
}

// Motors off, no damping: a suspended leg swinging under gravity keeps its energy. With the
// motors off gravity opens the linkage fully, so the leg starts on its stop at theta_max
// (where gravity and the swing keep it) and swings like a pendulum from beta = 40, 70 and
// 90 deg. On the stop the direct solver runs (physics.stop_solver): with PGS the closures
// opened to ~3.8 mm at 70 deg, the linkage left the stop and the energy band was 3.6x the
// swing energy.
TEST(SimEnergy, SuspendedLegSwingingUnderGravityKeepsEnergy) {
  SimConfig cfg = Config();
  cfg.physics.fixed_body = true;
  cfg.motor.enabled = false;
  const RobotDescription& robot = Robot();
  for (const double amplitude_deg : {40.0, 70.0, 90.0}) {
    gaits::InitialPose pose = UniformPose(robot.theta_max, amplitude_deg * kDeg, 1.0);
    Simulation sim(robot, cfg, pose);
    MotorCommand cmd;
    SensorSample s;
    GroundTruth t;
    const double e0 = sim.LegEnergyJ(0);
    double e_min = e0, e_max = e0, theta_lo = 10, theta_hi = 0, closure = 0;
    for (int k = 0; k < 2000; ++k) {
      sim.Step(cmd, &s, &t);
      const double e = sim.LegEnergyJ(0);
      e_min = std::min(e_min, e);
      e_max = std::max(e_max, e);
      theta_lo = std::min(theta_lo, t.theta_rad[0]);
      theta_hi = std::max(theta_hi, t.theta_rad[0]);
      closure = std::max(closure, sim.ClosureErrorM());
    }
    // Scale: the potential energy the swing converts, m g R_m (1 - cos amplitude) with the leg
    // COM about 0.18 m from the hip at theta_max.
    const double swing_scale =
        robot.LegMass() * robot.gravity_mps2 * 0.18 * (1 - std::cos(amplitude_deg * kDeg));
    RecordProperty("energy_band_uJ_" + std::to_string(static_cast<int>(amplitude_deg)),
                   static_cast<int>((e_max - e_min) * 1e6));
    EXPECT_GT(theta_lo, robot.theta_max - 0.5 * kDeg)
        << "the leg left its stop, amplitude " << amplitude_deg;
    EXPECT_LT(closure, 1e-4) << "amplitude " << amplitude_deg;
    EXPECT_LT((e_max - e_min) / swing_scale, 0.01)
        << "amplitude " << amplitude_deg << " deg: energy band " << (e_max - e_min) << " J, theta "
        << theta_lo / kDeg << ".." << theta_hi / kDeg;
  }
}

// Same seed, same run; a different seed changes only the noise.
TEST(SimSensors, SeededNoiseIsReproducibleAndHasTheConfiguredSpread) {
  const RobotDescription& robot = Robot();
  auto run = [&](uint64_t seed, std::vector<double>* gyro_err, std::vector<double>* enc_err) {
    SimConfig cfg = Config();
    cfg.noise.seed = seed;
    SimRunner runner(robot, cfg, gaits::CreateCommandSource("stand", robot));
    for (int k = 0; k < 600; ++k) {
      const TickOutput& out = runner.Tick();
      if (k < 100) continue;
      gyro_err->push_back(out.sensors.gyro_B[0] - out.truth.w_WB_B[0]);
      const double phi_true =
          out.truth.beta_rad[0] + (out.truth.theta_rad[0] - robot.linkage.theta0);
      enc_err->push_back(out.sensors.motor_angle_rad[0] - phi_true);
    }
  };
  std::vector<double> g1, e1, g2, e2, g3, e3;
  run(7, &g1, &e1);
  run(7, &g2, &e2);
  run(8, &g3, &e3);
  EXPECT_EQ(g1, g2);
  EXPECT_NE(g1, g3);
  auto sd = [](const std::vector<double>& v) {
    double m = 0, q = 0;
    for (double x : v) m += x;
    m /= v.size();
    for (double x : v) q += (x - m) * (x - m);
    return std::sqrt(q / v.size());
  };
  const SimConfig cfg = Config();
  EXPECT_NEAR(sd(g1), cfg.noise.gyro_sigma, 0.15 * cfg.noise.gyro_sigma);
  EXPECT_NEAR(sd(e1), cfg.noise.encoder_sigma, 0.15 * cfg.noise.encoder_sigma);
}

// Standing: the accelerometer reads +g along body z (specific force), torque feedback equals the
// applied (limited) torque up to its noise.
TEST(SimSensors, AccelerometerReadsSpecificForceWhenStanding) {
  const RobotDescription& robot = Robot();
  SimConfig cfg = Config();
  SimRunner runner(robot, cfg, gaits::CreateCommandSource("stand", robot));
  double az = 0.0;
  int n = 0;
  for (int k = 0; k < 1500; ++k) {
    const TickOutput& out = runner.Tick();
    if (k < 500) continue;
    az += out.sensors.accel_B[2];
    ++n;
    for (double tau : out.sensors.motor_torque_nm) {
      EXPECT_LE(std::abs(tau), robot.motor.torque_limit_nm + 0.1);
    }
  }
  EXPECT_NEAR(az / n, robot.gravity_mps2, 0.01);
}

}  // namespace
}  // namespace legwheel::sim
