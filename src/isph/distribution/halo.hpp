#pragma once
// The halo of a rank: copies of the particles of the other ranks that lie within a radius (the kernel
// support) of one of its own, |domain.separation(own, other)| < radius, so across the periodic sides too.
// Built once per partition; refreshed, field by field, along the same send lists for the later stages of a
// step. Positions along periodic axes are expected in the box (as Domain::wrap leaves them), and the radius
// below half of every period.
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "isph/distribution/exchange.hpp"
#include "isph/model/boundary.hpp"
#include "isph/neighbours/cell_grid.hpp"
#include "isph/particles/particle_set.hpp"

namespace isph {

template <int D>
class Halo {
 public:
  // Gathers every field of the other ranks' particles within `radius` of one of `owned` (collective).
  void build(const ParticleSet<D>& owned, const Domain<D>& domain, double radius, MPI_Comm comm);
  // Sends the named fields of the owners' particles to their copies again (owned unchanged in order since
  // build; collective).
  void refresh(const ParticleSet<D>& owned, std::span<const std::string_view> fields, MPI_Comm comm);

  // The copies, grouped by the rank that owns them, each group in its owner's order.
  const ParticleSet<D>& particles() const { return copies_; }
  std::size_t size() const { return copies_.size(); }
  // Who sends what to whom: the local particles each rank's copies are of, and where those land there.
  const ExchangePlan& plan() const { return plan_; }

 private:
  ExchangePlan plan_;  // owners -> copies, what build found and refresh reuses
  ParticleSet<D> copies_;
  std::vector<std::byte> bytes_;
  // build's scratch: the candidates (within radius of a rank's box), their positions here and the verdicts
  std::vector<double> boxes_;
  ExchangePlan candidates_, answers_;
  std::vector<Vec<D>> candidate_position_;
  std::vector<std::uint8_t> keep_, kept_;
  CellGrid<D> grid_;
};

}  // namespace isph
