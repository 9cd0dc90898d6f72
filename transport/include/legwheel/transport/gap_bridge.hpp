// Bridging a short seq gap (a few lost samples) without resetting the observer: the estimator
// is stepped over samples interpolated between the last one it saw and the first one after the
// gap, so its fixed-rate filters and the momentum observer's integral keep their time base.
// The interpolated samples are never answered. Allocation-free, for the 1 kHz path.
#pragma once

#include "legwheel/types.hpp"

namespace legwheel::transport {

/// *out = the sample a fraction `f` (0..1) of the way from `before` to `after`: seq and stamp
/// interpolated (seq rounded down), angles, torques, gyro and accelerometer linearly, the
/// attitude quaternion q_WB normalised-linearly on the shorter arc; robot id of `after`.
void InterpolateSample(const SensorSample& before, const SensorSample& after, double f,
                       SensorSample* out);

}  // namespace legwheel::transport
