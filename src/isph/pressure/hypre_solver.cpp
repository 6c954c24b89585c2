// hypre's BoomerAMG as preconditioner of BiCGSTAB, behind the LinearSolver interface (notes §8), on this
// process alone (hypre works on the PPE's own compressed rows, without a copy) or over the ranks of a
// distributed run (each rank's rows renumbered by GlobalRows).
#include "isph/pressure/hypre_solver.hpp"

#ifdef ISPH_HAVE_HYPRE

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <memory>

#include "isph/core/errors.hpp"
#include "isph/pressure/hypre_system.hpp"

namespace isph {

namespace {

// Open MPI's start (its PMIx store) makes files of about 4 MiB, and under a smaller file-size limit
// (ulimit -f) MPI_Init aborts the process with a page of PMIx errors: say so first, and what to do.
void refuse_small_file_size_limit() {
  constexpr rlim_t needed = 8 << 20;  // twice what it was seen to need, to spare
  rlimit limit{};
  if (getrlimit(RLIMIT_FSIZE, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY || limit.rlim_cur >= needed)
    return;
  throw InputError(fmt::format(
      "numerics.ppe_solver = \"bicgstab-amg\": MPI cannot start under a file-size limit of {} KiB (ulimit "
      "-f); raise it to {} KiB or more, or choose numerics.ppe_solver = \"bicgstab-ilut\"",
      limit.rlim_cur / 1024, needed / 1024));
}

class HypreBiCGSTAB final : public LinearSolver {
 public:
  HypreBiCGSTAB(double tolerance, int max_iterations, int reuse, AmgSmoother smoother, bool keep_setup_matrix)
      : tolerance_(tolerance),
        max_iterations_(max_iterations),
        max_reuse_(reuse),
        smoother_(smoother),
        keep_setup_matrix_(keep_setup_matrix) {
    refuse_small_file_size_limit();
    ensure_mpi();
  }

  // The distributed run's solve: `rows` numbers the rows of every rank of `comm` (hypre_solver.hpp).
  HypreBiCGSTAB(MPI_Comm comm, const GlobalRows& rows, double tolerance, int max_iterations, int reuse,
                AmgSmoother smoother)
      : HypreBiCGSTAB(tolerance, max_iterations, reuse, smoother, false) {
    comm_ = comm;
    rows_ = &rows;
  }

  SolveReport solve(const CsrMatrix& A, const Vector& b, Vector& x) override {
    return solve_blocks(A, {}, b, x);
  }

  SolveReport solve_blocks(const CsrMatrix& A, const CsrMatrix& halo, const Vector& b, Vector& x) override {
    const int n = A.rows();
    if (over_ranks(b.squaredNorm(), MPI_SUM) == 0.0) {
      x.setZero();
      return {true, 0, 0.0};
    }
    // The whole system's size, this rank's first row and its count of rows.
    const std::array<int, 3> shape = rows_ ? std::array<int, 3>{rows_->total, rows_->first, rows_->count}
                                           : std::array<int, 3>{n, 0, n};
    // A new system, and so a new hierarchy, where any rank's rows changed: the ranks decide together.
    if (!system_ || over_ranks(shape != shape_ ? 1.0 : 0.0, MPI_MAX) > 0.0) {
      system_.reset();
      system_ = std::make_unique<HypreSystem>(comm_, shape[0], shape[1], shape[2]);
      shape_ = shape;
    }
    if (rows_) global_columns(halo, *rows_, halo_global_);
    system_->set_rows(A, halo, halo_global_.data());
    std::copy_n(b.data(), system_->count(), system_->b());

    guess_ = x;
    SolveReport report = run(A, x, !system_->has_hierarchy() || memory_.solves_on_hierarchy >= max_reuse_);
    // A hierarchy that has aged (more iterations than right after its set-up, or no convergence: BiCGSTAB
    // can break down with a stale preconditioner) is rebuilt on this step's matrix and the solve repeated
    // from the same initial guess.
    if (memory_.solves_on_hierarchy > 0 && (!report.converged || report.iterations > memory_.fresh_iterations + 2)) {
      x = guess_;
      report = run(A, x, true);
    }
    if (memory_.solves_on_hierarchy == 0) memory_.fresh_iterations = report.iterations;
    ++memory_.solves_on_hierarchy;
    return report;
  }

  const SolverMemory* memory() const override { return &memory_; }

  // The hierarchy is rebuilt on the matrix it was built on; the next solve puts its own matrix in as the
  // fine level, as it does on a kept hierarchy (hypre_system.hpp). The set-up comes with one solve of that
  // matrix (A x = 1 from x = 0, on every rank), whose result is dropped.
  void restore(const SolverMemory& m) override {
    if (m.hierarchy_matrix.rows() == 0) return;
    const Vector b = Vector::Ones(m.hierarchy_matrix.rows());
    Vector x = Vector::Zero(b.size());
    system_.reset();
    solve(m.hierarchy_matrix, b, x);  // a new system, so a new hierarchy on this matrix
    memory_.solves_on_hierarchy = m.solves_on_hierarchy;
    memory_.fresh_iterations = m.fresh_iterations;
  }

 private:
  SolveReport run(const CsrMatrix& A, Vector& x, bool rebuild) {
    std::copy_n(x.data(), system_->count(), system_->x());
    if (rebuild) {
      system_->rebuild_hierarchy(tolerance_, max_iterations_, smoother_);
      memory_.solves_on_hierarchy = 0;
      if (keep_setup_matrix_) memory_.hierarchy_matrix = A;
    }
    SolveReport report = system_->solve(tolerance_);
    std::copy_n(system_->x(), system_->count(), x.data());
    report.converged = report.converged && over_ranks(x.allFinite() ? 1.0 : 0.0, MPI_MIN) == 1.0;
    return report;
  }
  // A distributed run's sum or extremum of v over the ranks (every rank must decide alike); v itself on one.
  double over_ranks(double v, MPI_Op op) const {
    if (rows_) MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, op, comm_);
    return v;
  }

  double tolerance_;
  int max_iterations_;
  int max_reuse_;  // steps on one AMG hierarchy at the most
  AmgSmoother smoother_;
  bool keep_setup_matrix_;  // for a checkpoint (make_linear_solver)
  std::array<int, 3> shape_{};  // the system's (size, first row, rows) here
  MPI_Comm comm_ = MPI_COMM_SELF;  // this process alone (a distributed run's: all its ranks)
  const GlobalRows* rows_ = nullptr;  // a distributed run's numbering, or none
  std::vector<std::int32_t> halo_global_;  // the global column of each entry of the halo block
  std::unique_ptr<HypreSystem> system_;  // this process's rows, reused while the size stays
  Vector guess_;
  SolverMemory memory_;  // the matrix of the last set-up and the solves on it: what a checkpoint needs
};

}  // namespace

std::unique_ptr<LinearSolver> make_distributed_hypre_solver(MPI_Comm comm, const GlobalRows& rows, double tolerance,
                                                            int max_iterations, int amg_reuse, AmgSmoother smoother) {
  return std::make_unique<HypreBiCGSTAB>(comm, rows, tolerance, max_iterations, amg_reuse, smoother);
}

std::unique_ptr<LinearSolver> make_hypre_solver(double tolerance, int max_iterations, int amg_reuse,
                                                AmgSmoother smoother, bool keep_setup_matrix) {
  return std::make_unique<HypreBiCGSTAB>(tolerance, max_iterations, amg_reuse, smoother, keep_setup_matrix);
}

}  // namespace isph

#else

#include "isph/core/errors.hpp"

namespace isph {
std::unique_ptr<LinearSolver> make_hypre_solver(double, int, int, AmgSmoother, bool) {
  throw InputError(
      "numerics.ppe_solver = \"bicgstab-amg\": this isph was built without hypre (libhypre-dev)");
}
}  // namespace isph

#endif
