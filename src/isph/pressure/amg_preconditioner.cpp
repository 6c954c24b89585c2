#include "isph/pressure/amg_preconditioner.hpp"

#include <algorithm>

#include "isph/core/errors.hpp"

#ifdef ISPH_HAVE_HYPRE
#include "isph/pressure/hypre_system.hpp"
#endif

namespace isph {

#ifdef ISPH_HAVE_HYPRE

AmgPreconditioner::AmgPreconditioner() = default;
AmgPreconditioner::~AmgPreconditioner() = default;

void AmgPreconditioner::build(const CsrMatrix& A) {
  const int n = A.rows();
  if (!system_ || n != size_) {
    system_.reset();
    system_ = std::make_unique<HypreSystem>(MPI_COMM_SELF, n, 0, n);
    size_ = n;
  }
  system_->set_rows({A.row_start.data(), A.column.data(), A.value.data()});
  system_->rebuild_hierarchy(0.0, 1, AmgSmoother::symmetric_gauss_seidel);
}

void AmgPreconditioner::apply(const double* r, double* z) {
  std::copy_n(r, size_, system_->b());
  system_->precondition();
  std::copy_n(system_->x(), size_, z);
}

#else

// Without hypre the class exists so that callers compile; building it is refused.
class HypreSystem {};
AmgPreconditioner::AmgPreconditioner() = default;
AmgPreconditioner::~AmgPreconditioner() = default;
void AmgPreconditioner::build(const CsrMatrix&) {
  throw InputError("numerics.viscous_preconditioner = \"amg\" needs hypre, and isph was built without it: "
                   "choose \"jacobi\"");
}
void AmgPreconditioner::apply(const double*, double*) {}

#endif

}  // namespace isph
