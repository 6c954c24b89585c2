#pragma once
// One BoomerAMG V-cycle (hypre) on a matrix of this process alone: the preconditioner of a Krylov solve that
// isph runs itself, the implicit viscous step's (stepping/implicit_viscosity.hpp). The hierarchy is built
// anew by each build(), so nothing carries over from one step to the next.
#include <memory>

#include "isph/pressure/csr_matrix.hpp"

namespace isph {

class HypreSystem;

class AmgPreconditioner {
 public:
  AmgPreconditioner();
  ~AmgPreconditioner();
  AmgPreconditioner(const AmgPreconditioner&) = delete;
  AmgPreconditioner& operator=(const AmgPreconditioner&) = delete;

  // A hierarchy on A, which must stay unchanged while apply() is used (hypre reads it in place). Throws
  // InputError if isph was built without hypre.
  void build(const CsrMatrix& A);
  // z = M^{-1} r, both of A's size.
  void apply(const double* r, double* z);

 private:
  std::unique_ptr<HypreSystem> system_;
  int size_ = 0;
};

}  // namespace isph
