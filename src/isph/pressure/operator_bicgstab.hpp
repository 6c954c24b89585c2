#pragma once
// BiCGSTAB on an operator that is never assembled (the implicit viscous step's, stepping/implicit_viscosity.hpp):
// Eigen's algorithm on this process alone, or hypre's generic BiCGSTAB over the ranks of a distributed run
// (hypre_solver.hpp), whose inner products are sums over the ranks. The operator and the preconditioner act on
// this rank's unknowns; what they read of other ranks' unknowns they fetch themselves (the halo's copies).
#include <functional>
#include <memory>

#include "isph/pressure/linear_solver.hpp"

namespace isph {

class OperatorBiCGSTAB {
 public:
  // out = the operator, or the preconditioner's inverse, applied to in: both of this rank's unknowns.
  using Apply = std::function<void(const double* in, double* out)>;
  virtual ~OperatorBiCGSTAB() = default;
  // A x = b to the relative residual |b - A x| / |b| of the tolerance, preconditioned by M (z = M^{-1} r);
  // x: in, the starting guess; out, the solution. Every rank calls it together.
  virtual SolveReport solve(const Apply& A, const Apply& M, const Vector& b, Vector& x) = 0;
};

// Eigen's BiCGSTAB, on this process (its OpenMP threads are the operator's).
std::unique_ptr<OperatorBiCGSTAB> make_operator_bicgstab(double tolerance, int max_iterations);

}  // namespace isph
