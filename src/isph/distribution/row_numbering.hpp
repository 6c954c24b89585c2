#pragma once
// The pressure rows numbered over the ranks (pressure/global_rows.hpp) from a rank's halo.
#include <mpi.h>

#include "isph/distribution/halo.hpp"
#include "isph/pressure/global_rows.hpp"

namespace isph {

// Numbers the rows of `halo`'s own particles and gives its copies their owners' rows (collective).
template <int D>
void number_rows(Halo<D>& halo, MPI_Comm comm, GlobalRows& rows);

}  // namespace isph
