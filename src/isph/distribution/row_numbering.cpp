#include "isph/distribution/row_numbering.hpp"

#include <cstdint>
#include <numeric>

#include "isph/pressure/hypre_system.hpp"

namespace isph {

template <int D>
void number_rows(Halo<D>& halo, MPI_Comm comm, GlobalRows& rows) {
  const RankBlock block = rank_block(comm, static_cast<long long>(halo.owned()), "the pressure system");
  rows.total = static_cast<std::int32_t>(block.total);
  rows.first = static_cast<std::int32_t>(block.first);
  rows.count = static_cast<std::int32_t>(block.count);
  rows.of_particle.resize(halo.owned());
  std::iota(rows.of_particle.begin(), rows.of_particle.end(), rows.first);
  halo.refresh(rows.of_particle, comm);
}

template void number_rows(Halo<2>&, MPI_Comm, GlobalRows&);
template void number_rows(Halo<3>&, MPI_Comm, GlobalRows&);

}  // namespace isph
