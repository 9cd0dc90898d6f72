// Settings of the Bullet simulation (config/sim.yaml): physics step and solver, motor PID,
// sensor noise, terrain, ground-truth thresholds. Plain structs whose member initialisers are the
// shipped values (sim_config_test checks them against the file); VisitSimConfig is the one place
// each key, range, unit and meaning is written. SI units; angles in radians (*_deg in the file).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "legwheel/config_schema.hpp"
#include "legwheel/types.hpp"
#include "legwheel/units.hpp"

namespace legwheel::sim {

/// Constraint solver: Bullet's PGS (sequential impulses), its direct Dantzig MLCP solver, or
/// PGS switching to Dantzig where PGS would raise its iteration count (adaptive).
enum class SolverKind { kPgs, kDantzig, kAdaptive };

enum class TerrainType : int { kFlat = 0, kStairs = 1, kObstacles = 2 };

struct PhysicsConfig {
  double control_rate_hz = 1000.0;  ///< one Step() per control tick
  int substeps = 1;                 ///< physics steps (and motor PID updates) per control tick
  int solver_iterations = 20;       ///< PGS iterations (the maximum when adaptive)
  /// Adaptive iterations: with min_solver_iterations < solver_iterations the solver runs the
  /// minimum while the largest loop-closure error after a step stays below
  /// adaptive_closure_threshold_m, and the full count for adaptive_hold_steps steps after it
  /// exceeded it (fast motions, impacts, near-singular poses).
  int min_solver_iterations = 10;
  double adaptive_closure_threshold_m = 3e-5;
  int adaptive_hold_steps = 50;
  double erp_closure = 0.9;   ///< Bullet m_erp: loop closures and hip mounts
  double erp_contact = 0.2;   ///< Bullet m_erp2: contacts
  double erp_friction = 0.2;  ///< Bullet m_frictionERP
  bool two_friction_directions = true;
  double closure_max_impulse_ns = 1.0;  ///< per-row impulse guard, N s
  double warmstart = 0.85;              ///< Bullet articulated warm-starting factor (0: off)
  /// Articulated warm-starting factor while a leg rests on its theta_min stop (wheel mode).
  /// Re-applying last step's closure impulses while the load path turns through the rolling
  /// linkage pumps energy into it (contact chatter at 25-80 Hz); 0 turns it off there.
  double wheel_warmstart = 0.2;
  /// Solver while a leg rests on a mechanical stop (theta_min: wheel mode, or theta_max): PGS
  /// or the direct Dantzig MLCP solver (exact row impulses; PGS is its fallback when Dantzig
  /// fails). PGS converges slowly through the unilateral stop rows and the closures.
  SolverKind stop_solver = SolverKind::kDantzig;
  /// Solver otherwise (pgs: adaptive iteration count; adaptive: Dantzig instead of the full
  /// count; dantzig: always).
  SolverKind solver = SolverKind::kPgs;
  /// Constraint force mixing (Bullet m_globalCfm) while the Dantzig solver runs: regularises
  /// the nearly dependent rows of wheel mode (added to the MLCP diagonal as cfm / dt; 1e-8
  /// gives inaccurate impulses there, rolling ripple 50-70 %).
  double dantzig_cfm = 1e-6;
  /// PGS iterations while a leg rests on its theta_min stop (0: the normal count): with
  /// stop_solver pgs, and as the Dantzig solver's fallback. The rim junctions in wheel mode
  /// (G: two lower rims pinned, both at the ground) need well converged closures or the
  /// unloaded rim's end protrudes by the closure error (~0.1 mm).
  int wheel_solver_iterations = 80;
  double friction_warmstart = 0.0;  ///< friction rows start from this x last impulse (0: off)
  /// PGS stops early once no row's impulse changed by more than this in an iteration, N s
  /// (0: always run solver_iterations).
  double residual_threshold_ns = 0.0;
  double hip_mount_mass_kg = 0.5;  ///< body mass carried by each leg's hip mount
  bool fixed_body = false;         ///< tests: the body is held in space (huge mass, no gravity)
  double PhysicsDt() const { return 1.0 / (control_rate_hz * substeps); }
  double ControlDt() const { return 1.0 / control_rate_hz; }
};

struct MotorConfig {
  double kp = 200.0;  ///< N m / rad
  double ki = 0.0;    ///< N m / (rad s)
  double kd = 2.0;    ///< N m s / rad
  double integral_limit_nm = 5.0;
  double theta_stop_margin_rad = 0.0;  ///< commanded theta >= theta_min + margin
  bool enabled = true;                 ///< false: motors apply no torque (tests)
  /// Simulate a hard stop at theta_min as a constraint row (config/sim.yaml: on). Resting on it
  /// is stable only with the wheel-mode solver settings (PhysicsConfig::wheel_warmstart,
  /// wheel_solver_iterations): with warm-started closures the rolling linkage chatters.
  /// Off: wheel mode is held by the position PID alone and sags ~0.5 deg under load.
  /// The stop at theta_max is always simulated.
  bool mechanical_stop = true;
  /// With the stop simulated, a command at theta_min holds the cranks against the stop with
  /// the PID target this far below it (preload torque ~ 2 kp x preload on theta).
  double theta_stop_preload_rad = 0.0;
  /// Friction in every motor's joint (gearbox, bearings), opposing the crank's velocity phidot:
  /// coulomb_nm tanh(phidot / coulomb_smoothing_radps) + viscous_nms phidot, N m. The torque
  /// sensors report the motor torque (before the friction). 0: none (the shipped default).
  double joint_coulomb_nm = 0.0;
  double joint_viscous_nms = 0.0;
  /// Velocity over which the Coulomb term goes from 0 to its full value, rad/s (regularised:
  /// an explicit sign(phidot) chatters at the 1 kHz step).
  double joint_coulomb_smoothing_radps = 0.2;
};

struct NoiseConfig {
  uint64_t seed = 1;
  double gyro_sigma = 0.01;         ///< rad/s
  double accel_sigma = 0.008;       ///< m/s^2
  double attitude_sigma = 0.00873;  ///< rad
  double encoder_sigma = 0.0015;    ///< rad
  double torque_sigma = 0.01;       ///< N m
  // Sensor conditions (robustness tests; defaults = the ideal sensors of paper Table III).
  /// Every sigma above times its scale (sensors.noise_scale.*), >= 0.
  double encoder_scale = 1.0, torque_scale = 1.0, gyro_scale = 1.0, accel_scale = 1.0,
         attitude_scale = 1.0;
  double gyro_bias_radps = 0.0;  ///< constant bias on every gyro axis, rad/s
  double accel_bias_mps2 = 0.0;  ///< constant bias on every accelerometer axis, m/s^2
  /// Per motor [phi_R, phi_L] x legs: reported torque = (1 + error) applied + offset.
  std::array<double, kNumMotors> torque_offset_nm{};
  std::array<double, kNumMotors> torque_constant_error{};
};

struct StairsConfig {
  int count = 3;
  double height_m = 0.12;
  double depth_m = 0.30;
  double start_x_m = 0.6;
  double edge_radius_m = 0.01;
};

/// Obstacle course for wheel mode along +x (terrain.type: obstacles): one bump per height,
/// bumps_spacing_m apart from start_x_m (a ramp up, a flat top, a sharp drop at bump_length_m),
/// then a full-width platform_height_m bump and, gap_m after it, a platform of the same height
/// (a short gap) with a ramp down off its end. Bump k spans the whole width (bump_sides[k] = 0) or
/// one wheel track only
/// (+1: left, -1: right; |y| from track_inner_y_m to track_outer_y_m, beside the body): in
/// wheel mode the body's underside is only R + r - body height / 2 = 34 mm above the wheels'
/// contacts, so a full-width drop higher than that grounds the body on the edge. The run uses
/// the course drawn from its seed (DrawObstacles, obstacle_layout.hpp) around these values.
struct ObstaclesConfig {
  double start_x_m = 1.0;                                  ///< foot of the first ramp, m
  std::array<double, 3> bump_heights_m{0.02, 0.04, 0.06};  ///< one bump per height, m
  std::array<int, 3> bump_sides{0, 1, -1};                 ///< 0 full width, +1 left, -1 right
  double track_inner_y_m = 0.18;  ///< one-track bump from |y| = this (body half width 0.165 m)
  double track_outer_y_m = 0.6;   ///< to |y| = this, m
  double bump_length_m = 0.6;     ///< ramp foot to drop, m
  double ramp_slope_deg = 15.0;   ///< slope of the ramps, deg
  double bumps_spacing_m = 1.15;  ///< ramp foot to ramp foot, m
  double platform_height_m = 0.04;
  double platform_length_m = 0.8;
  double gap_m = 0.10;  ///< between the last bump and the platform, m
  double edge_radius_m = 0.005;
  /// Front face x of bump k (0-based) and of the first platform, m.
  double BumpX(int k) const { return start_x_m + k * bumps_spacing_m; }
  double PlatformX() const { return BumpX(static_cast<int>(bump_heights_m.size())); }
};

/// Rough ground (terrain.rough): a seeded Gaussian heightfield of RMS height rms_m (0: off)
/// whose autocorrelation falls to 1/e at correlation_m, on a grid_m grid over x in
/// [x_min_m, x_max_m], |y| <= half_width_m. The ground is flat (z = 0) for x < flat_until_x_m
/// (where the robot is spawned) and reaches its full roughness at x = flat_until_x_m +
/// blend_m. The heights come from the run's seed (sensors.seed, sim_server --seed).
struct RoughConfig {
  double rms_m = 0.0;
  double correlation_m = 0.2;
  double grid_m = 0.02;
  double x_min_m = -3.0;
  double x_max_m = 12.0;
  double half_width_m = 1.5;
  double flat_until_x_m = 0.4;
  double blend_m = 0.6;
};

struct TerrainConfig {
  TerrainType type = TerrainType::kFlat;
  double friction = 0.8;
  double restitution = 0.0;
  /// Ground tilted about {W}'s y axis through the origin: z = tan(slope) x (> 0: uphill along
  /// +x, < 0: downhill). The robot is spawned standing on it (body pitched with the ground).
  double slope_rad = 0.0;
  RoughConfig rough;
  StairsConfig stairs;
  ObstaclesConfig obstacles;
};

/// A payload fixed to the body (payload.*): its mass, kg (0: none), at com_offset_m from the
/// body frame's origin in {B}, m, with the inertia of a solid box of size_m (x, y, z in {B}).
/// Only the simulator knows it (never the estimator).
struct PayloadConfig {
  double mass_kg = 0.0;
  std::array<double, 3> com_offset_m{};
  std::array<double, 3> size_m{0.1, 0.1, 0.1};
};

/// A seeded variation of the commanded motion (motion_variation.*): the command source runs on
/// a warped clock whose rate is 1 + a sum of three sines with random periods around period_s and
/// random phases, at most rate_amplitude away from 1 (a speed profile with gait timing jitter:
/// events move by up to ~rate_amplitude period_s / 2 pi). The draws come from the run's seed.
/// 0: the nominal command (the shipped default).
struct MotionVariationConfig {
  double rate_amplitude = 0.0;
  double period_s = 4.0;
};

struct TruthConfig {
  double contact_threshold_n = 1.0;
  double fall_tilt_rad = DegToRad(30.0);
  double fall_height_m = 0.08;
};

struct SimConfig {
  PhysicsConfig physics;
  MotorConfig motor;
  NoiseConfig noise;
  TerrainConfig terrain;
  PayloadConfig payload;
  MotionVariationConfig motion_variation;
  TruthConfig truth;
};

/// Every field of a SimConfig with its key in config/sim.yaml, range, unit and meaning (see
/// config_schema.hpp). fixed_body and motor.enabled are test switches, not in the file.
void VisitSimConfig(ConfigVisitor& v, SimConfig& c);

/// Throws ConfigError naming the key if a programmatically built config is out of range or
/// inconsistent (the checks LoadSimConfig runs).
void ValidateSimConfig(const SimConfig& config);

/// Throws ConfigError naming payload.mass_kg when the payload is heavier than the robot
/// (robot_mass_kg: body and legs of the description).
void CheckPayloadAgainstRobot(const PayloadConfig& payload, double robot_mass_kg);

/// Loads config/sim.yaml-style YAML. Throws ConfigError naming key, value and range.
SimConfig LoadSimConfig(const std::string& path);
/// Same from YAML text (tests); `source` names it in errors.
SimConfig LoadSimConfigFromString(const std::string& yaml, const std::string& source);

}  // namespace legwheel::sim
