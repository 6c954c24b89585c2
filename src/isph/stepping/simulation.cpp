#include "isph/stepping/simulation.hpp"

#include <fmt/format.h>

#include <cmath>

#include "isph/core/errors.hpp"
#include "isph/core/parallel.hpp"
#include "isph/core/timer.hpp"
#include "isph/operators/viscous.hpp"
#include "isph/particles/layout.hpp"
#include "isph/phases/blending.hpp"
#include "isph/stepping/shifting.hpp"
#include "isph/stepping/time_step.hpp"

namespace isph {

namespace {

// The particle closest to a point (used once, to choose the pinned pressure row).
std::int32_t nearest(const ParticleSet& p, Vec2 target) {
  std::int32_t best = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (norm2(p.position[i] - target) < norm2(p.position[best] - target)) best = static_cast<std::int32_t>(i);
  return best;
}

template <class T>
void permute(std::vector<T>& field, const std::vector<std::int32_t>& order, std::vector<T>& scratch) {
  scratch.resize(field.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = field[order[k]];
  field.swap(scratch);
}

}  // namespace

Simulation::Simulation(Case config)
    : config_(std::move(config)),
      particles_(make_layout(config_)),
      walls_(std::make_unique<MirrorBox>(config_.domain.width, config_.domain.height)),
      solver_(make_linear_solver(config_.numerics.ppe_solver, config_.numerics.ppe_tolerance,
                                 config_.numerics.ppe_max_iterations, config_.numerics.ppe_amg_reuse,
                                 config_.numerics.ppe_ranks)),
      kernel_(config_.numerics.kernel, config_.h()),
      colour_kernel_(config_.numerics.colour_kernel, config_.h()),
      viscous_{config_.numerics.viscous_operator, config_.numerics.viscosity_blending, laplacian_eta2()},
      implicit_viscosity_(config_.numerics.viscous_tolerance, config_.numerics.viscous_max_iterations) {
  if (colour_kernel_.support() > kernel_.support() + 1e-12)
    throw InputError("numerics.colour_kernel: its support must not exceed that of numerics.kernel");
  const std::size_t n = particles_.size();
  bodies_.resize(config_.bodies.size());
  collect_members(particles_, bodies_);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    auto& body = bodies_[b];
    if (body.members.empty())
      throw InputError(fmt::format("bodies.{}: the body holds no particle at this resolution", b));
    Vec2 centre;
    for (auto j : body.members) centre += particles_.position[j];
    body.state.centre = (1.0 / static_cast<double>(body.members.size())) * centre;
    for (auto j : body.members) particles_.body_offset[j] = particles_.position[j] - body.state.centre;
  }
  // Pin the pressure at t = 0 near the top centre; the body only descends (notes §8).
  pinned_id_ = particles_.id[nearest(particles_, {0.5 * config_.domain.width, config_.domain.height})];
  pinned_ = pinned_id_;

  const double s = kernel_.support();
  grid_.reset({-s, -s}, {config_.domain.width + s, config_.domain.height + s}, s, 2);
  points_.n_real = n;
  points_.position.assign(n, {});
  points_.parent.resize(n);
  for (std::size_t i = 0; i < n; ++i) points_.parent[i] = static_cast<std::int32_t>(i);
  points_.reflect.assign(n, {1.0, 1.0});
  points_.velocity_sign.assign(n, 1.0);
  u_star_.resize(n);
  u_new_.resize(n);
  shift_.resize(n);
  grad_u_.resize(n);
  div_tau_.resize(n);
  if (config_.numerics.viscous_step == ViscousStep::backward_euler) {
    predictor_rhs_.resize(n);
    viscous_scale_.resize(n);
    viscous_diagonal_.resize(n);
  }
  rhs_.setZero(static_cast<Eigen::Index>(n));
  p_.setZero(static_cast<Eigen::Index>(n));
  bodies_before_.resize(bodies_.size());
}

void Simulation::reorder_by_cell() {
  order_by_cell(grid_, particles_.position, order_);
  particles_.for_each_field([&](std::string_view, auto& field, bool) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    if constexpr (std::is_same_v<T, double>) permute(field, order_, scratch_scalar_);
    if constexpr (std::is_same_v<T, Vec2>) permute(field, order_, scratch_vector_);
    if constexpr (std::is_same_v<T, std::int32_t>) permute(field, order_, scratch_int_);
  });
  collect_members(particles_, bodies_);
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (particles_.id[i] == pinned_id_) pinned_ = static_cast<std::int32_t>(i);
}

void Simulation::find_neighbours() {
  ScopedTimer timer(times_.neighbours);
  std::copy(particles_.position.begin(), particles_.position.end(), points_.position.begin());
  walls_->add_images(points_, kernel_.support());
  neighbours_.build(points_, kernel_, grid_);
}

void Simulation::update_phases() {
  ScopedTimer timer(times_.operators);
  const Neighbourhood nb = neighbourhood();
  for_each_particle(points_.n_real, [&](std::size_t i) { particles_.number_density[i] = number_density(nb, i); });
  compute_correction(nb, config_.numerics.tensor_det_min, correction_);
  const auto& num = config_.numerics;
  blend_phases(nb, colour_kernel_, config_.bodies, num.viscosity_blending, num.density_blending, particles_);
}

StepBounds Simulation::step_bounds() const {
  const auto& p = particles_;
  const std::size_t n = p.size();
  StepBounds b;
  b.u_max = max_over(n, [&](std::size_t i) { return norm(p.velocity[i]); });
  b.force_max = max_over(n, [&](std::size_t i) { return std::abs(1.0 - 1.0 / p.density[i]); });
  b.fluid_rho_over_mu_min = min_over(n, [&](std::size_t i) {
    return p.is_solid(i) ? std::numeric_limits<double>::infinity() : p.density[i] / p.viscosity[i];
  });
  return b;
}

// Eq. (13) with the viscous term and the body force of notes §3, then the rigid projection. The viscous
// term is taken at u^n (explicit, the paper's) or at u* (implicit, notes §10).
ViscousSolveReport Simulation::predict(double dt) {
  ScopedTimer timer(times_.operators);
  const Neighbourhood nb = neighbourhood();
  const auto& u = particles_.velocity;
  const auto& mu = particles_.viscosity;
  const auto& rho = particles_.density;
  const double re = config_.fluid.reynolds;
  const std::size_t n = particles_.size();
  auto body_force = [&](std::size_t i) { return Vec2{0.0, -(1.0 - 1.0 / rho[i])}; };

  ViscousSolveReport report{true, 0, 0.0};
  if (config_.numerics.viscous_step == ViscousStep::explicit_euler) {
    viscous_.apply(nb, correction_, u, mu, grad_u_, div_tau_);
    for_each_particle(n, [&](std::size_t i) {
      u_star_[i] = u[i] + dt * ((1.0 / (rho[i] * re)) * div_tau_[i] + body_force(i));  // Eq. (13)
    });
  } else {
    for_each_particle(n, [&](std::size_t i) {
      predictor_rhs_[i] = u[i] + dt * body_force(i);
      viscous_scale_[i] = dt / (rho[i] * re);
      viscous_diagonal_[i] = viscous_.diagonal(nb, correction_, mu, i);
      u_star_[i] = u[i];  // starting guess
    });
    const ImplicitViscosity::Term V = [&](const std::vector<Vec2>& v, std::vector<Vec2>& div_tau) {
      viscous_.apply(nb, correction_, v, mu, grad_u_, div_tau);
    };
    // Eq. (13) with div tau at u*: (I - dt/(rho Re) V) u* = u^n + dt f.
    report = implicit_viscosity_.solve(V, viscous_scale_, viscous_diagonal_, predictor_rhs_, u_star_);
  }
  project_bodies(u_star_, false);
  return report;
}

// Eq. (15): lap(p)/rho = div u* / dt, assembled as A p = -div u* / dt.
void Simulation::assemble_pressure(double dt, double& divergence_max) {
  const Neighbourhood nb = neighbourhood();
  const std::size_t n = particles_.size();
  const double eta2 = laplacian_eta2();
  ScopedTimer timer(times_.assembly);
  for_each_particle(n, [&](std::size_t i) { rhs_[i] = -divergence(nb, correction_, u_star_, i) / dt; });
  divergence_max = dt * max_over(n, [&](std::size_t i) { return std::abs(rhs_[i]); });
  // Remove the volume-weighted mean of the source, so that the pinned row absorbs only what is left of
  // the inconsistency of the singular Neumann problem.
  const double volume = sum_over(n, [&](std::size_t i) { return 1.0 / particles_.number_density[i]; });
  const double mean =
      sum_over(n, [&](std::size_t i) { return rhs_[i] / particles_.number_density[i]; }) / volume;
  for_each_particle(n, [&](std::size_t i) { rhs_[i] -= mean; });
  rhs_[pinned_] = 0.0;
  ppe_.assemble(nb, correction_, particles_.density, eta2, pinned_);
}

SolveReport Simulation::solve_pressure() {
  const std::size_t n = particles_.size();
  ScopedTimer timer(times_.solve);
  for (std::size_t i = 0; i < n; ++i) p_[i] = particles_.pressure[i];  // warm start
  const SolveReport report = solver_->solve(ppe_.matrix(), rhs_, p_);
  for (std::size_t i = 0; i < n; ++i) particles_.pressure[i] = p_[i];
  return report;
}

// Eq. (16), then the rigid projection.
void Simulation::correct(double dt) {
  ScopedTimer timer(times_.operators);
  const Neighbourhood nb = neighbourhood();
  const auto& rho = particles_.density;
  for_each_particle(particles_.size(), [&](std::size_t i) {
    u_new_[i] = u_star_[i] - (dt / rho[i]) * gradient(nb, correction_, particles_.pressure, i);
  });
  project_bodies(u_new_, true);
}

void Simulation::project_bodies(std::vector<Vec2>& u, bool keep_state) {
  for (auto& body : bodies_) {
    const RigidMotion m = project_rigid(body, particles_, u, config_.numerics.rigid_weights);
    if (keep_state) {
      body.state.velocity = m.U;
      body.state.omega = m.omega;
    }
  }
}

// Eq. (17) for fluid particles with shifting; the bodies advance by the same trapezoidal rule and their
// particles are placed rigidly. Returns how many particles were put back inside the walls.
std::int64_t Simulation::move(double dt) {
  ScopedTimer timer(times_.operators);
  auto& p = particles_;
  std::int64_t reflected = 0;
#pragma omp parallel for schedule(static) reduction(+ : reflected)
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_solid(i)) continue;
    p.position[i] += (0.5 * dt) * (p.velocity[i] + u_new_[i]) + shift_[i];
    reflected += walls_->keep_inside(p.position[i]);
  }
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    auto& s = bodies_[b].state;
    const auto& before = bodies_before_[b];
    s.centre += (0.5 * dt) * (before.velocity + s.velocity);
    s.theta += 0.5 * dt * (before.omega + s.omega);
    place_rigidly(bodies_[b], p);
  }
  p.velocity.swap(u_new_);
  return reflected;
}

StepRecord Simulation::advance() {
  const auto& num = config_.numerics;
  const std::size_t n = particles_.size();
  auto fail = [this](const std::string& cause) {
    throw NumericalFailure(fmt::format("step {} at t = {:.6g}: {}", step_ + 1, t_, cause));
  };
  auto largest_speed = [n](const std::vector<Vec2>& u) {
    return max_over(n, [&](std::size_t i) { return norm(u[i]); });
  };
  if (step_ % num.reorder_interval == 0) reorder_by_cell();
  find_neighbours();
  update_phases();
  const StepBounds bounds = step_bounds();
  TimeStep dt = choose_time_step(num, config_.h(), config_.fluid.reynolds, bounds);
  if (!(dt.dt >= num.dt_min)) fail(fmt::format("time step {:.3g} below dt_min (limit {})", dt.dt, dt.limit));
  if (t_ + dt.dt > num.end_time && num.end_time > t_) dt = {num.end_time - t_, "end_time"};
  const double u_max = bounds.u_max;
  {
    ScopedTimer timer(times_.operators);
    const Neighbourhood nb = neighbourhood();
    for_each_particle(n, [&](std::size_t i) {
      shift_[i] = particles_.is_solid(i) ? Vec2{} : shifting_displacement(nb, i, num.shifting, u_max, dt.dt);
    });
  }
  for (std::size_t b = 0; b < bodies_.size(); ++b) bodies_before_[b] = bodies_[b].state;

  StepRecord record;
  const ViscousSolveReport viscous = predict(dt.dt);
  if (!viscous.converged)
    fail(fmt::format(
        "the implicit viscous solve did not converge ({} iterations, relative residual {:.3g}, tolerance {:.3g})",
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
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    for (auto j : bodies_[b].members)
      if (!walls_->inside(particles_.position[j], 0.0))
        fail(fmt::format("body {} reached a wall (centre {:.4f}, {:.4f})", b, bodies_[b].state.centre.x,
                         bodies_[b].state.centre.y));

  t_ += dt.dt;
  ++step_;
  record.step = step_;
  record.t = t_;
  record.dt = dt.dt;
  record.dt_limit = std::string(dt.limit);
  record.u_max = u_max_new;
  record.ppe_iterations = solve.iterations;
  record.ppe_residual = solve.residual;
  record.psi_min = min_over(n, [&](std::size_t i) { return particles_.number_density[i]; });
  for (const auto& b : bodies_) record.bodies.push_back(b.state);
  return record;
}

double Simulation::driving_force(std::size_t b) const {
  double sum = 0.0;
  for (auto j : bodies_[b].members) sum += 1.0 - 1.0 / particles_.density[j];
  return bodies_[b].members.empty() ? 0.0 : sum / static_cast<double>(bodies_[b].members.size());
}

}  // namespace isph
