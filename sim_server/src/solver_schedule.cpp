// Which constraint solver runs each physics step, and how (see solver_schedule.hpp).
#include "solver_schedule.hpp"

namespace legwheel::sim {

SolverSchedule::SolverSchedule(const PhysicsConfig& physics, double dt, BulletWorld* world)
    : physics_(physics), world_(world) {
  btContactSolverInfo& info = world_->world->getSolverInfo();
  const PhysicsConfig& p = physics_;
  info.m_numIterations = p.solver_iterations;
  info.m_erp = p.erp_closure;
  info.m_erp2 = p.erp_contact;
  info.m_frictionERP = p.erp_friction;
  info.m_globalCfm = 0.0;
  info.m_splitImpulse = false;
  info.m_timeStep = dt;
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD;
  // Bullet warm-starts multibody rows (closures, welds, contacts) only with this flag; without
  // it every row restarts from zero each step.
  if (p.warmstart > 0.0) info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
  info.m_articulatedWarmstartingFactor = p.warmstart;
  info.m_leastSquaresResidualThreshold = p.residual_threshold_ns * p.residual_threshold_ns;
  if (p.two_friction_directions) info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  if (p.solver == SolverKind::kDantzig) UseDirectSolver(true);
}

void SolverSchedule::Update(const StopState& stops, double closure_error_m) {
  const PhysicsConfig& p = physics_;
  const bool on_stop = stops.on_stop;  // a leg resting on a stop: the stop rows need the full count
  const bool wheel = stops.wheel;      // a leg on its theta_min stop (wheel mode)
  btContactSolverInfo& info = world_->world->getSolverInfo();
  if (p.warmstart > 0.0)
    info.m_articulatedWarmstartingFactor = wheel ? p.wheel_warmstart : p.warmstart;
  // PGS: min_solver_iterations while the closures are good and no leg is on a stop, else the
  // full count for adaptive_hold_steps (wheel mode: wheel_solver_iterations).
  if (on_stop || closure_error_m > p.adaptive_closure_threshold_m) {
    hold_steps_left_ = p.adaptive_hold_steps;
  } else if (hold_steps_left_ > 0) {
    --hold_steps_left_;
  }
  const bool full = hold_steps_left_ > 0 || p.min_solver_iterations >= p.solver_iterations;
  // The direct solver: always (solver dantzig), while a leg rests on a stop (stop_solver
  // dantzig), or instead of the full PGS count (solver adaptive). PGS stays its fallback.
  UseDirectSolver(p.solver == SolverKind::kDantzig ||
                  (on_stop && p.stop_solver == SolverKind::kDantzig) ||
                  (full && p.solver == SolverKind::kAdaptive));
  info.m_numIterations = wheel && p.wheel_solver_iterations > 0 ? p.wheel_solver_iterations
                         : full                                 ? p.solver_iterations
                                                                : p.min_solver_iterations;
}

// The direct (Dantzig MLCP) solver gives exact impulses of every row of the island; the
// closures then hold to rounding. Dantzig needs a small CFM: with the linkage on its stop and
// two rims touching at a junction the rows are nearly dependent (without it Dantzig returns
// inaccurate impulses and the rolling force ripple is 50-90 %).
void SolverSchedule::UseDirectSolver(bool direct) {
  if (direct == using_mlcp_) return;
  using_mlcp_ = direct;
  btContactSolverInfo& info = world_->world->getSolverInfo();
  if (direct) {
    world_->world->setMultiBodyConstraintSolver(world_->mlcp_solver.get());
    info.m_globalCfm = physics_.dantzig_cfm;
  } else {
    world_->world->setMultiBodyConstraintSolver(world_->solver.get());
    info.m_globalCfm = 0.0;
  }
}

}  // namespace legwheel::sim
