// Plain data exchanged between the simulator, the estimator, the transport and the tools.
// No Eigen, no DDS: fixed-size arrays of doubles in SI units, so every layer can copy them
// without allocation.
//
// Conventions used in every file and message of this project:
//  - Leg order: LF, RF, RH, LH (index 0..3), see kLegNames.
//  - Motor order inside a leg: phi_R then phi_L (paper eq. 1); motor k of leg i is at 2*i + k.
//  - {W} world: z up. {B} body: origin at the body COM, x forward, y left, z up.
//  - Hip frame {H_i}: origin at hip O_i, axes parallel to {B}; the leg moves in its x-z plane.
//  - Vectors named v_<what>_<frame>; angles in radians, forces in N, torques in N m.
#pragma once

#include <array>
#include <cstdint>

namespace legwheel {

constexpr int kNumLegs = 4;
constexpr int kNumMotors = 2 * kNumLegs;
enum Leg : int { kLF = 0, kRF = 1, kRH = 2, kLH = 3 };
constexpr std::array<const char*, kNumLegs> kLegNames = {"LF", "RF", "RH", "LH"};

/// Contact segments of one leg-wheel rim (paper Fig. 2), in the order of the rim from the
/// left upper rim round to the right upper rim. kNone means "no contact".
enum class RimSegment : int {
  kUpperL = 0,
  kLowerL = 1,
  kToe = 2,
  kLowerR = 3,
  kUpperR = 4,
  kNone = -1
};
constexpr int kNumSegments = 5;
constexpr std::array<const char*, kNumSegments> kSegmentNames = {"upper_L", "lower_L", "toe",
                                                                 "lower_R", "upper_R"};

/// One 1 kHz sensor sample: what the robot's motor drivers and IMU give. Proprioceptive only.
struct SensorSample {
  uint64_t seq = 0;                                  ///< sample counter, +1 per sample
  double stamp_s = 0.0;                              ///< sample time (sim time), s
  uint32_t robot_id = 0;                             ///< which robot sent it
  std::array<double, kNumMotors> motor_angle_rad{};  ///< encoder angles [phi_R, phi_L] per leg
  std::array<double, kNumMotors> motor_torque_nm{};  ///< torque feedback, N m (applied torque)
  std::array<double, 3> gyro_B{};                    ///< body angular velocity in {B}, rad/s
  std::array<double, 3> accel_B{};                 ///< specific force at the body COM in {B}, m/s^2
  std::array<double, 4> q_WB{1.0, 0.0, 0.0, 0.0};  ///< attitude of {B} in {W}, (w, x, y, z)
};

/// Ground truth of one leg at one sample (evaluation only; the estimator never reads it).
struct LegTruth {
  bool contact = false;                    ///< total normal force > contact threshold
  double normal_force_n = 0.0;             ///< total normal force of the leg on the terrain, N
  std::array<double, 3> f_contact_W{};     ///< total contact force on the leg, {W}, N
  std::array<double, 3> p_contact_W{};     ///< force-weighted contact centroid, {W}, m
  std::array<double, 2> p_contact_H{};     ///< same point in the hip frame, (x, z), m
  RimSegment segment = RimSegment::kNone;  ///< segment of the largest-force contact point
  double alpha_rad = 0.0;                  ///< rim coordinate of that point (see rim.hpp)
  int num_points = 0;                      ///< contact points summed
};

/// Ground truth of the whole robot at one sample.
struct GroundTruth {
  uint64_t seq = 0;
  double stamp_s = 0.0;
  std::array<LegTruth, kNumLegs> legs{};
  std::array<double, 3> p_WB{};                    ///< body COM position in {W}, m
  std::array<double, 4> q_WB{1.0, 0.0, 0.0, 0.0};  ///< body attitude (w, x, y, z)
  std::array<double, 3> v_WB_W{};                  ///< body COM velocity in {W}, m/s
  std::array<double, 3> w_WB_B{};                  ///< body angular velocity in {B}, rad/s
  std::array<double, kNumLegs> theta_rad{};        ///< true linkage angles theta, rad
  std::array<double, kNumLegs> beta_rad{};         ///< true leg rotations beta, rad
};

/// Motor position commands of one sample (what the gait or a script asks the PID for).
struct MotorCommand {
  uint64_t seq = 0;
  double stamp_s = 0.0;
  std::array<double, kNumMotors> motor_angle_rad{};  ///< target [phi_R, phi_L] per leg
};

/// Detector state of one leg.
enum class ContactState : int { kSwing = 0, kStance = 1, kInvalid = -1 };

/// Estimate of one leg at one sample.
struct LegEstimate {
  ContactState state = ContactState::kSwing;
  double stance_probability = 0.0;         ///< P(stance), in [0, 1]
  double tau_beta_nm = 0.0;                ///< estimated external torque on the beta row, N m
  double f_theta_nm = 0.0;                 ///< estimated external generalized force, theta row, N m
  double f_rm_n = 0.0;                     ///< same along R_m, N (0 where dR_m/dtheta is ~0)
  bool f_rm_valid = false;                 ///< f_rm_n defined (|dR_m/dtheta| large enough)
  RimSegment segment = RimSegment::kNone;  ///< localised segment (kNone in swing)
  double alpha_rad = 0.0;                  ///< localised rim coordinate
  std::array<double, 2> p_contact_H{};     ///< contact point in the hip frame (x, z), m
  std::array<double, 3> p_contact_B{};     ///< contact point in {B}, m
  std::array<double, 2> f_contact_H{};     ///< contact force (F_x, F_z) in the hip frame, N
};

/// Status flags of an estimate (bit set).
enum EstimateStatus : uint32_t {
  kEstimateOk = 0,
  kEstimateWarmUp = 1u << 0,        ///< observer still within its warm-up time
  kEstimateBadInput = 1u << 1,      ///< the sample had NaN/inf/out-of-range fields; state kept
  kEstimateReset = 1u << 2,         ///< observer re-initialised at this sample
  kEstimateNotLocalised = 1u << 3,  ///< localisation skipped or ill-posed
  kEstimateStale = 1u << 4,  ///< set by the simulator: arrived later than its max estimate age
};

/// The estimator's answer to one sensor sample.
struct ContactEstimate {
  uint64_t seq = 0;      ///< seq of the sample answered
  double stamp_s = 0.0;  ///< stamp of the sample answered
  uint32_t robot_id = 0;
  uint32_t status = kEstimateOk;  ///< EstimateStatus bits
  std::array<LegEstimate, kNumLegs> legs{};
  std::array<double, 4> w_body{};  ///< body wrench [F_x N, F_z N, tau_roll N m, tau_pitch N m]
  double residual = 0.0;           ///< weighted localisation residual (eq. 18)
  double compute_time_us = 0.0;    ///< estimator step time
};

}  // namespace legwheel
