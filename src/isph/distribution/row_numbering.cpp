#include "isph/distribution/row_numbering.hpp"

#include <cstdint>
#include <numeric>
#include <stdexcept>

namespace isph {

template <int D>
void number_rows(Halo<D>& halo, MPI_Comm comm, GlobalRows& rows) {
  const long long own = static_cast<long long>(halo.owned());
  long long before = 0, all = 0;
  MPI_Exscan(&own, &before, 1, MPI_LONG_LONG, MPI_SUM, comm);
  MPI_Allreduce(&own, &all, 1, MPI_LONG_LONG, MPI_SUM, comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) before = 0;  // MPI_Exscan leaves rank 0's result undefined
  if (all > INT32_MAX)  // Debian's hypre is built with 32-bit global indices (HYPRE_BigInt)
    throw std::runtime_error("the pressure system has more than 2^31 - 1 rows over all ranks");
  rows.total = static_cast<std::int32_t>(all);
  rows.first = static_cast<std::int32_t>(before);
  rows.count = static_cast<std::int32_t>(own);
  rows.of_particle.resize(halo.owned());
  std::iota(rows.of_particle.begin(), rows.of_particle.end(), rows.first);
  halo.refresh(rows.of_particle, comm);
}

template void number_rows(Halo<2>&, MPI_Comm, GlobalRows&);
template void number_rows(Halo<3>&, MPI_Comm, GlobalRows&);

}  // namespace isph
