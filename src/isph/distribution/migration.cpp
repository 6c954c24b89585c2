#include "isph/distribution/migration.hpp"

#include <stdexcept>
#include <utility>

namespace isph {

template <int D>
void migrate(ParticleSet<D>& particles, const std::vector<int>& owner, MigrationBuffers<D>& buffers,
             MPI_Comm comm) {
  if (owner.size() != particles.size())
    throw std::invalid_argument("migrate: one owner per particle expected");
  plan_by_destination(owner, buffers.plan, comm);
  exchange_particles(particles, buffers.plan, buffers.arriving, buffers.bytes, comm);
  std::swap(particles, buffers.arriving);  // the old fields' storage serves the next migration
}

template void migrate(ParticleSet<2>&, const std::vector<int>&, MigrationBuffers<2>&, MPI_Comm);
template void migrate(ParticleSet<3>&, const std::vector<int>&, MigrationBuffers<3>&, MPI_Comm);

}  // namespace isph
