#pragma once
// The pressure unknowns numbered over the ranks of a distributed run, as hypre's ParCSR wants them: rank r's
// own particles are the rows [first, first + count) in their order on r (first the sum of the counts of the
// ranks before it), and a halo copy is its owner's row (distribution/row_numbering.hpp numbers them). A rank
// assembles the rows of its own particles with columns in its local indices (own particles and copies;
// images folded into their parents) and renumbers the columns by these.
#include <cstdint>
#include <vector>

#include "isph/pressure/csr_matrix.hpp"

namespace isph {

struct GlobalRows {
  std::int32_t total = 0;  // rows over all ranks
  std::int32_t first = 0;  // this rank's first row
  std::int32_t count = 0;  // its own rows
  std::vector<std::int32_t> of_particle;  // the row of each own particle, then of each copy of the halo
};

// The columns of `rows` (local indices of own particles and copies) as global rows, in `column`, entry for
// entry: the diagonal stays first. With `components` unknowns a particle (the implicit step's D), local
// column c p + m is global c row(p) + m.
inline void global_columns(const CsrMatrix& rows, const GlobalRows& numbering, std::vector<std::int32_t>& column,
                           int components = 1) {
  column.resize(rows.column.size());
  for (std::size_t k = 0; k < column.size(); ++k) {
    const std::int32_t p = rows.column[k] / components, m = rows.column[k] % components;
    column[k] = components * numbering.of_particle[static_cast<std::size_t>(p)] + m;
  }
}

}  // namespace isph
