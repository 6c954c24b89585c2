#pragma once
// Migration: each particle, with every field of the registry, sent to the rank that owns it now (after a
// partition); the count of particles and the set of ids over all ranks are conserved.
#include <mpi.h>

#include <cstddef>
#include <vector>

#include "isph/distribution/exchange.hpp"
#include "isph/particles/particle_set.hpp"

namespace isph {

// Storage kept between migrations, so that steady steps do not allocate.
template <int D>
struct MigrationBuffers {
  ExchangePlan plan;
  ParticleSet<D> arriving;
  std::vector<std::byte> bytes;
};

// Sends particle i to rank owner[i] (collective); afterwards `particles` holds what this rank owns, grouped
// by the rank it came from, each group in its old order.
template <int D>
void migrate(ParticleSet<D>& particles, const std::vector<int>& owner, MigrationBuffers<D>& buffers,
             MPI_Comm comm);

}  // namespace isph
