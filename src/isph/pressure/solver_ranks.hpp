#pragma once
// The pressure solve on several MPI ranks (only where isph is built with hypre). Rank 0 is the isph run
// itself; ranks 1.. are helper processes it spawns (the isph_pressure_worker executable), which receive
// their block of rows of each step's PPE, take part in hypre's solve and send their part of the solution
// back. Between solves a helper sleeps, so that the run's OpenMP threads have the cores. A watchdog
// (helper_watchdog.hpp) ends the run with status 3 where a helper goes or stalls inside a solve.
#include <mpi.h>

#include <memory>
#include <string>
#include <vector>

#include "isph/pressure/csr_matrix.hpp"
#include "isph/pressure/helper_watchdog.hpp"
#include "isph/pressure/linear_solver.hpp"

namespace isph {

class SolverRanks {
 public:
  // What rank 0 tells a helper (followed by the data it needs).
  enum class Op : int { rows, solve, stop };
  struct Command {
    Op op = Op::stop;
    int n = 0, first = 0, count = 0, entries = 0, rebuild = 0, max_iterations = 0;
    AmgSmoother smoother = AmgSmoother::l1_gauss_seidel;
    double tolerance = 0.0;
  };

  // Spawn ranks - 1 helpers; nullptr (and why in `failure`) where they cannot be started. A helper that
  // stops between solves is a NumericalFailure at the next command sent to it; one that stops inside a
  // solve (see watchdog()) ends the process.
  static std::unique_ptr<SolverRanks> spawn(int ranks, std::string& failure);
  ~SolverRanks();  // stops the helpers
  SolverRanks(const SolverRanks&) = delete;
  SolverRanks& operator=(const SolverRanks&) = delete;

  MPI_Comm comm() const { return comm_; }
  int size() const { return size_; }
  // Rank r holds rows [first_row(r, n), first_row(r + 1, n)).
  int first_row(int rank, int n) const;

  // Every helper's rows and right-hand side.
  void send_rows(const CsrMatrix& A, const Vector& b);
  // Start a solve on every helper from its part of x, after a new hierarchy if `rebuild`.
  void send_solve(const Vector& x, bool rebuild, double tolerance, int max_iterations, AmgSmoother smoother);
  // The helpers' parts of the solution, into x.
  void receive_solution(Vector& x);
  // Whoever calls the members above for one solve holds a HelperWatchdog::Solve of it from before the
  // first to after the last, so that the watchdog knows when rank 0 may be blocked on a helper.
  HelperWatchdog& watchdog() { return *watchdog_; }

 private:
  SolverRanks(MPI_Comm inter, MPI_Comm comm, std::vector<int> wake);
  void receive_pids_and_watch();
  void send_command(const Command& c, int rank);
  MPI_Comm inter_, comm_;
  std::vector<int> wake_;  // per helper rank, the write end of its wake-up pipe
  int size_ = 1;
  bool broken_ = false;  // a helper is gone
  std::unique_ptr<HelperWatchdog> watchdog_;
  std::vector<std::int32_t> rebased_;
};

// The helper's main loop: serves solves until rank 0 says stop (or is gone); returns the exit code.
int serve_pressure_solves(int argc, char** argv);

}  // namespace isph
