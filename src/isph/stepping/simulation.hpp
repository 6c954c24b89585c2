#pragma once
// A Simulation owns the particles, bodies, walls, solver and clock of one run; advance() takes one step of
// the predictor-corrector, Eq. (12)-(17), with the rigid projection after every velocity update.
// No global state: two simulations in one process are independent.
#include <cstdint>
#include <memory>
#include <vector>

#include "isph/bodies/rigid_body.hpp"
#include "isph/boundaries/walls.hpp"
#include "isph/cases/case.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/neighbours/cell_grid.hpp"
#include "isph/neighbours/neighbour_list.hpp"
#include "isph/operators/operators.hpp"
#include "isph/operators/viscous.hpp"
#include "isph/output/records.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/pressure/linear_solver.hpp"
#include "isph/pressure/ppe.hpp"
#include "isph/stepping/implicit_viscosity.hpp"
#include "isph/stepping/time_step.hpp"

namespace isph {

class Simulation {
 public:
  explicit Simulation(Case config);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // One step from t to t + dt. Throws NumericalFailure (NaN, runaway velocity, PPE not converged).
  StepRecord advance();

  const Case& config() const { return config_; }
  const ParticleSet& particles() const { return particles_; }
  ParticleSet& particles() { return particles_; }
  const std::vector<RigidBody>& bodies() const { return bodies_; }
  double time() const { return t_; }
  std::int64_t steps() const { return step_; }
  const PhaseTimes& times() const { return times_; }
  // Mean of (1 - 1/rho) over the solid particles of body b, the effective driving force (notes §6).
  double driving_force(std::size_t b) const;

  // The phases of advance(), in order; public so that benchmarks can time each on a real state.
  void reorder_by_cell();
  void find_neighbours();
  void update_phases();
  StepBounds step_bounds() const;  // u_max, |f|max, min rho/mu over the fluid: the inputs of the time step
  ViscousSolveReport predict(double dt);  // the report of the implicit viscous solve, if there is one
  void assemble_pressure(double dt, double& divergence_max);
  SolveReport solve_pressure();
  void correct(double dt);
  std::int64_t move(double dt);

  const PressureSystem& pressure_system() const { return ppe_; }
  const Vector& pressure_source() const { return rhs_; }
  std::size_t neighbour_pairs() const { return neighbours_.pairs(); }

 private:
  double laplacian_eta2() const { return 0.01 * config_.h() * config_.h(); }  // eta^2 of Eq. (20), notes §4
  void project_bodies(std::vector<Vec2>& u, bool keep_state);
  Neighbourhood neighbourhood() const { return {neighbours_, points_, particles_.number_density}; }

  Case config_;
  ParticleSet particles_;
  std::vector<RigidBody> bodies_;
  std::unique_ptr<WallModel> walls_;
  std::unique_ptr<LinearSolver> solver_;
  Kernel kernel_, colour_kernel_;
  ViscousTerm viscous_;
  ImplicitViscosity implicit_viscosity_;
  double t_ = 0.0;
  std::int64_t step_ = 0;
  std::int32_t pinned_id_ = 0, pinned_ = 0;
  PhaseTimes times_;

  // Workspace, reused from step to step.
  Points points_;
  CellGrid grid_;
  NeighbourList neighbours_;
  Correction correction_;
  PressureSystem ppe_;
  std::vector<Vec2> u_star_, u_new_, shift_, div_tau_, predictor_rhs_;
  std::vector<Mat2> grad_u_;
  std::vector<double> viscous_scale_, viscous_diagonal_;
  Vector rhs_, p_;
  std::vector<BodyState> bodies_before_;
  std::vector<std::int32_t> order_;
  std::vector<double> scratch_scalar_;
  std::vector<Vec2> scratch_vector_;
  std::vector<std::int32_t> scratch_int_;
};

}  // namespace isph
