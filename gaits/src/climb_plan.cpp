// Stair climb: an open-loop static walk (lateral sequence) while the body follows the stair:
// hip heights keep stand_height_m above the line through the tread centres and the body
// pitches with it. Toe footholds are planned in the world on the step treads, clear of the
// nosings and risers (climb.rim_on_edge, the paper's climb, is planned by rim_climb_plan.cpp).
// Everything is planned once on a 5 ms grid; the 1 kHz path interpolates. The
// body's world position is not measured: the plan trusts that the contacts do not slip
// (climb.closed_loop runs it on proprioception instead: climb_feedback.hpp).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "climb_types.hpp"
#include "legwheel/leg_ik.hpp"
#include "legwheel/rim.hpp"
#include "plan_internal.hpp"

namespace legwheel::gaits {
namespace {

using namespace climb;  // the planner's own types (climb_types.hpp)

class ClimbPlanner {
 public:
  ClimbPlanner(const RobotDescription& robot, GaitPlan* plan)
      : robot_(robot), plan_(*plan), g_(plan->gait), s_(g_.stairs) {}

  void Run() {
    const double hx = robot_.p_BoH_B[0].x();
    // Stop the body once its rear hips are well over the top tread.
    const double x_end = g_.climb.end_x_m > 0.0
                             ? g_.climb.end_x_m
                             : s_.RiserX(s_.num_steps) + hx + g_.climb.nosing_margin_m + 0.15;
    if (x_end <= 0.0) PlanFail(g_, "climb.end_x_m", "the climb must end ahead of the start");
    if (s_.start_x_m < hx + 0.2) {
      PlanFail(g_, "stair_start_x_m",
               "the first riser must be at least 0.2 m ahead of the front hips");
    }
    // Body runs at speed_mps with a C1 ramp up and down: x(t) = v * integral of the weight.
    g_.stop_time_s = g_.start_delay_s + x_end / g_.speed_mps;
    plan_.gait.stop_time_s = g_.stop_time_s;
    const double t_body_stop = g_.stop_time_s + g_.ramp_s;
    const double t_end = t_body_stop + g_.period_s + 0.5;
    const int n = static_cast<int>(std::ceil(t_end / kDt)) + 1;
    plan_.timeline_dt_s = kDt;
    // Footholds on the nominal body path, then the body shift that keeps the COM over them.
    std::array<std::vector<Foothold>, kNumLegs> holds_of;
    for (int leg = 0; leg < kNumLegs; ++leg) holds_of[leg] = Footholds(leg, t_body_stop, t_end);
    if (g_.climb.keep_com_inside) {
      ComputeShift(holds_of, n);
    }
    plan_.body_timeline.assign(n, {0.0, 0.0, 0.0});
    for (int k = 0; k < n; ++k) {
      const BodyPose b = Body(k * kDt);
      plan_.body_timeline[k] = {b.x, b.z, b.pitch};
    }
    plan_.body_height_m = Body(0.0).z;
    double t_done = 0.0;
    // Toe targets in the hip frames first, so that a plan out of reach is reported as a whole.
    const double d_lo = ToeDistance(robot_.theta_min + 2.0 * M_PI / 180.0);
    const double d_hi = ToeDistance(robot_.theta_max - 2.0 * M_PI / 180.0);
    double d_min = 1e9, d_max = 0.0;
    std::string where_min, where_max;
    std::array<std::vector<Vec2>, kNumLegs> targets;
    std::array<std::vector<bool>, kNumLegs> stances;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const std::vector<Foothold>& holds = holds_of[leg];
      t_done = std::max(t_done, holds.back().t_td);
      targets[leg].resize(n);
      stances[leg].resize(n);
      size_t j = 0;
      for (int k = 0; k < n; ++k) {
        const double t = k * kDt;
        while (j + 1 < holds.size() && t >= holds[j + 1].t_td) ++j;
        Vec2 p_W = holds[j].p_W;
        bool stance = true;
        if (t >= holds[j].t_lo && j + 1 < holds.size()) {
          stance = false;
          const double s = (t - holds[j].t_lo) / (holds[j + 1].t_td - holds[j].t_lo);
          p_W = SwingPoint(holds[j].p_W, holds[j + 1].p_W, s);
        }
        targets[leg][k] = WorldToHip(leg, Body(t), p_W);
        stances[leg][k] = stance;
        const double d = targets[leg][k].norm();
        std::ostringstream os;
        if (d < d_min || d > d_max)
          os << kLegNames[leg] << (stance ? " stance" : " swing") << " t " << t;
        if (d < d_min) d_min = d, where_min = os.str();
        if (d > d_max) d_max = d, where_max = os.str();
      }
    }
    if (d_min < d_lo || d_max > d_hi) {
      std::ostringstream os;
      os << "toe targets span " << d_min << " m (" << where_min << ") to " << d_max << " m ("
         << where_max << ") from the hip; the leg reaches " << d_lo << " to " << d_hi << " m";
      PlanFail(g_, "stand_height_m / swing_height_m / speed_mps / stair geometry", os.str());
    }
    for (int leg = 0; leg < kNumLegs; ++leg) {
      auto& tl = plan_.timeline[leg];
      tl.assign(n, LegSample{});
      LegAngles prev{};
      for (int k = 0; k < n; ++k) {
        const double t = k * kDt;
        const Vec2& p_H = targets[leg][k];
        LegSample& out = tl[k];
        out.stance = stances[leg][k];
        out.p_HoC_H = p_H;
        const IkResult ik = SolveToeIk(robot_, p_H);
        if (!ik.ok()) {
          std::ostringstream os;
          os << kLegNames[leg] << " at t = " << t << " s: toe target (" << p_H.x() << ", "
             << p_H.y() << ") in the hip frame: " << ToString(ik.status);
          PlanFail(g_, "stand_height_m / stair geometry", os.str());
        }
        out.angles = ik.angles;
        if (out.stance) out.contact_segment = RimSegment::kToe;
        // Toe normal straight down in the world: beta plus the body pitch.
        out.contact_alpha_rad = -(ik.angles.beta_rad + Body(t).pitch);
        if (k > 0 && std::abs(out.angles.theta_rad - prev.theta_rad) > 0.1) {
          std::ostringstream os;
          os << kLegNames[leg] << " at t = " << t << " s: theta jumps from "
             << prev.theta_rad * 180.0 / M_PI << " to " << out.angles.theta_rad * 180.0 / M_PI
             << " deg in " << kDt << " s";
          PlanFail(g_, "speed_mps / swing_height_m", os.str());
        }
        prev = out.angles;
      }
    }
    plan_.neutral = {};
    for (int leg = 0; leg < kNumLegs; ++leg) plan_.neutral[leg] = plan_.timeline[leg][0].angles;
    plan_.end_time_s = std::min(t_end, t_done + 0.5);
  }

 private:
  double ShiftAt(double t) const {
    if (shift_.empty()) return 0.0;
    const double x = std::clamp(t / kDt, 0.0, static_cast<double>(shift_.size() - 1));
    const size_t i = std::min(static_cast<size_t>(x), shift_.size() - 1);
    const size_t j = std::min(i + 1, shift_.size() - 1);
    return shift_[i] + (shift_[j] - shift_[i]) * (x - static_cast<double>(i));
  }

  // Where the line y = 0 (the body's centre line) crosses the support polygon of the stance
  // toes at time index k: [*lo, *hi] in world x. Toes at the hips' y, polygon LF-RF-RH-LH.
  void SupportInterval(const std::array<std::vector<Foothold>, kNumLegs>& holds, int k, double* lo,
                       double* hi) const {
    const double t = k * kDt;
    Vec2 pts[kNumLegs];
    int m = 0;
    for (int leg : {kLF, kRF, kRH, kLH}) {
      const auto& h = holds[leg];
      size_t j = 0;
      while (j + 1 < h.size() && t >= h[j + 1].t_td) ++j;
      if (t >= h[j].t_lo && j + 1 < h.size()) continue;  // swinging
      pts[m++] = Vec2(h[j].p_W.x(), robot_.p_BoH_B[leg].y());
    }
    *lo = 1e9;
    *hi = -1e9;
    for (int e = 0; e < m; ++e) {
      const Vec2& p = pts[e];
      const Vec2& q = pts[(e + 1) % m];
      if ((p.y() > 0.0) == (q.y() > 0.0)) continue;
      const double x = p.x() + (q.x() - p.x()) * (0.0 - p.y()) / (q.y() - p.y());
      *lo = std::min(*lo, x);
      *hi = std::max(*hi, x);
    }
  }

  // Fore-aft body shift (m, on the time grid) that keeps the COM com_margin_m inside the
  // support polygon along the centre line: the smallest shift at every sample, spread over
  // +-0.35 s (largest magnitude wins) and smoothed over +-0.2 s so it starts before each swing.
  void ComputeShift(const std::array<std::vector<Foothold>, kNumLegs>& holds, int n) {
    const double m = g_.climb.com_margin_m;
    std::vector<double> raw(n, 0.0);
    for (int k = 0; k < n; ++k) {
      double lo, hi;
      SupportInterval(holds, k, &lo, &hi);
      if (lo > hi) continue;
      const double x = g_.speed_mps * GaitWeightIntegral(g_, k * kDt);
      if (lo + m > hi - m) {
        raw[k] = 0.5 * (lo + hi) - x;
      } else if (x < lo + m) {
        raw[k] = lo + m - x;
      } else if (x > hi - m) {
        raw[k] = hi - m - x;
      }
    }
    const int w1 = static_cast<int>(0.35 / kDt), w2 = static_cast<int>(0.2 / kDt);
    std::vector<double> wide(n, 0.0);
    for (int k = 0; k < n; ++k) {
      for (int j = std::max(0, k - w1); j <= std::min(n - 1, k + w1); ++j) {
        if (std::abs(raw[j]) > std::abs(wide[k])) wide[k] = raw[j];
      }
    }
    shift_.assign(n, 0.0);
    for (int k = 0; k < n; ++k) {
      double sum = 0.0;
      int cnt = 0;
      for (int j = std::max(0, k - w2); j <= std::min(n - 1, k + w2); ++j, ++cnt) sum += wide[j];
      shift_[k] = sum / cnt;
    }
    // The robot is spawned with its COM at x = 0: the shift the smoothing spreads back to t = 0
    // (before the first swing) is taken out over the start delay, so the plan starts where the
    // robot is (a shift left at t = 0 offsets every foothold against the stair).
    const double s0 = shift_[0];
    const double t_fade = std::max(g_.start_delay_s, kDt);
    for (int k = 0; k < n; ++k) shift_[k] -= s0 * (1.0 - SmoothStep(k * kDt / t_fade));
  }

  double ToeDistance(double theta) const {
    return ComputeLegPoints(robot_.linkage, theta, 0.0).side[0].G.norm();
  }

  BodyPose Body(double t) const {
    // Forward motion plus the fore-aft shift that keeps the COM inside the support triangle.
    const double x = g_.speed_mps * GaitWeightIntegral(g_, t) + ShiftAt(t);
    return StairBodyPose(robot_, s_, g_.stand_height_m, g_.climb.pitch_gain, x);
  }

  Vec2 HipW(int leg, const BodyPose& b) const { return HipInWorld(robot_, leg, b); }

  Vec2 WorldToHip(int leg, const BodyPose& b, const Vec2& p_W) const {
    return WorldToHipFrame(robot_, leg, b, p_W);
  }

  // Moves a nominal foothold x off the forbidden bands next to each riser.
  double SafeFootX(double x) const {
    for (int k = 1; k <= s_.num_steps; ++k) {
      const double lo = s_.RiserX(k) - g_.climb.edge_margin_m;    // toe in front of the riser face
      const double hi = s_.RiserX(k) + g_.climb.nosing_margin_m;  // toe behind the nosing
      if (x > lo && x < hi) return (x - lo < hi - x) ? lo : hi;
    }
    return x;
  }

  std::vector<Foothold> Footholds(int leg, double t_body_stop, double t_end) const {
    const double r = robot_.linkage.r;
    std::vector<Foothold> holds;
    Foothold first;
    first.t_td = 0.0;
    const double x0 = HipW(leg, Body(0.0)).x() + g_.foot_x_m;
    first.p_W = Vec2(x0, s_.HeightAt(x0) + r);  // where the robot is spawned
    holds.push_back(first);
    const double T = g_.period_s, t0 = g_.start_delay_s;
    const double t_swing = (1.0 - g_.duty_factor) * T;
    // Lift-offs: gait time tau = t - t0 with phase(tau) = duty.
    double m = std::ceil(-(g_.duty_factor - g_.phase_offset[leg]));
    for (;; m += 1.0) {
      const double t_lo = t0 + (g_.duty_factor - g_.phase_offset[leg] + m) * T;
      if (t_lo < t0) continue;
      if (t_lo > t_body_stop) break;
      holds.back().t_lo = t_lo;
      Foothold h;
      h.t_td = t_lo + t_swing;
      const double t_mid = std::min(h.t_td + 0.5 * g_.duty_factor * T, t_end);
      // Below the hip at mid-stance, moved forward along the pitched body's vertical by
      // foothold_tilt (0: straight below in the world, 1: along the body's -z axis).
      const BodyPose b_mid = Body(t_mid);
      const Vec2 hip = HipW(leg, b_mid);
      double x = hip.x() + g_.foot_x_m;
      for (int it = 0; it < 3; ++it) {
        x = hip.x() + g_.foot_x_m +
            g_.climb.foothold_tilt * std::tan(b_mid.pitch) * (hip.y() - s_.HeightAt(x) - r);
      }
      x = SafeFootX(x);
      // Toe planned stance_press below the tread: every stance leg keeps pushing on the tread
      // although the position-controlled legs sag under load by different amounts.
      h.p_W = Vec2(x, s_.HeightAt(x) + r - g_.climb.stance_press_m);
      holds.push_back(h);
    }
    holds.back().t_lo = t_end + 1.0;
    return holds;
  }

  // Toe path in the world from a to b: straight up to clear every edge in between, across,
  // and down (x waits for the lift; C1 at both ends).
  Vec2 SwingPoint(const Vec2& a, const Vec2& b, double s) const {
    const double r = robot_.linkage.r;
    double z_top = std::max(a.y(), b.y());
    for (double x = std::min(a.x(), b.x()) - 0.03; x <= std::max(a.x(), b.x()) + 0.03; x += 0.005) {
      z_top = std::max(z_top, s_.HeightAt(x) + r);
    }
    z_top += g_.swing_height_m;
    const double x = a.x() + (b.x() - a.x()) * SmoothStep((s - 0.1) / 0.65);
    const double z = s < 0.5 ? a.y() + (z_top - a.y()) * SmoothStep(s / 0.35)
                             : b.y() + (z_top - b.y()) * SmoothStep((1.0 - s) / 0.25);
    return Vec2(x, z);
  }

  const RobotDescription& robot_;
  GaitPlan& plan_;
  Gait g_;
  StairGeometry s_;
  std::vector<double> shift_;  // fore-aft body shift on the planning grid, m
};

}  // namespace

void PlanClimb(const RobotDescription& robot, GaitPlan* plan) {
  plan->rho_m = robot.linkage.r;
  const Gait asked = plan->gait;
  if (asked.climb.rim_on_edge) {  // the paper's climb: its own stop-and-shift sequence
    PlanRimClimb(robot, plan);
    return;
  }
  // Stairs steeper than kMaxPitchRad: the body pitches less than the stair (the plan pitches
  // about as far as the simulated body tolerates before it tips past its fall tilt).
  const StairGeometry& s = asked.stairs;
  const double slope = std::atan2(s.rise_m, s.depth_m);
  const double gain0 = std::min(asked.climb.pitch_gain, kMaxPitchRad / slope);
  std::string first_error;
  for (const ClimbAdaptation& c : ClimbAdaptations()) {
    plan->gait = asked;
    Gait& g = plan->gait;
    g.period_s = asked.period_s * c.stride_scale;
    g.stand_height_m = asked.stand_height_m + c.stand_offset_m;
    g.climb.pitch_gain = gain0;
    if (g.stand_height_m < asked.limits.stand_height_m[0] ||
        g.stand_height_m > asked.limits.stand_height_m[1]) {
      continue;
    }
    try {
      ClimbPlanner(robot, plan).Run();
      return;
    } catch (const ConfigError& e) {
      if (first_error.empty()) first_error = e.what();
    }
  }
  plan->gait = asked;
  throw ConfigError(first_error +
                    " (also with the stand height moved by up to 0.03 m and strides down to "
                    "0.55 of the planned; the stairs this climb plans are limits.stair_rise_m / "
                    "stair_run_m in " +
                    asked.source + ")");
}

}  // namespace legwheel::gaits
