// Test helper: plain samples with every field distinct and non-trivial, and field-by-field
// equality checks (exact: the transport must not change a single bit).
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "legwheel/types.hpp"

namespace legwheel::test {

/// A plausible sample (passes ValidateSample with default limits), all fields from `seq`.
inline SensorSample MakeSample(uint64_t seq, uint32_t robot_id = 0) {
  SensorSample s;
  s.seq = seq;
  s.stamp_s = 0.001 * static_cast<double>(seq) + 1.0 / 3.0;
  s.robot_id = robot_id;
  for (int i = 0; i < kNumMotors; ++i) {
    s.motor_angle_rad[i] = 0.1 * i + 1e-3 * static_cast<double>(seq % 1000) + M_PI / 7.0;
    s.motor_torque_nm[i] = -3.0 + 0.77 * i + std::sin(0.01 * static_cast<double>(seq));
  }
  for (int k = 0; k < 3; ++k) {
    s.gyro_B[k] = 0.01 * (k + 1) * std::cos(0.02 * static_cast<double>(seq));
    s.accel_B[k] = (k == 2 ? 9.81 : 0.1 * k) + 1e-4 * static_cast<double>(seq % 97);
  }
  const double a = 0.001 * static_cast<double>(seq % 500);
  s.q_WB = {std::cos(a), std::sin(a), 0.0, 0.0};
  return s;
}

inline GroundTruth MakeTruth(uint64_t seq) {
  GroundTruth t;
  t.seq = seq;
  t.stamp_s = 0.001 * static_cast<double>(seq) + 0.1;
  for (int i = 0; i < kNumLegs; ++i) {
    LegTruth& l = t.legs[i];
    l.contact = (i + seq) % 2 == 0;
    l.normal_force_n = 40.0 + i + 1.0 / 7.0;
    l.f_contact_W = {1.0 * i, 2.0 + i, 50.0 / 3.0};
    l.p_contact_W = {0.3 * i, -0.2, 0.01};
    l.p_contact_H = {0.05 * i, -0.2};
    l.segment = static_cast<RimSegment>(i);
    l.alpha_rad = 0.3 - 0.1 * i;
    l.num_points = i + 1;
  }
  t.p_WB = {1.0, 2.0, 0.3};
  t.q_WB = {0.9, 0.1, 0.2, std::sqrt(1.0 - 0.81 - 0.01 - 0.04)};
  t.v_WB_W = {0.5, 0.01, -0.02};
  t.w_WB_B = {0.1, 0.2, 0.3};
  t.theta_rad = {0.3, 0.4, 0.5, 0.6};
  t.beta_rad = {-0.1, 0.1, -0.2, 0.2};
  return t;
}

inline ContactEstimate MakeEstimate(uint64_t seq, uint32_t robot_id = 0) {
  ContactEstimate e;
  e.seq = seq;
  e.stamp_s = 0.001 * static_cast<double>(seq) + 1.0 / 3.0;
  e.robot_id = robot_id;
  e.status = kEstimateWarmUp | kEstimateNotLocalised;
  for (int i = 0; i < kNumLegs; ++i) {
    LegEstimate& l = e.legs[i];
    l.state = i % 2 ? ContactState::kStance : ContactState::kSwing;
    l.stance_probability = 0.25 * i + 1e-9;
    l.tau_beta_nm = -1.5 + i;
    l.f_theta_nm = 2.5 * i;
    l.f_rm_n = 100.0 / 3.0 + i;
    l.f_rm_valid = i != 2;
    l.segment = i == 3 ? RimSegment::kNone : static_cast<RimSegment>(i + 1);
    l.alpha_rad = 0.123 * i;
    l.p_contact_H = {0.01 * i, -0.21};
    l.p_contact_B = {0.25, -0.15 * i, -0.2};
    l.f_contact_H = {3.0, 60.0 + i};
  }
  e.w_body = {1.0, 200.0, 0.3, -0.4};
  e.residual = 1e-7;
  e.compute_time_us = 12.5;
  return e;
}

inline void ExpectEqual(const SensorSample& a, const SensorSample& b) {
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.stamp_s, b.stamp_s);
  EXPECT_EQ(a.robot_id, b.robot_id);
  EXPECT_EQ(a.motor_angle_rad, b.motor_angle_rad);
  EXPECT_EQ(a.motor_torque_nm, b.motor_torque_nm);
  EXPECT_EQ(a.gyro_B, b.gyro_B);
  EXPECT_EQ(a.accel_B, b.accel_B);
  EXPECT_EQ(a.q_WB, b.q_WB);
}

inline void ExpectEqual(const GroundTruth& a, const GroundTruth& b) {
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.stamp_s, b.stamp_s);
  for (int i = 0; i < kNumLegs; ++i) {
    EXPECT_EQ(a.legs[i].contact, b.legs[i].contact);
    EXPECT_EQ(a.legs[i].normal_force_n, b.legs[i].normal_force_n);
    EXPECT_EQ(a.legs[i].f_contact_W, b.legs[i].f_contact_W);
    EXPECT_EQ(a.legs[i].p_contact_W, b.legs[i].p_contact_W);
    EXPECT_EQ(a.legs[i].p_contact_H, b.legs[i].p_contact_H);
    EXPECT_EQ(a.legs[i].segment, b.legs[i].segment);
    EXPECT_EQ(a.legs[i].alpha_rad, b.legs[i].alpha_rad);
    EXPECT_EQ(a.legs[i].num_points, b.legs[i].num_points);
  }
  EXPECT_EQ(a.p_WB, b.p_WB);
  EXPECT_EQ(a.q_WB, b.q_WB);
  EXPECT_EQ(a.v_WB_W, b.v_WB_W);
  EXPECT_EQ(a.w_WB_B, b.w_WB_B);
  EXPECT_EQ(a.theta_rad, b.theta_rad);
  EXPECT_EQ(a.beta_rad, b.beta_rad);
}

inline void ExpectEqual(const ContactEstimate& a, const ContactEstimate& b) {
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.stamp_s, b.stamp_s);
  EXPECT_EQ(a.robot_id, b.robot_id);
  EXPECT_EQ(a.status, b.status);
  for (int i = 0; i < kNumLegs; ++i) {
    const LegEstimate& x = a.legs[i];
    const LegEstimate& y = b.legs[i];
    EXPECT_EQ(x.state, y.state);
    EXPECT_EQ(x.stance_probability, y.stance_probability);
    EXPECT_EQ(x.tau_beta_nm, y.tau_beta_nm);
    EXPECT_EQ(x.f_theta_nm, y.f_theta_nm);
    EXPECT_EQ(x.f_rm_n, y.f_rm_n);
    EXPECT_EQ(x.f_rm_valid, y.f_rm_valid);
    EXPECT_EQ(x.segment, y.segment);
    EXPECT_EQ(x.alpha_rad, y.alpha_rad);
    EXPECT_EQ(x.p_contact_H, y.p_contact_H);
    EXPECT_EQ(x.p_contact_B, y.p_contact_B);
    EXPECT_EQ(x.f_contact_H, y.f_contact_H);
  }
  EXPECT_EQ(a.w_body, b.w_body);
  EXPECT_EQ(a.residual, b.residual);
  EXPECT_EQ(a.compute_time_us, b.compute_time_us);
}

}  // namespace legwheel::test
