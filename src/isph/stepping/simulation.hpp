#pragma once
// A Simulation owns the state of one run (particles, bodies, clock: state.hpp) and the workspace of its step;
// advance() sequences one step of the predictor-corrector, Eq. (12)-(17), with the rigid projection after
// every velocity update (stepping/body_system.hpp). Each equation lives in the folder of its idea. No global
// state: two simulations in one process are independent. Written once for D = 2 and 3 and instantiated for
// both; the run layer picks the dimension a case asks for.
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <vector>

#include "isph/boundaries/walls.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/model/model.hpp"
#include "isph/neighbours/cell_grid.hpp"
#include "isph/neighbours/neighbour_list.hpp"
#include "isph/operators/operators.hpp"
#include "isph/operators/viscous.hpp"
#include "isph/output/records.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/pressure/linear_solver.hpp"
#include "isph/pressure/ppe.hpp"
#include "isph/stepping/body_system.hpp"
#include "isph/stepping/implicit_viscosity.hpp"
#include "isph/stepping/rank_exchange.hpp"
#include "isph/stepping/state.hpp"
#include "isph/stepping/time_step.hpp"

namespace isph {

template <int D>
class Simulation {
 public:
  explicit Simulation(Model<D> model);
  // Continues from a state (a checkpoint's): the case's layout is not built again. InputError where the
  // state does not fit the case (the number of bodies, a body without particles, no pressure reference).
  Simulation(Model<D> model, State<D> state);
  // One rank of a distributed run (stepping/rank_exchange.hpp): each rank lays out its share of the case;
  // the step then runs over this rank's own particles, the bodies' sums over the ranks. Between steps
  // particles() holds the rank's own particles alone, and a body's members are its particles among them.
  Simulation(Model<D> model, std::unique_ptr<RankExchange<D>> ranks);
  // One rank of a distributed run continued from its share of a checkpoint (CheckpointShare), on as many
  // ranks as wrote it or on another number.
  Simulation(Model<D> model, State<D> share, std::unique_ptr<RankExchange<D>> ranks);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // One step from t to t + dt. Throws NumericalFailure (NaN, runaway velocity, PPE not converged).
  StepRecord<D> advance();

  const Model<D>& model() const { return model_; }
  const State<D>& state() const { return state_; }
  const ParticleSet<D>& particles() const { return state_.particles; }
  // The particles this process steps: all of them, or in a distributed run the rank's own, the first of
  // particles() (the halo's copies follow them during a step).
  std::size_t own() const { return ranks_ ? ranks_->owned() : state_.particles.size(); }
  const RankExchange<D>* ranks() const { return ranks_.get(); }
  ParticleSet<D>& particles() { return state_.particles; }
  const std::vector<RigidBody<D>>& bodies() const { return state_.bodies; }
  std::vector<RigidBody<D>>& bodies() { return state_.bodies; }  // as particles(): a benchmark puts a state back
  double time() const { return state_.time; }
  std::int64_t steps() const { return state_.step; }
  const PhaseTimes& times() const { return times_; }
  // The force and torque the fluid exerted on each body over the last step (FluidLoad<D>).
  const std::vector<FluidLoad<D>>& loads() const { return bodies_.loads(); }
  // The body force on body b's particles, sum m_j f_j (Eq. 4): what the fluid carries at terminal velocity.
  // In a distributed run this and driving_force are sums over the ranks, which every rank must call alike.
  FluidLoad<D> body_force_load(std::size_t b) const { return bodies_.body_force_load(state_, b); }
  // Mean over the solid particles of body b of the body force along gravity, (1 - 1/rho) |g|: the effective
  // driving force (notes §6).
  double driving_force(std::size_t b) const { return bodies_.driving_force(state_, b); }

  // The phases of advance(), in order; public so that benchmarks can time each on a real state.
  void reorder_by_cell();
  void find_neighbours();
  void update_phases();
  StepBounds step_bounds() const;  // u_max, |f|max, min rho/mu over the fluid: the inputs of the time step
  ViscousSolveReport predict(double dt);  // the report of the implicit viscous solve, if there is one
  void assemble_pressure(double dt, double& divergence_max);
  SolveReport solve_pressure();
  void apply_pressure(const std::vector<double>& f, const std::vector<Vec<D>>& before, std::vector<Vec<D>>& after,
                      double dt);
  void correct(double dt);
  std::int64_t move(double dt);
  // The body phases within them (stepping/body_system.hpp), public for the benchmark of many bodies.
  void project_bodies_at_u_star(double t) { bodies_.project(state_, u_star_, false, t); }
  void apply_contact(double dt) { bodies_.apply_contact(state_, dt, u_star_); }
  void move_bodies(double dt) { bodies_.move(state_, dt); }
  ClosestApproach closest_approach();

  // What the pressure solver carries to the next step (a checkpoint keeps it), and its restoration.
  const SolverMemory* solver_memory() const { return solver_->memory(); }
  void restore_solver(const SolverMemory& m) { solver_->restore(m); }

  const PressureSystem& pressure_system() const { return ppe_; }
  const Vector& pressure_source() const { return rhs_; }
  std::size_t neighbour_pairs() const { return neighbours_.pairs(); }

 private:
  Simulation(Model<D> model, std::optional<State<D>> resumed, std::unique_ptr<RankExchange<D>> ranks);
  void size_workspace();
  // A distributed run's start of a step: every reorder_interval steps the own particles migrated to their
  // parts and ordered by cell; every step the halo's copies appended.
  void distribute();
  // The copies' named fields from their owners (a distributed run; nothing on one process).
  void refresh(std::initializer_list<std::string_view> fields);
  // eta^2 of Eq. (20), notes §4: 0.01 h^2 by default.
  double laplacian_eta2() const { return model_.numerics.laplacian_eta2 * model_.h() * model_.h(); }
  void set_initial_velocity();
  Neighbourhood<D> neighbourhood() const {
    return {neighbours_, points_, state_.particles.number_density, point_volumes_};
  }

  Model<D> model_;
  std::unique_ptr<RankExchange<D>> ranks_;  // the other ranks of a distributed run, or none
  State<D> state_;
  std::unique_ptr<WallModel<D>> walls_;
  std::unique_ptr<LinearSolver> solver_;
  Kernel<D> kernel_, colour_kernel_;
  ViscousTerm viscous_;
  ImplicitViscosity<D> implicit_viscosity_;
  BodySystem<D> bodies_;
  std::int32_t pinned_ = 0;  // the index of the particle state_.pinned_id (-1: another rank's)
  double lattice_psi_ = 1.0;  // psi of the lattice of spacing dx: the density relaxation's target
  PhaseTimes times_;

  // Workspace, reused from step to step.
  Points<D> points_;
  CellGrid<D> grid_;
  NeighbourList<D> neighbours_;
  Correction<D> correction_;
  PressureSystem ppe_;
  std::vector<Vec<D>> u_star_, u_new_, shift_, predictor_rhs_, wall_term_;
  std::vector<Vec<D>> u_surface_;              // u with the no-slip bodies' particles extrapolated (Eq. S1)
  std::vector<std::uint8_t> at_no_slip_body_;  // per particle; empty without no-slip bodies
  ViscousWorkspace<D> viscous_workspace_;  // the nested form's first pass
  std::vector<double> viscous_scale_;
  std::vector<double> point_volumes_;  // V_j of every point, after psi (update_phases)
  Vector rhs_, p_;
  std::vector<double> pressure_increment_;  // the PPE's unknown with the incremental projection
  std::vector<std::int32_t> order_;
  std::vector<std::int64_t> point_id_;  // a distributed run's: the particle id of each point (neighbour order)
  std::vector<double> scratch_scalar_;
  std::vector<Vec<D>> scratch_vector_;
  std::vector<std::int32_t> scratch_int_;
};

}  // namespace isph
