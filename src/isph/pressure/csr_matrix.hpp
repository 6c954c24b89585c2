#pragma once
// The PPE matrix in compressed rows, in the layout hypre's ParCSR diagonal block uses, so that hypre works
// on it in place: 32-bit indices, and each row's diagonal entry first (hypre's smoothers read it there).
// The other entries follow in ascending column order, except that the one the diagonal displaced from the
// front sits in the diagonal's place.
#include <cstdint>
#include <vector>

namespace isph {

struct CsrMatrix {
  std::vector<std::int32_t> row_start;  // row i is [row_start[i], row_start[i+1])
  std::vector<std::int32_t> column;
  std::vector<double> value;

  std::int32_t rows() const { return row_start.empty() ? 0 : static_cast<std::int32_t>(row_start.size() - 1); }
  std::int32_t non_zeros() const { return row_start.empty() ? 0 : row_start.back(); }
};

}  // namespace isph
