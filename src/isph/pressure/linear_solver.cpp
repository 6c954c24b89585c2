#include "isph/pressure/linear_solver.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <limits>

#include "isph/pressure/hypre_solver.hpp"

namespace isph {

namespace {

template <class Preconditioner>
class EigenBiCGSTAB final : public LinearSolver {
 public:
  EigenBiCGSTAB(double tolerance, int max_iterations) {
    solver_.setTolerance(tolerance);
    solver_.setMaxIterations(max_iterations);
  }
  SolveReport solve(const SparseMatrix& A, const Vector& b, Vector& x) override {
    solver_.compute(A);
    if (solver_.info() != Eigen::Success) return {false, 0, std::numeric_limits<double>::quiet_NaN()};
    x = solver_.solveWithGuess(b, x);
    const double bnorm = b.norm();
    const double residual = bnorm > 0.0 ? (b - A * x).norm() / bnorm : 0.0;
    return {solver_.info() == Eigen::Success && x.allFinite(), static_cast<int>(solver_.iterations()), residual};
  }

 private:
  Eigen::BiCGSTAB<SparseMatrix, Preconditioner> solver_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind, double tolerance, int max_iterations,
                                                 int amg_reuse) {
  switch (kind) {
    case LinearSolverKind::bicgstab_jacobi:
      return std::make_unique<EigenBiCGSTAB<Eigen::DiagonalPreconditioner<double>>>(tolerance, max_iterations);
    case LinearSolverKind::bicgstab_amg:
      return make_hypre_solver(tolerance, max_iterations, amg_reuse);
    case LinearSolverKind::bicgstab_ilut:
      break;
  }
  return std::make_unique<EigenBiCGSTAB<Eigen::IncompleteLUT<double, std::int32_t>>>(tolerance, max_iterations);
}

}  // namespace isph
