#pragma once
// The other ranks of a distributed run over MPI (stepping/rank_exchange.hpp): Zoltan's parts, the particles
// migrated to the part they are in at the start of every step and re-partitioned when the imbalance passes
// the threshold, the halo built again every step (positions move), the pressure rows numbered over the ranks,
// and the pressure solved by hypre on all ranks.
#include <mpi.h>

#include "isph/core/timer.hpp"
#include "isph/distribution/halo.hpp"
#include "isph/distribution/migration.hpp"
#include "isph/distribution/partition.hpp"
#include "isph/model/boundary.hpp"
#include "isph/pressure/global_rows.hpp"
#include "isph/pressure/hypre_solver.hpp"
#include "isph/stepping/rank_exchange.hpp"

namespace isph {

// Whether this process is one of several ranks that mpirun, mpiexec or srun started: where their environment
// says so (Open MPI's OMPI_COMM_WORLD_SIZE, PMI's PMI_SIZE, PMIx's PMIX_RANK), MPI is initialised and
// MPI_COMM_WORLD asked. A run is then distributed over MPI_COMM_WORLD.
bool started_on_several_ranks();

template <int D>
class MpiExchange final : public RankExchange<D> {
 public:
  MpiExchange(MPI_Comm comm, const Domain<D>& domain, PartitionMethod method = PartitionMethod::rcb);
  ~MpiExchange() override;
  MpiExchange(const MpiExchange&) = delete;
  MpiExchange& operator=(const MpiExchange&) = delete;

  void keep_share(const ParticleSet<D>& particles) override { owned_ = particles.size(); }
  bool gather_own(ParticleSet<D>& particles, bool regroup) override;
  // The own particles are always the first owned_ (keep_share and gather_own count them; the halo only
  // appends), so cutting the set there drops the copies, or nothing where there are none.
  void drop_copies(ParticleSet<D>& particles) override { particles.resize(owned_); }
  void build_halo(ParticleSet<D>& particles, double radius) override;
  std::size_t owned() const override { return owned_; }
  int rank() const override { return rank_; }
  int ranks() const override { return ranks_; }
  void refresh(ParticleSet<D>& particles, std::span<const std::string_view> fields) override;
  void refresh(std::vector<double>& field) override { refresh_field(field); }
  void refresh(std::vector<Vec<D>>& field) override { refresh_field(field); }
  void refresh(std::vector<Mat<D>>& field) override { refresh_field(field); }
  const ExchangeTimes& times() const override { return times_; }
  std::unique_ptr<LinearSolver> pressure_solver(const Numerics& numerics) override;
  std::unique_ptr<OperatorBiCGSTAB> operator_solver(double tolerance, int max_iterations) override {
    return make_distributed_operator_bicgstab(solver_comm_, tolerance, max_iterations);
  }
  std::unique_ptr<AmgPreconditioner> viscous_amg() override {
    return make_distributed_amg_preconditioner(solver_comm_, rows_, D);
  }
  std::pair<std::size_t, std::size_t> owned_range() const override;
  std::pair<double, double> halo_copies_range() const override;

  double sum(double local) const override { return reduce(local, MPI_SUM); }
  double max(double local) const override { return reduce(local, MPI_MAX); }
  double min(double local) const override { return reduce(local, MPI_MIN); }
  void max_in_place(std::span<double> values) const override {
    MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_MAX, comm_);
  }
  void sum_in_place(std::span<Int128> values) const override;

  // How many times the particles were partitioned anew (the first included).
  int partitions() const { return partitions_; }

 private:
  template <class T>
  void refresh_field(std::vector<T>& field) {
    ScopedTimer timer(times_.refresh);
    halo_.refresh(field, comm_);
  }
  double reduce(double v, MPI_Op op) const {
    MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, op, comm_);
    return v;
  }

  MPI_Comm comm_;
  MPI_Comm solver_comm_ = MPI_COMM_NULL;  // the linear solvers' (hypre's), a duplicate of comm_
  int rank_ = 0, ranks_ = 1;
  Domain<D> domain_;
  Partitioner<D> partitioner_;
  int partitions_ = 0;
  std::size_t owned_ = 0;
  std::vector<int> owner_;
  MigrationBuffers<D> migration_;
  Halo<D> halo_;
  GlobalRows rows_;
  ExchangeTimes times_;
  double copies_ = 0.0;  // the halo's copies, summed over its builds
  int builds_ = 0;
  mutable std::vector<Int128> gathered_integers_;  // sum_in_place's
};

}  // namespace isph
