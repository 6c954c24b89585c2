#pragma once
// The viscous term div tau of Eq. (2)-(3) in its two forms (notes §4), for D = 2 and 3.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "isph/model/numerics.hpp"
#include "isph/operators/operators.hpp"

namespace isph {

// Stress tau = mu (G + G^T), Eq. (3), from the velocity gradient G seen at point j (images: G' = S G R).
template <int D>
Mat<D> stress_at(const Neighbourhood<D>& nb, const std::vector<Mat<D>>& G, const std::vector<double>& mu,
                 std::int32_t j) {
  const Mat<D> g = nb.points.gradient_at(G, j);
  return mu[nb.points.parent[j]] * (g + g.transpose());
}

// The nested form's first pass over the real particles: grad u (Eq. 18) and the stress of Eq. (3).
template <int D>
struct ViscousWorkspace {
  std::vector<Mat<D>> grad_u;
  std::vector<Mat<D>> stress;  // tau_i = mu_i (G_i + G_i^T); an image's is built from grad_u, stress_at
  // A distributed run's refresh of the copies' entries of a field from their owners, between the passes
  // (stepping/rank_exchange.hpp); none on one process.
  std::function<void(std::vector<Mat<D>>&)> refresh_copies;
};

// Nested form: corrected divergence of tau, each row of tau a vector field; the workspace holds grad u and
// tau of every real particle (first pass), this is the second pass.
template <int D>
Vec<D> nested_viscous_divergence(const Neighbourhood<D>& nb, const Correction<D>& c, const ViscousWorkspace<D>& w,
                                 const std::vector<double>& mu, std::size_t i) {
  const Mat<D> tau_i = w.stress[i];
  const auto n_real = static_cast<std::int32_t>(nb.points.n_real);
  std::array<Mat<D>, D> B;  // B_m^{kl} = sum_j V_j (tau_j - tau_i)^{mk} dW/dx^l for each row m of tau
  for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
    const auto j = nb.list.index[k];
    const Mat<D> dtau = (j < n_real ? w.stress[j] : stress_at(nb, w.grad_u, mu, j)) - tau_i;
    const double v = nb.volume(j);
    for (int m = 0; m < D; ++m) B[m] += v * Mat<D>::outer(dtau.row(m), nb.grad_W(i, k));
  }
  const Mat<D>& ainv = c.a_inverse[i];
  return make_vec<D>([&](int m) { return (B[m] * ainv).trace(); });
}

// Pair viscosity of the pairwise form: harmonic mean for WHM, arithmetic for WAM.
inline double pair_viscosity(Blending blending, double mu_i, double mu_j) {
  return blending == Blending::harmonic ? 2.0 * mu_i * mu_j / (mu_i + mu_j) : 0.5 * (mu_i + mu_j);
}

// Pairwise form (Eq. 19-20 style): sum_j w_ij mu_ij (u_i - u_j); drops the grad u^T term.
template <int D>
Vec<D> pairwise_viscous_term(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<Vec<D>>& u,
                             const std::vector<double>& mu, Blending blending, double eta2, std::size_t i) {
  return vector_laplacian(nb, c, u, i, eta2,
                          [&](std::int32_t p) { return pair_viscosity(blending, mu[i], mu[p]); });
}

// The viscous term div tau of every real particle for the velocity field u, in the chosen form; the
// workspace holds the nested form's first pass.
//
// The wall band: the rows whose support meets a mirror image (a wall's, not a periodic copy). Up to the
// walls the nested form has growing modes there (the images' G' = S G R and the half-empty corrective
// tensor), so by default those rows take the pairwise form, which is dissipative; with it every eigenvalue
// of the operator is <= 0 (ViscousSpectrum.*, docs/decisions.md). The rows whose support meets a particle
// of a no-slip body (boundaries/body_surface.hpp) join the band: its extrapolated velocities reach one
// support into the body, the reach of the pairwise form, where the nested form reads two.
struct ViscousTerm {
  ViscousTerm(ViscousOperator form_, Blending blending_, double eta2_, WallBand band_form_ = WallBand::pairwise)
      : form(form_), blending(blending_), eta2(eta2_), band_form(band_form_) {}

  ViscousOperator form;
  Blending blending;  // picks the pair viscosity of the pairwise form
  double eta2;        // of Eq. (20)
  WallBand band_form;

  // Mark the rows of the wall band for this step's neighbour lists (before apply); at_no_slip_body: per real
  // particle, whether it belongs to a no-slip body (empty: none does).
  template <int D>
  void find_wall_band(const Neighbourhood<D>& nb, const std::vector<std::uint8_t>& at_no_slip_body = {});
  // Whether row i takes the pairwise form: the pairwise term, or the nested one's wall band.
  bool pairwise_row(std::size_t i) const {
    return form == ViscousOperator::pairwise || (i < in_wall_band_.size() && in_wall_band_[i]);
  }

  template <int D>
  void apply(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<Vec<D>>& u,
             const std::vector<double>& mu, ViscousWorkspace<D>& w, std::vector<Vec<D>>& div_tau) const;
  // Row i of the linear part of V as derivatives: visit(r, a, d) with d = dV_i / du_r^a (a vector of D
  // components), for r a real particle and a component a (0: x, 1: y, 2: z); a column may be visited more
  // than once (the entry is the sum). The nested form by the chain rule through grad u, a two-support
  // stencil; the pairwise form (and the wall band) by its pairs. On a distributed run the gradient of a
  // halo's copy, whose row is its owner's, is not differentiated: the terms through it are left out (the
  // stiff block, a preconditioner, is all that reads them).
  template <int D, class Visit>
  void linearised_row(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<double>& mu,
                      std::size_t i, Visit&& visit) const;

  // An estimate of -d(div tau)_i/du_i, the same for both components: the pairwise form's own diagonal,
  // with a wall image of i itself (u' = S u_i) folded in. The preconditioner of the implicit update.
  template <int D>
  double diagonal(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<double>& mu,
                  std::size_t i) const;

 private:
  std::vector<std::uint8_t> in_wall_band_;  // per real particle; empty: no band
};

namespace detail {
template <int D>
Vec<D> unit(int a) {
  return make_vec<D>([a](int k) { return k == a ? 1.0 : 0.0; });
}
}  // namespace detail

template <int D, class Visit>
void ViscousTerm::linearised_row(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<double>& mu,
                                 std::size_t i, Visit&& visit) const {
  auto unit = [](int a) { return detail::unit<D>(a); };
  const auto self = static_cast<std::int32_t>(i);
  if (pairwise_row(i)) {  // V_i^m = sum_j w_ij mu_ij (u_i^m - S_j^m u_p^m)
    for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
      const auto j = nb.list.index[k];
      const auto p = nb.points.parent[j];
      const double cij = laplacian_weight(nb, c, i, k, eta2) * pair_viscosity(blending, mu[i], mu[p]);
      const Vec<D> S = nb.points.velocity_scale[j];
      for (int m = 0; m < D; ++m) {
        visit(self, m, cij * unit(m));
        visit(p, m, -cij * S[m] * unit(m));
      }
    }
    return;
  }
  // V_i^m = sum_j tau_j^{mk} w_j^k over the points j of i's row and i itself, w_j = V_j gradW_ij a_i^-1 and
  // w_i = -sum_j w_j; tau_j = mu_q (G' + G'^T) with G' = S G_q R, q the parent of j.
  // G_q^{ab} = sum_l V_l (S_l^a u_p(l)^a - u_q^a) g_ql^b, g_ql = gradW_ql a_q^-1.
  auto through_gradient = [&](std::int32_t q, Vec<D> S, Vec<D> R, Vec<D> w) {
    if (static_cast<std::size_t>(q) >= nb.list.rows()) return;  // a copy's: its row is on its owner
    double T[D][D][D] = {};  // V_i^m += T[m][a][b] G_q^{ab}
    for (int m = 0; m < D; ++m)
      for (int k = 0; k < D; ++k) {
        T[m][m][k] += mu[q] * S[m] * R[k] * w[k];
        T[m][k][m] += mu[q] * S[k] * R[m] * w[k];
      }
    auto dV_dG = [&](int a, Vec<D> g) {  // (T[m][a][b] g^b) for every m
      return make_vec<D>([&](int m) {
        double v = T[m][a][0] * g[0];
        for (int b = 1; b < D; ++b) v += T[m][a][b] * g[b];
        return v;
      });
    };
    Vec<D> g_sum;
    for (auto l = nb.list.begin(q); l < nb.list.end(q); ++l) {
      const auto jl = nb.list.index[l];
      const Vec<D> g = gradient_weight(nb, c, q, l);
      g_sum += g;
      for (int a = 0; a < D; ++a) visit(nb.points.parent[jl], a, nb.points.velocity_scale[jl][a] * dV_dG(a, g));
    }
    for (int a = 0; a < D; ++a) visit(q, a, -dV_dG(a, g_sum));
  };
  Vec<D> w_sum;
  for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
    const auto j = nb.list.index[k];
    const Vec<D> w = gradient_weight(nb, c, i, k);
    w_sum += w;
    through_gradient(nb.points.parent[j], nb.points.velocity_scale[j], nb.points.reflect[j], w);
  }
  through_gradient(self, filled<D>(1.0), filled<D>(1.0), -w_sum);
}

}  // namespace isph
