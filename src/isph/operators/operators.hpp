#pragma once
// The corrected SPH operators of the paper, Eq. (18)-(20), as functions of one particle i and its
// neighbour row. Conventions (notes §4): r_ij = r_i - r_j, grad_i W_ij = W'(r) r_ij / r, V_j = 1 / psi_j,
// self term and wall images included; image j carries its parent's scalars and S_j times its vectors.
// Written once for D = 2 and 3.
#include <vector>

#include "isph/boundaries/points.hpp"
#include "isph/core/vec.hpp"
#include "isph/neighbours/neighbour_list.hpp"

namespace isph {

template <int D>
struct Neighbourhood {
  const NeighbourList<D>& list;
  const Points<D>& points;
  const std::vector<double>& psi;     // number density of the real particles
  const std::vector<double>& volumes;  // V_j = 1 / psi of j's parent, for every point (point_volumes)

  double volume(std::int32_t j) const { return volumes[static_cast<std::size_t>(j)]; }
  Vec<D> r_ij(std::size_t i, std::int32_t j) const { return points.position[i] - points.position[j]; }
  // grad_i W_ij of pair k of row i, from what the list keeps of it (PairData).
  Vec<D> grad_W(std::size_t i, std::int64_t k) const {
    return PairData<D>::gradient(list.gradient[k], [&] { return r_ij(i, list.index[k]); });
  }
  // W_ij of another kernel than the list's, evaluated from the distance.
  template <class K>
  double W(const K& kernel, std::size_t i, std::int32_t j) const {
    return kernel.W(norm(r_ij(i, j)));
  }
};

// psi_i = sum_j W_ij, the number density that gives the volumes V_j = 1 / psi_j.
template <int D>
double number_density(const Neighbourhood<D>& nb, std::size_t i) {
  double psi = 0.0;
  for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) psi += nb.list.W[k];
  return psi;
}

// The volume V_j = 1 / psi of every point, an image taking its parent's: the sums' weights, computed once
// after psi (so that no pair divides).
template <int D>
void point_volumes(const Points<D>& points, const std::vector<double>& psi, std::vector<double>& volumes);

// The corrective tensor of particle i: its inverse (for Eq. 18) and the Laplacian factor of Eq. (20).
template <int D>
struct Correction {
  std::vector<Mat<D>> a_inverse;
  std::vector<double> laplacian_factor;  // 4D / (D + a^kk): 8 / (2 + a^kk) in 2D (docs/decisions.md)
};

// Eq. (20)'s factor: lap f (D + a^kk) = 4D sum_j ..., which is the paper's 8 / (2 + a^kk) in 2D and, in any
// dimension, the factor 2 of the uncorrected Laplacian on a full support (a = I).
template <int D>
double laplacian_factor(const Mat<D>& a) {
  return (4.0 * D) / (D + a.trace());
}

// a_i^{kl} = sum_j V_j (x_j - x_i)^k dW_ij/dx_i^l; tends to +I on a full support (notes §4).
template <int D>
Mat<D> corrective_tensor(const Neighbourhood<D>& nb, std::size_t i) {
  Mat<D> a;
  for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
    const auto j = nb.list.index[k];
    a += nb.volume(j) * Mat<D>::outer(-nb.r_ij(i, j), nb.grad_W(i, k));
  }
  return a;
}

// Eq. (18) for a scalar: (grad f)_k a^{kl} = sum_j V_j (f_j - f_i) dW/dx^l, so grad f = b a^{-1} (row form).
template <int D>
Vec<D> gradient(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<double>& f, std::size_t i) {
  Vec<D> b;
  for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
    const auto j = nb.list.index[k];
    b += (nb.volume(j) * (f[nb.points.parent[j]] - f[i])) * nb.grad_W(i, k);
  }
  return b * c.a_inverse[i];
}

// Eq. (18) for a vector: G^{mk} = du^m/dx^k = B a^{-1}, B^{ml} = sum_j V_j (u_j - u_i)^m dW/dx^l.
template <int D>
Mat<D> vector_gradient(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<Vec<D>>& u,
                       std::size_t i) {
  const auto n_real = static_cast<std::int32_t>(nb.points.n_real);
  Mat<D> B;
  for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
    const auto j = nb.list.index[k];
    const Vec<D> u_j = j < n_real ? u[j] : nb.points.velocity_at(u, j);  // a real point: S = 1, b = 0
    B += nb.volume(j) * Mat<D>::outer(u_j - u[i], nb.grad_W(i, k));
  }
  return B * c.a_inverse[i];
}

// The weight of pair k of row i in Eq. (18): grad f_i = sum_k (f_j - f_i) V_j gradW_ij a_i^{-1} (row form).
template <int D>
Vec<D> gradient_weight(const Neighbourhood<D>& nb, const Correction<D>& c, std::size_t i, std::int64_t k) {
  return nb.volume(nb.list.index[k]) * (nb.grad_W(i, k) * c.a_inverse[i]);
}

// Divergence: the trace of the corrected gradient.
template <int D>
double divergence(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<Vec<D>>& u, std::size_t i) {
  return vector_gradient(nb, c, u, i).trace();
}

// Eq. (20): weight of the pair (i, j) in lap f_i = sum_j w_ij (f_i - f_j), before any pair coefficient.
template <int D>
double laplacian_weight(const Neighbourhood<D>& nb, const Correction<D>& c, std::size_t i, std::int64_t k,
                        double eta2) {
  const auto j = nb.list.index[k];
  const Vec<D> rij = nb.r_ij(i, j);
  const double d2 = norm2(rij) + eta2;  // zero only for the self pair with eta = 0, whose weight is 0
  return d2 > 0.0 ? c.laplacian_factor[i] * nb.volume(j) * dot(rij, nb.grad_W(i, k)) / d2 : 0.0;
}

// Eq. (20) applied to a vector field with a pair coefficient: sum_j w_ij coef_ij (u_i - u_j).
template <int D, class PairCoefficient>
Vec<D> vector_laplacian(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<Vec<D>>& u,
                        std::size_t i, double eta2, PairCoefficient&& coefficient) {
  Vec<D> lap;
  for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
    const auto j = nb.list.index[k];
    lap += (laplacian_weight(nb, c, i, k, eta2) * coefficient(nb.points.parent[j])) *
           (u[i] - nb.points.velocity_at(u, j));
  }
  return lap;
}

// Compute the correction of every row of the neighbour list (every real particle, or a rank's own); a
// near-singular tensor (det a < det_min) falls back to I.
template <int D>
void compute_correction(const Neighbourhood<D>& nb, double det_min, Correction<D>& c);

}  // namespace isph
