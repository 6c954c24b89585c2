#include "isph/phases/blending.hpp"

#include <algorithm>

#include "isph/core/parallel.hpp"

namespace isph {

template <int D>
void blend_phases(const Neighbourhood<D>& nb, const Kernel<D>& colour_kernel, const std::vector<BodySpec<D>>& bodies,
                  Blending viscosity_blending, Blending density_blending, ParticleSet<D>& particles) {
  const auto& phase = particles.phase;
  colour_kernel.visit([&](const auto& kernel) {
    for_each_particle(nb.list.rows(), [&](std::size_t i) {
      double all = 0.0, solid = 0.0, solid_rho = 0.0, solid_mu = 0.0;
      // A row of fluid points only has c = 0 whatever its weights: the kernel is evaluated on the others.
      const bool meets_solid =
          std::any_of(nb.list.index.begin() + nb.list.begin(i), nb.list.index.begin() + nb.list.end(i),
                      [&](std::int32_t j) { return phase[nb.points.parent[j]] != fluid_phase; });
      for (auto k = nb.list.begin(i); meets_solid && k < nb.list.end(i); ++k) {
        const auto j = nb.list.index[k];
        const double w = nb.W(kernel, i, j);
        const std::int32_t b = phase[nb.points.parent[j]];
        all += w;
        if (b != fluid_phase) {
          solid += w;
          solid_rho += w * bodies[b].density_ratio;
          solid_mu += w * bodies[b].blended_viscosity_ratio();
        }
      }
      const double c = all > 0.0 ? solid / all : 0.0;
      const double rho_s = solid > 0.0 ? solid_rho / solid : 1.0, mu_s = solid > 0.0 ? solid_mu / solid : 1.0;
      particles.colour[i] = c;
      particles.density[i] = blend(density_blending, c, rho_s, 1.0);
      particles.viscosity[i] = blend(viscosity_blending, c, mu_s, 1.0);
    });
  });
}

template void blend_phases(const Neighbourhood<2>&, const Kernel<2>&, const std::vector<BodySpec<2>>&, Blending,
                           Blending, ParticleSet<2>&);
template void blend_phases(const Neighbourhood<3>&, const Kernel<3>&, const std::vector<BodySpec<3>>&, Blending,
                           Blending, ParticleSet<3>&);

}  // namespace isph
