#include "isph/stepping/implicit_viscosity.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>

#include "isph/core/parallel.hpp"
#include "isph/core/storage.hpp"

namespace isph {

namespace {

// Unknowns interleaved: (u_0x, u_0y, (u_0z,) u_1x, ...), of particles [0, n).
template <int D>
void to_vector(const std::vector<Vec<D>>& field, std::size_t n, Eigen::VectorXd& v) {
  v.resize(D * static_cast<Eigen::Index>(n));
  for_each_particle(n, [&](std::size_t i) {
    for (int a = 0; a < D; ++a) v[D * i + a] = field[i][a];
  });
}
template <int D>
Vec<D> particle_of(const double* x, std::size_t i) {
  return make_vec<D>([&](int a) { return x[D * i + a]; });
}

}  // namespace

template <int D>
void PairwiseStepMatrix<D>::assemble(const Neighbourhood<D>& nb, const Correction<D>& c, const ViscousTerm& term,
                                     const std::vector<double>& mu, const std::vector<double>& scale) {
  const std::size_t n = nb.list.rows();
  const auto longest = static_cast<std::size_t>(
      max_over(n, [&](std::size_t i) { return static_cast<double>(nb.list.end(i) - nb.list.begin(i)); }) + 1.0);
  scratch_.resize(static_cast<std::size_t>(thread_count()));
  for (RowScratch& row : scratch_)
    if (row.column.size() < longest) {
      row.column.resize(longest);
      row.value.resize(longest);
    }
  // Row i of every component, merged by parent: -s_i V_i = sum_j c_ij (S_j u_p - u_i), c_ij = s_i w_ij mu_ij
  // (Eq. 20 with the pair viscosity); component m's values in value[m]. Returns the merged length.
  auto stage = [&](std::size_t i) {
    RowScratch& row = scratch_[static_cast<std::size_t>(thread_index())];
    std::int32_t m = 0;
    double diagonal = 1.0;
    for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
      const auto j = nb.list.index[k];
      const std::int32_t p = nb.points.parent[j];
      const double cij =
          scale[i] * laplacian_weight(nb, c, i, k, term.eta2) * pair_viscosity(term.blending, mu[i], mu[p]);
      diagonal -= cij;
      row.column[m] = p;
      row.value[m] = cij * nb.points.velocity_scale[j];
      ++m;
    }
    row.column[m] = static_cast<std::int32_t>(i);
    row.value[m] = filled<D>(diagonal);
    return merge_row_entries(row.column.data(), row.value.data(), m + 1);
  };
  resize_for_overwrite(row_length_, n);
  for_each_particle(n, [&](std::size_t i) { row_length_[i] = stage(i); });
  resize_for_overwrite(A.row_start, D * n + 1);
  A.row_start[0] = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t m = 0; m < D; ++m) A.row_start[D * i + m + 1] = A.row_start[D * i + m] + row_length_[i];
  resize_for_overwrite(A.column, static_cast<std::size_t>(A.row_start[D * n]));
  resize_for_overwrite(A.value, static_cast<std::size_t>(A.row_start[D * n]));
  for_each_particle(n, [&](std::size_t i) {
    const std::int32_t length = stage(i);
    assert(length == row_length_[i]);
    const RowScratch& row = scratch_[static_cast<std::size_t>(thread_index())];
    const auto d = std::find(row.column.begin(), row.column.begin() + length, static_cast<std::int32_t>(i)) -
                   row.column.begin();
    for (int m = 0; m < D; ++m) {  // the diagonal first, the others in ascending order but the displaced one
      std::int32_t* out_col = &A.column[static_cast<std::size_t>(A.row_start[D * i + m])];
      double* out_val = &A.value[static_cast<std::size_t>(A.row_start[D * i + m])];
      for (std::int32_t e = 0; e < length; ++e) {
        const std::int32_t slot = e == 0 ? static_cast<std::int32_t>(d) : e == d ? 0 : e;
        out_col[e] = D * row.column[slot] + m;
        out_val[e] = row.value[slot][m];
      }
    }
  });
}

template <int D>
void StiffBlock<D>::assemble(const Neighbourhood<D>& nb, const Correction<D>& c, const ViscousTerm& term,
                             const std::vector<double>& mu, const std::vector<double>& scale, double threshold,
                             std::size_t max_members) {
  const std::size_t n = nb.list.rows();
  resize_for_overwrite(stiffness_, n);
  for_each_particle(n, [&](std::size_t i) {  // s_i max_j mu_j over the row
    double mu_max = 0.0;
    for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k)
      mu_max = std::max(mu_max, mu[nb.points.parent[nb.list.index[k]]]);
    stiffness_[i] = scale[i] * mu_max;
  });
  // More stiff rows than the block may hold: only those stiffer than the (max_members + 1)-th stiffest (so a
  // uniformly stiff box, a fluid at low Re, gets none and stays with Jacobi).
  const auto stiff_rows = static_cast<std::size_t>(
      std::count_if(stiffness_.begin(), stiffness_.end(), [&](double v) { return v >= threshold; }));
  double above = 0.0;  // select v >= threshold, or v > above where the block would be too large
  if (stiff_rows > max_members) {
    ordered_ = stiffness_;
    std::nth_element(ordered_.begin(), ordered_.begin() + static_cast<std::ptrdiff_t>(max_members), ordered_.end(),
                     std::greater<>());
    above = ordered_[max_members];
  }
  members_.clear();
  resize_for_overwrite(local_, n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool stiff = stiffness_[i] > 0.0 && stiffness_[i] >= threshold && (stiff_rows <= max_members || stiffness_[i] > above);
    local_[i] = stiff ? static_cast<std::int32_t>(members_.size()) : -1;
    if (stiff) members_.push_back(static_cast<std::int32_t>(i));
  }
  factorised_ = false;
  if (members_.empty()) return;
  triplets_.clear();
  for (std::size_t row = 0; row < members_.size(); ++row) {
    const auto i = static_cast<std::size_t>(members_[row]);
    const auto r0 = static_cast<int>(D * row);
    for (int m = 0; m < D; ++m) triplets_.emplace_back(r0 + m, r0 + m, 1.0);
    term.linearised_row(nb, c, mu, i, [&](std::int32_t r, int a, Vec<D> d) {
      // A column of a halo's copy (a distributed run) is another rank's unknown: outside this block.
      if (static_cast<std::size_t>(r) >= n) return;
      const std::int32_t col = local_[static_cast<std::size_t>(r)];
      if (col < 0) return;
      for (int m = 0; m < D; ++m) triplets_.emplace_back(r0 + m, D * col + a, -scale[i] * d[m]);
    });
  }
  const auto size = static_cast<Eigen::Index>(D * members_.size());
  A_.resize(size, size);
  A_.setFromTriplets(triplets_.begin(), triplets_.end());
  A_.makeCompressed();
  lu_.compute(A_);
  factorised_ = lu_.info() == Eigen::Success;
}

template <int D>
void StiffBlock<D>::solve(const Eigen::Ref<const Eigen::VectorXd>& r, Eigen::Ref<Eigen::VectorXd> z) const {
  const auto size = static_cast<Eigen::Index>(D * members_.size());
  r_s_.resize(size);
  for (std::size_t k = 0; k < members_.size(); ++k)
    for (int m = 0; m < D; ++m) r_s_[D * k + m] = r[D * members_[k] + m];
  z_s_ = lu_.solve(r_s_);
  for (std::size_t k = 0; k < members_.size(); ++k)
    for (int m = 0; m < D; ++m) z[D * members_[k] + m] = z_s_[D * k + m];
}

template <int D>
void ImplicitViscosity<D>::prepare(const Neighbourhood<D>& nb, const Correction<D>& c, const ViscousTerm& term,
                                   const std::vector<double>& mu, const std::vector<double>& scale) {
  rows_ = nb.list.rows();
  if (preconditioner_ == ViscousPreconditioner::amg) {
    pairwise_.assemble(nb, c, term, mu, scale);
    amg_->build(pairwise_.A);
    return;
  }
  inverse_diagonal_.resize(D * static_cast<Eigen::Index>(rows_));
  for_each_particle(rows_, [&](std::size_t i) {
    const double d = term.diagonal(nb, c, mu, i);
    for (int m = 0; m < D; ++m) inverse_diagonal_[D * i + m] = 1.0 / (1.0 + scale[i] * std::max(d, 0.0));
  });
  if (preconditioner_ == ViscousPreconditioner::stiff_block)
    stiff_.assemble(nb, c, term, mu, scale, stiff_threshold_, max_block_);
}

template <int D>
ViscousSolveReport ImplicitViscosity<D>::solve(const Term& V, const std::vector<double>& scale,
                                               const std::vector<Vec<D>>& b, std::vector<Vec<D>>& u) {
  const std::size_t n = rows_;
  in_.resize(u.size());  // the rows' entries and the copies' that V refreshes
  out_.resize(u.size());
  to_vector(b, n, b_);
  to_vector(u, n, x_);
  // I - s V, from the rows' unknowns to their products.
  const OperatorBiCGSTAB::Apply A = [&](const double* x, double* y) {
    for_each_particle(n, [&](std::size_t i) { in_[i] = particle_of<D>(x, i); });
    V(in_, out_);
    for_each_particle(n, [&](std::size_t i) {
      for (int a = 0; a < D; ++a) y[D * i + a] = x[D * i + a] - scale[i] * out_[i][a];
    });
  };
  // Jacobi: the inverse of 1 + s_i d_i, the diagonal of I - s V_pairwise, with the stiff block solved
  // exactly where there is one; or AMG: one V-cycle on I - s V_pairwise.
  const bool stiff = preconditioner_ == ViscousPreconditioner::stiff_block && stiff_.usable();
  const auto size = static_cast<Eigen::Index>(D * n);
  const OperatorBiCGSTAB::Apply M = [&](const double* r, double* z) {
    if (preconditioner_ == ViscousPreconditioner::amg) {
      amg_->apply(r, z);
      return;
    }
    Eigen::Map<Eigen::VectorXd> zv(z, size);
    const Eigen::Map<const Eigen::VectorXd> rv(r, size);
    zv = inverse_diagonal_.cwiseProduct(rv);
    if (stiff) stiff_.solve(rv, zv);
  };
  const SolveReport report = krylov_->solve(A, M, b_, x_);
  for_each_particle(n, [&](std::size_t i) { u[i] = particle_of<D>(x_.data(), i); });
  return {report.converged, report.iterations, report.residual};
}

template struct PairwiseStepMatrix<2>;
template struct PairwiseStepMatrix<3>;
template class StiffBlock<2>;
template class StiffBlock<3>;
template class ImplicitViscosity<2>;
template class ImplicitViscosity<3>;

}  // namespace isph
