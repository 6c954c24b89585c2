#pragma once
// What a Simulation asks of the other ranks of a distributed run (src/isph/distribution/ implements it over
// MPI; docs/decisions.md, "Particles over MPI ranks"). The particle set of a rank holds its own particles,
// [0, owned()), followed by the halo's copies of other ranks' particles; every sweep runs over the own
// particles' rows, and what a row reads of a copy is refreshed from its owner before the sweep. A run on one
// process has no RankExchange, and its step is the one-process step bit for bit.
#include <cstddef>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "isph/core/over_ranks.hpp"
#include "isph/core/vec.hpp"
#include "isph/model/numerics.hpp"
#include "isph/output/records.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/pressure/amg_preconditioner.hpp"
#include "isph/pressure/linear_solver.hpp"
#include "isph/pressure/operator_bicgstab.hpp"

namespace isph {

template <int D>
class RankExchange : public OverRanks {
 public:
  // This rank's share of the particles, as it stands: of a new layout (particles/layout.hpp, LayoutShare)
  // or of a checkpoint (restart/checkpoint_file.hpp); the first gather_own partitions it.
  virtual void keep_share(const ParticleSet<D>& particles) = 0;
  // Drops the copies, re-partitions where the parts' imbalance passes the threshold (and at the first call),
  // and sends each particle to the rank whose part holds it now: afterwards `particles` holds this rank's
  // own particles alone. The partition is checked and the particles sent only where `regroup` (every rank
  // alike; the first call always): between, a rank keeps the particles that left its part, which the halo,
  // found by distance, serves as well, and the pressure rows keep their ranks (so the AMG hierarchy can be
  // kept, as on one process between reorderings). Returns whether the particles were sent (the first call,
  // a resumed run's too, always sends them), after which their order is new.
  virtual bool gather_own(ParticleSet<D>& particles, bool regroup) = 0;
  // Drops the copies (a no-op without them): `particles` holds this rank's own particles alone.
  virtual void drop_copies(ParticleSet<D>& particles) = 0;
  // Appends the copies of the particles of other ranks within `radius` of one of the own ones, every field.
  virtual void build_halo(ParticleSet<D>& particles, double radius) = 0;
  virtual std::size_t owned() const = 0;  // this rank's own particles, the first of the set
  virtual int rank() const = 0;
  virtual int ranks() const = 0;
  // The named fields of the copies again from their owners.
  virtual void refresh(ParticleSet<D>& particles, std::span<const std::string_view> fields) = 0;
  // A field kept beside the particle set: its copies' entries (it holds owned() or more entries on entry).
  virtual void refresh(std::vector<double>& field) = 0;
  virtual void refresh(std::vector<Vec<D>>& field) = 0;
  virtual void refresh(std::vector<Mat<D>>& field) = 0;
  // The pressure solve over every rank's rows: the matrix a rank gives it has the rows of its own particles
  // and their columns in its local numbering (own particles and copies), as PressureSystem assembles them.
  virtual std::unique_ptr<LinearSolver> pressure_solver(const Numerics& numerics) = 0;
  // BiCGSTAB over every rank's unknowns on an operator (the implicit viscous step's): a rank gives the
  // operator's action on its own particles' unknowns.
  virtual std::unique_ptr<OperatorBiCGSTAB> operator_solver(double tolerance, int max_iterations) = 0;
  // One AMG V-cycle over every rank's rows of an assembled matrix of D unknowns a particle (the implicit
  // step's pairwise I - s V), columns in the local numbering.
  virtual std::unique_ptr<AmgPreconditioner> viscous_amg() = 0;
  // What the exchanges cost this rank so far (output/records.hpp).
  virtual const ExchangeTimes& times() const = 0;
  // The smallest and largest count of own particles over the ranks.
  virtual std::pair<std::size_t, std::size_t> owned_range() const = 0;
  // The smallest and largest over the ranks of a rank's halo copies, their mean over the steps so far.
  virtual std::pair<double, double> halo_copies_range() const = 0;
};

}  // namespace isph
