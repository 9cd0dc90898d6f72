#include "legwheel/sim/sim_config.hpp"

#include <cmath>

#include "legwheel/config_reader.hpp"

namespace legwheel::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

SimConfig Load(const ConfigReader& c) {
  c.RejectUnknownKeys({"physics.control_rate_hz",
                       "physics.substeps",
                       "physics.solver_iterations",
                       "physics.min_solver_iterations",
                       "physics.adaptive_closure_threshold_m",
                       "physics.adaptive_hold_steps",
                       "physics.erp_closure",
                       "physics.erp_contact",
                       "physics.erp_friction",
                       "physics.two_friction_directions",
                       "physics.closure_max_impulse_ns",
                       "physics.warmstart",
                       "physics.friction_warmstart",
                       "physics.residual_threshold_ns",
                       "physics.wheel_warmstart",
                       "physics.stop_solver",
                       "physics.solver",
                       "physics.dantzig_cfm",
                       "physics.wheel_solver_iterations",
                       "physics.hip_mount_mass",
                       "motor.kp",
                       "motor.ki",
                       "motor.kd",
                       "motor.integral_limit_nm",
                       "motor.theta_stop_margin_deg",
                       "motor.mechanical_stop",
                       "motor.theta_stop_preload_deg",
                       "sensors.seed",
                       "sensors.gyro_sigma",
                       "sensors.accel_sigma",
                       "sensors.attitude_sigma",
                       "sensors.encoder_sigma",
                       "sensors.torque_sigma",
                       "sensors.noise_scale.encoder",
                       "sensors.noise_scale.torque",
                       "sensors.noise_scale.gyro",
                       "sensors.noise_scale.accel",
                       "sensors.noise_scale.attitude",
                       "sensors.gyro_bias_radps",
                       "sensors.accel_bias_mps2",
                       "sensors.torque_offset_nm",
                       "sensors.torque_constant_error",
                       "terrain.type",
                       "terrain.friction",
                       "terrain.restitution",
                       "terrain.stairs.count",
                       "terrain.stairs.height",
                       "terrain.stairs.depth",
                       "terrain.stairs.start_x",
                       "terrain.stairs.edge_radius",
                       "truth.contact_threshold_n",
                       "truth.fall_tilt_deg",
                       "truth.fall_height_m"});
  SimConfig s;
  PhysicsConfig& p = s.physics;
  p.control_rate_hz = c.Number("physics.control_rate_hz", 100.0, 10000.0, p.control_rate_hz);
  p.substeps = static_cast<int>(c.Integer("physics.substeps", 1, 20, p.substeps));
  p.solver_iterations =
      static_cast<int>(c.Integer("physics.solver_iterations", 1, 500, p.solver_iterations));
  p.min_solver_iterations = static_cast<int>(
      c.Integer("physics.min_solver_iterations", 1, p.solver_iterations, p.solver_iterations));
  p.adaptive_closure_threshold_m =
      c.Number("physics.adaptive_closure_threshold_m", 1e-7, 1e-2, p.adaptive_closure_threshold_m);
  p.adaptive_hold_steps =
      static_cast<int>(c.Integer("physics.adaptive_hold_steps", 1, 100000, p.adaptive_hold_steps));
  p.erp_closure = c.Number("physics.erp_closure", 0.0, 1.0, p.erp_closure);
  p.erp_contact = c.Number("physics.erp_contact", 0.0, 1.0, p.erp_contact);
  p.erp_friction = c.Number("physics.erp_friction", 0.0, 1.0, p.erp_friction);
  p.two_friction_directions = c.Bool("physics.two_friction_directions", p.two_friction_directions);
  p.closure_max_impulse_ns =
      c.Number("physics.closure_max_impulse_ns", 1e-3, 1e3, p.closure_max_impulse_ns);
  p.warmstart = c.Number("physics.warmstart", 0.0, 1.0, p.warmstart);
  p.wheel_warmstart = c.Number("physics.wheel_warmstart", 0.0, 1.0, p.wheel_warmstart);
  p.stop_solver = c.String("physics.stop_solver", {"pgs", "dantzig"}, "pgs") == "dantzig"
                      ? SolverKind::kDantzig
                      : SolverKind::kPgs;
  {
    const std::string k = c.String("physics.solver", {"pgs", "dantzig", "adaptive"}, "pgs");
    p.solver = k == "dantzig"    ? SolverKind::kDantzig
               : k == "adaptive" ? SolverKind::kAdaptive
                                 : SolverKind::kPgs;
  }
  p.dantzig_cfm = c.Number("physics.dantzig_cfm", 0.0, 1e-3, p.dantzig_cfm);
  p.wheel_solver_iterations = static_cast<int>(
      c.Integer("physics.wheel_solver_iterations", 0, 500, p.wheel_solver_iterations));
  p.friction_warmstart = c.Number("physics.friction_warmstart", 0.0, 1.0, p.friction_warmstart);
  p.residual_threshold_ns =
      c.Number("physics.residual_threshold_ns", 0.0, 1.0, p.residual_threshold_ns);
  p.hip_mount_mass_kg = c.Number("physics.hip_mount_mass", 0.01, 2.0, p.hip_mount_mass_kg);
  MotorConfig& m = s.motor;
  m.kp = c.Number("motor.kp", 0.0, 5000.0, m.kp);
  m.ki = c.Number("motor.ki", 0.0, 1e5, m.ki);
  m.kd = c.Number("motor.kd", 0.0, 100.0, m.kd);
  m.integral_limit_nm = c.Number("motor.integral_limit_nm", 0.0, 100.0, m.integral_limit_nm);
  m.theta_stop_margin_rad =
      kDeg * c.Number("motor.theta_stop_margin_deg", 0.0, 10.0, m.theta_stop_margin_rad / kDeg);
  m.mechanical_stop = c.Bool("motor.mechanical_stop", m.mechanical_stop);
  m.theta_stop_preload_rad =
      kDeg * c.Number("motor.theta_stop_preload_deg", 0.0, 5.0, m.theta_stop_preload_rad / kDeg);
  NoiseConfig& n = s.noise;
  n.seed = static_cast<uint64_t>(c.Integer("sensors.seed", 0, 2147483647L, 1));
  n.gyro_sigma = c.Number("sensors.gyro_sigma", 0.0, 1.0, n.gyro_sigma);
  n.accel_sigma = c.Number("sensors.accel_sigma", 0.0, 10.0, n.accel_sigma);
  n.attitude_sigma = c.Number("sensors.attitude_sigma", 0.0, 0.5, n.attitude_sigma);
  n.encoder_sigma = c.Number("sensors.encoder_sigma", 0.0, 0.5, n.encoder_sigma);
  n.torque_sigma = c.Number("sensors.torque_sigma", 0.0, 10.0, n.torque_sigma);
  n.encoder_scale = c.Number("sensors.noise_scale.encoder", 0.0, 20.0, n.encoder_scale);
  n.torque_scale = c.Number("sensors.noise_scale.torque", 0.0, 20.0, n.torque_scale);
  n.gyro_scale = c.Number("sensors.noise_scale.gyro", 0.0, 20.0, n.gyro_scale);
  n.accel_scale = c.Number("sensors.noise_scale.accel", 0.0, 20.0, n.accel_scale);
  n.attitude_scale = c.Number("sensors.noise_scale.attitude", 0.0, 20.0, n.attitude_scale);
  n.gyro_bias_radps = c.Number("sensors.gyro_bias_radps", -1.0, 1.0, n.gyro_bias_radps);
  n.accel_bias_mps2 = c.Number("sensors.accel_bias_mps2", -5.0, 5.0, n.accel_bias_mps2);
  // Per motor (a list of 8, order of motor_angle_rad), or one value for every motor.
  auto per_motor = [&](const std::string& key, double lo, double hi,
                       std::array<double, kNumMotors>* out) {
    if (!c.Has(key)) return;
    std::vector<double> vals;
    try {
      vals = c.Numbers(key, kNumMotors, lo, hi);
    } catch (const ConfigError&) {
      vals = {c.Number(key, lo, hi)};  // a scalar (its error names the range)
    }
    for (int m = 0; m < kNumMotors; ++m) (*out)[m] = vals.size() == 1 ? vals[0] : vals[m];
  };
  per_motor("sensors.torque_offset_nm", -5.0, 5.0, &n.torque_offset_nm);
  per_motor("sensors.torque_constant_error", -0.5, 0.5, &n.torque_constant_error);
  TerrainConfig& t = s.terrain;
  t.type = c.String("terrain.type", {"flat", "stairs"}, "flat") == "stairs" ? TerrainType::kStairs
                                                                            : TerrainType::kFlat;
  t.friction = c.Number("terrain.friction", 0.0, 5.0, t.friction);
  t.restitution = c.Number("terrain.restitution", 0.0, 1.0, t.restitution);
  t.stairs.count = static_cast<int>(c.Integer("terrain.stairs.count", 1, 50, t.stairs.count));
  t.stairs.height_m = c.Number("terrain.stairs.height", 0.01, 0.5, t.stairs.height_m);
  t.stairs.depth_m = c.Number("terrain.stairs.depth", 0.05, 5.0, t.stairs.depth_m);
  t.stairs.start_x_m = c.Number("terrain.stairs.start_x", -10.0, 10.0, t.stairs.start_x_m);
  t.stairs.edge_radius_m =
      c.Number("terrain.stairs.edge_radius", 0.0, 0.05, t.stairs.edge_radius_m);
  TruthConfig& tr = s.truth;
  tr.contact_threshold_n =
      c.Number("truth.contact_threshold_n", 0.0, 100.0, tr.contact_threshold_n);
  tr.fall_tilt_rad = kDeg * c.Number("truth.fall_tilt_deg", 1.0, 90.0, 30.0);
  tr.fall_height_m = c.Number("truth.fall_height_m", 0.0, 1.0, tr.fall_height_m);
  if (t.stairs.edge_radius_m * 2.0 >= t.stairs.height_m) {
    throw ConfigError(c.source() + ": terrain.stairs.edge_radius must be < height / 2");
  }
  return s;
}

}  // namespace

SimConfig LoadSimConfig(const std::string& path) { return Load(ConfigReader::FromFile(path)); }

SimConfig LoadSimConfigFromString(const std::string& yaml, const std::string& source) {
  return Load(ConfigReader::FromString(yaml, source));
}

}  // namespace legwheel::sim
