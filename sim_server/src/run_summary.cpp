#include "legwheel/sim/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "legwheel/attitude.hpp"

namespace legwheel::sim {

RunSummary::RunSummary(const SimConfig& config, double total_weight_n, double commanded_speed_mps)
    : config_(config),
      ground_(config.terrain, config.noise.seed),
      weight_n_(total_weight_n),
      commanded_speed_(commanded_speed_mps) {
  planned_stance_min_.fill(std::numeric_limits<double>::quiet_NaN());
  planned_stance_max_ = planned_stance_min_;
}

void RunSummary::SetPlan(const std::array<double, kNumLegs>& planned_stance_min,
                         const std::array<double, kNumLegs>& planned_stance_max,
                         std::vector<gaits::PhaseWindow> windows) {
  planned_stance_min_ = planned_stance_min;
  planned_stance_max_ = planned_stance_max;
  windows_ = std::move(windows);
}

std::vector<std::string> RunSummary::Warnings() const {
  std::vector<std::string> out;
  std::ostringstream os;
  os << std::fixed << std::setprecision(3);
  const double v = MeanForwardSpeedMps();
  if (commanded_speed_ > 0.0 && v < 0.8 * commanded_speed_) {
    os << "mean forward speed " << v << " m/s is " << std::setprecision(0)
       << 100.0 * v / commanded_speed_ << " % of the commanded " << std::setprecision(3)
       << commanded_speed_ << " m/s (under 80 %)";
    out.push_back(os.str());
    os.str("");
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double lo = planned_stance_min_[leg], hi = planned_stance_max_[leg];
    const double got = StanceFraction(leg);
    if (std::isnan(lo) || std::isnan(hi) || (got >= lo - 0.15 && got <= hi + 0.15)) continue;
    os << kLegNames[leg] << " was in stance " << std::setprecision(2) << got
       << " of the run, planned " << lo;
    if (hi > lo + 0.005) os << "-" << hi;
    os << " (more than 0.15 off)";
    out.push_back(os.str());
    os.str("");
  }
  return out;
}

void RunSummary::Add(const TickOutput& tick, double closure_error_m) {
  const GroundTruth& t = tick.truth;
  if (n_ == 0) {
    x0_ = t.p_WB[0];
    z0_ = t.p_WB[2];
    t_first_ = t.stamp_s;
    t0_ = t.stamp_s - config_.physics.ControlDt();
  }
  x_last_ = t.p_WB[0];
  z_last_ = t.p_WB[2];
  t_last_ = t.stamp_s;
  duration_s_ = t_last_ - t0_;
  ++n_;
  double fn = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegTruth& l = t.legs[leg];
    fn += l.normal_force_n;
    if (l.contact) {
      ++stance_[leg];
      ++stance_total_;
      if (l.segment != RimSegment::kNone) ++segment_count_[static_cast<int>(l.segment)];
      max_contact_z_[leg] = std::max(max_contact_z_[leg], l.p_contact_W[2]);
    }
  }
  sum_fn_ += fn;
  max_closure_m_ = std::max(max_closure_m_, closure_error_m);
  sum_closure_m_ += closure_error_m;
  double roll, pitch;
  RollPitchOf(t.q_WB, &roll, &pitch);
  max_roll_ = std::max(max_roll_, std::abs(roll));
  max_pitch_ = std::max(max_pitch_, std::abs(pitch));
  // Height of the terrain under the body COM.
  double ground_z = ground_.At(t.p_WB[0], t.p_WB[1]);
  if (config_.terrain.type == TerrainType::kStairs) {
    const StairsConfig& s = config_.terrain.stairs;
    const double k = std::floor((t.p_WB[0] - s.start_x_m) / s.depth_m) + 1.0;
    ground_z = std::clamp(k, 0.0, double(s.count)) * s.height_m;
  }
  // The body stands pitched by -slope on a slope (about y, nose up when uphill).
  if (std::abs(roll) > config_.truth.fall_tilt_rad ||
      std::abs(pitch + config_.terrain.slope_rad) > config_.truth.fall_tilt_rad ||
      t.p_WB[2] - ground_z < config_.truth.fall_height_m) {
    fell_ = true;
  }
}

double RunSummary::MeanForwardSpeedMps() const {
  const double dt = t_last_ - t_first_;
  const double a = config_.terrain.slope_rad;
  return dt > 0.0 ? ((x_last_ - x0_) * std::cos(a) + (z_last_ - z0_) * std::sin(a)) / dt : 0.0;
}

int RunSummary::StepsClimbed() const {
  if (config_.terrain.type != TerrainType::kStairs) return 0;
  const StairsConfig& s = config_.terrain.stairs;
  double min_z = max_contact_z_[0];
  for (double z : max_contact_z_) min_z = std::min(min_z, z);
  const int k = static_cast<int>(std::floor((min_z + 0.02) / s.height_m));
  return std::clamp(k, 0, s.count);
}

void RunSummary::WriteJson(const std::string& path, const std::string& scenario, uint64_t seed,
                           const std::string& extra_members) const {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << std::setprecision(10);
  f << "{\n";
  f << "  \"scenario\": \"" << scenario << "\",\n";
  f << "  \"seed\": " << seed << ",\n";
  f << "  \"terrain\": \""
    << (config_.terrain.type == TerrainType::kStairs      ? "stairs"
        : config_.terrain.type == TerrainType::kObstacles ? "obstacles"
                                                          : "flat")
    << "\",\n";
  f << "  \"duration_s\": " << duration_s_ << ",\n";
  f << "  \"samples\": " << n_ << ",\n";
  f << "  \"physics_dt_s\": " << config_.physics.PhysicsDt() << ",\n";
  f << "  \"solver_iterations\": " << config_.physics.solver_iterations << ",\n";
  f << "  \"wall_time_s\": " << wall_s_ << ",\n";
  f << "  \"realtime_factor\": " << RealtimeFactor() << ",\n";
  f << "  \"max_loop_closure_error_m\": " << max_closure_m_ << ",\n";
  f << "  \"mean_loop_closure_error_m\": " << (n_ ? sum_closure_m_ / n_ : 0.0) << ",\n";
  f << "  \"mean_total_normal_force_n\": " << MeanTotalNormalForceN() << ",\n";
  f << "  \"total_weight_n\": " << weight_n_ << ",\n";
  f << "  \"commanded_speed_mps\": " << commanded_speed_ << ",\n";
  f << "  \"mean_forward_speed_mps\": " << MeanForwardSpeedMps() << ",\n";
  f << "  \"fell\": " << (fell_ ? "true" : "false") << ",\n";
  f << "  \"max_roll_rad\": " << max_roll_ << ",\n";
  f << "  \"max_pitch_rad\": " << max_pitch_ << ",\n";
  f << "  \"stance_fraction\": {";
  for (int leg = 0; leg < kNumLegs; ++leg) {
    f << (leg ? ", " : "") << "\"" << kLegNames[leg] << "\": " << StanceFraction(leg);
  }
  f << "},\n";
  f << "  \"segment_fraction\": {";
  for (int s = 0; s < kNumSegments; ++s) {
    f << (s ? ", " : "") << "\"" << kSegmentNames[s]
      << "\": " << (stance_total_ ? double(segment_count_[s]) / stance_total_ : 0.0);
  }
  f << "},\n";
  f << "  \"steps_climbed\": " << StepsClimbed() << ",\n";
  f << "  \"planned_stance_fraction\": {";
  for (int leg = 0; leg < kNumLegs; ++leg) {
    f << (leg ? ", " : "") << "\"" << kLegNames[leg] << "\": ";
    if (std::isnan(planned_stance_min_[leg]) || std::isnan(planned_stance_max_[leg])) {
      f << "null";
    } else {
      f << "[" << planned_stance_min_[leg] << ", " << planned_stance_max_[leg] << "]";
    }
  }
  f << "},\n";
  f << "  \"windows\": [";
  for (size_t i = 0; i < windows_.size(); ++i) {
    f << (i ? ", " : "") << "{\"name\": \"" << windows_[i].name
      << "\", \"t_begin_s\": " << windows_[i].t_begin_s << ", \"t_end_s\": " << windows_[i].t_end_s
      << "}";
  }
  f << "],\n";
  f << "  \"warnings\": [";
  const std::vector<std::string> warnings = Warnings();
  for (size_t i = 0; i < warnings.size(); ++i) f << (i ? ", " : "") << "\"" << warnings[i] << "\"";
  f << "],\n";
  // The sensor conditions of this run (config.noise), as the simulator applied them.
  const NoiseConfig& n = config_.noise;
  auto list = [&](const std::array<double, kNumMotors>& v) {
    f << "[";
    for (int m = 0; m < kNumMotors; ++m) f << (m ? ", " : "") << v[m];
    f << "]";
  };
  f << "  \"sensor_conditions\": {\"noise_scale\": {\"encoder\": " << n.encoder_scale
    << ", \"torque\": " << n.torque_scale << ", \"gyro\": " << n.gyro_scale
    << ", \"accel\": " << n.accel_scale << ", \"attitude\": " << n.attitude_scale
    << "}, \"gyro_bias_radps\": " << n.gyro_bias_radps
    << ", \"accel_bias_mps2\": " << n.accel_bias_mps2 << ", \"torque_offset_nm\": ";
  list(n.torque_offset_nm);
  f << ", \"torque_constant_error\": ";
  list(n.torque_constant_error);
  f << "},\n";
  // The other conditions of this run, as the simulator applied them.
  const TerrainConfig& t = config_.terrain;
  const MotorConfig& mc = config_.motor;
  const PayloadConfig& p = config_.payload;
  f << "  \"conditions\": {\"friction\": " << t.friction
    << ", \"slope_deg\": " << RadToDeg(t.slope_rad) << ", \"rough\": {\"rms_m\": " << t.rough.rms_m
    << ", \"correlation_m\": " << t.rough.correlation_m << ", \"grid_m\": " << t.rough.grid_m
    << "}, \"payload\": {\"mass_kg\": " << p.mass_kg << ", \"com_offset_m\": [" << p.com_offset_m[0]
    << ", " << p.com_offset_m[1] << ", " << p.com_offset_m[2] << "], \"size_m\": [" << p.size_m[0]
    << ", " << p.size_m[1] << ", " << p.size_m[2]
    << "]}, \"joint_friction\": {\"coulomb_nm\": " << mc.joint_coulomb_nm
    << ", \"viscous_nms\": " << mc.joint_viscous_nms
    << ", \"coulomb_smoothing_radps\": " << mc.joint_coulomb_smoothing_radps
    << "}, \"motion_variation\": {\"rate_amplitude\": " << config_.motion_variation.rate_amplitude
    << ", \"period_s\": " << config_.motion_variation.period_s << "}}";
  if (!extra_members.empty()) f << ",\n  " << extra_members;
  f << "\n}\n";
}

}  // namespace legwheel::sim
