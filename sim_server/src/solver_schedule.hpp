// Internal: which constraint solver runs each physics step, and how. Sets the world's solver
// info from PhysicsConfig once; after every step picks, for the next one, PGS with adaptive
// iterations (the minimum while the closures hold, the full count for a while after they did
// not or while a leg rests on a stop), the direct Dantzig MLCP solver (always, on a stop, or
// instead of the full count, by physics.solver / stop_solver) and the wheel-mode warm start
// and iterations.
#pragma once

#include "bullet_world.hpp"
#include "legwheel/sim/sim_config.hpp"
#include "robot_parts.hpp"

namespace legwheel::sim {

class SolverSchedule {
 public:
  /// Writes the solver settings of `physics` (dt: physics step, s) into `world`, which must
  /// outlive this schedule, and installs the first solver.
  SolverSchedule(const PhysicsConfig& physics, double dt, BulletWorld* world);

  /// After a physics step: solver, iterations and warm start for the next one, from the stops
  /// and the largest closure error after the step, m. No allocation.
  void Update(const StopState& stops, double closure_error_m);

 private:
  // Switches between PGS and the direct solver (no-op if already there).
  void UseDirectSolver(bool direct);

  const PhysicsConfig& physics_;
  BulletWorld* world_;
  bool using_mlcp_ = false;
  int hold_steps_left_ = 0;  // physics steps the full PGS count is still held
};

}  // namespace legwheel::sim
