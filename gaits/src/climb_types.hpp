// Internal types of the stair-climb planners (climb_plan.cpp, rim_climb_plan.cpp): the planning
// grid, the body pose on it and one toe foothold of the static walk.
#pragma once

#include <cmath>
#include <vector>

#include "legwheel/linkage.hpp"
#include "legwheel/rim.hpp"
#include "plan_internal.hpp"

namespace legwheel::gaits::climb {

constexpr double kDt = 0.005;  // planning grid, s

// Largest body pitch the climb plans, rad: on steeper stairs climb.pitch_gain is lowered to it
// (the default 0.12 m / 0.30 m stair, 21.8 deg, climbs; 0.12 / 0.28, 23.2 deg, tips over 30 deg).
constexpr double kMaxPitchRad = 22.0 * M_PI / 180.0;

// One way of fitting the climb to a stair the gait file's values do not reach on: the period
// (stride at the same speed) scaled and the stand height moved. Tried in order; the first
// that plans wins, so a stair the file's values plan on keeps them.
struct ClimbAdaptation {
  double stride_scale = 1.0;
  double stand_offset_m = 0.0;
};
inline const std::vector<ClimbAdaptation>& ClimbAdaptations() {
  static const std::vector<ClimbAdaptation> list = [] {
    std::vector<ClimbAdaptation> l;
    for (double scale : {1.0, 0.85, 0.7, 0.55}) {
      for (double dz : {0.0, -0.01, 0.01, -0.02, 0.02, -0.03, 0.03}) l.push_back({scale, dz});
    }
    return l;
  }();
  return list;
}

// C1 clamp of u to [0, n] with quadratic corners of half-width w.
inline double SoftClamp(double u, double n, double w) {
  if (u <= -w) return 0.0;
  if (u < w) return (u + w) * (u + w) / (4.0 * w);
  if (u <= n - w) return u;
  if (u < n + w) return n - (n + w - u) * (n + w - u) / (4.0 * w);
  return n;
}

struct BodyPose {
  double x = 0, z = 0, pitch = 0;  // COM (x, z) in {W}; pitch nose-up, rad (CCW in x-z)
};

// Height of the line through the tread centres (ground: 0, top: N * rise), C1 at both ends, m.
inline double StairLine(const StairGeometry& s, double x_W) {
  const double u = (x_W - (s.start_x_m - 0.5 * s.depth_m)) / s.depth_m;
  return s.rise_m * SoftClamp(u, s.num_steps, 0.5);
}

// Body pose with its COM at world x_W: the hips stand_height_m above the stair line, the body
// pitched by pitch_gain times the slope between the front and rear hips' points of that line.
inline BodyPose StairBodyPose(const RobotDescription& robot, const StairGeometry& s,
                              double stand_height_m, double pitch_gain, double x_W) {
  const double hx = robot.p_BoH_B[0].x();
  BodyPose b;
  b.x = x_W;
  const double z_f = StairLine(s, x_W + hx) + stand_height_m;
  const double z_r = StairLine(s, x_W - hx) + stand_height_m;
  b.pitch = pitch_gain * std::atan2(z_f - z_r, 2.0 * hx);
  b.z = 0.5 * (z_f + z_r) - robot.p_BoH_B[0].z();
  return b;
}

// Hip of `leg` in {W} (x, z), m, for body pose b.
inline Vec2 HipInWorld(const RobotDescription& robot, int leg, const BodyPose& b) {
  const Vec2 p_BoH(robot.p_BoH_B[leg].x(), robot.p_BoH_B[leg].z());
  return Vec2(b.x, b.z) + RotBeta(b.pitch) * p_BoH;
}

// World point p_W (x, z) in the hip frame {H} of `leg`, m, for body pose b.
inline Vec2 WorldToHipFrame(const RobotDescription& robot, int leg, const BodyPose& b,
                            const Vec2& p_W) {
  return RotBeta(-b.pitch) * (p_W - HipInWorld(robot, leg, b));
}

struct Foothold {
  double t_td = 0.0;  // touch-down time (0 for the initial stance)
  double t_lo = 0.0;  // lift-off time (end of plan for the last one)
  Vec2 p_W;           // toe centre G in the world (x, z)
};

}  // namespace legwheel::gaits::climb
