#pragma once
// Rank 0's watch over the helper ranks of a pressure solve (solver_ranks.hpp): a thread that sleeps in
// poll() on the write ends of the helpers' wake-up pipes, which report an error the moment a helper's
// process is gone, and that times the solves. A helper that goes while rank 0 waits on it inside a solve
// leaves rank 0 blocked in an MPI call for ever, and nothing can unwind a thread out of one; so then, and
// when a solve takes far longer than any before it (a helper that hangs), the watchdog writes one line
// "isph: run failed: ..." on stderr, ends the other helpers and ends the process with status 3 (_exit: the
// run's files are as the last completed step left them, since rank 0 writes none inside a solve). A helper
// that goes between solves is only recorded: the next command to it is a NumericalFailure, which the run
// loop handles as any other (summary.json marked failed).
#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace isph {

class HelperWatchdog {
 public:
  struct Helper {
    int rank;
    pid_t pid;
    int pipe;  // the write end of its wake-up pipe (rank 0 keeps it open)
  };
  // How long the watchdog waits for rank 0 to leave a solve by itself once a helper is gone, and the
  // longest a solve may take: stall_factor times the longest so far, and never less than stall_floor or
  // stall_per_row per row of the system (the first solve has no longest).
  struct Bounds {
    std::chrono::duration<double> grace{2.0};
    std::chrono::duration<double> stall_floor{120.0};
    std::chrono::duration<double> stall_per_row{20e-6};
    double stall_factor = 20.0;
  };

  explicit HelperWatchdog(std::vector<Helper> helpers) : HelperWatchdog(std::move(helpers), Bounds{}) {}
  HelperWatchdog(std::vector<Helper> helpers, Bounds bounds);
  ~HelperWatchdog();  // stops watching (before rank 0 stops the helpers)
  HelperWatchdog(const HelperWatchdog&) = delete;
  HelperWatchdog& operator=(const HelperWatchdog&) = delete;

  // The rank of a helper found gone; 0 while all are there.
  int gone() const;

  // While one lives, rank 0 is inside a solve of `rows` rows with the helpers.
  class Solve {
   public:
    Solve(HelperWatchdog& watchdog, long long rows);
    ~Solve();
    Solve(const Solve&) = delete;
    Solve& operator=(const Solve&) = delete;

   private:
    HelperWatchdog& watchdog_;
  };

 private:
  using Clock = std::chrono::steady_clock;
  void watch();
  void helper_gone(const Helper& h);
  [[noreturn]] void end_run(const std::string& cause, int spare_rank);

  std::vector<Helper> helpers_;
  Bounds bounds_;
  int stop_[2] = {-1, -1};  // a pipe whose write end the destructor closes to wake the thread
  mutable std::mutex mutex_;
  std::condition_variable solve_left_;
  int gone_ = 0;
  bool in_solve_ = false;
  long long rows_ = 0;
  Clock::time_point solve_start_;
  std::chrono::duration<double> longest_{0.0};
  std::thread thread_;
};

}  // namespace isph
