#pragma once
// One BoomerAMG V-cycle (hypre) on an assembled matrix: the preconditioner of a Krylov solve that isph runs
// itself, the implicit viscous step's (stepping/implicit_viscosity.hpp). On this process, or over the ranks
// of a distributed run, whose rows a rank gives with columns in its local numbering (own particles and
// copies, `components` unknowns each) and which the rank's exchange numbers over the ranks
// (hypre_solver.hpp, make_distributed_amg_preconditioner). The hierarchy is built anew by each build(), so
// nothing carries over from one step to the next.
#include <memory>

#include "isph/pressure/csr_matrix.hpp"

namespace isph {

class AmgPreconditioner {
 public:
  virtual ~AmgPreconditioner() = default;
  // A hierarchy on A, which must stay unchanged while apply() is used (on one process hypre reads it in
  // place). Throws InputError if isph was built without hypre. Every rank calls it together.
  virtual void build(const CsrMatrix& A) = 0;
  // z = M^{-1} r, both of A's rows.
  virtual void apply(const double* r, double* z) = 0;
};

// On this process alone.
std::unique_ptr<AmgPreconditioner> make_amg_preconditioner();

}  // namespace isph
