#include "isph/stepping/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "isph/core/errors.hpp"
#include "isph/core/expression.hpp"
#include "isph/core/parallel.hpp"
#include "isph/core/reproducible_sum.hpp"
#include "isph/core/step_progress.hpp"
#include "isph/core/timer.hpp"
#include "isph/operators/viscous.hpp"
#include "isph/particles/layout.hpp"
#include "isph/phases/blending.hpp"
#include "isph/stepping/run_size.hpp"
#include "isph/stepping/shifting.hpp"
#include "isph/stepping/time_step.hpp"

namespace isph {

namespace {

// The longest shifting step, in dx (stepping/shifting.hpp; docs/decisions.md, "Shifting's cap").
constexpr double kMaxShift = 0.5;

// The particle closest to a point (used once, to choose the pinned pressure row).
template <int D>
std::int32_t nearest(const ParticleSet<D>& p, Vec<D> target) {
  std::int32_t best = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (norm2(p.position[i] - target) < norm2(p.position[best] - target)) best = static_cast<std::int32_t>(i);
  return best;
}

// The id of the particle nearest to target: over the ranks of a distributed run the nearest of theirs, of
// equally near ones the smallest id (the first in a layout's order, as on one process).
template <int D>
std::int32_t nearest_id(const ParticleSet<D>& p, Vec<D> target, const OverRanks* ranks) {
  if (!ranks) return p.id[nearest(p, target)];
  const double mine = p.size() == 0 ? INFINITY : norm2(p.position[nearest(p, target)] - target);
  const double least = ranks->min(mine);
  double id = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (norm2(p.position[i] - target) == least) id = std::min(id, static_cast<double>(p.id[i]));
  return static_cast<std::int32_t>(ranks->min(id));
}

template <class T>
void permute(std::vector<T>& field, const std::vector<std::int32_t>& order, std::vector<T>& scratch) {
  scratch.resize(field.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = field[order[k]];
  field.swap(scratch);
}

}  // namespace

// The pressure reference near the top centre of the box, where the paper's body never goes (notes §8).
template <int D>
Vec<D> top_centre(const Domain<D>& d) {
  return make_vec<D>([&](int k) { return k == 1 ? d.length(1) : 0.5 * d.length(k); });
}

template <int D>
Simulation<D>::Simulation(Model<D> model) : Simulation(std::move(model), std::nullopt, nullptr) {}

template <int D>
Simulation<D>::Simulation(Model<D> model, State<D> state)
    : Simulation(std::move(model), std::optional<State<D>>(std::move(state)), nullptr) {}

template <int D>
Simulation<D>::Simulation(Model<D> model, std::unique_ptr<RankExchange<D>> ranks)
    : Simulation(std::move(model), std::nullopt, std::move(ranks)) {}

template <int D>
Simulation<D>::Simulation(Model<D> model, State<D> share, std::unique_ptr<RankExchange<D>> ranks)
    : Simulation(std::move(model), std::optional<State<D>>(std::move(share)), std::move(ranks)) {}

template <int D>
Simulation<D>::Simulation(Model<D> model, std::optional<State<D>> resumed, std::unique_ptr<RankExchange<D>> ranks)
    : model_(std::move(model)),
      ranks_(std::move(ranks)),
      walls_(std::make_unique<MirrorBox<D>>(model_.domain)),
      solver_(ranks_ ? ranks_->pressure_solver(model_.numerics)
                     : make_linear_solver(model_.numerics.ppe_solver, model_.numerics.ppe_tolerance,
                                          model_.numerics.ppe_max_iterations, model_.numerics.ppe_amg_reuse,
                                          model_.numerics.ppe_smoother, model_.output.checkpoints)),
      kernel_(model_.numerics.kernel, model_.h()),
      colour_kernel_(model_.numerics.colour_kernel, model_.h()),
      viscous_{model_.numerics.viscous_operator, model_.numerics.viscosity_blending, laplacian_eta2(),
               model_.numerics.viscous_wall_band},
      implicit_viscosity_(model_.numerics.viscous_preconditioner,
                          ranks_ ? ranks_->operator_solver(model_.numerics.viscous_tolerance,
                                                           model_.numerics.viscous_max_iterations)
                                 : make_operator_bicgstab(model_.numerics.viscous_tolerance,
                                                          model_.numerics.viscous_max_iterations),
                          model_.h() * model_.h(), static_cast<std::size_t>(model_.numerics.viscous_block_size),
                          ranks_ ? ranks_->viscous_amg() : make_amg_preconditioner()),
      bodies_(model_) {
  if (colour_kernel_.support() > kernel_.support() + 1e-12)
    throw InputError("numerics.colour_kernel: its support must not exceed that of numerics.kernel");
  const auto no_slip =
      std::find_if(model_.bodies.begin(), model_.bodies.end(), [](auto& b) { return b.no_slip(); });
  if (ranks_ && no_slip != model_.bodies.end())
    throw InputError(
        fmt::format("bodies.{}.surface = \"no_slip\" is not built for a distributed run yet: run it on "
                    "one process",
                    no_slip - model_.bodies.begin()));
  auto& particles = state_.particles;
  if (resumed) {
    if (resumed->bodies.size() != model_.bodies.size())
      throw InputError(fmt::format("the state holds {} bodies, the case {}", resumed->bodies.size(),
                                   model_.bodies.size()));
    state_ = std::move(*resumed);
  } else {
    {
      StepProgress step("laying out about " + count_text(layout_size_estimate(model_)) + " particles");
      // A distributed run's rank makes its share of the layout alone (ids rank, rank + ranks, ...).
      particles = make_layout(model_, step.reporter(),
                              ranks_ ? LayoutShare{ranks_->rank(), ranks_->ranks()} : LayoutShare{});
    }
    if (sum_over_ranks(ranks_.get(), static_cast<double>(particles.size())) == 0.0)
      throw InputError(fmt::format("the layout holds no particle: the box {} x {} is smaller than the spacing "
                                   "dx = {:g} (domain.width, domain.height, numerics.resolution)",
                                   model_.domain.width, model_.domain.height, model_.dx()));
    state_.bodies.resize(model_.bodies.size());
  }
  const StepProgress rest("setting up the bodies and the workspace");
  // A distributed run's share, a new layout's or a checkpoint's, is this rank's as it stands: the bodies
  // are set up on it, their sums over the ranks.
  if (ranks_) {
    ranks_->keep_share(particles);
    bodies_.share(state_, ranks_.get());
  }
  bodies_.set_up(state_, resumed.has_value());
  if (!resumed) {
    if (!model_.initial.at_rest()) set_initial_velocity();
    bodies_.set_initial_motion(state_);
    // Pin the pressure at t = 0 near the top centre; the body only descends (notes §8).
    state_.pinned_id = nearest_id(particles, top_centre(model_.domain), ranks_.get());
  }
  // The bodies' state at the start of the step: advance() sets it every step; a phase called on its own (a
  // benchmark's) reads it as the state the simulation starts from, its initial motion included.
  bodies_.start_step(state_);
  const auto pinned = std::find(particles.id.begin(), particles.id.end(), state_.pinned_id);
  if (sum_over_ranks(ranks_.get(), pinned == particles.id.end() ? 0.0 : 1.0) == 0.0)
    throw InputError(fmt::format("the state has no particle {} (the pressure reference)", state_.pinned_id));
  pinned_ = pinned == particles.id.end() ? -1 : static_cast<std::int32_t>(pinned - particles.id.begin());
  if (ranks_)
    viscous_workspace_.refresh_copies = [this](std::vector<Mat<D>>& field) { ranks_->refresh(field); };

  const double s = kernel_.support();
  lattice_psi_ = lattice_number_density(kernel_, model_.dx());
  grid_.reset(filled<D>(-s), make_vec<D>([&](int k) { return model_.domain.length(k) + s; }), s, 2);
  points_.reset(particles.position);
  size_workspace();
}

// The step's vectors: one entry per particle of the set (own and copies), the pressure system's per row.
template <int D>
void Simulation<D>::size_workspace() {
  const std::size_t n = state_.particles.size();
  const auto rows = static_cast<Eigen::Index>(own());
  u_star_.resize(n);
  u_new_.resize(n);
  shift_.resize(n);
  if (model_.numerics.viscous_step == ViscousStep::backward_euler) {
    predictor_rhs_.resize(n);
    wall_term_.resize(n);
    viscous_scale_.resize(n);
  }
  if (rhs_.size() != rows) rhs_.setZero(rows);
  if (p_.size() != rows) p_.setZero(rows);
  if (model_.numerics.projection == Projection::incremental) pressure_increment_.resize(n);
}

template <int D>
void Simulation<D>::distribute() {
  ScopedTimer timer(times_.neighbours);  // the halo is the part's neighbours: its time goes with theirs
  // As a reordering: the particles sent to their parts and ordered by cell every reorder_interval steps.
  // The first step of a run, a resumed one's too, partitions whatever its step (the bodies' members and the
  // pinned row then found again).
  const bool regroup = state_.step % model_.numerics.reorder_interval == 0;
  if (ranks_->gather_own(state_.particles, regroup)) reorder_by_cell();
  ranks_->build_halo(state_.particles, kernel_.support());
  size_workspace();
}

template <int D>
void Simulation<D>::refresh(std::initializer_list<std::string_view> fields) {
  if (ranks_) ranks_->refresh(state_.particles, std::span<const std::string_view>(fields.begin(), fields.size()));
}

// The initial velocity of the case's expressions (with [physical]: of x L, divided by U); the bodies take the
// rigid motion their particles average to.
template <int D>
void Simulation<D>::set_initial_velocity() {
  const InitialFlow<D>& flow = model_.initial;
  std::vector<Expression> u;
  for (int k = 0; k < D; ++k)
    u.emplace_back(flow.velocity[k], fmt::format("initial.velocity[{}]", k), coordinate_names<D>());
  const double L = model_.physical ? model_.physical->length : 1.0;
  const double U = model_.physical ? model_.physical->velocity_scale() : 1.0;
  auto& p = state_.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec<D> x = L * p.position[i];
    p.velocity[i] = (1.0 / U) * make_vec<D>([&](int k) { return u[k](x); });
  }
  bodies_.project(state_, p.velocity, true, 0.0);
}

template <int D>
void Simulation<D>::reorder_by_cell() {
  auto& particles = state_.particles;
  order_by_cell(grid_, particles.position, order_);
  particles.for_each_field([&](std::string_view, auto& field, bool) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    if constexpr (std::is_same_v<T, double>) permute(field, order_, scratch_scalar_);
    if constexpr (std::is_same_v<T, Vec<D>>) permute(field, order_, scratch_vector_);
    if constexpr (std::is_same_v<T, std::int32_t>) permute(field, order_, scratch_int_);
  });
  bodies_.collect_members(state_);
  pinned_ = -1;  // another rank's, in a distributed run
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.id[i] == state_.pinned_id) pinned_ = static_cast<std::int32_t>(i);
}

template <int D>
void Simulation<D>::find_neighbours() {
  ScopedTimer timer(times_.neighbours);
  const auto& x = state_.particles.position;
  if (points_.n_real == x.size())
    std::copy(x.begin(), x.end(), points_.position.begin());
  else  // a distributed run's own particles and copies, their count new each step
    points_.reset(x);
  walls_->add_images(points_, kernel_.support());
  if (ranks_) {  // the rows in an order of the particles' ids, whatever the partition
    point_id_.resize(points_.size());
    for (std::size_t j = 0; j < points_.size(); ++j) point_id_[j] = state_.particles.id[points_.parent[j]];
  }
  neighbours_.build(points_, kernel_, grid_, own(), ranks_ ? &point_id_ : nullptr);
  // The particles whose rows' neighbours join the wall band (operators/viscous.hpp).
  if (bodies_.any_no_slip()) {
    const auto& phase = state_.particles.phase;
    at_no_slip_body_.resize(phase.size());
    for (std::size_t i = 0; i < phase.size(); ++i)
      at_no_slip_body_[i] = phase[i] != fluid_phase && model_.bodies[phase[i]].no_slip();
  }
  viscous_.find_wall_band(neighbourhood(), at_no_slip_body_);
}

template <int D>
void Simulation<D>::update_phases() {
  ScopedTimer timer(times_.operators);
  const Neighbourhood<D> nb = neighbourhood();
  auto& particles = state_.particles;
  for_each_particle(own(), [&](std::size_t i) { particles.number_density[i] = number_density(nb, i); });
  refresh({"number_density"});
  point_volumes(points_, particles.number_density, point_volumes_);
  compute_correction(nb, model_.numerics.tensor_det_min, correction_);
  const auto& num = model_.numerics;
  blend_phases(nb, colour_kernel_, model_.bodies, num.viscosity_blending, num.density_blending, particles);
  refresh({"colour", "density", "viscosity"});
}

template <int D>
StepBounds Simulation<D>::step_bounds() const {
  const auto& p = state_.particles;
  const std::size_t n = own();
  const OverRanks* ranks = ranks_.get();
  StepBounds b;
  b.u_max = max_over_ranks(ranks, max_over(n, [&](std::size_t i) { return norm(p.velocity[i]); }));
  b.force_max = max_over_ranks(
      ranks, max_over(n, [&](std::size_t i) { return norm(model_.forcing.acceleration(p.density[i])); }));
  b.fluid_rho_over_mu_min = min_over_ranks(ranks, min_over(n, [&](std::size_t i) {
    return p.is_solid(i) ? std::numeric_limits<double>::infinity() : p.density[i] / p.viscosity[i];
  }));
  return b;
}

// Eq. (13) with the viscous term and the body force (model/forcing.hpp), then the rigid projection. The
// viscous term is taken at u^n (explicit, the paper's) or at u* (implicit, notes §10).
template <int D>
ViscousSolveReport Simulation<D>::predict(double dt) {
  ScopedTimer timer(times_.operators);
  const Neighbourhood<D> nb = neighbourhood();
  const auto& u = state_.particles.velocity;
  const auto& mu = state_.particles.viscosity;
  const auto& rho = state_.particles.density;
  auto& div_tau = state_.particles.div_tau;
  const double re = model_.fluid.reynolds;
  const std::size_t n = own();
  auto body_force = [&](std::size_t i) { return model_.forcing.acceleration(rho[i]); };

  const bool increment = model_.numerics.projection == Projection::incremental;
  ViscousSolveReport report{true, 0, 0.0};
  if (model_.numerics.viscous_step == ViscousStep::explicit_euler) {
    // A no-slip body's particles carry the fluid's velocity extrapolated through its outline (Eq. S1).
    if (bodies_.any_no_slip()) bodies_.surface_velocities(state_, nb, u_surface_);
    viscous_.apply(nb, correction_, bodies_.any_no_slip() ? u_surface_ : u, mu, viscous_workspace_, div_tau);
    for_each_particle(n, [&](std::size_t i) {
      u_star_[i] = u[i] + dt * ((1.0 / (rho[i] * re)) * div_tau[i] + body_force(i));  // Eq. (13)
    });
  } else {
    for_each_particle(n, [&](std::size_t i) { u_new_[i] = u[i] + dt * body_force(i); });
    // With the incremental projection the last step's pressure is in the solve's right-hand side (Eq. 18),
    // not taken after it: a held body's no-slip rows then bind the velocity that the increment corrects,
    // so that at a steady state (increment 0) the velocity is no-slip and divergence-free whatever dt
    // (docs/decisions.md, "Time step": "Held bodies and the implicit step").
    if (increment) {
      bodies_.clear_loads();
      apply_pressure(state_.particles.pressure, u_new_, predictor_rhs_, dt);
    } else {
      predictor_rhs_.swap(u_new_);
    }
    for_each_particle(n, [&](std::size_t i) {
      viscous_scale_[i] = dt / (rho[i] * re);
      u_star_[i] = predictor_rhs_[i] + viscous_scale_[i] * div_tau[i];  // the guess: the last step's div tau
    });
    // A held body is a Dirichlet boundary of the solve: its rows read u* = its rigid velocity at t + dt.
    bodies_.hold_rows(state_, state_.time + dt, predictor_rhs_, viscous_scale_, u_star_);
    // A moving wall makes div tau affine, V u + c with c = div tau of u = 0 (the walls' own motion): the
    // solve takes the linear part V and moves s c to the right-hand side.
    if (points_.affine) {
      std::fill(u_new_.begin(), u_new_.end(), Vec<D>{});
      viscous_.apply(nb, correction_, u_new_, mu, viscous_workspace_, wall_term_);
      for_each_particle(n, [&](std::size_t i) { predictor_rhs_[i] += viscous_scale_[i] * wall_term_[i]; });
    }
    const typename ImplicitViscosity<D>::Term V = [&](std::vector<Vec<D>>& v, std::vector<Vec<D>>& Vv) {
      if (ranks_) ranks_->refresh(v);  // the copies' entries of the argument from their owners
      viscous_.apply(nb, correction_, v, mu, viscous_workspace_, Vv);
      if (points_.affine) for_each_particle(n, [&](std::size_t i) { Vv[i] -= wall_term_[i]; });
    };
    // Eq. (13) with div tau at u*: (I - dt/(rho Re) V) u* = u^n + dt f (+ s c).
    implicit_viscosity_.prepare(nb, correction_, viscous_, mu, viscous_scale_);
    report = implicit_viscosity_.solve(V, viscous_scale_, predictor_rhs_, u_star_);
    // div tau at u* for the body loads. The solved equation gives it, to the solve's tolerance, where s > 0:
    // div tau = (u* - u^n - dt f) / s (the wall term included); a held body's rows (s = 0), and the
    // pressure in the right-hand side, need the operator.
    if (bodies_.any_held() || increment) {
      if (ranks_) ranks_->refresh(u_star_);  // the copies' u*, which the operator reads
      viscous_.apply(nb, correction_, u_star_, mu, viscous_workspace_, div_tau);
    } else {
      for_each_particle(n, [&](std::size_t i) {
        div_tau[i] = (1.0 / viscous_scale_[i]) * (u_star_[i] - u[i] - dt * body_force(i));
      });
    }
  }
  // The viscous load on each body: sum m_j div(tau)_j / (rho_j Re) over its particles.
  const auto viscous_acceleration = [&](std::int32_t j) { return (1.0 / (rho[j] * re)) * div_tau[j]; };
  const bool pressure_in_solve = increment && model_.numerics.viscous_step == ViscousStep::backward_euler;
  if (pressure_in_solve)
    bodies_.add_viscous_loads(state_, viscous_acceleration);
  else
    bodies_.set_viscous_loads(state_, viscous_acceleration);
  if (increment && !pressure_in_solve) {
    // The incremental projection's predictor also takes the last step's pressure, at today's positions:
    // u* -= dt grad p^n / rho (Eq. 18); the PPE then gives only its increment. Its load on the bodies is
    // that of the pressure, as the correction's.
    u_star_.swap(u_new_);
    apply_pressure(state_.particles.pressure, u_new_, u_star_, dt);
  }
  bodies_.project(state_, u_star_, false, state_.time + dt);
  apply_contact(dt);
  return report;
}

template <int D>
ClosestApproach Simulation<D>::closest_approach() {
  ScopedTimer timer(times_.operators);
  return bodies_.closest_approach(state_);
}

// Eq. (15): lap(p)/rho = div u* / dt, assembled as A p = -div u* / dt.
template <int D>
void Simulation<D>::assemble_pressure(double dt, double& divergence_max) {
  const Neighbourhood<D> nb = neighbourhood();
  ScopedTimer timer(times_.assembly);
  if (ranks_) ranks_->refresh(u_star_);  // the divergence reads the copies' u*
  divergence_max = isph::pressure_source(nb, correction_, u_star_, dt, pinned_, rhs_,
                                         {model_.numerics.density_relaxation, lattice_psi_, model_.h(),
                                          &state_.particles.phase},
                                         ranks_.get());
  ppe_.assemble(nb, correction_, state_.particles.density, laplacian_eta2(), pinned_);
}

// The pressure, or with the incremental projection its increment (from no increment: a warm start that a
// checkpoint need not keep).
template <int D>
SolveReport Simulation<D>::solve_pressure() {
  const bool increment = model_.numerics.projection == Projection::incremental;
  auto& unknown = increment ? pressure_increment_ : state_.particles.pressure;
  ScopedTimer timer(times_.solve);
  const std::size_t n = own();
  if (increment)
    p_.setZero();
  else
    for (std::size_t i = 0; i < n; ++i) p_[i] = unknown[i];  // warm start
  const SolveReport report = solver_->solve_blocks(ppe_.matrix(), ppe_.halo_block(), rhs_, p_);
  for (std::size_t i = 0; i < n; ++i) unknown[i] = p_[i];
  return report;
}

// Eq. (16) with the field f: after = before - dt grad f / rho, and its load on the bodies.
template <int D>
void Simulation<D>::apply_pressure(const std::vector<double>& f, const std::vector<Vec<D>>& before,
                                   std::vector<Vec<D>>& after, double dt) {
  const Neighbourhood<D> nb = neighbourhood();
  const auto& rho = state_.particles.density;
  for_each_particle(own(), [&](std::size_t i) {
    after[i] = before[i] - (dt / rho[i]) * gradient(nb, correction_, f, i);  // Eq. (16)
  });
  bodies_.add_pressure_loads(state_, after, before, dt);
}

// Eq. (16), then the rigid projection; with the incremental projection, by the pressure's increment, which
// then updates the pressure, p^{n+1} = p^n + phi.
template <int D>
void Simulation<D>::correct(double dt) {
  ScopedTimer timer(times_.operators);
  auto& p = state_.particles;
  const bool increment = model_.numerics.projection == Projection::incremental;
  // The gradient reads the copies' pressure, or its increment (the copies' pressure p^n came with the halo).
  if (!increment)
    refresh({"pressure"});
  else if (ranks_)
    ranks_->refresh(pressure_increment_);
  apply_pressure(increment ? pressure_increment_ : p.pressure, u_star_, u_new_, dt);
  if (increment) for_each_particle(own(), [&](std::size_t i) { p.pressure[i] += pressure_increment_[i]; });
  bodies_.project(state_, u_new_, true, state_.time + dt);
}

// Eq. (17) for fluid particles with shifting; the bodies advance by the same trapezoidal rule, plus the
// contact's displacement where it was sub-stepped (Eq. C5), and their particles are placed rigidly. Returns
// how many particles were put back inside the walls.
template <int D>
std::int64_t Simulation<D>::move(double dt) {
  ScopedTimer timer(times_.operators);
  auto& p = state_.particles;
  std::int64_t reflected = 0;
  const std::size_t n = own();
#pragma omp parallel for schedule(static) reduction(+ : reflected)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.is_solid(i)) continue;
    p.position[i] += (0.5 * dt) * (p.velocity[i] + u_new_[i]) + shift_[i];
    reflected += walls_->keep_inside(p.position[i]);
  }
  move_bodies(dt);
  p.velocity.swap(u_new_);
  return reflected;
}

template <int D>
StepRecord<D> Simulation<D>::advance() {
  const auto& num = model_.numerics;
  const auto& particles = state_.particles;
  if (ranks_)
    distribute();
  else if (state_.step % num.reorder_interval == 0)
    reorder_by_cell();
  const std::size_t n = own();
  const OverRanks* ranks = ranks_.get();
  auto fail = [this](const std::string& cause) {
    if (ranks_) ranks_->drop_copies(state_.particles);  // what a failed run writes is its own particles
    throw NumericalFailure(fmt::format("step {} at t = {:.6g}: {}", state_.step + 1, state_.time, cause));
  };
  auto largest_speed = [n, ranks](const std::vector<Vec<D>>& u) {
    return max_over_ranks(ranks, max_over(n, [&](std::size_t i) { return norm(u[i]); }));
  };
  find_neighbours();
  update_phases();
  const StepBounds bounds = step_bounds();
  TimeStep dt = choose_time_step(num, model_.h(), model_.fluid.reynolds, bounds);
  if (!(dt.dt >= num.dt_min)) fail(fmt::format("time step {:.3g} below dt_min (limit {})", dt.dt, dt.limit));
  const double t = state_.time;
  if (t + dt.dt > num.end_time && num.end_time > t) dt = {num.end_time - t, "end_time"};
  const double u_max = bounds.u_max;
  const double max_shift = kMaxShift * model_.dx();
  {
    ScopedTimer timer(times_.operators);
    const Neighbourhood<D> nb = neighbourhood();
    for_each_particle(n, [&](std::size_t i) {
      shift_[i] = particles.is_solid(i) ? Vec<D>{}
                                        : shifting_displacement(nb, i, num.shifting, u_max, dt.dt, max_shift);
    });
  }
  bodies_.start_step(state_);

  StepRecord<D> record;
  const ViscousSolveReport viscous = predict(dt.dt);
  if (!viscous.converged)
    fail(
        fmt::format("the implicit viscous solve did not converge ({} iterations, relative residual {:.3g}, "
                    "tolerance {:.3g})",
                    viscous.iterations, viscous.residual, num.viscous_tolerance));
  record.viscous_iterations = viscous.iterations;
  if (!std::isfinite(largest_speed(u_star_)))
    fail("the velocity is not finite (NaN) after the viscous predictor");
  assemble_pressure(dt.dt, record.divergence_max);
  const SolveReport solve = solve_pressure();
  if (!solve.converged)
    fail(fmt::format(
        "the pressure solve did not converge ({} iterations, relative residual {:.3g}, tolerance {:.3g})",
        solve.iterations, solve.residual, num.ppe_tolerance));
  correct(dt.dt);
  const double u_max_new = largest_speed(u_new_);
  if (!std::isfinite(u_max_new)) fail("the velocity is not finite (NaN)");
  if (u_max_new > num.max_velocity)
    fail(
        fmt::format("runaway velocity, u_max = {:.4g} > max_velocity = {:.4g}", u_max_new, num.max_velocity));
  record.wall_reflections = move(dt.dt);
  // Overlap is never silent: outlines that interpenetrate deeper than contact.max_overlap stop the run.
  const ClosestApproach closest = closest_approach();
  if (closest.gap < -model_.contact.max_overlap * model_.dx()) {
    const std::string partner =
        closest.b >= 0 ? fmt::format("bodies {} and {}", closest.a, closest.b)
                       : fmt::format("body {} and the {} wall", closest.a, side_names[-1 - closest.b]);
    state_.time += dt.dt;
    ++state_.step;
    if (ranks_) ranks_->drop_copies(state_.particles);  // every rank meets it: the bodies' states are alike
    throw NumericalFailure(fmt::format(
        "step {} at t = {:.6g}: {} overlap: their outlines interpenetrate by {:.3g} dx, deeper than "
        "contact.max_overlap = {} dx (contact.model = {})",
        state_.step, state_.time, partner, -closest.gap / model_.dx(), model_.contact.max_overlap,
        name_of(contact_model_names, model_.contact.model)));
  }

  state_.time += dt.dt;
  ++state_.step;
  record.step = state_.step;
  record.t = state_.time;
  record.dt = dt.dt;
  record.dt_limit = std::string(dt.limit);
  record.u_max = u_max_new;
  record.ppe_iterations = solve.iterations;
  record.ppe_residual = solve.residual;
  record.psi_min = min_over_ranks(ranks, min_over(n, [&](std::size_t i) { return particles.number_density[i]; }));
  record.kinetic_energy = sum_over_particles(ranks, n, [&](std::size_t i) {
    return 0.5 * particles.density[i] * norm2(particles.velocity[i]) / particles.number_density[i];
  });
  for (const auto& b : state_.bodies) record.bodies.push_back(b.state);
  record.loads = bodies_.loads();
  record.contacts = bodies_.contact_report().active;
  record.contact_substeps = bodies_.contact_report().substeps;
  record.gap_min = closest.gap;
  if (ranks_) ranks_->drop_copies(state_.particles);  // between steps a rank holds its own particles alone
  return record;
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace isph
