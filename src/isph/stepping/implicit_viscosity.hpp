#pragma once
// Backward Euler of the viscous term (notes §10): (I - s V) u* = u^n + dt f, with s_i = dt / (rho_i Re) and V
// the case's viscous term (nested or pairwise), which is linear in u (a wall image carries S u). V is never
// assembled: BiCGSTAB applies it, two or four particle sweeps per product, with a diagonal preconditioner.
// Stable at any step for a dissipative V, so the viscous limit no longer sets the step.
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "isph/core/vec2.hpp"

namespace isph {

struct ViscousSolveReport {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  // relative residual |b - (I - s V) u| / |b|
};

class ImplicitViscosity {
 public:
  // div_tau = V(u) at every real particle.
  using Term = std::function<void(const std::vector<Vec2>& u, std::vector<Vec2>& div_tau)>;

  ImplicitViscosity(double tolerance, int max_iterations) : tolerance_(tolerance), max_iterations_(max_iterations) {}

  // scale: s_i; diagonal: an estimate of -dV_i/du_i (both components). u: in, the starting guess; out, u*.
  ViscousSolveReport solve(const Term& V, const std::vector<double>& scale, const std::vector<double>& diagonal,
                           const std::vector<Vec2>& b, std::vector<Vec2>& u);

 private:
  double tolerance_;
  int max_iterations_;
  std::vector<Vec2> in_, out_;  // V's argument and value, reused between products
  Eigen::VectorXd b_, x_, inverse_diagonal_;
};

}  // namespace isph
