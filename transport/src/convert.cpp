#include "convert.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace legwheel::transport::detail {
namespace {

template <size_t N>
void CopyOut(const std::array<double, N>& in, double (&out)[N]) {
  for (size_t i = 0; i < N; ++i) out[i] = in[i];
}
template <size_t N>
void CopyIn(const double (&in)[N], std::array<double, N>* out) {
  for (size_t i = 0; i < N; ++i) (*out)[i] = in[i];
}

RimSegment SegmentFromWire(int32_t v) {
  return (v >= 0 && v < kNumSegments) ? static_cast<RimSegment>(v) : RimSegment::kNone;
}
ContactState StateFromWire(int32_t v) {
  if (v == static_cast<int32_t>(ContactState::kSwing)) return ContactState::kSwing;
  if (v == static_cast<int32_t>(ContactState::kStance)) return ContactState::kStance;
  return ContactState::kInvalid;
}

// Motor joint names in motor order (types.hpp): leg name + "_R" (phi_R) / "_L" (phi_L).
char kJointNames[kNumMotors][8] = {"LF_R", "LF_L", "RF_R", "RF_L", "RH_R", "RH_L", "LH_R", "LH_L"};

}  // namespace

void ToDds(const SensorSample& in, DdsSensorSample* out) {
  out->stamp_s = in.stamp_s;
  out->seq = in.seq;
  out->robot_id = in.robot_id;
  CopyOut(in.motor_angle_rad, out->motor_angle_rad);
  CopyOut(in.motor_torque_nm, out->motor_torque_nm);
  CopyOut(in.gyro_B, out->gyro_b);
  CopyOut(in.accel_B, out->accel_b);
  CopyOut(in.q_WB, out->q_wb);
}

void FromDds(const DdsSensorSample& in, SensorSample* out) {
  out->stamp_s = in.stamp_s;
  out->seq = in.seq;
  out->robot_id = in.robot_id;
  CopyIn(in.motor_angle_rad, &out->motor_angle_rad);
  CopyIn(in.motor_torque_nm, &out->motor_torque_nm);
  CopyIn(in.gyro_b, &out->gyro_B);
  CopyIn(in.accel_b, &out->accel_B);
  CopyIn(in.q_wb, &out->q_WB);
}

void ToDds(const GroundTruth& in, uint32_t robot_id, DdsGroundTruth* out) {
  out->stamp_s = in.stamp_s;
  out->seq = in.seq;
  out->robot_id = robot_id;
  for (int i = 0; i < kNumLegs; ++i) {
    const LegTruth& l = in.legs[i];
    legwheel_msgs_msg_dds__LegTruth_& o = out->legs[i];
    o.contact = l.contact;
    o.normal_force_n = l.normal_force_n;
    CopyOut(l.f_contact_W, o.f_contact_w);
    CopyOut(l.p_contact_W, o.p_contact_w);
    CopyOut(l.p_contact_H, o.p_contact_h);
    o.segment = static_cast<int32_t>(l.segment);
    o.alpha_rad = l.alpha_rad;
    o.num_points = l.num_points;
  }
  CopyOut(in.p_WB, out->p_wb);
  CopyOut(in.q_WB, out->q_wb);
  CopyOut(in.v_WB_W, out->v_wb_w);
  CopyOut(in.w_WB_B, out->w_wb_b);
  CopyOut(in.theta_rad, out->theta_rad);
  CopyOut(in.beta_rad, out->beta_rad);
}

void FromDds(const DdsGroundTruth& in, GroundTruth* out) {
  out->stamp_s = in.stamp_s;
  out->seq = in.seq;
  for (int i = 0; i < kNumLegs; ++i) {
    const legwheel_msgs_msg_dds__LegTruth_& l = in.legs[i];
    LegTruth& o = out->legs[i];
    o.contact = l.contact;
    o.normal_force_n = l.normal_force_n;
    CopyIn(l.f_contact_w, &o.f_contact_W);
    CopyIn(l.p_contact_w, &o.p_contact_W);
    CopyIn(l.p_contact_h, &o.p_contact_H);
    o.segment = SegmentFromWire(l.segment);
    o.alpha_rad = l.alpha_rad;
    o.num_points = l.num_points;
  }
  CopyIn(in.p_wb, &out->p_WB);
  CopyIn(in.q_wb, &out->q_WB);
  CopyIn(in.v_wb_w, &out->v_WB_W);
  CopyIn(in.w_wb_b, &out->w_WB_B);
  CopyIn(in.theta_rad, &out->theta_rad);
  CopyIn(in.beta_rad, &out->beta_rad);
}

void ToDds(const ContactEstimate& in, DdsContactEstimate* out) {
  out->stamp_s = in.stamp_s;
  out->seq = in.seq;
  out->robot_id = in.robot_id;
  out->status = in.status;
  for (int i = 0; i < kNumLegs; ++i) {
    const LegEstimate& l = in.legs[i];
    legwheel_msgs_msg_dds__LegEstimate_& o = out->legs[i];
    o.state = static_cast<int32_t>(l.state);
    o.stance_probability = l.stance_probability;
    o.tau_beta_nm = l.tau_beta_nm;
    o.f_theta_nm = l.f_theta_nm;
    o.f_rm_n = l.f_rm_n;
    o.f_rm_valid = l.f_rm_valid;
    o.segment = static_cast<int32_t>(l.segment);
    o.alpha_rad = l.alpha_rad;
    CopyOut(l.p_contact_H, o.p_contact_h);
    CopyOut(l.p_contact_B, o.p_contact_b);
    CopyOut(l.f_contact_H, o.f_contact_h);
  }
  CopyOut(in.w_body, out->w_body);
  out->residual = in.residual;
  out->compute_time_us = in.compute_time_us;
}

void FromDds(const DdsContactEstimate& in, ContactEstimate* out) {
  out->stamp_s = in.stamp_s;
  out->seq = in.seq;
  out->robot_id = in.robot_id;
  out->status = in.status;
  for (int i = 0; i < kNumLegs; ++i) {
    const legwheel_msgs_msg_dds__LegEstimate_& l = in.legs[i];
    LegEstimate& o = out->legs[i];
    o.state = StateFromWire(l.state);
    o.stance_probability = l.stance_probability;
    o.tau_beta_nm = l.tau_beta_nm;
    o.f_theta_nm = l.f_theta_nm;
    o.f_rm_n = l.f_rm_n;
    o.f_rm_valid = l.f_rm_valid;
    o.segment = SegmentFromWire(l.segment);
    o.alpha_rad = l.alpha_rad;
    CopyIn(l.p_contact_h, &o.p_contact_H);
    CopyIn(l.p_contact_b, &o.p_contact_B);
    CopyIn(l.f_contact_h, &o.f_contact_H);
  }
  CopyIn(in.w_body, &out->w_body);
  out->residual = in.residual;
  out->compute_time_us = in.compute_time_us;
}

DdsTime ToRosTime(double t_s) {
  DdsTime t{0, 0};
  if (!std::isfinite(t_s) || t_s <= 0.0) return t;
  constexpr double kMaxS = static_cast<double>(std::numeric_limits<int32_t>::max());
  if (t_s >= kMaxS) {
    t.sec = std::numeric_limits<int32_t>::max();
    t.nanosec = 999999999u;
    return t;
  }
  double sec = std::floor(t_s);
  double ns = std::round((t_s - sec) * 1e9);
  if (ns >= 1e9) {
    sec += 1.0;
    ns -= 1e9;
  }
  t.sec = static_cast<int32_t>(sec);
  t.nanosec = static_cast<uint32_t>(ns);
  return t;
}

double FromRosTime(const DdsTime& t) { return static_cast<double>(t.sec) + 1e-9 * t.nanosec; }

void ToImu(const SensorSample& in, const ImuCovariance& cov, char* frame_id, DdsImu* out) {
  out->header.stamp = ToRosTime(in.stamp_s);
  out->header.frame_id = frame_id;
  out->orientation.w = in.q_WB[0];
  out->orientation.x = in.q_WB[1];
  out->orientation.y = in.q_WB[2];
  out->orientation.z = in.q_WB[3];
  out->angular_velocity.x = in.gyro_B[0];
  out->angular_velocity.y = in.gyro_B[1];
  out->angular_velocity.z = in.gyro_B[2];
  out->linear_acceleration.x = in.accel_B[0];
  out->linear_acceleration.y = in.accel_B[1];
  out->linear_acceleration.z = in.accel_B[2];
  for (int i = 0; i < 9; ++i) {
    const bool diag = (i % 4) == 0;
    out->orientation_covariance[i] = diag ? cov.orientation_var : 0.0;
    out->angular_velocity_covariance[i] = diag ? cov.angular_velocity_var : 0.0;
    out->linear_acceleration_covariance[i] = diag ? cov.linear_acceleration_var : 0.0;
  }
}

void InitJointState(JointStateStorage* storage, char* frame_id, DdsJointState* out) {
  std::memset(out, 0, sizeof(*out));
  for (int i = 0; i < kNumMotors; ++i) storage->names[i] = kJointNames[i];
  out->header.frame_id = frame_id;
  out->name._maximum = out->name._length = kNumMotors;
  out->name._buffer = storage->names.data();
  out->name._release = false;
  out->position._maximum = out->position._length = kNumMotors;
  out->position._buffer = storage->position.data();
  out->position._release = false;
  out->velocity._maximum = out->velocity._length = 0;
  out->velocity._buffer = nullptr;
  out->velocity._release = false;
  out->effort._maximum = out->effort._length = kNumMotors;
  out->effort._buffer = storage->effort.data();
  out->effort._release = false;
}

void ToJointState(const SensorSample& in, JointStateStorage* storage, DdsJointState* out) {
  out->header.stamp = ToRosTime(in.stamp_s);
  storage->position = in.motor_angle_rad;
  storage->effort = in.motor_torque_nm;
}

}  // namespace legwheel::transport::detail
