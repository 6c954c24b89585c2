#include "isph/stepping/implicit_viscosity.hpp"

#include <Eigen/IterativeLinearSolvers>

#include "isph/core/parallel.hpp"

namespace isph {

namespace {

// Unknowns interleaved: (u_0x, u_0y, u_1x, ...).
void to_vector(const std::vector<Vec2>& field, Eigen::VectorXd& v) {
  v.resize(2 * static_cast<Eigen::Index>(field.size()));
  for_each_particle(field.size(), [&](std::size_t i) {
    v[2 * i] = field[i].x;
    v[2 * i + 1] = field[i].y;
  });
}

// The operator I - s V as Eigen's BiCGSTAB sees it: cols() and a product with a vector.
struct BackwardEulerOperator {
  const ImplicitViscosity::Term& V;
  const std::vector<double>& scale;
  std::vector<Vec2>& in;
  std::vector<Vec2>& out;

  Eigen::Index cols() const { return 2 * static_cast<Eigen::Index>(scale.size()); }
  Eigen::VectorXd operator*(const Eigen::VectorXd& x) const {
    for_each_particle(scale.size(), [&](std::size_t i) { in[i] = {x[2 * i], x[2 * i + 1]}; });
    V(in, out);
    Eigen::VectorXd y(x.size());
    for_each_particle(scale.size(), [&](std::size_t i) {
      y[2 * i] = x[2 * i] - scale[i] * out[i].x;
      y[2 * i + 1] = x[2 * i + 1] - scale[i] * out[i].y;
    });
    return y;
  }
};

// Jacobi: the inverse of 1 + s_i d_i, the diagonal of I - s V.
struct DiagonalPreconditioner {
  const Eigen::VectorXd& inverse;
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const { return inverse.cwiseProduct(r); }
};

}  // namespace

ViscousSolveReport ImplicitViscosity::solve(const Term& V, const std::vector<double>& scale,
                                            const std::vector<double>& diagonal, const std::vector<Vec2>& b,
                                            std::vector<Vec2>& u) {
  const std::size_t n = scale.size();
  in_.resize(n);
  out_.resize(n);
  to_vector(b, b_);
  to_vector(u, x_);
  inverse_diagonal_.resize(2 * static_cast<Eigen::Index>(n));
  for_each_particle(n, [&](std::size_t i) {
    inverse_diagonal_[2 * i] = inverse_diagonal_[2 * i + 1] = 1.0 / (1.0 + scale[i] * std::max(diagonal[i], 0.0));
  });
  const BackwardEulerOperator A{V, scale, in_, out_};
  Eigen::Index iterations = max_iterations_;
  double residual = tolerance_;
  // Eigen's BiCGSTAB, the algorithm of Eigen::BiCGSTAB, called on an operator that is not a matrix.
  const bool ok = Eigen::internal::bicgstab(A, b_, x_, DiagonalPreconditioner{inverse_diagonal_}, iterations,
                                            residual);
  for_each_particle(n, [&](std::size_t i) { u[i] = {x_[2 * i], x_[2 * i + 1]}; });
  return {ok && residual <= tolerance_, static_cast<int>(iterations), residual};
}

}  // namespace isph
