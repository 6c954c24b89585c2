#include "isph/stepping/body_system.hpp"

#include <fmt/format.h>

#include <array>

#include "isph/boundaries/body_surface.hpp"
#include "isph/core/errors.hpp"
#include "isph/core/parallel.hpp"
#include "isph/shapes/placed_solid.hpp"

namespace isph {

namespace {

bool is_zero(double v) { return v == 0.0; }
template <int D>
bool is_zero(Vec<D> v) {
  bool zero = true;
  for (int k = 0; k < D; ++k) zero = zero && v[k] == 0.0;
  return zero;
}

// A sum with the count of its terms (a mean's).
struct CountedSum {
  double sum = 0.0;
  double count = 0.0;
  CountedSum& operator+=(const CountedSum& t) {
    sum += t.sum;
    count += t.count;
    return *this;
  }
};

}  // namespace

template <int D>
BodySystem<D>::BodySystem(const Model<D>& model) : model_(model), contact_(model) {}

template <int D>
void BodySystem<D>::set_up(State<D>& state, bool resumed) {
  auto& particles = state.particles;
  motions_.resize(state.bodies.size());
  isph::collect_members(particles, state.bodies);
  // A new run's bodies: the centre of each one's particles, over the ranks that hold them.
  std::vector<CentreSums<D>> centres(resumed ? 0 : state.bodies.size());
  sum_over_members(centres, [&](std::size_t b, auto&& add) {
    centre_terms(state.bodies[b], particles, model_.bodies[b].center, model_.domain, add);
  });
  for (std::size_t b = 0; b < state.bodies.size(); ++b) {
    auto& body = state.bodies[b];
    if (sum_over_ranks(ranks_, static_cast<double>(body.members.size())) == 0.0)
      throw InputError(fmt::format("bodies.{}: the body holds no particle at this resolution", b));
    if (!resumed)
      set_reference_shape(body, particles, centres[b], model_.domain, initial_orientation(model_.bodies[b]));
    held_.emplace_back(model_.bodies[b], b, model_.physical);
    any_held_ = any_held_ || model_.bodies[b].held();
    any_no_slip_ = any_no_slip_ || model_.bodies[b].no_slip();
    shapes_.push_back(shape_of(model_.bodies[b], b));
  }
  loads_.resize(state.bodies.size());
  contact_.set_up(model_, shapes_);
}

template <int D>
void BodySystem<D>::set_initial_motion(State<D>& state) {
  for (std::size_t b = 0; b < state.bodies.size(); ++b) {
    const BodySpec<D>& spec = model_.bodies[b];
    const bool given = !is_zero(spec.initial_velocity) || !is_zero(spec.initial_angular_velocity);
    if (!spec.held() && !given) continue;
    const RigidMotion<D> m =
        spec.held() ? held_[b].at(0.0) : RigidMotion<D>{spec.initial_velocity, spec.initial_angular_velocity};
    auto& body = state.bodies[b];
    assign_rigid(body, state.particles, m, state.particles.velocity, model_.domain);
    body.state.velocity = m.U;
    body.state.omega = m.omega;
  }
}

template <int D>
void BodySystem<D>::start_step(const State<D>& state) {
  before_.resize(state.bodies.size());
  for (std::size_t b = 0; b < state.bodies.size(); ++b) before_[b] = state.bodies[b].state;
}

// Eq. (9)-(11): the free bodies' sums in two stages (U, then omega about it), each over the ranks.
template <int D>
void BodySystem<D>::project(State<D>& state, std::vector<Vec<D>>& u, bool keep_state, double t) {
  const std::size_t n = state.bodies.size();
  const auto weights = model_.numerics.rigid_weights;
  auto free = [&](std::size_t b) { return !model_.bodies[b].held(); };
  momentum_.resize(n);
  spin_.resize(n);
  sum_over_members(momentum_, [&](std::size_t b, auto&& add) {
    if (free(b)) momentum_terms(state.bodies[b], state.particles, u, weights, add);
  });
  sum_over_members(spin_, [&](std::size_t b, auto&& add) {
    if (free(b))
      spin_terms(state.bodies[b], state.particles, u, mean_velocity(momentum_[b]), weights, model_.domain, add);
  });
  for_each_body(n, [&](std::size_t b) {
    auto& body = state.bodies[b];
    const RigidMotion<D> m = free(b) ? rigid_motion(momentum_[b], spin_[b]) : held_[b].at(t);
    assign_rigid(body, state.particles, m, u, model_.domain);
    motions_[b] = m;
    if (keep_state) {
      body.state.velocity = m.U;
      body.state.omega = m.omega;
    }
  });
}

template <int D>
void BodySystem<D>::hold_rows(const State<D>& state, double t, std::vector<Vec<D>>& rhs,
                              std::vector<double>& scale, std::vector<Vec<D>>& u) const {
  for (std::size_t b = 0; b < state.bodies.size(); ++b) {
    if (!model_.bodies[b].held()) continue;
    const RigidBody<D>& body = state.bodies[b];
    assign_rigid(body, state.particles, held_[b].at(t), rhs, model_.domain);
    for (auto j : body.members) {
      scale[j] = 0.0;
      u[j] = rhs[j];
    }
  }
}

// A no-slip body as Eq. (S1) sees it: its signed distance and rigid velocity field, across a periodic side
// from the nearest image of its centre.
template <int D>
struct RigidSurface {
  Placed<D> placed;
  RigidMotion<D> motion;
  const Domain<D>& domain;

  double distance(Vec<D> x) const {
    return placed.signed_distance(placed.centre + domain.separation(x, placed.centre));
  }
  Vec<D> velocity(Vec<D> x) const {
    return motion.U + spin_velocity(motion.omega, domain.separation(x, placed.centre));
  }
};

template <int D>
void BodySystem<D>::surface_velocities(const State<D>& state, const Neighbourhood<D>& nb,
                                       std::vector<Vec<D>>& u) const {
  const auto& particles = state.particles;
  u.assign(particles.velocity.begin(), particles.velocity.end());
  const double s_min = 0.5 * model_.dx();  // no fluid particle's centre lies nearer the outline
  for (std::size_t b = 0; b < state.bodies.size(); ++b) {
    if (!model_.bodies[b].no_slip()) continue;
    const RigidBody<D>& body = state.bodies[b];
    const RigidSurface<D> surface{
        {&shapes_[b], body.state.centre, body.state.orientation}, held_[b].at(state.time), model_.domain};
    const auto& members = body.members;
    for_each_particle(members.size(), [&](std::size_t m) {
      const auto j = static_cast<std::size_t>(members[m]);
      u[j] = no_slip_velocity(nb, particles.velocity, particles.phase, surface, s_min, j);
    });
  }
}

template <int D>
void BodySystem<D>::add_pressure_loads(const State<D>& state, const std::vector<Vec<D>>& u,
                                       const std::vector<Vec<D>>& u_star, double dt) {
  gather_loads(
      state.bodies.size(),
      [&](std::size_t b, auto&& add) {  // the momentum rate of the correction (bodies/rigid_body.hpp)
        load_terms(state.bodies[b], state.particles, model_.domain,
                   [&](std::int32_t j) { return (1.0 / dt) * (u[j] - u_star[j]); }, add);
      },
      true);
}

template <int D>
void BodySystem<D>::apply_contact(const State<D>& state, double dt, std::vector<Vec<D>>& u_star) {
  if (state.bodies.empty()) return;
  if (contact_.integrate(before_, motions_, dt).substeps == 0) return;
  for_each_body(state.bodies.size(), [&](std::size_t b) {
    const std::optional<RigidMotion<D>> dm = contact_.velocity_change(b);
    if (!dm) return;
    for (auto j : state.bodies[b].members)
      u_star[j] += dm->U + spin_velocity(dm->omega, model_.domain.separation(state.particles.position[j],
                                                                           state.bodies[b].state.centre));
  });
}

template <int D>
void BodySystem<D>::move(State<D>& state, double dt) {
  for_each_body(state.bodies.size(), [&](std::size_t b) {
    auto& body = state.bodies[b];
    advance_rigidly(body.state, before_[b], dt);
    contact_.displace(b, body.state);
    body.state.centre = model_.domain.wrap(body.state.centre);
    place_rigidly(body, state.particles, model_.domain);
  });
}

template <int D>
FluidLoad<D> BodySystem<D>::body_force_load(const State<D>& state, std::size_t b) const {
  std::vector<FluidLoad<D>> load(1);
  sum_over_members(load, [&](std::size_t, auto&& add) {
    load_terms(state.bodies[b], state.particles, model_.domain,
               [&](std::int32_t j) { return model_.forcing.acceleration(state.particles.density[j]); }, add);
  });
  return load[0];
}

template <int D>
double BodySystem<D>::driving_force(const State<D>& state, std::size_t b) const {
  const auto& members = state.bodies[b].members;
  const Vec<D> g = model_.forcing.gravity;
  const double g_norm = norm(g);
  std::vector<CountedSum> sums(1);  // the sum and the count
  sum_over_members(sums, [&](std::size_t, auto&& add) {
    for (auto j : members) {
      const Vec<D> f = model_.forcing.acceleration(state.particles.density[j]);
      add(CountedSum{g_norm > 0.0 ? dot(f, g) / g_norm : norm(f), 1.0});
    }
  });
  return sums[0].count > 0.0 ? sums[0].sum / sums[0].count : 0.0;
}

template class BodySystem<2>;
template class BodySystem<3>;

}  // namespace isph
