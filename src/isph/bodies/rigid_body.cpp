#include "isph/bodies/rigid_body.hpp"

namespace isph {

template <int D>
RigidMotion<D> reduce_to_rigid(const RigidBody<D>& body, const ParticleSet<D>& particles,
                               const std::vector<Vec<D>>& u, RigidWeights weights, const Domain<D>& domain) {
  const MomentumSums<D> m = momentum_sums(body, particles, u, weights);
  return rigid_motion(m, spin_sums(body, particles, u, mean_velocity(m), weights, domain));
}

template <int D>
void assign_rigid(const RigidBody<D>& body, const ParticleSet<D>& particles, RigidMotion<D> m,
                  std::vector<Vec<D>>& u, const Domain<D>& domain) {
  for (const auto j : body.members)
    u[j] = m.U + spin_velocity(m.omega, domain.separation(particles.position[j], body.state.centre));  // Eq. (11)
}

template <int D>
RigidMotion<D> project_rigid(const RigidBody<D>& body, const ParticleSet<D>& particles, std::vector<Vec<D>>& u,
                             RigidWeights weights, const Domain<D>& domain) {
  const RigidMotion<D> m = reduce_to_rigid(body, particles, u, weights, domain);
  assign_rigid(body, particles, m, u, domain);
  return m;
}

template <int D>
void place_rigidly(const RigidBody<D>& body, ParticleSet<D>& particles, const Domain<D>& domain) {
  for (const auto j : body.members)
    particles.position[j] =
        domain.wrap(body.state.centre + to_world(particles.body_offset[j], body.state.orientation));
}

template <int D>
CentreSums<D> centre_sums(const RigidBody<D>& body, const ParticleSet<D>& particles, Vec<D> near,
                          const Domain<D>& domain) {
  CentreSums<D> sums;
  centre_terms(body, particles, near, domain, [&](const CentreSums<D>& term) { sums += term; });
  return sums;
}

template <int D>
void set_reference_shape(RigidBody<D>& body, ParticleSet<D>& particles, Vec<D> near, const Domain<D>& domain,
                         Orientation<D> orientation) {
  set_reference_shape(body, particles, centre_sums(body, particles, near, domain), domain, orientation);
}

template <int D>
void set_reference_shape(RigidBody<D>& body, ParticleSet<D>& particles, const CentreSums<D>& sums,
                         const Domain<D>& domain, Orientation<D> orientation) {
  body.state.centre = domain.wrap((1.0 / sums.count) * sums.position);
  body.state.orientation = orientation;
  for (auto j : body.members)
    particles.body_offset[j] = to_body(domain.separation(particles.position[j], body.state.centre), orientation);
}

template <int D>
void collect_members(const ParticleSet<D>& particles, std::vector<RigidBody<D>>& bodies) {
  for (auto& b : bodies) b.members.clear();
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.is_solid(i)) bodies[particles.phase[i]].members.push_back(static_cast<std::int32_t>(i));
}

#define ISPH_RIGID_BODY(D)                                                                                        \
  template RigidMotion<D> reduce_to_rigid(const RigidBody<D>&, const ParticleSet<D>&, const std::vector<Vec<D>>&, \
                                          RigidWeights, const Domain<D>&);                                        \
  template void assign_rigid(const RigidBody<D>&, const ParticleSet<D>&, RigidMotion<D>, std::vector<Vec<D>>&,    \
                             const Domain<D>&);                                                                   \
  template RigidMotion<D> project_rigid(const RigidBody<D>&, const ParticleSet<D>&, std::vector<Vec<D>>&,         \
                                        RigidWeights, const Domain<D>&);                                          \
  template void place_rigidly(const RigidBody<D>&, ParticleSet<D>&, const Domain<D>&);                            \
  template void set_reference_shape(RigidBody<D>&, ParticleSet<D>&, Vec<D>, const Domain<D>&, Orientation<D>);    \
  template CentreSums<D> centre_sums(const RigidBody<D>&, const ParticleSet<D>&, Vec<D>, const Domain<D>&);       \
  template void set_reference_shape(RigidBody<D>&, ParticleSet<D>&, const CentreSums<D>&, const Domain<D>&,        \
                                    Orientation<D>);                                                              \
  template void collect_members(const ParticleSet<D>&, std::vector<RigidBody<D>>&);
ISPH_RIGID_BODY(2)
ISPH_RIGID_BODY(3)
#undef ISPH_RIGID_BODY

}  // namespace isph
