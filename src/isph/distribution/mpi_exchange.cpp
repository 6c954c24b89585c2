#include "isph/distribution/mpi_exchange.hpp"

#include <cstdlib>

#include "isph/core/errors.hpp"
#include "isph/distribution/row_numbering.hpp"
#include "isph/pressure/hypre_solver.hpp"
#include "isph/pressure/hypre_system.hpp"

namespace isph {

bool started_on_several_ranks() {
  static const bool several = [] {
    bool launched = std::getenv("PMIX_RANK") != nullptr;  // srun --mpi=pmix, or a PMIx launcher
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
      if (const char* size = std::getenv(name)) launched = launched || std::atoi(size) > 1;
    if (!launched) return false;
    ensure_mpi();
    int ranks = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    return ranks > 1;
  }();
  return several;
}

template <int D>
MpiExchange<D>::MpiExchange(MPI_Comm comm, const Domain<D>& domain, PartitionMethod method)
    : comm_(comm), domain_(domain), partitioner_(comm, method) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &ranks_);
  // hypre's messages within a solve must not meet the halo's, which the implicit step's products send
  // between its preconditioner's V-cycles: the solvers talk on a communicator of their own.
  MPI_Comm_dup(comm_, &solver_comm_);
}

template <int D>
MpiExchange<D>::~MpiExchange() {
  if (!mpi_finalised()) MPI_Comm_free(&solver_comm_);
}

template <int D>
bool MpiExchange<D>::gather_own(ParticleSet<D>& particles, bool regroup) {
  drop_copies(particles);
  if (partitions_ > 0 && !regroup) return false;
  ScopedTimer timer(times_.migration);
  if (partitions_ > 0) {  // each particle to the part it is in now
    partitioner_.locate(particles.position, owner_);
    migrate(particles, owner_, migration_, comm_);
  }
  if (partitions_ == 0 || imbalance(particles.size(), comm_) > repartition_threshold) {
    partitioner_.assign(particles.position, owner_);
    migrate(particles, owner_, migration_, comm_);
    ++partitions_;
  }
  owned_ = particles.size();
  return true;
}

template <int D>
void MpiExchange<D>::build_halo(ParticleSet<D>& particles, double radius) {
  // The radius a hair wider: the neighbour list takes a pair by |x_i - x_j'| to an image, the halo by the
  // periodic separation, which differ in the last bits, and pairs at the support's edge persist (a lattice
  // translated as a whole keeps them; shifting, unlike the kernel, does not vanish there). A copy too many
  // meets no row.
  ScopedTimer timer(times_.halo);
  halo_.build(particles, domain_, radius * (1.0 + 1e-9), comm_);
  copies_ += static_cast<double>(particles.size() - owned_);
  ++builds_;
  number_rows(halo_, comm_, rows_);
}

template <int D>
void MpiExchange<D>::refresh(ParticleSet<D>& particles, std::span<const std::string_view> fields) {
  ScopedTimer timer(times_.refresh);
  halo_.refresh(particles, fields, comm_);
}

template <int D>
std::unique_ptr<LinearSolver> MpiExchange<D>::pressure_solver(const Numerics& numerics) {
  if (numerics.ppe_solver != LinearSolverKind::bicgstab_amg)
    throw InputError(
        "numerics.ppe_solver: a run on several MPI ranks solves the pressure with hypre (\"bicgstab-amg\")");
  return make_distributed_hypre_solver(solver_comm_, rows_, numerics.ppe_tolerance, numerics.ppe_max_iterations,
                                       numerics.ppe_amg_reuse, numerics.ppe_smoother);
}

template <int D>
std::pair<std::size_t, std::size_t> MpiExchange<D>::owned_range() const {
  unsigned long long mine = owned_, least = 0, most = 0;
  MPI_Allreduce(&mine, &least, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, comm_);
  MPI_Allreduce(&mine, &most, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm_);
  return {static_cast<std::size_t>(least), static_cast<std::size_t>(most)};
}

template <int D>
std::pair<double, double> MpiExchange<D>::halo_copies_range() const {
  const double mean = builds_ > 0 ? copies_ / builds_ : 0.0;
  return {this->min(mean), this->max(mean)};
}

template <int D>
void MpiExchange<D>::sum_in_place(std::span<Int128> values) const {
  const auto n = values.size();
  gathered_integers_.resize(n * static_cast<std::size_t>(ranks_));
  const int bytes = static_cast<int>(n * sizeof(Int128));
  MPI_Allgather(values.data(), bytes, MPI_BYTE, gathered_integers_.data(), bytes, MPI_BYTE, comm_);
  for (std::size_t k = 0; k < n; ++k) {
    Int128 sum = 0;
    for (std::size_t r = 0; r < static_cast<std::size_t>(ranks_); ++r) sum += gathered_integers_[r * n + k];
    values[k] = sum;
  }
}

template class MpiExchange<2>;
template class MpiExchange<3>;

}  // namespace isph
