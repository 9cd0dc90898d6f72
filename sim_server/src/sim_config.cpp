// Loading and validation of SimConfig (config/sim.yaml): every key once, in VisitSimConfig;
// the rules between fields in CheckCrossFieldRules.
#include "legwheel/sim/sim_config.hpp"

#include <sstream>

#include "legwheel/config_reader.hpp"

namespace legwheel::sim {
namespace {

constexpr std::initializer_list<std::pair<const char*, SolverKind>> kStopSolvers = {
    {"pgs", SolverKind::kPgs}, {"dantzig", SolverKind::kDantzig}};

void VisitPhysics(ConfigVisitor& v, PhysicsConfig& p) {
  v.Number({"physics.control_rate_hz", "Hz", "sensor / command / truth rate (one Step())"},
           p.control_rate_hz, 100.0, 10000.0);
  v.Int({"physics.substeps", "", "physics steps (and motor PID updates) per control tick"},
        p.substeps, 1, 20);
  v.Int({"physics.solver_iterations", "", "PGS iterations (the maximum when adaptive)"},
        p.solver_iterations, 1, 500);
  v.Int({"physics.min_solver_iterations", "",
         "< solver_iterations: adaptive count (this minimum while the closures are good)"},
        p.min_solver_iterations, 1, 500);
  v.Number({"physics.adaptive_closure_threshold_m", "m",
            "closure error that switches to the full iteration count"},
           p.adaptive_closure_threshold_m, 1e-7, 1e-2);
  v.Int({"physics.adaptive_hold_steps", "", "steps the full count is kept after that"},
        p.adaptive_hold_steps, 1, 100000);
  v.Number({"physics.erp_closure", "", "Bullet m_erp: loop closures and hip mounts"}, p.erp_closure,
           0.0, 1.0);
  v.Number({"physics.erp_contact", "", "Bullet m_erp2: contacts"}, p.erp_contact, 0.0, 1.0);
  v.Number({"physics.erp_friction", "", "Bullet m_frictionERP"}, p.erp_friction, 0.0, 1.0);
  v.Bool({"physics.two_friction_directions", "", "two friction rows per contact"},
         p.two_friction_directions);
  v.Number({"physics.closure_max_impulse_ns", "N s", "per-row impulse guard (blow-ups only)"},
           p.closure_max_impulse_ns, 1e-3, 1e3);
  v.Number({"physics.residual_threshold_ns", "N s",
            "stop PGS early when no row impulse changes more than this; 0 = never"},
           p.residual_threshold_ns, 0.0, 1.0);
  v.Number({"physics.friction_warmstart", "",
            "friction rows start from this fraction of last impulse; 0 = off"},
           p.friction_warmstart, 0.0, 1.0);
  v.Number({"physics.warmstart", "", "articulated warm-starting factor; 0 = off"}, p.warmstart, 0.0,
           1.0);
  v.Number({"physics.wheel_warmstart", "",
            "warm-starting factor while a leg rests on its theta_min stop (wheel mode)"},
           p.wheel_warmstart, 0.0, 1.0);
  v.Enum({"physics.solver", "",
          "solver off the stops: pgs, adaptive (Dantzig instead of the full count) or dantzig"},
         p.solver,
         {{"pgs", SolverKind::kPgs},
          {"dantzig", SolverKind::kDantzig},
          {"adaptive", SolverKind::kAdaptive}});
  v.Enum({"physics.stop_solver", "", "solver while a leg rests on a mechanical stop"},
         p.stop_solver, kStopSolvers);
  v.Int({"physics.wheel_solver_iterations", "",
         "PGS iterations on the theta_min stop (and Dantzig's fallback); 0 = solver_iterations"},
        p.wheel_solver_iterations, 0, 500);
  v.Number({"physics.dantzig_cfm", "", "constraint force mixing while Dantzig runs"}, p.dantzig_cfm,
           0.0, 1e-3);
  v.Number({"physics.hip_mount_mass", "kg", "body mass carried by each leg's hip mount"},
           p.hip_mount_mass_kg, 0.01, 2.0);
}

void VisitMotor(ConfigVisitor& v, MotorConfig& m) {
  v.Number({"motor.kp", "N m/rad", "motor PID proportional gain"}, m.kp, 0.0, 5000.0);
  v.Number({"motor.ki", "N m/(rad s)", "motor PID integral gain"}, m.ki, 0.0, 1e5);
  v.Number({"motor.kd", "N m s/rad", "motor PID derivative gain"}, m.kd, 0.0, 100.0);
  v.Number({"motor.integral_limit_nm", "N m", "|ki * integral| clamp"}, m.integral_limit_nm, 0.0,
           100.0);
  v.Bool({"motor.mechanical_stop", "", "hard stop row at theta_min (wheel mode rests on it)"},
         m.mechanical_stop);
  v.Angle({"motor.theta_stop_preload_deg", "deg",
           "a command at theta_min: PID target this far below the stop"},
          m.theta_stop_preload_rad, 0.0, 5.0);
  v.Angle(
      {"motor.theta_stop_margin_deg", "deg", "commands are clamped to theta >= theta_min + margin"},
      m.theta_stop_margin_rad, 0.0, 10.0);
  v.Number({"motor.joint_friction.coulomb_nm", "N m",
            "Coulomb friction in every motor joint (not in the torque reading); 0 = none"},
           m.joint_coulomb_nm, 0.0, 2.0);
  v.Number({"motor.joint_friction.viscous_nms", "N m s/rad",
            "viscous friction in every motor joint (not in the torque reading); 0 = none"},
           m.joint_viscous_nms, 0.0, 1.0);
  v.Number({"motor.joint_friction.coulomb_smoothing_radps", "rad/s",
            "the Coulomb term is coulomb_nm tanh(phidot / this)"},
           m.joint_coulomb_smoothing_radps, 0.01, 10.0);
}

void VisitNoise(ConfigVisitor& v, NoiseConfig& n) {
  v.Int({"sensors.seed", "", "sensor noise seed (sim_server --seed overrides it)"}, n.seed, 0,
        2147483647L);
  v.Number({"sensors.gyro_sigma", "rad/s", "gyro noise std (paper Table III)"}, n.gyro_sigma, 0.0,
           1.0);
  v.Number({"sensors.accel_sigma", "m/s^2", "accelerometer noise std"}, n.accel_sigma, 0.0, 10.0);
  v.Number({"sensors.attitude_sigma", "rad", "attitude noise std"}, n.attitude_sigma, 0.0, 0.5);
  v.Number({"sensors.encoder_sigma", "rad", "encoder noise std"}, n.encoder_sigma, 0.0, 0.5);
  v.Number({"sensors.torque_sigma", "N m", "motor torque noise std"}, n.torque_sigma, 0.0, 10.0);
  // Sensor conditions (robustness tests); the defaults are the ideal sensors above.
  v.Number({"sensors.noise_scale.encoder", "", "encoder_sigma times this"}, n.encoder_scale, 0.0,
           20.0);
  v.Number({"sensors.noise_scale.torque", "", "torque_sigma times this"}, n.torque_scale, 0.0,
           20.0);
  v.Number({"sensors.noise_scale.gyro", "", "gyro_sigma times this"}, n.gyro_scale, 0.0, 20.0);
  v.Number({"sensors.noise_scale.accel", "", "accel_sigma times this"}, n.accel_scale, 0.0, 20.0);
  v.Number({"sensors.noise_scale.attitude", "", "attitude_sigma times this"}, n.attitude_scale, 0.0,
           20.0);
  v.Number({"sensors.gyro_bias_radps", "rad/s", "constant bias on every gyro axis"},
           n.gyro_bias_radps, -1.0, 1.0);
  v.Number({"sensors.accel_bias_mps2", "m/s^2", "constant bias on every accelerometer axis"},
           n.accel_bias_mps2, -5.0, 5.0);
  v.Numbers({"sensors.torque_offset_nm", "N m",
             "torque feedback offset per motor (order of the motor angles)"},
            n.torque_offset_nm.data(), kNumMotors, -5.0, 5.0);
  v.Numbers(
      {"sensors.torque_constant_error", "", "torque feedback = (1 + this) x applied, per motor"},
      n.torque_constant_error.data(), kNumMotors, -0.5, 0.5);
}

void VisitTerrain(ConfigVisitor& v, TerrainConfig& t) {
  v.Enum({"terrain.type", "", "ground: flat, stairs or obstacles (wheel-mode bumps and a gap)"},
         t.type,
         {{"flat", TerrainType::kFlat},
          {"stairs", TerrainType::kStairs},
          {"obstacles", TerrainType::kObstacles}});
  v.Number({"terrain.friction", "", "friction coefficient of the ground"}, t.friction, 0.05, 3.0);
  v.Number({"terrain.restitution", "", "restitution of the ground"}, t.restitution, 0.0, 1.0);
  v.Angle({"terrain.slope_deg", "deg",
           "flat type only: ground z = tan(slope) x (> 0 uphill along +x); 0 = level"},
          t.slope_rad, -20.0, 20.0);
  RoughConfig& r = t.rough;
  v.Number({"terrain.rough.rms_m", "m",
            "flat type only: RMS height of the seeded heightfield; 0 = smooth ground"},
           r.rms_m, 0.0, 0.05);
  v.Number(
      {"terrain.rough.correlation_m", "m", "distance at which the heights' correlation is 1/e"},
      r.correlation_m, 0.05, 2.0);
  v.Number({"terrain.rough.grid_m", "m", "heightfield grid spacing, <= correlation_m / 2"},
           r.grid_m, 0.005, 0.1);
  v.Number({"terrain.rough.x_min_m", "m", "heightfield start along x in {W}"}, r.x_min_m, -50.0,
           0.0);
  v.Number({"terrain.rough.x_max_m", "m", "heightfield end along x in {W}"}, r.x_max_m, 1.0, 50.0);
  v.Number({"terrain.rough.half_width_m", "m", "heightfield half width along y"}, r.half_width_m,
           0.5, 10.0);
  v.Number({"terrain.rough.flat_until_x_m", "m", "the ground is flat before this x (the spawn)"},
           r.flat_until_x_m, -10.0, 10.0);
  v.Number({"terrain.rough.blend_m", "m", "distance over which the roughness fades in"}, r.blend_m,
           0.0, 5.0);
  StairsConfig& s = t.stairs;
  v.Int({"terrain.stairs.count", "", "number of steps"}, s.count, 1, 50);
  v.Number({"terrain.stairs.height", "m", "rise of every step"}, s.height_m, 0.01, 0.5);
  v.Number({"terrain.stairs.depth", "m", "tread depth of every step"}, s.depth_m, 0.05, 5.0);
  v.Number({"terrain.stairs.start_x", "m", "x of the first riser in {W}"}, s.start_x_m, -10.0,
           10.0);
  v.Number({"terrain.stairs.edge_radius", "m", "box collision margin (rounded edges), < height/2"},
           s.edge_radius_m, 0.0, 0.05);
}

void VisitPayload(ConfigVisitor& v, PayloadConfig& p) {
  v.Number({"payload.mass_kg", "kg",
            "payload fixed to the body, simulator only (<= the robot's mass); 0 = none"},
           p.mass_kg, 0.0, 100.0);
  v.Numbers({"payload.com_offset_m", "m", "the payload's centre of mass in {B} (x, y, z)"},
            p.com_offset_m.data(), 3, -0.5, 0.5);
  v.Numbers({"payload.size_m", "m",
             "the payload's inertia is a solid box's of this size in {B} (x, y, z)"},
            p.size_m.data(), 3, 0.01, 1.0);
}

void VisitMotionVariation(ConfigVisitor& v, MotionVariationConfig& m) {
  v.Number({"motion_variation.rate_amplitude", "",
            "seeded speed profile: the command clock's rate stays within 1 +- this; 0 = nominal"},
           m.rate_amplitude, 0.0, 0.2);
  v.Number({"motion_variation.period_s", "s", "mean period of the rate variation"}, m.period_s, 1.0,
           60.0);
}

void VisitTruth(ConfigVisitor& v, TruthConfig& t) {
  v.Number({"truth.contact_threshold_n", "N", "a leg is in contact above this normal force"},
           t.contact_threshold_n, 0.0, 100.0);
  v.Angle({"truth.fall_tilt_deg", "deg", "a fall: body tilt beyond this"}, t.fall_tilt_rad, 1.0,
          90.0);
  v.Number({"truth.fall_height_m", "m", "a fall: body COM below this height"}, t.fall_height_m, 0.0,
           1.0);
}

void Require(bool ok, const std::string& source, const std::string& what) {
  if (!ok) throw ConfigError(source + ": " + what);
}

// The rules between fields (the ranges of single fields are in VisitSimConfig).
void CheckCrossFieldRules(const SimConfig& s, const std::string& source) {
  Require(s.physics.min_solver_iterations <= s.physics.solver_iterations, source,
          "key 'physics.min_solver_iterations' must be <= physics.solver_iterations");
  Require(s.terrain.stairs.edge_radius_m * 2.0 < s.terrain.stairs.height_m, source,
          "terrain.stairs.edge_radius must be < height / 2");
  const TerrainConfig& t = s.terrain;
  const bool shaped = t.slope_rad != 0.0 || t.rough.rms_m > 0.0;
  Require(!shaped || t.type == TerrainType::kFlat, source,
          "keys 'terrain.slope_deg' and 'terrain.rough.rms_m' apply to terrain.type flat only");
  Require(t.slope_rad == 0.0 || t.rough.rms_m == 0.0, source,
          "keys 'terrain.slope_deg' and 'terrain.rough.rms_m' cannot both be set");
  Require(t.rough.grid_m <= 0.5 * t.rough.correlation_m, source,
          "key 'terrain.rough.grid_m' must be <= terrain.rough.correlation_m / 2");
  Require(t.rough.x_min_m < t.rough.flat_until_x_m && t.rough.flat_until_x_m < t.rough.x_max_m,
          source, "key 'terrain.rough.flat_until_x_m' must lie inside [x_min_m, x_max_m]");
}

SimConfig Load(const ConfigReader& c) {
  const SimConfig s = LoadWithVisitor<SimConfig>(c, VisitSimConfig);
  CheckCrossFieldRules(s, c.source());
  return s;
}

}  // namespace

void VisitSimConfig(ConfigVisitor& v, SimConfig& c) {
  VisitPhysics(v, c.physics);
  VisitMotor(v, c.motor);
  VisitNoise(v, c.noise);
  VisitTerrain(v, c.terrain);
  VisitPayload(v, c.payload);
  VisitMotionVariation(v, c.motion_variation);
  VisitTruth(v, c.truth);
}

void ValidateSimConfig(const SimConfig& config) {
  CheckRanges(config, VisitSimConfig, "sim config");
  CheckCrossFieldRules(config, "sim config");
}

void CheckPayloadAgainstRobot(const PayloadConfig& payload, double robot_mass_kg) {
  if (payload.mass_kg <= robot_mass_kg) return;
  std::ostringstream os;
  os << "key 'payload.mass_kg': value " << payload.mass_kg
     << " is heavier than the robot; allowed range [0, " << robot_mass_kg << "] kg";
  throw ConfigError(os.str());
}

SimConfig LoadSimConfig(const std::string& path) { return Load(ConfigReader::FromFile(path)); }

SimConfig LoadSimConfigFromString(const std::string& yaml, const std::string& source) {
  return Load(ConfigReader::FromString(yaml, source));
}

}  // namespace legwheel::sim
