#pragma once
// A no-slip surface for a held body (model/bodies.hpp, surface = "no_slip"): the velocity each of its
// particles carries into the viscous term, the fluid's velocity extrapolated through the outline, so that the
// fluid meets the body's rigid velocity at the outline with its own viscosity and no viscous band (Morris,
// Fox & Zhu 1997; per particle as Adami, Hu & Adams 2012; docs/decisions.md, "A no-slip surface for held
// bodies"). Written once for D = 2 and 3.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "isph/operators/operators.hpp"
#include "isph/particles/particle_set.hpp"

namespace isph {

// Eq. (S1): u'_j = U_b(x_j) - (d_j / s_j) w_j, from the Shepard means over j's fluid neighbours f,
//   w_j = sum_f W_jf (u_f - U_b(x_f)) / sum_f W_jf   (the fluid's velocity relative to the body),
//   s_j = sum_f W_jf phi(x_f) / sum_f W_jf           (their distance outside the outline, at least s_min),
// with d_j = -phi(x_j) >= 0 the depth of j and U_b the body's rigid velocity field. Where the fluid's
// velocity relative to a flat outline is linear in the distance from it, u' is that line continued through
// the outline, so that a corrected operator sees one linear field across it. A particle with no fluid
// neighbour keeps U_b(x_j). `surface` gives phi(x) (signed, > 0 outside) and U_b(x) as distance(x) and
// velocity(x).
template <int D, class Surface>
Vec<D> no_slip_velocity(const Neighbourhood<D>& nb, const std::vector<Vec<D>>& u,
                        const std::vector<std::int32_t>& phase, const Surface& surface, double s_min,
                        std::size_t j) {
  double weight = 0.0, distance = 0.0;
  Vec<D> relative;
  for (auto k = nb.list.begin(j); k < nb.list.end(j); ++k) {
    const auto f = nb.list.index[k];
    if (phase[nb.points.parent[f]] != fluid_phase) continue;
    const Vec<D> x_f = nb.points.position[f];
    const double w = nb.list.W[k];
    weight += w;
    distance += w * surface.distance(x_f);
    relative += w * (nb.points.velocity_at(u, f) - surface.velocity(x_f));
  }
  const Vec<D> x_j = nb.points.position[j];
  if (weight <= 0.0) return surface.velocity(x_j);
  const double depth = std::max(-surface.distance(x_j), 0.0);
  const double s = std::max(distance / weight, s_min);
  return surface.velocity(x_j) - (depth / (s * weight)) * relative;  // Eq. (S1)
}

}  // namespace isph
