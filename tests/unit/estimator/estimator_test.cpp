// Estimator API: config loading and validation, bad inputs, reset, status bits, detectors.
#include "legwheel/estimator/estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "legwheel/config_reader.hpp"
#include "legwheel/estimator/detector.hpp"
#include "model_sim.hpp"
#include "test_common.hpp"

namespace legwheel {
namespace {

TEST(EstimatorConfig, LoadsShippedFile) {
  const EstimatorConfig c = test::TestConfig();
  EXPECT_GT(c.observer.cutoff_hz, 0.0);
  EXPECT_EQ(c.localisation.search, SearchMode::kFast);
  EXPECT_EQ(c.detector.mode, DetectorMode::kFinal);
}

TEST(EstimatorConfig, RejectsUnknownAndOutOfRange) {
  EXPECT_THROW(LoadEstimatorConfigFromString("observer:\n  cutof_hz: 10\n", "typo"), ConfigError);
  EXPECT_THROW(LoadEstimatorConfigFromString("observer:\n  cutoff_hz: -1\n", "neg"), ConfigError);
  EXPECT_THROW(LoadEstimatorConfigFromString("detector:\n  mode: magic\n", "mode"), ConfigError);
  EXPECT_THROW(LoadEstimatorConfigFromString("detector:\n  p_enter: 0.3\n  p_exit: 0.6\n", "hyst"),
               ConfigError);
  EXPECT_NO_THROW(LoadEstimatorConfigFromString("detector:\n  mode: paper\n", "ok"));
  EXPECT_THROW(LoadEstimatorConfigFromString("detector:\n  stop_weight_fraction: -0.1\n", "f"),
               ConfigError);
  EXPECT_THROW(LoadEstimatorConfigFromString("detector:\n  stop_height_band_m: 0.5\n", "b"),
               ConfigError);
  EXPECT_THROW(LoadEstimatorConfigFromString("detector:\n  stop_theta_tol_deg: 20\n", "t"),
               ConfigError);
  EXPECT_NO_THROW(LoadEstimatorConfigFromString("detector:\n  stop_weight_fraction: 0\n", "0"));
  EstimatorConfig c;
  c.localisation.roll_torque_weight = 0.0;
  EXPECT_THROW(ValidateEstimatorConfig(c), ConfigError);
  c = EstimatorConfig{};
  c.localisation.pitch_torque_weight = -1.0;
  EXPECT_THROW(ValidateEstimatorConfig(c), ConfigError);
}

class EstimatorTest : public ::testing::Test {
 protected:
  RobotDescription robot = test::TestRobot();
  DynamicsModel model = MakeDynamicsModel(robot);
  EstimatorConfig config = test::TestConfig();

  std::vector<SensorSample> Samples(int n) {
    test::ModelSim sim(robot, model);
    sim.q = test::NominalPose();
    test::ExternalForce ext;
    ext.f_W = {3.0, 0.0, 60.0};
    std::mt19937 rng(3);
    std::vector<SensorSample> out;
    const VecQ q0 = sim.q;
    // Legs held by PD plus the static compensation of the force (the leg stays in range).
    const test::TorqueFn tau = [&](double, const VecQ& q, const VecQ& qd) {
      VecQ t = VecQ::Zero();
      for (int j = 4; j < kNumDof; ++j) t[j] = 20.0 * (q0[j] - q[j]) - 0.5 * qd[j];
      t.tail<8>() -= sim.ExternalGeneralized(q, ext).tail<8>();
      return t;
    };
    for (int k = 0; k < n; ++k) {
      out.push_back(sim.Sample(k, k * 1e-3, tau(0, sim.q, sim.qd), &ext, &rng, 1.0));
      sim.Advance(k * 1e-3, 1e-3, 4, tau, &ext);
    }
    return out;
  }
};

void ExpectSameEstimate(const ContactEstimate& a, const ContactEstimate& b) {
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.status, b.status);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.w_body[i], b.w_body[i]);
  for (int l = 0; l < kNumLegs; ++l) {
    EXPECT_EQ(a.legs[l].state, b.legs[l].state);
    EXPECT_EQ(a.legs[l].tau_beta_nm, b.legs[l].tau_beta_nm);
    EXPECT_EQ(a.legs[l].alpha_rad, b.legs[l].alpha_rad);
  }
}

TEST_F(EstimatorTest, NanAndInfAreFlaggedAndDoNotPropagate) {
  const auto samples = Samples(80);
  const double bad_values[] = {std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::infinity(), 1e9};
  for (double bad : bad_values) {
    for (int field = 0; field < 5; ++field) {
      Estimator a(robot, config), b(robot, config);
      ContactEstimate ea, eb;
      for (int k = 0; k < 40; ++k) {
        a.Step(samples[k], &ea);
        b.Step(samples[k], &eb);
      }
      SensorSample s = samples[40];
      switch (field) {
        case 0:
          s.motor_angle_rad[3] = bad;
          break;
        case 1:
          s.motor_torque_nm[5] = bad;
          break;
        case 2:
          s.gyro_B[1] = bad;
          break;
        case 3:
          s.accel_B[2] = bad;
          break;
        case 4:
          s.q_WB[0] = bad;
          break;
      }
      const ContactEstimate before = ea;
      const uint32_t st = a.Step(s, &ea);
      EXPECT_TRUE(st & kEstimateBadInput) << "field " << field << " value " << bad;
      EXPECT_EQ(ea.status, st);
      EXPECT_EQ(ea.seq, s.seq);
      // Output: the last good estimate, all finite.
      for (int i = 0; i < 4; ++i) {
        EXPECT_TRUE(std::isfinite(ea.w_body[i]));
        EXPECT_EQ(ea.w_body[i], before.w_body[i]);
      }
      for (const auto& l : ea.legs) {
        EXPECT_TRUE(std::isfinite(l.tau_beta_nm) && std::isfinite(l.f_theta_nm) &&
                    std::isfinite(l.alpha_rad) && std::isfinite(l.stance_probability));
      }
      // State kept: continuing with good samples gives exactly what an estimator that never
      // saw the bad sample gives.
      for (int k = 41; k < 80; ++k) {
        const uint32_t sa = a.Step(samples[k], &ea);
        b.Step(samples[k], &eb);
        EXPECT_FALSE(sa & kEstimateBadInput);
        ExpectSameEstimate(ea, eb);
      }
    }
  }
}

// The estimator validates with the config's limits plus the robot's theta range (the limits
// it hands to the transport), and a leg angle beyond that range is bad input.
TEST_F(EstimatorTest, LegAngleOutsideTheJointLimitsIsBadInput) {
  Estimator est(robot, config);
  const SampleLimits& lim = est.sample_limits();
  EXPECT_EQ(lim.max_abs_torque_nm, config.limits.max_abs_torque_nm);
  EXPECT_EQ(lim.theta0_rad, robot.linkage.theta0);
  EXPECT_LT(lim.theta_min_rad, robot.theta_min);
  EXPECT_GT(lim.theta_max_rad, robot.theta_max);
  const auto samples = Samples(20);
  ContactEstimate e;
  for (int k = 0; k < 19; ++k) EXPECT_FALSE(est.Step(samples[k], &e) & kEstimateBadInput);
  SensorSample s = samples[19];
  // theta = (phi_R - phi_L) / 2 + theta0: open RH's phi_R until theta is 0.2 rad past the max.
  s.motor_angle_rad[4] = s.motor_angle_rad[5] + 2.0 * (lim.theta_max_rad + 0.2 - lim.theta0_rad);
  EXPECT_TRUE(est.Step(s, &e) & kEstimateBadInput);
  EXPECT_STREQ(ValidateSample(s, lim).field, "theta");
  EXPECT_EQ(ValidateSample(s, lim).index, kRH);
}

// Wheel mode turns both motors of a leg on and on (2.5 rad/s in the wheel scenario): encoder
// angles of many turns, theta in range, are good input.
TEST_F(EstimatorTest, EncoderAnglesOfManyWheelTurnsAreGoodInput) {
  Estimator est(robot, config);
  const auto samples = Samples(20);
  ContactEstimate e;
  for (int k = 0; k < 20; ++k) {
    SensorSample s = samples[k];
    for (double& phi : s.motor_angle_rad) phi -= 50.0 * M_PI;  // 25 turns: beta - 157 rad
    EXPECT_FALSE(est.Step(s, &e) & kEstimateBadInput) << k;
  }
}

TEST_F(EstimatorTest, WarmUpResetAndStampGap) {
  auto samples = Samples(60);
  Estimator est(robot, config);
  ContactEstimate e;
  EXPECT_TRUE(est.Step(samples[0], &e) & kEstimateReset);
  EXPECT_TRUE(e.status & kEstimateWarmUp);
  for (int k = 1; k < 40; ++k) est.Step(samples[k], &e);
  EXPECT_FALSE(e.status & kEstimateWarmUp);  // 5 / (2 pi 30 Hz) = 27 ms
  EXPECT_FALSE(e.status & kEstimateReset);
  SensorSample late = samples[40];
  late.stamp_s += 1.0;  // a gap in the stream
  EXPECT_TRUE(est.Step(late, &e) & kEstimateReset);
  est.Reset();
  EXPECT_TRUE(est.Step(samples[41], &e) & kEstimateReset);
}

TEST_F(EstimatorTest, LoadedLegInStanceAndLocalised) {
  // 60 N on LF's toe: LF in stance (both detectors), others in swing, point on the toe.
  for (DetectorMode mode : {DetectorMode::kPaper, DetectorMode::kFinal}) {
    EstimatorConfig c = config;
    c.detector.mode = mode;
    Estimator est(robot, c);
    ContactEstimate e;
    for (const auto& s : Samples(80)) est.Step(s, &e);
    EXPECT_EQ(e.legs[kLF].state, ContactState::kStance);
    for (int l = 1; l < kNumLegs; ++l) EXPECT_EQ(e.legs[l].state, ContactState::kSwing) << l;
    EXPECT_EQ(e.legs[kLF].segment, RimSegment::kToe);
    EXPECT_NEAR(e.legs[kLF].f_contact_H[1], 60.0, 6.0);
    EXPECT_FALSE(e.status & kEstimateNotLocalised);
  }
}

// Final detector with every leg detected in stance (tiny final thresholds) while only LF is
// loaded on the 30 Hz channel: LF is localised alone (same point and force as the paper
// detector, which has only LF in stance); the unloaded legs go to the second solve.
TEST_F(EstimatorTest, LightlyLoadedDetectedLegsDoNotBiasTheLoadedLeg) {
  const auto samples = Samples(80);
  EstimatorConfig cp = config, cf = config;
  cp.detector.mode = DetectorMode::kPaper;
  cf.detector.mode = DetectorMode::kFinal;
  cf.detector.final_eps_force_n = 1e-3;
  cf.detector.final_eps_tau_beta_nm = 1e-4;
  Estimator ep(robot, cp), ef(robot, cf);
  ContactEstimate a, b;
  for (const auto& s : samples) {
    ep.Step(s, &a);
    ef.Step(s, &b);
  }
  for (int l = 0; l < kNumLegs; ++l) EXPECT_EQ(b.legs[l].state, ContactState::kStance) << l;
  EXPECT_EQ(a.legs[kLF].state, ContactState::kStance);
  EXPECT_EQ(b.legs[kLF].segment, a.legs[kLF].segment);
  EXPECT_DOUBLE_EQ(b.legs[kLF].alpha_rad, a.legs[kLF].alpha_rad);
  EXPECT_DOUBLE_EQ(b.legs[kLF].f_contact_H[1], a.legs[kLF].f_contact_H[1]);
  // The unloaded legs have no candidate inside the friction cone: their (second) solve fails
  // and is flagged, but the loaded leg keeps its point (one joint solve would lose it too).
  EXPECT_EQ(b.legs[kLF].segment, RimSegment::kToe);
  for (int l = 1; l < kNumLegs; ++l) EXPECT_EQ(b.legs[l].segment, RimSegment::kNone) << l;
  EXPECT_TRUE(b.status & kEstimateNotLocalised);
}

TEST(Detector, PaperThresholdsExactly) {
  DetectorConfig c;
  c.eps_tau_beta_nm = 2.0;
  c.eps_force_n = 10.0;
  LegContactDetector d(c, 1e-3);
  double p = 0;
  EXPECT_FALSE(d.Update(DetectorScore(c, 1.99, 0.0), DetectorMode::kPaper, &p));
  EXPECT_TRUE(d.Update(DetectorScore(c, -2.01, 0.0), DetectorMode::kPaper, &p));
  EXPECT_TRUE(d.Update(DetectorScore(c, 0.0, -10.5), DetectorMode::kPaper, &p));
  EXPECT_FALSE(d.Update(DetectorScore(c, 0.0, 9.9), DetectorMode::kPaper, &p));
  EXPECT_EQ(p, 0.0);
  bool valid = true;
  EXPECT_DOUBLE_EQ(DetectorForce(1.0, 0.001, 0.02, &valid), 50.0);  // floored dR_m/dtheta
  EXPECT_FALSE(valid);
  EXPECT_DOUBLE_EQ(DetectorForce(1.0, -0.1, 0.02, &valid), -10.0);
  EXPECT_TRUE(valid);
}

TEST(Detector, FinalSuppressesSingleSpikeAndHasHysteresis) {
  DetectorConfig c;
  c.score_slope = 3.0;
  c.p_touchdown = c.p_liftoff = 0.02;
  c.p_enter = 0.6;
  c.p_exit = 0.4;
  c.exit_score = 0.5;
  c.min_stance_s = c.min_swing_s = 0.0;
  LegContactDetector d(c, 1e-3);
  double p = 0;
  for (int k = 0; k < 20; ++k) d.Update(0.0, DetectorMode::kFinal, &p);
  EXPECT_FALSE(d.Update(1.5, DetectorMode::kFinal, &p));  // one spike: still swing
  EXPECT_FALSE(d.Update(0.0, DetectorMode::kFinal, &p));
  int k = 0;
  while (!d.Update(3.0, DetectorMode::kFinal, &p) && k < 50) ++k;
  EXPECT_LT(k, 10);
  for (int j = 0; j < 20; ++j) EXPECT_TRUE(d.Update(0.7, DetectorMode::kFinal, &p));  // > exit
  EXPECT_GT(p, 0.9);
  k = 0;
  while (d.Update(0.0, DetectorMode::kFinal, &p) && k < 50) ++k;
  EXPECT_LT(k, 10);
  EXPECT_LT(p, 0.4);
}

// The final detector's Euclidean score: a wrench whose two normalised components are each
// below 1 but whose norm is above 1 is stance; with the max norm (the paper's) it is not.
TEST(Detector, FinalEuclideanScoreCombinesBothComponents) {
  DetectorConfig c;
  c.final_eps_tau_beta_nm = 2.0;
  c.final_eps_force_n = 10.0;
  c.score_euclidean = true;
  LegContactDetector d(c, 1e-3, 2.0 * M_PI * 40.0);
  EXPECT_NEAR(d.FinalScore(1.6, -8.0), std::sqrt(0.8 * 0.8 + 0.8 * 0.8), 1e-12);
  c.score_euclidean = false;
  LegContactDetector m(c, 1e-3, 2.0 * M_PI * 40.0);
  EXPECT_NEAR(m.FinalScore(1.6, -8.0), 0.8, 1e-12);
  // final_eps_* = 0 falls back to the paper thresholds.
  DetectorConfig p;
  p.eps_tau_beta_nm = 4.0;
  p.eps_force_n = 20.0;
  p.final_eps_tau_beta_nm = p.final_eps_force_n = 0.0;
  LegContactDetector q(p, 1e-3, 2.0 * M_PI * 40.0);
  EXPECT_NEAR(q.FinalScore(0.0, 10.0), 0.5, 1e-12);
}

// Samples of a constant score s until the decided state differs from `from` (at most n);
// returns how many it took (n: it did not change).
int SamplesUntilChange(LegContactDetector* d, double s, bool at_stop, bool from, int n) {
  double p = 0.0;
  for (int k = 0; k < n; ++k)
    if (d->Update(s, s, DetectorMode::kFinal, at_stop, &p) != from) return k;
  return n;
}

// A leg at the theta0 stop leaves stance below stop_exit_score (above exit_score elsewhere):
// a wheel just off the ground keeps the motors' torque against the stop in its theta row.
TEST(Detector, AtTheStopStanceEndsBelowTheStopExitScore) {
  DetectorConfig c;  // exit_score 1.39, stop_exit_score 1.7, fallback on
  for (const bool at_stop : {false, true}) {
    LegContactDetector d(c, 1e-3);
    ASSERT_LT(SamplesUntilChange(&d, 5.0, at_stop, false, 100), 100);  // into stance
    const int k = SamplesUntilChange(&d, 1.55, at_stop, true, 200);
    if (at_stop)
      EXPECT_LT(k, 30);
    else
      EXPECT_EQ(k, 200);  // 1.55 > exit_score: stays in stance
  }
}

// A leg at the stop enters stance above stop_enter_score (above 1 elsewhere): the stop takes
// part of a loaded wheel's theta row.
TEST(Detector, AtTheStopStanceBeginsAboveTheStopEnterScore) {
  DetectorConfig c;  // stop_enter_score 0.4
  for (const bool at_stop : {false, true}) {
    LegContactDetector d(c, 1e-3);
    ASSERT_EQ(SamplesUntilChange(&d, 0.0, at_stop, false, 50), 50);  // settled in swing
    const int k = SamplesUntilChange(&d, 0.7, at_stop, false, 200);
    if (at_stop)
      EXPECT_LT(k, 50);
    else
      EXPECT_EQ(k, 200);
  }
}

// With the wheel-mode fallback off (stop_weight_fraction 0), or the stop references 0, a leg
// at the stop is treated as everywhere else.
TEST(Detector, StopReferencesActOnlyWithTheFallbackOnAndSet) {
  DetectorConfig off;
  off.stop_weight_fraction = 0.0;
  DetectorConfig unset;
  unset.stop_enter_score = unset.stop_exit_score = 0.0;
  for (const DetectorConfig& c : {off, unset}) {
    LegContactDetector d(c, 1e-3);
    EXPECT_EQ(SamplesUntilChange(&d, 0.7, true, false, 200), 200);  // 0.7 < 1: swing
    ASSERT_LT(SamplesUntilChange(&d, 5.0, true, false, 100), 100);
    EXPECT_EQ(SamplesUntilChange(&d, 1.55, true, true, 200), 200);  // 1.55 > exit_score
  }
}

// The HMM integrates evidence (shipped-like parameters: slope 5.5, p_liftoff 0.05, exit 1.4):
// a short dip of the score below the exit level (a few samples, e.g. a load oscillation in
// stance) does not end a stance, a sustained one does, and exit_score > 1 ends it while the
// score is still above the touchdown level 1. The paper detector follows every sample.
TEST(Detector, FinalHoldsStanceThroughShortDip) {
  DetectorConfig c;
  c.score_slope = 5.5;
  c.p_touchdown = c.p_liftoff = 0.05;
  c.p_enter = 0.9;
  c.p_exit = 0.3;
  c.exit_score = 1.4;
  c.min_stance_s = c.min_swing_s = 0.0;
  LegContactDetector d(c, 1e-3);
  double p = 0;
  for (int k = 0; k < 30; ++k) d.Update(8.0, DetectorMode::kFinal, &p);
  ASSERT_GT(p, 0.99);
  // Dip to 1.2 (below the exit level) for 2 samples: the final detector holds.
  for (int k = 0; k < 2; ++k) EXPECT_TRUE(d.Update(1.2, DetectorMode::kFinal, &p));
  EXPECT_GT(p, 0.3);
  // The paper detector has no memory: one sample below 1 is swing.
  double pp = 0;
  LegContactDetector paper(c, 1e-3);
  EXPECT_TRUE(paper.Update(8.0, DetectorMode::kPaper, &pp));
  EXPECT_FALSE(paper.Update(0.9, DetectorMode::kPaper, &pp));
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(d.Update(8.0, DetectorMode::kFinal, &p));
  // Sustained fall to 1.2 (> 1, < exit_score): lift-off within a few samples.
  int k = 0;
  while (d.Update(1.2, DetectorMode::kFinal, &p) && k < 50) ++k;
  EXPECT_GT(k, 2);
  EXPECT_LT(k, 20);
}

// Lag compensation: on a falling ramp of the wrench, lead_gain > 0 (applied in stance) makes
// the score fall below the exit level earlier than without it; in swing lead_gain_swing = 0
// leaves the score unchanged.
TEST(Detector, FinalLeadCompensationExitsEarlierOnFallingRamp) {
  auto samples_to_liftoff = [](double lead) {
    DetectorConfig c;
    c.final_eps_tau_beta_nm = 1.0;
    c.final_eps_force_n = 10.0;
    c.score_slope = 20.0;
    c.p_touchdown = c.p_liftoff = 0.3;
    c.p_enter = 0.7;
    c.p_exit = 0.3;
    c.exit_score = 1.0;
    c.min_stance_s = c.min_swing_s = 0.0;
    c.lead_gain = lead;
    LegContactDetector d(c, 1e-3, 2.0 * M_PI * 30.0);
    double p = 0;
    for (int k = 0; k < 30; ++k)
      d.Update(0.0, d.FinalScore(0.0, -100.0), DetectorMode::kFinal, false, &p);
    EXPECT_GT(p, 0.99);
    for (int k = 0; k < 200; ++k) {
      const double f = -100.0 + 1.0 * k;  // unloading at 1 N per sample
      if (!d.Update(0.0, d.FinalScore(0.0, f), DetectorMode::kFinal, false, &p)) return k;
    }
    return 1000;
  };
  const int plain = samples_to_liftoff(0.0), lead = samples_to_liftoff(1.0);
  EXPECT_LT(plain, 200);
  // lead 1: score of f + 1/(lambda dt) df/dt = f + 5.3 N, i.e. ~5 samples earlier.
  EXPECT_LE(lead, plain - 4);
  DetectorConfig c;
  c.final_eps_force_n = 10.0;
  c.lead_gain_swing = 0.0;
  c.lead_gain = 1.0;
  LegContactDetector d(c, 1e-3, 2.0 * M_PI * 30.0);
  d.FinalScore(0.0, 1.0);
  EXPECT_NEAR(d.FinalScore(0.0, 5.0), 0.5, 1e-12);  // swing: no lead
}

// Wheel-mode fallback of the final detector (DetectorConfig::stop_weight_fraction): every
// linkage at the theta0 stop, motor torques zero (no contact signature on tau_beta / F_Rm),
// the body at rest. accel_g: the accelerometer's specific force along world up (g: the body
// wrench carries the weight; 0: free fall, w_body ~ 0).
class WheelStopTest : public EstimatorTest {
 protected:
  ContactEstimate Run(const EstimatorConfig& c, double accel_g, double pitch_rad) {
    Estimator est(robot, c);
    ContactEstimate e;
    for (int k = 0; k < 200; ++k) {
      SensorSample s{};
      s.seq = k;
      s.stamp_s = k * 1e-3;
      for (double& a : s.motor_angle_rad) a = 0.0;  // theta = theta0, beta = 0
      for (double& t : s.motor_torque_nm) t = 0.0;
      s.q_WB = {std::cos(0.5 * pitch_rad), 0.0, std::sin(0.5 * pitch_rad), 0.0};
      s.gyro_B = {0.0, 0.0, 0.0};
      // f_B = R^T (0, 0, accel_g), R = Ry(pitch).
      s.accel_B = {-std::sin(pitch_rad) * accel_g, 0.0, std::cos(pitch_rad) * accel_g};
      est.Step(s, &e);
    }
    return e;
  }
  EstimatorConfig On() const {
    EstimatorConfig c = config;
    c.detector.mode = DetectorMode::kFinal;
    c.detector.stop_weight_fraction = 0.5;
    c.detector.stop_theta_tol_rad = DegToRad(1.0);
    c.detector.stop_height_band_m = 0.025;
    return c;
  }
};

TEST_F(WheelStopTest, FinalHoldsLegsAtTheStopInStanceWhenTheBodyCarriesTheWeight) {
  EstimatorConfig off = On();
  off.detector.stop_weight_fraction = 0.0;
  const ContactEstimate e_off = Run(off, model.gravity, 0.0);
  for (int l = 0; l < kNumLegs; ++l) EXPECT_EQ(e_off.legs[l].state, ContactState::kSwing) << l;
  EXPECT_GT(e_off.w_body[1], 0.5 * model.m_total * model.gravity);  // the body sees the weight
  const ContactEstimate e_on = Run(On(), model.gravity, 0.0);
  for (int l = 0; l < kNumLegs; ++l) EXPECT_EQ(e_on.legs[l].state, ContactState::kStance) << l;
  // The paper detector (eq. 12) is never changed by the fallback.
  EstimatorConfig paper = On();
  paper.detector.mode = DetectorMode::kPaper;
  const ContactEstimate e_p = Run(paper, model.gravity, 0.0);
  for (int l = 0; l < kNumLegs; ++l) EXPECT_EQ(e_p.legs[l].state, ContactState::kSwing) << l;
}

// LocalisationConfig::stop_point_from_geometry: a stance leg at the stop gets the tyre point
// lowest in the world-aligned frame, and the forces split the body wrench (min-norm where the
// four legs are statically indeterminate: equal shares by symmetry here).
TEST_F(WheelStopTest, StopLegContactIsTheLowestTyrePointAndForcesCarryTheWeight) {
  const ContactEstimate e = Run(On(), model.gravity, 0.0);
  const RimGeometry g = ComputeRimGeometry(robot.linkage, model.theta0);
  double z_low = 1e9;  // lowest rim point at beta = 0, by dense sampling
  for (int seg = 0; seg < kNumSegments; ++seg)
    for (int i = 0; i <= 2000; ++i) {
      const SegmentFrame& f = g[static_cast<RimSegment>(seg)];
      const double a = f.alpha_min + (f.alpha_max - f.alpha_min) * i / 2000.0;
      z_low = std::min(z_low, EvaluateRimPoint(g, static_cast<RimSegment>(seg), a, 0.0).p_H.y());
    }
  double fz_sum = 0.0;
  for (int l = 0; l < kNumLegs; ++l) {
    const LegEstimate& le = e.legs[l];
    ASSERT_EQ(le.state, ContactState::kStance) << l;
    EXPECT_NE(le.segment, RimSegment::kNone) << l;
    EXPECT_NEAR(le.p_contact_H[0], 0.0, 1e-6) << l;
    EXPECT_NEAR(le.p_contact_H[1], z_low, 1e-5) << l;
    EXPECT_NEAR(le.f_contact_H[0], 0.0, 0.5) << l;
    EXPECT_NEAR(le.f_contact_H[1], 0.25 * e.w_body[1], 0.02 * e.w_body[1]) << l;
    fz_sum += le.f_contact_H[1];
  }
  EXPECT_NEAR(fz_sum, e.w_body[1], 0.01 * e.w_body[1]);
}

TEST_F(WheelStopTest, FinalFallbackStaysOffWhenTheBodyWrenchIsZero) {
  const ContactEstimate e = Run(On(), 0.0, 0.0);  // free fall: nothing supports the body
  EXPECT_LT(std::abs(e.w_body[1]), 0.1 * model.m_total * model.gravity);
  for (int l = 0; l < kNumLegs; ++l) EXPECT_EQ(e.legs[l].state, ContactState::kSwing) << l;
}

TEST_F(WheelStopTest, FinalFallbackMarksOnlyTheLowestLegs) {
  // Pitched 10 deg nose-down (positive pitch: front hips lower by ~L sin 10 deg >> 2.5 cm):
  // only the front legs' tyres touch the common ground plane.
  const double pitch = 10.0 * M_PI / 180.0;
  const ContactEstimate e = Run(On(), model.gravity, pitch);
  for (int l = 0; l < kNumLegs; ++l) {
    const bool front = model.p_BoH_B[l].x() > 0.0;
    EXPECT_EQ(e.legs[l].state, front ? ContactState::kStance : ContactState::kSwing) << l;
  }
}

}  // namespace
}  // namespace legwheel
