#include "isph/pressure/amg_preconditioner.hpp"

#include <algorithm>

#include "isph/core/errors.hpp"

#ifdef ISPH_HAVE_HYPRE
#include "isph/pressure/hypre_solver.hpp"
#include "isph/pressure/hypre_system.hpp"
#endif

namespace isph {

#ifdef ISPH_HAVE_HYPRE

namespace {

// The rows' block over the ranks: on one process all of them, hypre reading them in place; over the ranks of
// `comm` the rank's, split into its own and halo blocks (a copy), the halo's columns renumbered by `rows`
// (the unknown m of particle p is column components p + m, globally components row(p) + m).
class HypreAmg final : public AmgPreconditioner {
 public:
  HypreAmg() = default;
  HypreAmg(MPI_Comm comm, const GlobalRows& rows, int components)
      : comm_(comm), rows_(&rows), components_(components) {}

  void build(const CsrMatrix& A) override {
    const int n = A.rows();
    const RowShape shape = rows_ ? RowShape{components_ * rows_->total, components_ * rows_->first, n}
                                 : RowShape{n, 0, n};
    if (!system_ || shape != shape_) {
      system_.reset();
      system_ = std::make_unique<HypreSystem>(comm_, shape.total, shape.first, shape.count);
      shape_ = shape;
    }
    if (!rows_) {
      system_->set_rows(A, {}, nullptr);
    } else {  // the rows in their own and halo blocks, the halo's columns as global ones
      split_at_halo(A, own_, halo_);
      global_columns(halo_, *rows_, halo_global_, components_);
      system_->set_rows(own_, halo_, halo_global_.data());
    }
    system_->rebuild_hierarchy(0.0, 1, AmgSmoother::symmetric_gauss_seidel);
  }

  void apply(const double* r, double* z) override {
    std::copy_n(r, shape_.count, system_->b());
    system_->precondition();
    std::copy_n(system_->x(), shape_.count, z);
  }

 private:
  struct RowShape {
    int total = 0, first = 0, count = 0;
    bool operator==(const RowShape&) const = default;
  };
  MPI_Comm comm_ = MPI_COMM_SELF;
  const GlobalRows* rows_ = nullptr;  // a distributed run's numbering (its exchange's), or none
  int components_ = 1;
  RowShape shape_;
  CsrMatrix own_, halo_;  // a distributed run's rows, split
  std::vector<std::int32_t> halo_global_;
  std::unique_ptr<HypreSystem> system_;
};

}  // namespace

std::unique_ptr<AmgPreconditioner> make_amg_preconditioner() { return std::make_unique<HypreAmg>(); }

std::unique_ptr<AmgPreconditioner> make_distributed_amg_preconditioner(MPI_Comm comm, const GlobalRows& rows,
                                                                       int components) {
  return std::make_unique<HypreAmg>(comm, rows, components);
}

#else

namespace {
// Without hypre the preconditioner exists so that callers compile; building it is refused.
class NoAmg final : public AmgPreconditioner {
 public:
  void build(const CsrMatrix&) override {
    throw InputError("numerics.viscous_preconditioner = \"amg\" needs hypre, and isph was built without it: "
                     "choose \"jacobi\"");
  }
  void apply(const double*, double*) override {}
};
}  // namespace

std::unique_ptr<AmgPreconditioner> make_amg_preconditioner() { return std::make_unique<NoAmg>(); }

#endif

}  // namespace isph
