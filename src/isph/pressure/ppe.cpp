#include "isph/pressure/ppe.hpp"

#include <algorithm>

#include "isph/core/parallel.hpp"

namespace isph {

namespace {
// Merge the (column, value) entries of one row in place: sort by column, add duplicates; returns the count.
std::int32_t merge_row(std::int32_t* col, double* val, std::int32_t n) {
  for (std::int32_t a = 1; a < n; ++a)  // insertion sort: rows hold a few dozen entries
    for (std::int32_t b = a; b > 0 && col[b - 1] > col[b]; --b) {
      std::swap(col[b - 1], col[b]);
      std::swap(val[b - 1], val[b]);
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
}  // namespace

void PressureSystem::assemble(const Neighbourhood& nb, const Correction& c, const std::vector<double>& rho,
                              double eta2, std::int32_t pinned) {
  const std::size_t n = nb.points.n_real;
  const std::size_t staged = nb.list.pairs() + n;
  staged_col_.resize(staged);
  staged_val_.resize(staged);
  row_count_.resize(n);

  // Stage row i at [offset_i + i, ...): its neighbours mapped to parents, plus the diagonal.
  for_each_particle(n, [&](std::size_t i) {
    const auto first = nb.list.begin(i) + static_cast<std::int64_t>(i);
    std::int32_t* col = &staged_col_[first];
    double* val = &staged_val_[first];
    std::int32_t m = 0;
    if (static_cast<std::int32_t>(i) == pinned) {
      col[0] = pinned;
      val[0] = 1.0;
      row_count_[i] = 1;
      return;
    }
    double diagonal = 0.0;
    for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
      const std::int32_t p = nb.points.parent[nb.list.index[k]];
      // Eq. (20) with 2/(rho_i + rho_j): lap p_i = sum_j w_ij (p_i - p_j); A = -L.
      const double w = laplacian_weight(nb, c, i, k, eta2) * 2.0 / (rho[i] + rho[p]);
      diagonal -= w;
      col[m] = p;
      val[m] = w;
      ++m;
    }
    col[m] = static_cast<std::int32_t>(i);
    val[m] = diagonal;
    row_count_[i] = merge_row(col, val, m + 1);
  });

  if (A_.rows() != static_cast<Eigen::Index>(n)) A_.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  std::int32_t* outer = A_.outerIndexPtr();
  outer[0] = 0;
  for (std::size_t i = 0; i < n; ++i) outer[i + 1] = outer[i] + row_count_[i];
  A_.resizeNonZeros(outer[n]);
  outer = A_.outerIndexPtr();
  std::int32_t* inner = A_.innerIndexPtr();
  double* values = A_.valuePtr();
  for_each_particle(n, [&](std::size_t i) {
    const auto first = nb.list.begin(i) + static_cast<std::int64_t>(i);
    std::copy_n(&staged_col_[first], row_count_[i], inner + outer[i]);
    std::copy_n(&staged_val_[first], row_count_[i], values + outer[i]);
  });
}

}  // namespace isph
