#pragma once
// Rigid bodies: the reduction of the solid particles' velocities to (U, omega), Eq. (9)-(10), and the
// rigid velocities assigned back, Eq. (11); rigid placement of the solid particles (notes §6). Written once
// for D = 2 and 3 on the rotation of rotation.hpp, instantiated for both.
#include <cstdint>
#include <vector>

#include "isph/bodies/body_motion.hpp"
#include "isph/bodies/body_state.hpp"
#include "isph/model/boundary.hpp"
#include "isph/model/numerics.hpp"
#include "isph/particles/particle_set.hpp"

namespace isph {

template <int D>
struct RigidBody {
  BodyState<D> state;
  std::vector<std::int32_t> members;  // indices of its solid particles (rebuilt after each reordering)
};

// Eq. (9)-(10) with weights w_j about the body centre r_c: U = sum w u / sum w, omega = I^-1 L with the
// angular momentum L = sum w s x (u - U) and the inertia I = sum w |s|^2 (2D) or sum w (|s|^2 1 - s s^T)
// (3D), s = r_j - r_c, taken across a periodic side where the body straddles it (the minimum image).
template <int D>
RigidMotion<D> reduce_to_rigid(const RigidBody<D>& body, const ParticleSet<D>& particles,
                               const std::vector<Vec<D>>& u, RigidWeights weights,
                               const Domain<D>& domain = {});

// The sums of that reduction, in its two stages, over the body's particles that a process holds: a
// distributed run adds them over the ranks before it takes U, then omega (stepping/body_system.hpp).
template <int D>
struct MomentumSums {  // Eq. (9): sum w and sum w u
  double weight = 0.0;
  Vec<D> momentum;
};
template <int D>
struct SpinSums {  // Eq. (10): L = sum w s x (u - U) and I = sum w I(s)
  Spin<D> angular_momentum{};
  Inertia<D> inertia{};
};
template <int D>
MomentumSums<D>& operator+=(MomentumSums<D>& a, const MomentumSums<D>& b) {
  a.weight += b.weight;
  a.momentum += b.momentum;
  return a;
}
template <int D>
SpinSums<D>& operator+=(SpinSums<D>& a, const SpinSums<D>& b) {
  a.angular_momentum += b.angular_momentum;
  a.inertia += b.inertia;
  return a;
}
// m_j = rho_j V_j, or 1 (numerics.rigid_weights).
template <int D>
double rigid_weight(const ParticleSet<D>& p, std::int32_t j, RigidWeights weights) {
  return weights == RigidWeights::mass ? p.density[j] / p.number_density[j] : 1.0;
}
// Each term of the sums, one per particle of the body a process holds, given to add(term) in member order:
// summed as they come on one process, by reproducible sums over the ranks (core/reproducible_sum.hpp).
template <int D, class Add>
void momentum_terms(const RigidBody<D>& body, const ParticleSet<D>& particles, const std::vector<Vec<D>>& u,
                    RigidWeights weights, Add&& add) {
  for (const auto j : body.members) {
    const double w = rigid_weight(particles, j, weights);
    add(MomentumSums<D>{w, w * u[j]});
  }
}
template <int D, class Add>
void spin_terms(const RigidBody<D>& body, const ParticleSet<D>& particles, const std::vector<Vec<D>>& u, Vec<D> U,
                RigidWeights weights, const Domain<D>& domain, Add&& add) {
  for (const auto j : body.members) {
    const double w = rigid_weight(particles, j, weights);
    const Vec<D> s = domain.separation(particles.position[j], body.state.centre);
    add(SpinSums<D>{w * moment(s, u[j] - U), w * inertia_at(s)});
  }
}
template <int D>
MomentumSums<D> momentum_sums(const RigidBody<D>& body, const ParticleSet<D>& particles,
                              const std::vector<Vec<D>>& u, RigidWeights weights) {
  MomentumSums<D> sums;
  momentum_terms(body, particles, u, weights, [&](const MomentumSums<D>& term) { sums += term; });
  return sums;
}
// Eq. (9): U = sum w u / sum w; none where no particle weighs.
template <int D>
Vec<D> mean_velocity(const MomentumSums<D>& m) {
  return m.weight <= 0.0 ? Vec<D>{} : (1.0 / m.weight) * m.momentum;
}
template <int D>
SpinSums<D> spin_sums(const RigidBody<D>& body, const ParticleSet<D>& particles, const std::vector<Vec<D>>& u,
                      Vec<D> U, RigidWeights weights, const Domain<D>& domain = {}) {
  SpinSums<D> sums;
  spin_terms(body, particles, u, U, weights, domain, [&](const SpinSums<D>& term) { sums += term; });
  return sums;
}
// Eq. (9)-(10) from the whole body's sums.
template <int D>
RigidMotion<D> rigid_motion(const MomentumSums<D>& m, const SpinSums<D>& s) {
  if (m.weight <= 0.0) return {};
  return {mean_velocity(m), spin_of(s.inertia, s.angular_momentum)};
}

// Eq. (11): the velocities of the body's particles become u_j = U + omega x s_j.
template <int D>
void assign_rigid(const RigidBody<D>& body, const ParticleSet<D>& particles, RigidMotion<D> m,
                  std::vector<Vec<D>>& u, const Domain<D>& domain = {});

// Eq. (9)-(11): replace the velocities of the body's particles by the rigid motion they average to.
template <int D>
RigidMotion<D> project_rigid(const RigidBody<D>& body, const ParticleSet<D>& particles, std::vector<Vec<D>>& u,
                             RigidWeights weights, const Domain<D>& domain = {});

// The load of accelerations a_j on the body's particles: F = sum m_j a_j, T = sum m_j s_j x a_j about its
// centre, with m_j = rho_j / psi_j.
template <int D, class Acceleration, class Add>
void load_terms(const RigidBody<D>& body, const ParticleSet<D>& particles, const Domain<D>& domain,
                Acceleration&& a, Add&& add) {
  for (const auto j : body.members) {
    const Vec<D> f = (particles.density[j] / particles.number_density[j]) * a(j);
    add(FluidLoad<D>{f, moment(domain.separation(particles.position[j], body.state.centre), f)});
  }
}
template <int D, class Acceleration>
FluidLoad<D> load_of(const RigidBody<D>& body, const ParticleSet<D>& particles, const Domain<D>& domain,
                     Acceleration&& a) {
  FluidLoad<D> load;
  load_terms(body, particles, domain, a, [&](const FluidLoad<D>& term) { load += term; });
  return load;
}

// The rate at which the body's particles gain momentum when their velocities go from `before` to `after`
// in dt: the load of (after - before) / dt.
template <int D>
FluidLoad<D> momentum_rate(const RigidBody<D>& body, const ParticleSet<D>& particles,
                           const std::vector<Vec<D>>& after, const std::vector<Vec<D>>& before, double dt,
                           const Domain<D>& domain = {}) {
  return load_of(body, particles, domain, [&](std::int32_t j) { return (1.0 / dt) * (after[j] - before[j]); });
}

// Eq. (17) for a body: its centre and orientation advance by the trapezoidal rule from the state before the
// step.
template <int D>
void advance_rigidly(BodyState<D>& s, const BodyState<D>& before, double dt) {
  s.centre += (0.5 * dt) * (before.velocity + s.velocity);
  s.orientation = turned(s.orientation, before.omega, s.omega, dt);
}

// Place the solid particles rigidly from their reference offsets: r_j = X + R s_j with R the body's
// orientation, wrapped into the box across periodic sides.
template <int D>
void place_rigidly(const RigidBody<D>& body, ParticleSet<D>& particles, const Domain<D>& domain = {});

// The centre of the body's particles (their mean, unwrapped about `near` across periodic sides and wrapped
// back), and each particle's offset from it: the reference shape that place_rigidly turns. The body starts
// at `orientation`; offsets are stored turned back to the reference frame.
template <int D>
void set_reference_shape(RigidBody<D>& body, ParticleSet<D>& particles, Vec<D> near, const Domain<D>& domain = {},
                         Orientation<D> orientation = {});
// The same in two stages, as a distributed run takes it: the sums of the mean over the body's particles
// that a process holds (added over the ranks), then the shape about their centre.
template <int D>
struct CentreSums {
  Vec<D> position;  // sum of the unwrapped positions
  double count = 0.0;
};
template <int D>
CentreSums<D>& operator+=(CentreSums<D>& a, const CentreSums<D>& b) {
  a.position += b.position;
  a.count += b.count;
  return a;
}
template <int D, class Add>
void centre_terms(const RigidBody<D>& body, const ParticleSet<D>& particles, Vec<D> near, const Domain<D>& domain,
                  Add&& add) {
  for (auto j : body.members) add(CentreSums<D>{domain.nearest_image(particles.position[j], near), 1.0});
}
template <int D>
CentreSums<D> centre_sums(const RigidBody<D>& body, const ParticleSet<D>& particles, Vec<D> near,
                          const Domain<D>& domain);
template <int D>
void set_reference_shape(RigidBody<D>& body, ParticleSet<D>& particles, const CentreSums<D>& sums,
                         const Domain<D>& domain, Orientation<D> orientation);

// Rebuild the member lists of all bodies from the phase field.
template <int D>
void collect_members(const ParticleSet<D>& particles, std::vector<RigidBody<D>>& bodies);

}  // namespace isph
