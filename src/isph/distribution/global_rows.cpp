#include "isph/distribution/global_rows.hpp"

#include <numeric>
#include <stdexcept>

namespace isph {

template <int D>
void GlobalRows::number(Halo<D>& halo, MPI_Comm comm) {
  const long long own = static_cast<long long>(halo.owned());
  long long before = 0, all = 0;
  MPI_Exscan(&own, &before, 1, MPI_LONG_LONG, MPI_SUM, comm);
  MPI_Allreduce(&own, &all, 1, MPI_LONG_LONG, MPI_SUM, comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) before = 0;  // MPI_Exscan leaves rank 0's result undefined
  if (all > INT32_MAX)  // hypre is built with 32-bit global indices (HYPRE_BigInt)
    throw std::runtime_error("the pressure system has more than 2^31 - 1 rows over all ranks");
  total = static_cast<std::int32_t>(all);
  first = static_cast<std::int32_t>(before);
  count = static_cast<std::int32_t>(own);
  of_particle.resize(halo.owned());
  std::iota(of_particle.begin(), of_particle.end(), first);
  halo.refresh(of_particle, comm);
}

void global_columns(const CsrMatrix& rows, const GlobalRows& numbering, std::vector<std::int32_t>& column) {
  column.resize(rows.column.size());
  for (std::size_t k = 0; k < column.size(); ++k) column[k] = numbering.of_particle[rows.column[k]];
}

template void GlobalRows::number(Halo<2>&, MPI_Comm);
template void GlobalRows::number(Halo<3>&, MPI_Comm);

}  // namespace isph
