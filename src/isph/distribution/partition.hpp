#pragma once
// The partition of the particles over MPI ranks: Zoltan's recursive coordinate bisection (RCB, or its Hilbert
// space-filling curve, HSFC), each particle weighted by one, so that every rank owns the same count of
// particles in a compact region; and the imbalance that tells a step when to partition again.
#include <mpi.h>

#include <array>
#include <cstddef>
#include <vector>

#include "isph/core/variants.hpp"
#include "isph/core/vec.hpp"

struct Zoltan_Struct;

namespace isph {

enum class PartitionMethod { rcb, hsfc };

inline constexpr std::array<Named<PartitionMethod>, 2> partition_method_names{{
    {"rcb", PartitionMethod::rcb, "recursive coordinate bisection: boxes cut at the weighted median"},
    {"hsfc", PartitionMethod::hsfc, "Hilbert space-filling curve cut into runs of equal weight"},
}};

// Partition again once the largest part holds this much more than the mean (imbalance() above it).
inline constexpr double repartition_threshold = 0.10;

template <int D>
class Partitioner {
 public:
  // A partitioner of the ranks of `comm` (one part each), Zoltan's state kept between calls.
  explicit Partitioner(MPI_Comm comm, PartitionMethod method = PartitionMethod::rcb);
  ~Partitioner();
  Partitioner(const Partitioner&) = delete;
  Partitioner& operator=(const Partitioner&) = delete;

  // owner[i] = the rank that owns this rank's particle at positions[i] in a partition of all ranks' particles
  // into parts of equal count (collective).
  void assign(const std::vector<Vec<D>>& positions, std::vector<int>& owner);
  // owner[i] = the rank whose part of space, as the last assign cut it, holds positions[i] (local: moved
  // particles follow the parts without a new partition).
  void locate(const std::vector<Vec<D>>& positions, std::vector<int>& owner) const;

 private:
  MPI_Comm comm_;
  Zoltan_Struct* zoltan_ = nullptr;
};

// Largest part / mean part - 1 over the ranks of `comm`, each rank's part being `count` (0 when all are
// empty).
double imbalance(std::size_t count, MPI_Comm comm);
// The same for parts not yet sent: the counts of `owner` (as assign gives it) per rank, summed over the
// ranks.
double imbalance(const std::vector<int>& owner, MPI_Comm comm);

}  // namespace isph
