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

// A rank's rows of a system distributed over the ranks come in the two blocks that hypre's ParCSR keeps
// (pressure/hypre_system.hpp): the own block, the entries at the rank's own unknowns (a local column is the
// unknown's index on the rank, so it is hypre's diagonal-block column as it stands; the diagonal first), and
// the halo block, those at the halo's copies (local columns from the own block's rows() on). On one process
// the halo block has no entries. This splits rows whose columns mix the two, entry order kept.
inline void split_at_halo(const CsrMatrix& rows, CsrMatrix& own, CsrMatrix& halo) {
  const std::int32_t n = rows.rows();
  for (CsrMatrix* block : {&own, &halo}) {
    block->row_start.assign(1, 0);
    block->column.clear();
    block->value.clear();
  }
  for (std::int32_t i = 0; i < n; ++i) {
    for (std::int32_t k = rows.row_start[i]; k < rows.row_start[i + 1]; ++k) {
      CsrMatrix& block = rows.column[k] < n ? own : halo;
      block.column.push_back(rows.column[k]);
      block.value.push_back(rows.value[k]);
    }
    own.row_start.push_back(static_cast<std::int32_t>(own.column.size()));
    halo.row_start.push_back(static_cast<std::int32_t>(halo.column.size()));
  }
}

// Merge the (column, value) entries of one row in place: sort by column, add duplicates; returns the count.
// Value: double, or a small vector type (the two components of a vector equation's rows).
template <class Value>
std::int32_t merge_row_entries(std::int32_t* col, Value* val, std::int32_t n) {
  for (std::int32_t a = 1; a < n; ++a) {  // insertion sort: rows hold a few dozen entries, nearly in order
    const std::int32_t c = col[a];
    const Value v = val[a];
    std::int32_t b = a;
    for (; b > 0 && col[b - 1] > c; --b) {  // shift, not swap: the swaps stalled the processor
      col[b] = col[b - 1];
      val[b] = val[b - 1];
    }
    col[b] = c;
    val[b] = v;
  }
  std::int32_t out = 0;
  for (std::int32_t a = 0; a < n; ++a) {
    if (out > 0 && col[out - 1] == col[a]) {
      val[out - 1] += val[a];
    } else {
      col[out] = col[a];
      val[out] = val[a];
      ++out;
    }
  }
  return out;
}

}  // namespace isph
