#pragma once
// The halo of a rank: copies, after its own particles, of the particles of the other ranks that lie within
// a radius (the kernel support) of one of its own, |domain.separation(own, other)| < radius, so across the periodic sides too.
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
  // Appends to `particles`, which holds this rank's own particles on entry, copies of every field of the
  // other ranks' particles within `radius` of one of them (collective): afterwards [0, owned()) are its own
  // and [owned(), owned() + size()) the copies, grouped by the rank that owns them, each group in its
  // owner's order. The copies are points like the own ones: wall images and periodic copies are made of
  // both.
  void build(ParticleSet<D>& particles, const Domain<D>& domain, double radius, MPI_Comm comm);
  // Sends the named fields of the owners' particles to their copies again (the own particles unchanged in
  // order since build; collective).
  void refresh(ParticleSet<D>& particles, std::span<const std::string_view> fields, MPI_Comm comm);
  // The same for a field kept outside the particle set, of owned() or owned() + size() entries on entry
  // and owned() + size() after.
  template <class T>
  void refresh(std::vector<T>& field, MPI_Comm comm) {
    exchange_field(field, plan_, field, bytes_, comm, owned_);
  }
  // Removes the copies, so that `particles` holds this rank's own again (as a migration wants them).
  void drop(ParticleSet<D>& particles) const { particles.resize(owned_); }

  std::size_t owned() const { return owned_; }
  std::size_t size() const { return plan_.received(); }  // the copies
  // Who sends what to whom: the own particles each rank's copies are of, and where those land there.
  const ExchangePlan& plan() const { return plan_; }

 private:
  ExchangePlan plan_;  // owners -> copies, what build found and refresh reuses
  std::size_t owned_ = 0;
  std::vector<std::byte> bytes_;
  // build's scratch: the candidates (within radius of a rank's box), their positions here and the verdicts
  std::vector<double> boxes_;
  ExchangePlan candidates_, answers_;
  std::vector<Vec<D>> candidate_position_;
  std::vector<std::uint8_t> keep_, kept_;
  CellGrid<D> grid_;
};

}  // namespace isph
