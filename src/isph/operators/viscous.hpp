#pragma once
// The viscous term div tau of Eq. (2)-(3) in its two forms (notes §4).
#include <cstdint>
#include <vector>

#include "isph/model/numerics.hpp"
#include "isph/operators/operators.hpp"

namespace isph {

// Stress tau = mu (G + G^T), Eq. (3), from the velocity gradient G seen at point j (images: G' = S G R).
inline Mat2 stress_at(const Neighbourhood& nb, const std::vector<Mat2>& G, const std::vector<double>& mu,
                      std::int32_t j) {
  const Mat2 g = nb.points.gradient_at(G, j);
  return mu[nb.points.parent[j]] * (g + g.transpose());
}

// Nested form: corrected divergence of tau, each row of tau a vector field; G holds grad u of every real
// particle (first pass), this is the second pass.
inline Vec2 nested_viscous_divergence(const Neighbourhood& nb, const Correction& c, const std::vector<Mat2>& G,
                                      const std::vector<double>& mu, std::size_t i) {
  const auto self = static_cast<std::int32_t>(i);
  const Mat2 tau_i = stress_at(nb, G, mu, self);
  Mat2 Bx, By;  // B_m^{kl} = sum_j V_j (tau_j - tau_i)^{mk} dW/dx^l for rows m = x, y
  for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
    const auto j = nb.list.index[k];
    const Mat2 dtau = stress_at(nb, G, mu, j) - tau_i;
    const double v = nb.volume(j);
    Bx += v * Mat2::outer({dtau.xx, dtau.xy}, nb.list.gradW[k]);
    By += v * Mat2::outer({dtau.yx, dtau.yy}, nb.list.gradW[k]);
  }
  const Mat2& ainv = c.a_inverse[i];
  return {(Bx * ainv).trace(), (By * ainv).trace()};
}

// Pair viscosity of the pairwise form: harmonic mean for WHM, arithmetic for WAM.
inline double pair_viscosity(Blending blending, double mu_i, double mu_j) {
  return blending == Blending::harmonic ? 2.0 * mu_i * mu_j / (mu_i + mu_j) : 0.5 * (mu_i + mu_j);
}

// Pairwise form (Eq. 19-20 style): sum_j w_ij mu_ij (u_i - u_j); drops the grad u^T term.
inline Vec2 pairwise_viscous_term(const Neighbourhood& nb, const Correction& c, const std::vector<Vec2>& u,
                                  const std::vector<double>& mu, Blending blending, double eta2,
                                  std::size_t i) {
  return vector_laplacian(nb, c, u, i, eta2,
                          [&](std::int32_t p) { return pair_viscosity(blending, mu[i], mu[p]); });
}

// The viscous term div tau of every real particle for the velocity field u, in the chosen form; G is the
// workspace of the nested form's first pass (grad u).
//
// The wall band: the rows whose support meets a mirror image (a wall's, not a periodic copy). Up to the
// walls the nested form has growing modes there (the images' G' = S G R and the half-empty corrective
// tensor), so by default those rows take the pairwise form, which is dissipative; with it every eigenvalue
// of the operator is <= 0 (ViscousSpectrum.*, docs/decisions.md).
struct ViscousTerm {
  ViscousTerm(ViscousOperator form_, Blending blending_, double eta2_, WallBand band_form_ = WallBand::pairwise)
      : form(form_), blending(blending_), eta2(eta2_), band_form(band_form_) {}

  ViscousOperator form;
  Blending blending;  // picks the pair viscosity of the pairwise form
  double eta2;        // of Eq. (20)
  WallBand band_form;

  // Mark the rows of the wall band for this step's neighbour lists (before apply).
  void find_wall_band(const Neighbourhood& nb);

  void apply(const Neighbourhood& nb, const Correction& c, const std::vector<Vec2>& u,
             const std::vector<double>& mu, std::vector<Mat2>& G, std::vector<Vec2>& div_tau) const;
  // An estimate of -d(div tau)_i/du_i, the same for both components: the pairwise form's own diagonal,
  // with a wall image of i itself (u' = S u_i) folded in. The preconditioner of the implicit update.
  double diagonal(const Neighbourhood& nb, const Correction& c, const std::vector<double>& mu,
                  std::size_t i) const;

 private:
  std::vector<std::uint8_t> in_wall_band_;  // per real particle; empty: no band
};

}  // namespace isph
