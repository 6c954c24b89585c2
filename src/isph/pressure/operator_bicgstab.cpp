#include "isph/pressure/operator_bicgstab.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <cmath>

#ifdef ISPH_HAVE_HYPRE
#include <_hypre_parcsr_ls.h>  // hypre's Krylov interface (krylov.h) and its ParVector functions

#include <vector>

#include "isph/pressure/hypre_solver.hpp"
#include "isph/pressure/hypre_system.hpp"
#endif

namespace isph {

namespace {

// The operator and the preconditioner as Eigen's BiCGSTAB sees them: cols() and a product with a vector,
// and solve().
struct EigenOperator {
  const OperatorBiCGSTAB::Apply& A;
  Eigen::Index size;
  Eigen::Index cols() const { return size; }
  Vector operator*(const Vector& x) const {
    Vector y(x.size());
    A(x.data(), y.data());
    return y;
  }
};
struct EigenPreconditioner {
  const OperatorBiCGSTAB::Apply& M;
  Vector solve(const Vector& r) const {
    Vector z(r.size());
    M(r.data(), z.data());
    return z;
  }
};

class EigenOperatorBiCGSTAB final : public OperatorBiCGSTAB {
 public:
  EigenOperatorBiCGSTAB(double tolerance, int max_iterations)
      : tolerance_(tolerance), max_iterations_(max_iterations) {}
  SolveReport solve(const Apply& A, const Apply& M, const Vector& b, Vector& x) override {
    Eigen::Index iterations = max_iterations_;
    double residual = tolerance_;
    // Eigen's BiCGSTAB, the algorithm of Eigen::BiCGSTAB, called on an operator that is not a matrix.
    const bool ok = Eigen::internal::bicgstab(EigenOperator{A, b.size()}, b, x, EigenPreconditioner{M},
                                              iterations, residual);
    return {ok && residual <= tolerance_, static_cast<int>(iterations), residual};
  }

 private:
  double tolerance_;
  int max_iterations_;
};

#ifdef ISPH_HAVE_HYPRE

// What hypre's generic BiCGSTAB takes for its matrix (void *A): the operator, the preconditioner, and the
// communicator of the ranks.
struct HypreOperator {
  MPI_Comm comm;
  const OperatorBiCGSTAB::Apply* A;
  const OperatorBiCGSTAB::Apply* M;
  std::vector<double>* product;  // A x, before y = alpha A x + beta y
};

double* data_of(void* v) { return hypre_VectorData(hypre_ParVectorLocalVector(static_cast<hypre_ParVector*>(v))); }
HYPRE_Int size_of(void* v) { return hypre_VectorSize(hypre_ParVectorLocalVector(static_cast<hypre_ParVector*>(v))); }

// The matrix-vector functions of hypre's Krylov interface (krylov.h) on HypreOperator; the vector functions
// are hypre's own on ParVectors.
void* no_matvec_data(void*, void*) { return nullptr; }
HYPRE_Int no_matvec_destroy(void*) { return 0; }
HYPRE_Int operator_product(void*, HYPRE_Complex alpha, void* A, void* x, HYPRE_Complex beta, void* y) {
  const auto& op = *static_cast<HypreOperator*>(A);
  std::vector<double>& Ax = *op.product;
  const HYPRE_Int n = size_of(y);
  Ax.resize(static_cast<std::size_t>(n));
  (*op.A)(data_of(x), Ax.data());
  double* out = data_of(y);
  for (HYPRE_Int i = 0; i < n; ++i) out[i] = alpha * Ax[static_cast<std::size_t>(i)] + (beta == 0.0 ? 0.0 : beta * out[i]);
  return 0;
}
HYPRE_Int communicator_of(void* A, HYPRE_Int* rank, HYPRE_Int* ranks) {
  const MPI_Comm comm = static_cast<HypreOperator*>(A)->comm;
  MPI_Comm_rank(comm, rank);
  MPI_Comm_size(comm, ranks);
  return 0;
}
HYPRE_Int no_preconditioner_setup(void*, void*, void*, void*) { return 0; }
HYPRE_Int preconditioner(void*, void* A, void* r, void* z) {
  (*static_cast<HypreOperator*>(A)->M)(data_of(r), data_of(z));
  return 0;
}

class HypreOperatorBiCGSTAB final : public OperatorBiCGSTAB {
 public:
  HypreOperatorBiCGSTAB(MPI_Comm comm, double tolerance, int max_iterations)
      : comm_(comm), tolerance_(tolerance), max_iterations_(max_iterations) {
    ensure_mpi();
  }
  ~HypreOperatorBiCGSTAB() override { release(); }
  HypreOperatorBiCGSTAB(const HypreOperatorBiCGSTAB&) = delete;
  HypreOperatorBiCGSTAB& operator=(const HypreOperatorBiCGSTAB&) = delete;

  SolveReport solve(const Apply& A, const Apply& M, const Vector& b, Vector& x) override {
    // This rank's unknowns are [first, first + count) of all ranks' (hypre's partition of its vectors).
    const auto [first, count, total] = rank_block(comm_, b.size(), "the implicit viscous solve");
    // Its work vectors have the partition of the first solve: a new one where any rank's count changed.
    int changed = !solver_ || first != first_ || count != count_ ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &changed, 1, MPI_INT, MPI_MAX, comm_);
    if (changed) start(first, count, total);
    std::copy_n(b.data(), count, data_of(b_));
    std::copy_n(x.data(), count, data_of(x_));
    HypreOperator op{comm_, &A, &M, &product_};
    auto* matrix = reinterpret_cast<HYPRE_Matrix>(&op);
    auto *rhs = reinterpret_cast<HYPRE_Vector>(b_), *solution = reinterpret_cast<HYPRE_Vector>(x_);
    HYPRE_BiCGSTABSetup(solver_, matrix, rhs, solution);
    const HYPRE_Int status = HYPRE_BiCGSTABSolve(solver_, matrix, rhs, solution);
    HYPRE_Int iterations = 0;
    double residual = 0.0;
    HYPRE_BiCGSTABGetNumIterations(solver_, &iterations);
    HYPRE_BiCGSTABGetFinalRelativeResidualNorm(solver_, &residual);
    HYPRE_ClearAllErrors();
    std::copy_n(data_of(x_), count, x.data());
    int finite = x.allFinite() ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &finite, 1, MPI_INT, MPI_MIN, comm_);
    return {status == 0 && finite == 1 && residual <= tolerance_, static_cast<int>(iterations), residual};
  }

 private:
  void start(long long first, long long count, long long total) {
    release();
    HYPRE_BigInt starts[2] = {static_cast<HYPRE_BigInt>(first), static_cast<HYPRE_BigInt>(first + count)};
    b_ = hypre_ParVectorCreate(comm_, static_cast<HYPRE_BigInt>(total), starts);
    x_ = hypre_ParVectorCreate(comm_, static_cast<HYPRE_BigInt>(total), starts);
    hypre_ParVectorInitialize(b_);
    hypre_ParVectorInitialize(x_);
    hypre_BiCGSTABFunctions* functions = hypre_BiCGSTABFunctionsCreate(
        hypre_ParKrylovCreateVector, hypre_ParKrylovDestroyVector, no_matvec_data, operator_product,
        no_matvec_destroy, hypre_ParKrylovInnerProd, hypre_ParKrylovCopyVector, hypre_ParKrylovClearVector,
        hypre_ParKrylovScaleVector, hypre_ParKrylovAxpy, communicator_of, no_preconditioner_setup, preconditioner);
    solver_ = static_cast<HYPRE_Solver>(hypre_BiCGSTABCreate(functions));
    HYPRE_BiCGSTABSetTol(solver_, tolerance_);
    HYPRE_BiCGSTABSetMaxIter(solver_, max_iterations_);
    first_ = first;
    count_ = count;
  }
  void release() {
    if (mpi_finalised()) return;  // no hypre object may be destroyed after MPI_Finalize (hypre_system.hpp)
    if (solver_) HYPRE_BiCGSTABDestroy(solver_);
    if (b_) hypre_ParVectorDestroy(b_);
    if (x_) hypre_ParVectorDestroy(x_);
    solver_ = nullptr;
    b_ = x_ = nullptr;
  }

  MPI_Comm comm_;
  double tolerance_;
  int max_iterations_;
  long long first_ = -1, count_ = -1;
  HYPRE_Solver solver_ = nullptr;
  hypre_ParVector *b_ = nullptr, *x_ = nullptr;
  std::vector<double> product_;
};

#endif  // ISPH_HAVE_HYPRE

}  // namespace

std::unique_ptr<OperatorBiCGSTAB> make_operator_bicgstab(double tolerance, int max_iterations) {
  return std::make_unique<EigenOperatorBiCGSTAB>(tolerance, max_iterations);
}

#ifdef ISPH_HAVE_HYPRE
std::unique_ptr<OperatorBiCGSTAB> make_distributed_operator_bicgstab(MPI_Comm comm, double tolerance,
                                                                     int max_iterations) {
  return std::make_unique<HypreOperatorBiCGSTAB>(comm, tolerance, max_iterations);
}
#endif

}  // namespace isph
