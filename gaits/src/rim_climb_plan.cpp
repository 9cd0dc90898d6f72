// The paper's stair climb (climb.rim_on_edge) as a stop-and-shift sequence, after the robot
// group's StairClimb state machine: one leg at a time swings while the other three stand with
// the COM climb.com_margin_m inside their support triangle; before each swing the body shifts
// on all four legs until it is there (forward before a hind swing, back before a front one).
// At every riser each leg lays an upper rim on the nosing from above, with the rim's centre
// above the edge, and keeps that tyre point (a fixed alpha) on the edge while the body moves on:
// the leg turns over the nosing and lifts the body. The rim stays only while the contact normal
// (edge -> rim centre) is within climb.edge_normal_deg of the vertical, so the nosing carries
// weight without sliding (friction 0.8: 39 deg); the toe footholds on the treads are kept clear
// of risers and nosings. The body follows the stair line (hips stand_height_m above the line
// through the tread centres, pitching with it) as a function of its x only. Planned once on a
// 5 ms grid, open loop: the stair is the gait file's, never the simulator's.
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

using namespace climb;

constexpr double kThetaMargin = 3.0 * M_PI / 180.0;  // stance theta kept off the linkage limits
constexpr double kMinClearance = 0.003;              // rest of a stance leg off the stair, m
constexpr double kMaxEdgeThetaRad = 135.0 * M_PI / 180.0;  // a rim laid on a nosing: not wider
constexpr double kPivotStepRad = 0.2;  // a rim met in stance closes its last mm in one step
constexpr double kPivotMinUp = 0.5;    // a rim met in stance: normal within 60 deg of vertical
constexpr int kMaxSwings = 400;        // a sequence that long does not progress

// One stance of a leg: a toe on a tread (p_W: toe centre G) or a rim point on a nosing (p_W:
// the rounding's centre; the tyre touches it at edge_radius_m from there).
struct Hold {
  Vec2 p_W = Vec2::Zero();
  bool edge = false;
  RimSegment segment = RimSegment::kToe;
  double alpha_rad = 0.0;
  int riser = 1;       // the riser this stance is in front of (a toe) or on (a rim)
  bool pivot = false;  // a toe that met its nosing in stance and pivots on it (rim on the edge)
  LegAngles a = {};    // leg angles at the last evaluation (Newton start for the next)
};

class RimClimbPlanner {
 public:
  RimClimbPlanner(const RobotDescription& robot, GaitPlan* plan)
      : robot_(robot), plan_(*plan), g_(plan->gait), s_(g_.stairs), c_(g_.climb) {}

  void Run() {
    const double hx = robot_.p_BoH_B[0].x();
    if (s_.start_x_m < hx + 0.2) {
      PlanFail(g_, "stair_start_x_m",
               "the first riser must be at least 0.2 m ahead of the front hips");
    }
    x_ = 0.0;
    d_lo_ = ComputeLegPoints(robot_.linkage, robot_.theta_min + kThetaMargin, 0.0).side[0].G.norm();
    d_hi_ = ComputeLegPoints(robot_.linkage, robot_.theta_max - kThetaMargin, 0.0).side[0].G.norm();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const double x0 = HipW(leg, PoseAt(0.0)).x();
      holds_[leg].p_W = Vec2(x0, s_.HeightAt(x0) + robot_.linkage.r);
      if (!StanceAngles(leg, PoseAt(0.0), &holds_[leg], nullptr)) {
        PlanFail(g_, "stand_height_m", "the standing pose is out of the legs' reach");
      }
      climbed_[leg] = 0;
    }
    Emit(g_.start_delay_s, x_, x_, -1, {});
    // Stop once every leg is up and the rear hips are well over the top tread.
    const double x_stop =
        c_.end_x_m > 0.0 ? c_.end_x_m : s_.RiserX(s_.num_steps) + hx + c_.nosing_margin_m + 0.15;
    int swings = 0;
    while (!AllUp() || x_ < x_stop) {
      if (++swings > kMaxSwings) {
        PlanFail(g_, "climb.stride_m / com_margin_m / stair geometry",
                 "the sequence makes no progress (" + Progress() + ")");
      }
      // The leg whose foothold is furthest behind its hip swings first, among those that can
      // swing with the COM com_margin_m inside the other three's triangle (at least 3/4 of it)
      // and whose next hold is ahead of the present one; else the one with the most margin.
      std::array<int, kNumLegs> by_lag = {kLF, kRF, kRH, kLH};
      const BodyPose b = PoseAt(x_);
      std::sort(by_lag.begin(), by_lag.end(), [&](int p, int q) {
        return holds_[p].p_W.x() - HipW(p, b).x() < holds_[q].p_W.x() - HipW(q, b).x();
      });
      int pick = -1, best = -1, pick_climbed = 0;
      double pick_x = x_, best_x = x_, best_margin = -1e9;
      Hold pick_hold;
      for (int leg : by_lag) {
        double margin = 0.0;
        const double x = ShiftTarget(leg, &margin);
        if (margin < 0.75 * c_.com_margin_m - 1e-9) {
          if (margin > best_margin) best = leg, best_x = x, best_margin = margin;
          continue;
        }
        int climbed = 0;
        const Hold h = NextHold(leg, x, &climbed);
        if (h.edge == holds_[leg].edge && h.p_W.x() < holds_[leg].p_W.x() + 0.025) continue;
        Hold check = h;
        if (!StanceAngles(leg, PoseAt(x), &check, nullptr)) continue;
        pick = leg, pick_x = x, margin_ = margin, pick_hold = h, pick_climbed = climbed;
        break;
      }
      if (pick < 0) {
        if (best < 0 || best_margin < 0.01) {
          PlanFail(g_, "climb.com_margin_m / stride_m / stair geometry",
                   "no leg can swing with the COM inside the other three's triangle (" +
                       Progress() + ")");
        }
        pick = best, pick_x = best_x, margin_ = best_margin;
        pick_hold = NextHold(pick, pick_x, &pick_climbed);
      }
      Shift(pick_x);
      climbed_[pick] = pick_climbed;
      SwingLeg(pick, pick_hold);
    }
    // Stand on all four: the COM between the front and hind footholds.
    const double mid =
        0.25 * (holds_[0].p_W.x() + holds_[1].p_W.x() + holds_[2].p_W.x() + holds_[3].p_W.x());
    Shift(ReachableX(x_, mid, -1));
    Emit(0.5, x_, x_, -1, {});
    plan_.neutral = {};
    for (int leg = 0; leg < kNumLegs; ++leg) plan_.neutral[leg] = plan_.timeline[leg][0].angles;
    plan_.timeline_dt_s = kDt;
    plan_.body_height_m = PoseAt(0.0).z;
    plan_.end_time_s = kDt * static_cast<double>(plan_.body_timeline.size() - 1);
    // The commanded speed of this climb is its planned mean speed (the shifts run at speed_mps).
    plan_.gait.speed_mps = x_ / plan_.end_time_s;
    plan_.gait.stop_time_s = plan_.end_time_s;
    if (upper_samples_ == 0) {
      PlanFail(g_, "stand_height_m / stair geometry",
               "no stance of any leg can rest an upper rim on a nosing");
    }
  }

 private:
  bool AllUp() const {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (climbed_[leg] < s_.num_steps) return false;
    }
    return true;
  }

  std::string Progress() const {
    std::ostringstream os;
    os << "body x " << x_ << " m, risers climbed LF " << climbed_[kLF] << " RF " << climbed_[kRF]
       << " RH " << climbed_[kRH] << " LH " << climbed_[kLH];
    return os.str();
  }

  // Body pose with its COM at world x: hips stand_height_m above the stair line, pitched with it.
  BodyPose PoseAt(double x) const {
    return StairBodyPose(robot_, s_, g_.stand_height_m, c_.pitch_gain, x);
  }

  Vec2 HipW(int leg, const BodyPose& b) const { return HipInWorld(robot_, leg, b); }

  Vec2 WorldToHip(int leg, const BodyPose& b, const Vec2& p_W) const {
    return WorldToHipFrame(robot_, leg, b, p_W);
  }

  // Centre of the rounding of nosing k in {W}.
  Vec2 NosingCentre(int k) const {
    const double e = c_.edge_radius_m;
    return Vec2(s_.RiserX(k) + e, k * s_.rise_m - e);
  }

  // Leg angles of a stance on hold h with the body at b (Newton from h->a); true when the leg
  // reaches it with theta off its limits and, on a nosing, the contact normal within
  // edge_normal_rad of the vertical and the rest of the leg off the stair. *up: the normal's
  // vertical component (toe: 1).
  bool StanceAngles(int leg, const BodyPose& b, Hold* h, double* up) const {
    if (up) *up = 1.0;
    LegAngles a = h->a;
    if (!h->edge) {
      const IkResult ik = SolveToeIk(robot_, WorldToHip(leg, b, h->p_W));
      if (!ik.ok()) return false;
      a = ik.angles;
      // The rest of the leg off the stair (a risers' face or nosing ahead of the toe).
      if (LegStairClearance(robot_, s_, a, HipW(leg, b), b.pitch, h->p_W, 0.035) < kMinClearance) {
        return false;
      }
    } else {
      // The tyre touches the rounding: its point alpha at edge_radius_m from the centre, along
      // the tyre normal there (two passes: the normal depends on the solution).
      const double e = c_.edge_radius_m;
      Vec2 n_W(0.0, -1.0);
      for (int pass = 0; pass < 2; ++pass) {
        const Vec2 target_W = h->p_W - e * n_W;
        if (!TrackRimPoint(robot_, h->segment, h->alpha_rad, WorldToHip(leg, b, target_W), &a)) {
          return false;
        }
        const RimPoint p =
            ComputeRimPoint(robot_.linkage, h->segment, h->alpha_rad, a.theta_rad, a.beta_rad);
        n_W = RotBeta(b.pitch) * p.n_H;
      }
      const double normal_up = -n_W.y();  // force on the rim: edge -> rim centre
      if (up) *up = normal_up;
      if (normal_up < (h->pivot ? kPivotMinUp : std::cos(c_.edge_normal_rad))) return false;
      const Vec2 contact_W = h->p_W - e * n_W;
      // (A rim met in stance starts with the toe still on the tread below.)
      if (LegStairClearance(robot_, s_, a, HipW(leg, b), b.pitch, contact_W, 0.035) <
          (h->pivot ? -0.015 : kMinClearance)) {
        return false;
      }
    }
    if (a.theta_rad < robot_.theta_min + kThetaMargin ||
        a.theta_rad > robot_.theta_max - kThetaMargin) {
      return false;
    }
    h->a = a;
    return true;
  }

  // StanceAngles, and where a toe waiting in front of its riser would run its rim into the
  // nosing, the leg takes the nosing on that rim instead (as the robot's StairClimb does): the
  // rim point nearest the nosing becomes the stance's contact and the toe leaves the tread.
  bool Stand(int leg, const BodyPose& b, Hold* h) const {
    if (StanceAngles(leg, b, h, nullptr)) return true;
    if (h->edge || h->riser > s_.num_steps ||
        h->p_W.x() < s_.RiserX(h->riser) - c_.edge_margin_m - 0.05) {
      return false;
    }
    const IkResult ik = SolveToeIk(robot_, WorldToHip(leg, b, h->p_W));
    if (!ik.ok()) return false;
    const Vec2 c = NosingCentre(h->riser);
    const RimGeometry geom = ComputeRimGeometry(robot_.linkage, ik.angles.theta_rad);
    Hold e = *h;
    e.edge = e.pivot = true;
    e.p_W = c;
    e.a = ik.angles;
    double best = 1e9;
    for (RimSegment seg : {RimSegment::kUpperL, RimSegment::kUpperR}) {
      const RimProjection p =
          ProjectOntoSegment(geom, seg, ik.angles.beta_rad, WorldToHip(leg, b, c));
      if (p.distance_m < best) best = p.distance_m, e.segment = seg, e.alpha_rad = p.alpha_rad;
    }
    if (best > c_.edge_radius_m + 0.008 || !StanceAngles(leg, b, &e, nullptr)) return false;
    if (std::abs(e.a.theta_rad - ik.angles.theta_rad) > kPivotStepRad ||
        std::abs(e.a.beta_rad - ik.angles.beta_rad) > kPivotStepRad) {
      return false;
    }
    *h = e;
    return true;
  }

  // The furthest body x from `from` towards `to` (2 mm steps) at which every stance leg
  // (all but `swing_leg`) still stands on its hold.
  double ReachableX(double from, double to, int swing_leg) const {
    const double step = 0.002 * (to > from ? 1.0 : -1.0);
    const int n = static_cast<int>(std::floor(std::abs(to - from) / 0.002));
    std::array<Hold, kNumLegs> h = holds_;
    double x = from;
    for (int i = 1; i <= n + 1; ++i) {
      const double xi = i <= n ? from + i * step : to;
      const BodyPose b = PoseAt(xi);
      for (int leg = 0; leg < kNumLegs; ++leg) {
        if (leg != swing_leg && !Stand(leg, b, &h[leg])) {
          return x;
        }
      }
      x = xi;
    }
    return x;
  }

  // Body x for the swing of `leg`: the COM com_margin_m behind (front swing) or ahead of (hind
  // swing) the diagonal of the other three legs' support triangle, as far as the legs reach.
  double ShiftTarget(int leg, double* margin) const {
    const int a = (leg + 1) % kNumLegs, b = (leg + 3) % kNumLegs;  // the diagonal's legs
    const double diag = 0.5 * (holds_[a].p_W.x() + holds_[b].p_W.x());
    const bool front = leg == kLF || leg == kRF;
    // Before a hind swing the body goes further forward (the hind hips come to the risers; the
    // next front swing takes it back).
    const double want = front ? diag - c_.com_margin_m : diag + 2.0 * c_.com_margin_m;
    const double x = ReachableX(x_, want, -1);
    *margin = std::min(c_.com_margin_m, front ? diag - x : x - diag);
    // And the swing itself must keep the three others standing (the same x).
    return x;
  }

  // Moves the body on all four legs from x_ to x at up to speed_mps (smooth step).
  void Shift(double x) {
    const double d = std::abs(x - x_);
    if (d < 1e-4) return;
    const double t = std::max(0.3, 1.5 * d / g_.speed_mps);
    Emit(t, x_, x, -1, {});
    x_ = x;
  }

  // The hold for the next stance of `leg`, with the body at x_ during the swing.
  Hold NextHold(int leg, double x_body, int* climbed) const {
    const double stride = c_.stride_m;
    const double hip = HipW(leg, PoseAt(x_body)).x();
    *climbed = climbed_[leg];
    double target = hip + 0.5 * stride;  // below the hip at mid-stance
    target = std::max(target, holds_[leg].p_W.x() + 0.03);
    const int k = climbed_[leg] + 1;  // next riser
    const double r = robot_.linkage.r;
    auto toe = [&](double x) {
      Hold h;
      h.p_W = Vec2(x, s_.HeightAt(x) + r - c_.stance_press_m);
      h.riser = *climbed + 1;
      h.a = holds_[leg].a;
      return h;
    };
    if (k <= s_.num_steps) {
      const double riser = s_.RiserX(k);
      if (target >= riser - c_.edge_margin_m) {
        // The rim goes on the nosing from above once the hip has come near it (the toe waits
        // edge_margin_m in front of the riser, where the leg clears the step meanwhile).
        if (hip >= riser - c_.edge_before_m && hip <= riser + c_.edge_after_m) {
          Hold h;
          if (FitEdge(leg, k, x_body, &h)) {
            *climbed = k;
            h.riser = k;
            return h;
          }
          // No rim fits: the toe steps up onto the tread.
          Hold up = toe(std::min(std::max(target, riser + c_.nosing_margin_m + 0.01),
                                 riser + s_.depth_m - c_.edge_margin_m));
          if (StanceAngles(leg, PoseAt(x_body), &up, nullptr)) {
            *climbed = k;
            up.riser = k + 1;
            return up;
          }
        }
        return toe(
            std::max(holds_[leg].edge ? -1e9 : holds_[leg].p_W.x(), riser - c_.edge_margin_m));
      }
    }
    // A tread: clear of the nosing behind and of the riser ahead, and within reach (pulled back
    // towards the hip if needed).
    const double lo = *climbed >= 1 ? s_.RiserX(*climbed) + c_.nosing_margin_m : -1e9;
    target = std::max(target, lo);
    const BodyPose b = PoseAt(x_body);
    for (double x = target; x >= std::max(lo, hip - 0.1); x -= 0.01) {
      Hold h = toe(x);
      if (StanceAngles(leg, b, &h, nullptr)) return h;
    }
    return toe(target);
  }

  // Rim on nosing k for the coming stance of `leg` (body now at x_; the stance lasts about one
  // stride of body travel): the upper-rim point whose contact normal stays nearest the vertical
  // over body x in [x_ - margin, x_ + stride] and at least over [x_, x_ + stride / 2].
  bool FitEdge(int leg, int k, double x_body, Hold* out) const {
    const Vec2 c = NosingCentre(k);
    const BodyPose b0 = PoseAt(x_body);
    const Vec2 p0_H = WorldToHip(leg, b0, c + Vec2(0.0, c_.edge_radius_m));
    double best = -1.0;
    for (RimSegment seg : {RimSegment::kUpperL, RimSegment::kUpperR}) {
      const SegmentFrame f = ComputeRimGeometry(robot_.linkage, M_PI / 2)[seg];
      for (double alpha = f.alpha_min + 0.07; alpha <= f.alpha_max - 0.07; alpha += 0.035) {
        const IkResult ik = SolveRimPointIk(robot_, seg, alpha, p0_H, 100.0 * M_PI / 180.0);
        if (!ik.ok()) continue;
        Hold h;
        h.p_W = c;
        h.edge = true;
        h.segment = seg;
        h.alpha_rad = alpha;
        h.a = ik.angles;
        double up = 0.0;
        if (!StanceAngles(leg, b0, &h, &up) || h.a.theta_rad > kMaxEdgeThetaRad) continue;
        const Hold at_td = h;
        double worst = up;
        bool ok = true;
        for (double dx = 0.01; dx <= c_.stride_m + 1e-9 && ok; dx += 0.01) {
          double u = 0.0;
          const bool valid = StanceAngles(leg, PoseAt(x_body + dx), &h, &u);
          if (!valid && dx <= 0.5 * c_.stride_m + 1e-9) ok = false;
          if (!valid) break;
          worst = std::min(worst, u);
        }
        double forward = 0.0;
        {
          Hold fwd = at_td;
          for (double dx = 0.01; dx <= c_.stride_m + 1e-9; dx += 0.01) {
            double u = 0.0;
            if (!StanceAngles(leg, PoseAt(x_body + dx), &fwd, &u)) break;
            forward = dx;
          }
        }
        Hold back = at_td;
        for (double dx = 0.01; dx <= c_.com_margin_m + 1e-9 && ok; dx += 0.01) {
          double u = 0.0;
          if (!StanceAngles(leg, PoseAt(x_body - dx), &back, &u)) break;
          worst = std::min(worst, u);
        }
        const double score = forward + 0.1 * worst;  // the longest stance, then the steepest
        if (ok && score > best) {
          best = score;
          *out = at_td;
        }
      }
    }
    return best > 0.0;
  }

  // Swings `leg` from its hold to the next one with the body standing at x_: the toe goes up,
  // across above every tread in between and down (onto a tread, or to where the rim lies on the
  // nosing: the toe's position at that pose).
  void SwingLeg(int leg, Hold to) {
    const BodyPose b = PoseAt(x_);
    Hold from = holds_[leg];
    StanceAngles(leg, b, &from, nullptr);
    if (!StanceAngles(leg, b, &to, nullptr)) {
      std::ostringstream os;
      os << kLegNames[leg] << " cannot reach its next " << (to.edge ? "nosing" : "foothold")
         << " at (" << to.p_W.x() << ", " << to.p_W.y() << ") (" << Progress() << ")";
      PlanFail(g_, "climb.stride_m / stand_height_m / stair geometry", os.str());
    }
    Swing sw;
    sw.leg = leg;
    sw.from_W = ToeW(leg, b, from.a);
    sw.to_W = ToeW(leg, b, to.a);
    Emit(c_.swing_time_s, x_, x_, leg, sw);
    holds_[leg] = to;
  }

  Vec2 ToeW(int leg, const BodyPose& b, const LegAngles& a) const {
    const Vec2 g_H =
        RotBeta(a.beta_rad) * ComputeLegPoints(robot_.linkage, a.theta_rad, 0.0).side[0].G;
    return HipW(leg, b) + RotBeta(b.pitch) * g_H;
  }

  struct Swing {
    int leg = -1;
    Vec2 from_W = Vec2::Zero(), to_W = Vec2::Zero();
  };

  // Toe path from a to b at s in [0, 1]: straight up to clear every tread in between, across,
  // and down (C1 at both ends).
  Vec2 SwingPoint(const Vec2& a, const Vec2& b, double s) const {
    const double r = robot_.linkage.r;
    double z_top = std::max(a.y(), b.y());
    for (double x = std::min(a.x(), b.x()) - 0.03; x <= std::max(a.x(), b.x()) + 0.03; x += 0.005) {
      z_top = std::max(z_top, s_.HeightAt(x) + r);
    }
    z_top += g_.swing_height_m;
    const double x = a.x() + (b.x() - a.x()) * SmoothStep((s - 0.25) / 0.5);
    const double z = s < 0.5 ? a.y() + (z_top - a.y()) * SmoothStep(s / 0.3)
                             : b.y() + (z_top - b.y()) * SmoothStep((1.0 - s) / 0.3);
    return Vec2(x, z);
  }

  // Appends `duration` of samples: the body from x0 to x1 (smooth step), every leg but the
  // swinging one on its hold.
  void Emit(double duration, double x0, double x1, int swing_leg, const Swing& sw) {
    const int n = std::max(1, static_cast<int>(std::lround(duration / kDt)));
    for (int i = 1; i <= n; ++i) {
      const double u = static_cast<double>(i) / n;
      const BodyPose b = PoseAt(x0 + (x1 - x0) * SmoothStep(u));
      const double t = kDt * static_cast<double>(plan_.body_timeline.size());
      plan_.body_timeline.push_back({b.x, b.z, b.pitch});
      for (int leg = 0; leg < kNumLegs; ++leg) {
        LegSample out;
        bool just_pivoted = false;
        if (leg == swing_leg) {
          Vec2 p_H = WorldToHip(leg, b, SwingPoint(sw.from_W, sw.to_W, u));
          // Keep the toe inside the reach (a swing off a nosing passes close to the hip).
          p_H *= std::clamp(p_H.norm(), d_lo_, d_hi_) / p_H.norm();
          const IkResult ik = SolveToeIk(robot_, p_H);
          if (!ik.ok()) Fail(leg, t, "swing toe target out of reach");
          out.angles = ik.angles;
          out.stance = false;
          out.p_HoC_H = p_H;
        } else {
          Hold& h = holds_[leg];
          if (!Stand(leg, b, &h)) {
            // A shift is only planned where the legs stand (ReachableX); a swing keeps the body.
            Fail(leg, t, h.edge ? "the rim leaves its nosing" : "toe foothold out of reach");
          }
          if (h.pivot && climbed_[leg] < h.riser) {
            just_pivoted = true;
            climbed_[leg] = h.riser;
          }
          out.angles = h.a;
          out.stance = true;
          out.contact_segment = h.segment;
          if (h.edge) {
            out.contact_alpha_rad = h.alpha_rad;
            const RimPoint p = ComputeRimPoint(robot_.linkage, h.segment, h.alpha_rad,
                                               h.a.theta_rad, h.a.beta_rad);
            out.p_HoC_H = p.p_H;
            ++upper_samples_;
          } else {
            out.contact_alpha_rad = -(h.a.beta_rad + b.pitch);  // toe normal straight down
            out.p_HoC_H = WorldToHip(leg, b, h.p_W);
          }
        }
        std::vector<LegSample>& tl = plan_.timeline[leg];
        if (!tl.empty() && !just_pivoted &&
            std::abs(out.angles.theta_rad - tl.back().angles.theta_rad) > 0.1) {
          Fail(leg, t, "theta jumps by more than 0.1 rad in one planning step");
        }
        tl.push_back(out);
      }
    }
  }

  [[noreturn]] void Fail(int leg, double t, const std::string& what) const {
    std::ostringstream os;
    os << kLegNames[leg] << " at t = " << t << " s: " << what << " (" << Progress() << ")";
    PlanFail(g_, "stand_height_m / climb.stride_m / stair geometry", os.str());
  }

  const RobotDescription& robot_;
  GaitPlan& plan_;
  const Gait g_;
  const StairGeometry s_;
  const ClimbParams c_;
  double x_ = 0.0;                       // body COM x now, m
  std::array<Hold, kNumLegs> holds_;     // each leg's current (or last) stance
  std::array<int, kNumLegs> climbed_{};  // risers each leg has climbed
  long upper_samples_ = 0;               // planned stance samples on an upper rim
  double margin_ = 0.0;                  // COM margin of the current swing, m
  double d_lo_ = 0.0, d_hi_ = 0.0;       // toe distances from the hip the swings keep within, m
};

}  // namespace

void PlanRimClimb(const RobotDescription& robot, GaitPlan* plan) {
  plan->rho_m = robot.linkage.r;
  const Gait asked = plan->gait;
  // Stairs steeper than kMaxPitchRad: the body pitches less than the stair, as in the toe climb
  // (run 0.25 m at rise 0.12 m, 25.6 deg, tips backwards past 30 deg when the body follows it).
  const double slope = std::atan2(asked.stairs.rise_m, asked.stairs.depth_m);
  const double pitch_gain = std::min(asked.climb.pitch_gain, kMaxPitchRad / slope);
  // A stair the file's values stall on: the toes wait closer to the risers (a lower rise lets the
  // leg come nearer before its rim meets the nosing), or the strides are 0.02 m shorter or longer
  // (the greedy swing order depends on where the footholds fall against the treads). The first
  // that plans wins, so a stair the file's values plan on keeps them.
  std::string first_error;
  for (double stride_dm : {0.0, -0.02, 0.02}) {
    for (double closer_m : {0.0, 0.02}) {
      plan->gait = asked;
      plan->gait.climb.pitch_gain = pitch_gain;
      plan->gait.climb.stride_m = asked.climb.stride_m + stride_dm;
      plan->gait.climb.edge_margin_m = asked.climb.edge_margin_m - closer_m;
      for (auto& tl : plan->timeline) tl.clear();
      plan->body_timeline.clear();
      try {
        RimClimbPlanner(robot, plan).Run();
        return;
      } catch (const ConfigError& e) {
        if (first_error.empty()) first_error = e.what();
      }
    }
  }
  plan->gait = asked;
  throw ConfigError(first_error +
                    " (also with the toes waiting 0.02 m closer to the risers and strides 0.02 m "
                    "shorter or longer; the stairs this climb plans are limits.stair_rise_m / "
                    "stair_run_m in " +
                    asked.source + ")");
}

}  // namespace legwheel::gaits
