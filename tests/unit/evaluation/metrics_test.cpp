// Metrics on hand-made sequences with known answers.
#include "legwheel/evaluation/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace legwheel {
namespace {

// 1000 samples at 1 kHz from t = 0; leg 0 in stance on [200, 600) truly, estimated on
// [210, 590); the other legs always in stance, estimated right. Contact points: truth at
// (0, -0.2), estimate 3 mm off in x for leg 0 and 4 mm off in z for the others.
void Make(std::vector<GroundTruth>* truth, std::vector<ContactEstimate>* est) {
  for (int k = 0; k < 1000; ++k) {
    GroundTruth t;
    ContactEstimate e;
    t.seq = e.seq = k;
    t.stamp_s = e.stamp_s = k * 1e-3;
    e.compute_time_us = k < 990 ? 10.0 : 100.0;
    for (int l = 0; l < kNumLegs; ++l) {
      const bool tr = l == 0 ? (k >= 200 && k < 600) : true;
      const bool es = l == 0 ? (k >= 210 && k < 590) : true;
      t.legs[l].contact = tr;
      t.legs[l].p_contact_H = {0.0, -0.2};
      t.legs[l].segment = RimSegment::kToe;
      e.legs[l].state = es ? ContactState::kStance : ContactState::kSwing;
      e.legs[l].segment = RimSegment::kToe;
      e.legs[l].p_contact_H =
          l == 0 ? std::array<double, 2>{0.003, -0.2} : std::array<double, 2>{0.0, -0.196};
    }
    truth->push_back(t);
    est->push_back(e);
  }
}

TEST(Metrics, KnownSequence) {
  std::vector<GroundTruth> truth;
  std::vector<ContactEstimate> est;
  Make(&truth, &est);
  EvaluationOptions opt;
  opt.settle_time_s = 0.1;  // drops samples 0..99
  opt.skip_warm_up = false;
  const EvaluationResult r = Evaluate(truth, est, opt);
  EXPECT_EQ(r.samples, 900);
  EXPECT_NEAR(r.leg_accuracy[0], 880.0 / 900.0, 1e-12);  // 20 wrong samples
  EXPECT_NEAR(r.leg_accuracy[1], 1.0, 1e-12);
  EXPECT_NEAR(r.single_leg_accuracy, (880.0 / 900.0 + 3.0) / 4.0, 1e-12);
  EXPECT_NEAR(r.overall_accuracy, 880.0 / 900.0, 1e-12);
  EXPECT_NEAR(r.precision, 1.0, 1e-12);
  const double true_stance = 400.0 + 3 * 900.0;
  EXPECT_NEAR(r.recall, (380.0 + 2700.0) / true_stance, 1e-12);
  EXPECT_EQ(r.touchdown.true_events, 1);
  EXPECT_EQ(r.touchdown.matched, 1);
  EXPECT_NEAR(r.touchdown.delay_ms.mean, 10.0, 1e-9);
  EXPECT_NEAR(r.liftoff.delay_ms.mean, -10.0, 1e-9);
  EXPECT_NEAR(r.point_coverage, (380.0 + 2700.0) / true_stance, 1e-12);
  const double rms = std::sqrt((380 * 9e-6 + 2700 * 16e-6) / 3080.0);
  EXPECT_NEAR(r.point_error_m.rms, rms, 1e-12);
  // Leg 0's error is always with the others right; the others' error while leg 0 is wrong
  // (20 samples x 3 legs) goes to the misdetected bucket.
  EXPECT_EQ(r.point_error_misdetected_m.count, 60);
  EXPECT_NEAR(r.point_error_misdetected_m.rms, 0.004, 1e-12);
  EXPECT_NEAR(r.compute_time_us.p50, 10.0, 1e-12);
  EXPECT_NEAR(r.compute_time_us.max, 100.0, 1e-12);
  EXPECT_NE(ToJson(r).find("\"single_leg_accuracy\""), std::string::npos);
}

TEST(Metrics, CycleTrimAndEmpty) {
  std::vector<GroundTruth> truth;
  std::vector<ContactEstimate> est;
  Make(&truth, &est);
  EvaluationOptions opt;
  opt.settle_time_s = 0.1;
  opt.cycle_period_s = 0.4;  // span 0.1..0.999 -> two whole cycles, 0.1..0.9
  opt.skip_warm_up = false;
  EXPECT_EQ(Evaluate(truth, est, opt).samples, 801);
  opt.settle_time_s = 5.0;
  EXPECT_THROW(Evaluate(truth, est, opt), std::invalid_argument);
}

// ToJson of the known sequence, evaluated after 0.1 s, with leg 1's estimated contact point at
// sample `nan_at` set to NaN (-1: none).
std::string KnownSequenceJson(int nan_at) {
  std::vector<GroundTruth> truth;
  std::vector<ContactEstimate> est;
  Make(&truth, &est);
  if (nan_at >= 0) est[nan_at].legs[1].p_contact_H[0] = std::nan("");
  EvaluationOptions opt;
  opt.settle_time_s = 0.1;
  return ToJson(Evaluate(truth, est, opt));
}

TEST(Metrics, JsonWritesNonFiniteValuesAsNullAndListsThem) {
  const std::string json = KnownSequenceJson(300);
  EXPECT_EQ(json.find("nan"), std::string::npos) << json;
  EXPECT_NE(json.find("\"point_rms_m\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"non_finite\": [\"point_error_m.mean\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"non_finite_reason\": \"NaN"), std::string::npos) << json;
}

TEST(Metrics, JsonOfFiniteResultListsNothingNonFinite) {
  const std::string json = KnownSequenceJson(-1);
  EXPECT_NE(json.find("\"non_finite\": []"), std::string::npos) << json;
  EXPECT_NE(json.find("\"non_finite_reason\": null"), std::string::npos) << json;
}

}  // namespace
}  // namespace legwheel
