// Public API of the contact estimator: simplified 12-DOF dynamics, discrete generalized
// momentum observer, contact state detector, contact point localisation.
// This is the only header the service (DDS), the offline replay, the tests and the benchmarks
// need. Plain C++17, no DDS, no Bullet.
//
// Real-time contract: the constructor and LoadEstimatorConfig allocate and may throw
// (ConfigError, std::invalid_argument). Step() and Reset() never allocate, never throw and
// never log; faults come back as EstimateStatus bits (common/include/legwheel/types.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "legwheel/estimator/adaptation.hpp"
#include "legwheel/estimator/estimator_config.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/sample_validation.hpp"
#include "legwheel/types.hpp"

namespace legwheel {

/// The estimator. One instance per robot; not thread-safe (call Step from one thread).
class Estimator {
 public:
  /// Needs a valid robot description (LoadRobotDescription) and config; fits R_m, I_c,
  /// allocates all scratch. Throws ConfigError on an invalid config.
  Estimator(const RobotDescription& robot, const EstimatorConfig& config);
  ~Estimator();
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;
  Estimator(Estimator&&) noexcept;
  Estimator& operator=(Estimator&&) noexcept;

  /// Processes one 1 kHz sensor sample and fills *out (seq, stamp, robot_id copied; per-leg
  /// state, probability, wrench, contact point and force; w_body; residual; compute time).
  /// Returns the EstimateStatus bits also written to out->status. Never allocates or throws.
  /// A sample with NaN/inf/out-of-range fields is not used: the internal state is kept, the
  /// output holds the last good estimate with kEstimateBadInput set.
  uint32_t Step(const SensorSample& sample, ContactEstimate* out);

  /// Re-initialises the filters and the observer; the next Step starts a new warm-up.
  void Reset();

  /// The config in use.
  const EstimatorConfig& config() const;
  /// The limits Step validates every sample against: config().limits with the robot's theta
  /// range (joint limits widened by 5 deg). Give the same to the transport so that both
  /// reject the same samples.
  const SampleLimits& sample_limits() const;

  /// Current noise and payload estimates (all neutral when adaptation is off or the detector
  /// mode is paper).
  AdaptationState adaptation_state() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace legwheel
