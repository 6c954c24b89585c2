#include "isph/pressure/ppe.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include "isph/core/parallel.hpp"
#include "isph/core/reproducible_sum.hpp"
#include "isph/core/storage.hpp"
#include "isph/particles/particle_set.hpp"

namespace isph {

namespace {

// The number of distinct columns of row i in the own block and in the halo block: its real neighbours (self
// included), and the parents of its images that are neither real neighbours nor parents of an earlier image;
// a column is the own block's below `own` (a rank's own particles; every real one on one process).
template <int D>
std::array<std::int32_t, 2> distinct_columns(const NeighbourList<D>& list, const Points<D>& points,
                                             std::size_t i, std::int32_t own) {
  const auto n_real = static_cast<std::int32_t>(points.n_real);
  const auto first = list.begin(i), last = list.end(i);
  std::array<std::int32_t, 2> count{0, 0};
  for (auto k = first; k < last; ++k) {
    const std::int32_t j = list.index[k];
    if (j < n_real) {
      ++count[j >= own];
      continue;
    }
    const std::int32_t p = points.parent[j];
    bool seen = false;
    for (auto q = first; q < last && !seen; ++q) {
      const std::int32_t jq = list.index[q];
      seen = jq < n_real ? jq == p : (q < k && points.parent[jq] == p);
    }
    if (!seen) ++count[p >= own];
  }
  return count;
}

}  // namespace

template <int D>
double pressure_source(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<Vec<D>>& u_star,
                       double dt, std::int32_t pinned, Eigen::VectorXd& rhs, DensityRelaxation relaxation,
                       const OverRanks* ranks) {
  const std::size_t n = nb.list.rows();
  for_each_particle(n, [&](std::size_t i) { rhs[i] = -divergence(nb, c, u_star, i) / dt; });  // Eq. (15)
  const double divergence_max =
      dt * max_over_ranks(ranks, max_over(n, [&](std::size_t i) { return std::abs(rhs[i]); }));
  if (relaxation.alpha > 0.0)  // lap(p)/rho = div u*/dt + alpha (1 - psi/psi_0)/(dt tau), after Asai et al.
    for_each_particle(n, [&](std::size_t i) {
      if (relaxation.phase && (*relaxation.phase)[i] != fluid_phase) return;
      rhs[i] -= relaxation.alpha * (1.0 - nb.psi[i] / relaxation.psi_0) / (dt * relaxation.time);
    });
  const double volume = sum_over_particles(ranks, n, [&](std::size_t i) { return 1.0 / nb.psi[i]; });
  const double mean =
      sum_over_particles(ranks, n, [&](std::size_t i) { return rhs[i] / nb.psi[i]; }) / volume;
  for_each_particle(n, [&](std::size_t i) { rhs[i] -= mean; });
  if (pinned >= 0) rhs[pinned] = 0.0;
  return divergence_max;
}

template <int D>
void PressureSystem::assemble(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<double>& rho,
                              double eta2, std::int32_t pinned) {
  const std::size_t n = nb.list.rows();
  const auto pinned_row = static_cast<std::size_t>(pinned);

  // Pass 1: the length of every merged row in each block, hence the row starts.
  const auto own = static_cast<std::int32_t>(n);
  resize_for_overwrite(row_length_, n);
  for_each_particle(n, [&](std::size_t i) {
    row_length_[i] =
        i == pinned_row ? std::array<std::int32_t, 2>{1, 0} : distinct_columns(nb.list, nb.points, i, own);
  });
  for (const int b : {0, 1}) {
    CsrMatrix& block = b == 0 ? A_ : halo_;
    resize_for_overwrite(block.row_start, n + 1);
    block.row_start[0] = 0;
    for (std::size_t i = 0; i < n; ++i) block.row_start[i + 1] = block.row_start[i] + row_length_[i][b];
    resize_for_overwrite(block.column, static_cast<std::size_t>(block.row_start[n]));
    resize_for_overwrite(block.value, static_cast<std::size_t>(block.row_start[n]));
  }
  // Every thread's scratch holds the longest unmerged row (its neighbours and the diagonal).
  const auto longest = static_cast<std::size_t>(
      max_over(n, [&](std::size_t i) { return static_cast<double>(nb.list.end(i) - nb.list.begin(i)); }) +
      1.0);
  scratch_.resize(static_cast<std::size_t>(thread_count()));
  for (RowScratch& row : scratch_)
    if (row.column.size() < longest) {
      row.column.resize(longest);
      row.value.resize(longest);
    }

  // Pass 2: each row staged (neighbours mapped to parents, plus the diagonal), merged, and written: the own
  // columns, which sort first, with the diagonal first, then the halo's.
  for_each_particle(n, [&](std::size_t i) {
    std::int32_t* out_col = &A_.column[static_cast<std::size_t>(A_.row_start[i])];
    double* out_val = &A_.value[static_cast<std::size_t>(A_.row_start[i])];
    if (i == pinned_row) {
      out_col[0] = pinned;
      out_val[0] = 1.0;
      return;
    }
    RowScratch& row = scratch_[static_cast<std::size_t>(thread_index())];
    std::int32_t m = 0;
    double diagonal = 0.0;
    for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
      const std::int32_t p = nb.points.parent[nb.list.index[k]];
      // Eq. (20) with 2/(rho_i + rho_j): lap p_i = sum_j w_ij (p_i - p_j); A = -L.
      const double w = laplacian_weight(nb, c, i, k, eta2) * 2.0 / (rho[i] + rho[p]);
      diagonal -= w;
      row.column[m] = p;
      row.value[m] = w;
      ++m;
    }
    row.column[m] = static_cast<std::int32_t>(i);
    row.value[m] = diagonal;
    const std::int32_t merged = merge_row_entries(row.column.data(), row.value.data(), m + 1);
    const std::int32_t in_own = row_length_[i][0];
    assert(merged == in_own + row_length_[i][1]);
    std::copy_n(row.column.data(), in_own, out_col);
    std::copy_n(row.value.data(), in_own, out_val);
    const auto d = std::find(out_col, out_col + in_own, static_cast<std::int32_t>(i)) - out_col;
    std::swap(out_col[0], out_col[d]);
    std::swap(out_val[0], out_val[d]);
    const auto halo_start = static_cast<std::size_t>(halo_.row_start[i]);
    std::copy(row.column.data() + in_own, row.column.data() + merged, halo_.column.data() + halo_start);
    std::copy(row.value.data() + in_own, row.value.data() + merged, halo_.value.data() + halo_start);
  });
}


template double pressure_source(const Neighbourhood<2>&, const Correction<2>&, const std::vector<Vec<2>>&, double,
                                std::int32_t, Eigen::VectorXd&, DensityRelaxation, const OverRanks*);
template double pressure_source(const Neighbourhood<3>&, const Correction<3>&, const std::vector<Vec<3>>&, double,
                                std::int32_t, Eigen::VectorXd&, DensityRelaxation, const OverRanks*);
template void PressureSystem::assemble(const Neighbourhood<2>&, const Correction<2>&, const std::vector<double>&,
                                       double, std::int32_t);
template void PressureSystem::assemble(const Neighbourhood<3>&, const Correction<3>&, const std::vector<double>&,
                                       double, std::int32_t);

}  // namespace isph
