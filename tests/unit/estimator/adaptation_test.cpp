// Online adaptation (adaptation.hpp): encoder noise estimate, velocity gain schedule, payload
// estimate, vertical ground force, and the config keys.
#include "legwheel/estimator/adaptation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "legwheel/config_reader.hpp"
#include "legwheel/estimator/estimator.hpp"

namespace legwheel {
namespace {

// Smooth motor motion (a 2 Hz swing of 0.5 rad) plus white noise of std sigma.
double EstimatedSigma(double sigma, double seconds) {
  EncoderNoiseEstimator est(0.0015, 1.0, 0.001);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, sigma);
  std::array<double, kNumMotors> z{};
  for (int k = 0; k < static_cast<int>(seconds * 1000); ++k) {
    const double t = 0.001 * k;
    for (int m = 0; m < kNumMotors; ++m) z[m] = 0.5 * std::sin(2 * M_PI * 2.0 * t + m) + n(rng);
    est.Update(z);
  }
  return est.sigma_rad();
}

TEST(EncoderNoiseEstimator, RecoversNominalNoiseOnMovingJoints) {
  EXPECT_NEAR(EstimatedSigma(0.0015, 5.0), 0.0015, 0.05 * 0.0015);
}

TEST(EncoderNoiseEstimator, RecoversDoubledAndHalvedNoise) {
  EXPECT_NEAR(EstimatedSigma(0.003, 8.0), 0.003, 0.05 * 0.003);
  EXPECT_NEAR(EstimatedSigma(0.00075, 8.0), 0.00075, 0.05 * 0.00075);
}

TEST(EncoderNoiseEstimator, SingleImpactSpikeBarelyMovesTheEstimate) {
  EncoderNoiseEstimator est(0.0015, 1.0, 0.001);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.0015);
  std::array<double, kNumMotors> z{};
  for (int k = 0; k < 3000; ++k) {
    for (auto& v : z) v = n(rng);
    if (k == 2500) z[0] += 0.2;  // a 0.2 rad step in one motor (an impact, not noise)
    est.Update(z);
  }
  EXPECT_LT(est.scale(), 1.1);
}

TEST(VelocityGainSchedule, NominalEqualsUnscheduledAndNoisierIsSlower) {
  VelocityGainSchedule s(0.001, 300.0, 0.001, 4.0);
  const VelocityFilterGains g0 = MakeVelocityFilterGains(0.001, 300.0, 0.001);
  EXPECT_DOUBLE_EQ(s.At(1.0).k_pos, g0.k_pos);
  EXPECT_DOUBLE_EQ(s.At(1.0).k_vel, g0.k_vel);
  const VelocityFilterGains g2 = MakeVelocityFilterGains(0.002, 300.0, 0.001);
  EXPECT_NEAR(s.At(2.0).k_pos, g2.k_pos, 0.02 * g2.k_pos);
  EXPECT_NEAR(s.At(2.0).k_vel, g2.k_vel, 0.02 * g2.k_vel);
  EXPECT_LT(s.At(2.0).k_vel, g0.k_vel);
}

// A trot-like load: two legs share (m g + oscillation); the specific force oscillates in phase.
double PayloadAfter(double true_mass, double model_mass, double dead_band) {
  AdaptationConfig c;
  c.mass_dead_band_kg = dead_band;
  PayloadEstimator est(c, model_mass, 0.001);
  for (int k = 0; k < 10000; ++k) {
    const double t = 0.001 * k;
    const double fz = 9.81 + 3.0 * std::sin(2 * M_PI * 2.0 * t);  // m/s^2
    est.Update(true_mass * fz, fz, true);
  }
  return est.delta_mass_kg();
}

TEST(PayloadEstimator, FindsAHeavierBodyLessTheDeadBand) {
  EXPECT_NEAR(PayloadAfter(24.0, 20.0, 0.5), 3.5, 0.05);
  EXPECT_NEAR(PayloadAfter(24.0, 20.0, 0.0), 4.0, 0.05);
}

TEST(PayloadEstimator, ZeroInsideTheDeadBandAndBeforeTheMinimumTime) {
  EXPECT_EQ(PayloadAfter(20.3, 20.0, 0.5), 0.0);
  AdaptationConfig c;
  PayloadEstimator est(c, 20.0, 0.001);
  for (int k = 0; k < 1000; ++k) est.Update(24.0 * 9.81, 9.81, true);  // 1 s < mass_min_time_s
  EXPECT_EQ(est.delta_mass_kg(), 0.0);
}

TEST(VerticalGroundForce, RecoversTheForceFromTheLegTorques) {
  Mat2 J;  // dP/d(theta, beta) columns
  J << 0.02, 0.2, -0.15, 0.01;
  const Vec2 f_H(5.0, 80.0);
  const Vec2 tau = J.transpose() * f_H;
  EXPECT_NEAR(VerticalGroundForceW(J, tau.x(), tau.y(), 0.0, 0.0), 80.0, 1e-9);
  const double pitch = 0.2;  // body pitched: world z of (F_x, F_z) = -sin(p) F_x + cos(p) F_z
  EXPECT_NEAR(VerticalGroundForceW(J, tau.x(), tau.y(), 0.0, pitch),
              -std::sin(pitch) * 5.0 + std::cos(pitch) * 80.0, 1e-9);
}

TEST(AdaptationConfig, KeysAreReadAndRangeChecked) {
  const EstimatorConfig c = LoadEstimatorConfigFromString(
      "adaptation:\n  threshold_exponent: 0.5\n  mass_dead_band_kg: 1.0\n", "test");
  EXPECT_EQ(c.adaptation.threshold_exponent, 0.5);
  EXPECT_EQ(c.adaptation.mass_dead_band_kg, 1.0);
  EXPECT_THROW(LoadEstimatorConfigFromString("adaptation:\n  noise_dead_band: 0.5\n", "test"),
               ConfigError);
  EXPECT_THROW(LoadEstimatorConfigFromString("adaptation:\n  noise_scale: 2\n", "test"),
               ConfigError);
}

// A lowest tyre point with J_eta = I straight below the hip: F_H = tau (60 N up).
RimPoint LowestBelowHip() {
  RimPoint rp;
  rp.p_H = Vec2(0.0, -0.25);
  rp.n_H = Vec2(0.0, -1.0);
  rp.J_eta = Mat2::Identity();
  rp.J_phi = Mat2::Identity();
  return rp;
}

TEST(PayloadLegForceW, AContactNearTheLowestPointCountsTheLowestPointsForce) {
  const RimPoint low = LowestBelowHip();
  // Localised 1 cm from the lowest point (0.03 m allowed): its force (100 N) is not used.
  const double f =
      PayloadLegForceW(low, 0.0, 60.0, true, Vec2(0.01, -0.25), Vec2(0.0, 100.0), 0.03, 0.0, 0.0);
  EXPECT_NEAR(f, 60.0, 1e-9);
}

TEST(PayloadLegForceW, AContactAwayFromTheLowestPointCountsItsOwnForce) {
  const RimPoint low = LowestBelowHip();
  // A rim on a nosing 7 cm forward and 4 cm up: its localised force, seen at 10 deg pitch.
  const double pitch = DegToRad(10.0);
  const double f = PayloadLegForceW(low, 0.0, 60.0, true, Vec2(0.07, -0.21), Vec2(10.0, 100.0),
                                    0.03, 0.0, pitch);
  EXPECT_NEAR(f, -std::sin(pitch) * 10.0 + std::cos(pitch) * 100.0, 1e-9);
}

TEST(PayloadLegForceW, WithoutALocalisedContactTheLowestPointsForceCounts) {
  const RimPoint low = LowestBelowHip();
  EXPECT_NEAR(
      PayloadLegForceW(low, 0.0, 60.0, false, Vec2(0.07, -0.21), Vec2(10.0, 100.0), 0.03, 0.0, 0.0),
      60.0, 1e-9);
}

}  // namespace
}  // namespace legwheel
