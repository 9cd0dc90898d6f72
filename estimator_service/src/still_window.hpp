// The localisation's stillness prior, its estimator side (internal): a fixed window of the
// legs' angles and the integrated gyro, the legs' stance ages and their last localised
// contacts; from them, per stance leg, the displacement inputs of StanceLegInput (the cost
// term itself is in localisation.cpp, see localisation.hpp).
#pragma once

#include <Eigen/Core>
#include <array>

#include "legwheel/estimator/dynamics.hpp"
#include "legwheel/estimator/estimator_config.hpp"
#include "legwheel/estimator/localisation.hpp"
#include "legwheel/linkage.hpp"

namespace legwheel {

/// Stillness window: a ring of kMaxStillWindowSamples running sums (fixed storage, no
/// allocation after construction). Per sample: Update (after the detector), Input per stance
/// leg (before the solve), then ForgetContacts and Remember per localised leg (after it).
class StillWindow {
 public:
  /// Off (Input never writes a term).
  StillWindow() = default;
  /// Needs config's still_* keys (validated: window + average below kMaxStillWindowSamples
  /// samples, still_force_n > 0, still_rolling_tol_m > 0), sample_period_s > 0, the hips from
  /// the body COM in {B} (m) and rim_plus_tyre_m = R + r of the linkage (m). The prior is on
  /// when config.still_weight > 0. Starts empty (Reset).
  StillWindow(const LocalisationConfig& config, double sample_period_s,
              const std::array<Eigen::Vector3d, kNumLegs>& p_BoH_B, double rim_plus_tyre_m);

  /// Empties the window, the stance ages and the remembered contacts.
  void Reset();

  /// One sample (estimator stage 6a). Needs q (theta_i, beta_i in rad; the other entries are
  /// not read), gyro_B (body rates, rad/s) and each leg's detected state (stance[leg]).
  /// Appends the angles and the integrated gyro to the window, counts the stance ages and
  /// forgets the contacts of the legs in swing. Does nothing when the prior is off.
  void Update(const VecQ& q, const std::array<double, 3>& gyro_B,
              const std::array<bool, kNumLegs>& stance);

  /// For detected stance leg `leg` (0..3) and the encoder noise scale noise_s (>= 1): writes
  /// into *in the angle and pitch changes over the window and the hip's displacement over it
  /// relative to the world, in {B}, and in->still_gain (the term's weight multiplier). Each
  /// other leg's remembered contact material point is taken as fixed, which gives the body's
  /// displacement; their per-component median (the mean of two), moved to this hip by the
  /// body's rotation. The leg and the other legs count only if in stance over the whole
  /// window, and the leg only if remembered; otherwise *in is not touched (still_gain 0).
  /// Gain: 1 / noise_s^2 times the leg's remembered contact force over still_force_n (at most
  /// 1), faded where a rolling rim's contact point moved by still_rolling_tol_m.
  void Input(int leg, double noise_s, StanceLegInput* in) const;

  /// Forgets every remembered contact (before the legs localised now are remembered).
  void ForgetContacts() { contact_ok_.fill(false); }
  /// Forgets leg `leg`'s remembered contact (0..3).
  void Forget(int leg) { contact_ok_[leg] = false; }
  /// Remembers leg `leg`'s (0..3) localised contact cp: its hip-frame point, the Jacobian of
  /// that material point and its force's magnitude.
  void Remember(int leg, const LegContactPoint& cp);

 private:
  struct Sample {
    std::array<double, kNumLegs> theta{}, beta{};     // running sums of the angles, rad
    Eigen::Vector3d phi_B = Eigen::Vector3d::Zero();  // running sum of the integrated gyro, rad
  };
  const Sample& At(int back) const {
    return ring_[(head_ - back + kMaxStillWindowSamples) % kMaxStillWindowSamples];
  }

  bool on_ = false;
  double period_s_ = 0.001;
  int window_ = 0;   // samples between the two means
  int average_ = 1;  // samples in each mean
  double force_n_ = 1.0;
  double rolling_tol_m_ = 1.0;
  double rim_plus_tyre_m_ = 0.0;
  std::array<Eigen::Vector3d, kNumLegs> p_BoH_B_{};
  std::array<Sample, kMaxStillWindowSamples> ring_;
  int head_ = 0, count_ = 0;
  Eigen::Vector3d phi_B_ = Eigen::Vector3d::Zero();  // integrated gyro, rad
  std::array<long, kNumLegs> stance_age_{};          // consecutive detected stance samples
  std::array<bool, kNumLegs> contact_ok_{};          // by leg: remembered contact valid
  std::array<Vec2, kNumLegs> contact_p_H_{};
  std::array<Mat2, kNumLegs> contact_J_{};
  std::array<double, kNumLegs> contact_f_{};  // its force's magnitude, N
};

}  // namespace legwheel
