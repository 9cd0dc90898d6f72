// A seeded variation of the commanded motion (motion_variation.* of sim.yaml): any command
// source run on a warped clock. The clock's rate is 1 + sum_k a_k cos(2 pi t / T_k + phi_k)
// over three components with periods T_k drawn from [0.5, 1.5] x period_s and phases phi_k
// from the seed, the amplitudes chosen so that the rate stays within 1 +- rate_amplitude: the
// gait speeds up and slows down (a speed profile) and its events move against the nominal
// timing (jitter). The warped time starts at 0 and its mean rate is 1.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "legwheel/gaits/command_source.hpp"
#include "legwheel/sim/sim_config.hpp"

namespace legwheel::sim {

/// The warped clock of a motion variation.
class VariedClock {
 public:
  VariedClock(const MotionVariationConfig& config, uint64_t seed);
  /// Warped time at sim time t_s, s (t_s itself when rate_amplitude is 0). No allocation.
  double At(double t_s) const;
  /// d At / dt at t_s.
  double Rate(double t_s) const;
  /// The sim time at which the warped clock reads tau_s (the inverse of At), s.
  double Inverse(double tau_s) const;

 private:
  std::array<double, 3> amplitude_s_{}, omega_radps_{}, phase_rad_{};
  double offset_s_ = 0.0;  // makes At(0) = 0
};

/// `inner` on the warped clock of `config` and `seed`; `inner` itself when rate_amplitude is 0.
std::unique_ptr<gaits::CommandSource> WithMotionVariation(
    std::unique_ptr<gaits::CommandSource> inner, const MotionVariationConfig& config,
    uint64_t seed);

}  // namespace legwheel::sim
