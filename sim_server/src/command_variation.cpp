// The seeded motion variation: a command source on a warped clock (see command_variation.hpp).
#include "legwheel/sim/command_variation.hpp"

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace legwheel::sim {
namespace {

// A stream of its own for the motion (the sensor noise and the heights draw elsewhere).
uint64_t MotionSeed(uint64_t seed) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * 0x6d07e0ULL;  // SplitMix64 of a shifted seed
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class VariedSource final : public gaits::CommandSource {
 public:
  VariedSource(std::unique_ptr<gaits::CommandSource> inner, const VariedClock& clock)
      : inner_(std::move(inner)), clock_(clock) {}
  const std::string& Name() const override { return inner_->Name(); }
  gaits::InitialPose Initial() const override { return inner_->Initial(); }
  void Command(double t_s, const SensorSample& latest, MotorCommand* out) override {
    inner_->Command(clock_.At(t_s), latest, out);
  }
  bool Done(double t_s) const override { return inner_->Done(clock_.At(t_s)); }
  double CommandedSpeed() const override { return inner_->CommandedSpeed(); }
  bool PlannedStance(int leg, double t_s) const override {
    return inner_->PlannedStance(leg, clock_.At(t_s));
  }
  std::vector<gaits::PhaseWindow> Windows() const override {
    std::vector<gaits::PhaseWindow> w = inner_->Windows();
    for (auto& p : w) {
      p.t_begin_s = clock_.Inverse(p.t_begin_s);
      p.t_end_s = clock_.Inverse(p.t_end_s);
    }
    return w;
  }

 private:
  std::unique_ptr<gaits::CommandSource> inner_;
  VariedClock clock_;
};

}  // namespace

VariedClock::VariedClock(const MotionVariationConfig& config, uint64_t seed) {
  if (config.rate_amplitude <= 0.0) return;
  std::mt19937_64 rng(MotionSeed(seed));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (size_t k = 0; k < amplitude_s_.size(); ++k) {
    const double period_s = config.period_s * (0.5 + u(rng));
    omega_radps_[k] = 2.0 * M_PI / period_s;
    phase_rad_[k] = 2.0 * M_PI * u(rng);
    // Rate term a_k omega_k cos(.): each contributes at most rate_amplitude / 3.
    amplitude_s_[k] = config.rate_amplitude / (3.0 * omega_radps_[k]);
  }
  offset_s_ = -At(0.0);
}

double VariedClock::At(double t_s) const {
  double tau = t_s + offset_s_;
  for (size_t k = 0; k < amplitude_s_.size(); ++k) {
    if (amplitude_s_[k] != 0.0)
      tau += amplitude_s_[k] * std::sin(omega_radps_[k] * t_s + phase_rad_[k]);
  }
  return tau;
}

double VariedClock::Rate(double t_s) const {
  double r = 1.0;
  for (size_t k = 0; k < amplitude_s_.size(); ++k) {
    r += amplitude_s_[k] * omega_radps_[k] * std::cos(omega_radps_[k] * t_s + phase_rad_[k]);
  }
  return r;
}

double VariedClock::Inverse(double tau_s) const {
  // At is increasing (rate >= 0.8) and within sum a_k + |offset| of t: bisection.
  double span = std::abs(offset_s_);
  for (double a : amplitude_s_) span += a;
  double lo = tau_s - span - 1e-9, hi = tau_s + span + 1e-9;
  for (int i = 0; i < 100 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (At(mid) < tau_s ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::unique_ptr<gaits::CommandSource> WithMotionVariation(
    std::unique_ptr<gaits::CommandSource> inner, const MotionVariationConfig& config,
    uint64_t seed) {
  if (config.rate_amplitude <= 0.0 || !inner) return inner;
  return std::make_unique<VariedSource>(std::move(inner), VariedClock(config, seed));
}

}  // namespace legwheel::sim
