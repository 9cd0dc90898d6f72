// Run statistics of a simulation, derived from the per-tick ground truth, written as
// summary.json next to the CSV recordings.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "legwheel/gaits/command_source.hpp"
#include "legwheel/sim/ground_height.hpp"
#include "legwheel/sim/sim_config.hpp"
#include "legwheel/sim/simulation.hpp"

namespace legwheel::sim {

/// Accumulates per-tick figures; Add() does not allocate.
///
/// steps_climbed (stairs terrain only; 0 on flat ground): the number of step tops k (1..count)
/// such that every one of the four legs has been in contact at a height of at least
/// k * step_height - 2 cm at some time during the run. "fell": roll or pitch (against the
/// slope's, on a slope) beyond truth.fall_tilt (30 deg) or the body COM lower than
/// truth.fall_height (0.08 m) above the terrain under it (GroundHeight; stairs) at any tick.
/// "warnings" (Warnings()) and "windows" (SetPlan) are listed too.
class RunSummary {
 public:
  RunSummary(const SimConfig& config, double total_weight_n, double commanded_speed_mps);
  /// Adds one tick (its truth) and the closure error at its end, m.
  void Add(const TickOutput& tick, double closure_error_m);
  /// Wall-clock time spent stepping, s (for the real-time factor).
  void SetWallTimeS(double wall_s) { wall_s_ = wall_s; }

  /// Simulated time covered by the added ticks, s.
  double DurationS() const { return duration_s_; }
  /// Simulated time / wall time given to SetWallTimeS (0 before).
  double RealtimeFactor() const { return wall_s_ > 0.0 ? duration_s_ / wall_s_ : 0.0; }
  /// Largest closure error passed to Add, m.
  double MaxClosureErrorM() const { return max_closure_m_; }
  /// Mean over ticks of the sum of the four legs' truth normal forces, N.
  double MeanTotalNormalForceN() const { return n_ ? sum_fn_ / n_ : 0.0; }
  /// Body COM displacement along the ground's forward direction (x, turned up the slope on a
  /// slope) between the first and last tick over their time difference, m/s.
  double MeanForwardSpeedMps() const;
  /// True once any tick met the fall condition (see the class comment).
  bool Fell() const { return fell_; }
  /// Largest |roll| and |pitch| (ZYX Euler) of the body, rad.
  double MaxRollRad() const { return max_roll_; }
  double MaxPitchRad() const { return max_pitch_; }
  /// Step tops reached by all four legs (stairs terrain; 0 on flat ground).
  int StepsClimbed() const;
  /// Fraction of the legs' true stance samples on `segment`.
  double SegmentFraction(RimSegment segment) const {
    return stance_total_ ? double(segment_count_[static_cast<int>(segment)]) / stance_total_ : 0.0;
  }
  /// Fraction of ticks with truth contact on leg `leg` (0..3).
  double StanceFraction(int leg) const { return n_ ? double(stance_[leg]) / n_ : 0.0; }

  /// The plan the run is checked against: each leg's planned stance fraction over the run as a
  /// range, from the planned stance without its soft-loading part (min) to the whole planned
  /// stance (max; min = max for gaits without soft loading; NaN: no plan), and the named time
  /// windows to mark (e.g. transformations).
  void SetPlan(const std::array<double, kNumLegs>& planned_stance_min,
               const std::array<double, kNumLegs>& planned_stance_max,
               std::vector<gaits::PhaseWindow> windows);
  /// Plain-language warnings about the run: mean forward speed under 80 % of the commanded
  /// speed, or a leg whose true stance fraction is more than 0.15 outside its planned range
  /// (named).
  std::vector<std::string> Warnings() const;

  /// Writes summary.json; `scenario` and `seed` are echoed. `extra_members` (e.g. the DDS
  /// latency figures, `"a": 1, "b": {...}`) is appended inside the top-level object when not
  /// empty. Throws std::runtime_error if the file cannot be written.
  void WriteJson(const std::string& path, const std::string& scenario, uint64_t seed,
                 const std::string& extra_members = "") const;

 private:
  SimConfig config_;
  GroundHeight ground_;
  double weight_n_ = 0.0, commanded_speed_ = 0.0;
  long n_ = 0;
  double duration_s_ = 0.0, wall_s_ = 0.0;
  double sum_fn_ = 0.0, max_closure_m_ = 0.0, sum_closure_m_ = 0.0;
  double x0_ = 0.0, x_last_ = 0.0, z0_ = 0.0, z_last_ = 0.0, t0_ = 0.0, t_first_ = 0.0,
         t_last_ = 0.0;
  bool fell_ = false;
  double max_roll_ = 0.0, max_pitch_ = 0.0;
  std::array<long, kNumLegs> stance_{};
  std::array<long, kNumSegments> segment_count_{};
  long stance_total_ = 0;
  std::array<double, kNumLegs> max_contact_z_{};
  std::array<double, kNumLegs> planned_stance_min_{}, planned_stance_max_{};
  std::vector<gaits::PhaseWindow> windows_;
};

}  // namespace legwheel::sim
