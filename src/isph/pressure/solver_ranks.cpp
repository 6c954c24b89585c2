// Built only with hypre (see CMakeLists.txt).
#ifdef ISPH_HAVE_HYPRE
#include "isph/pressure/solver_ranks.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <thread>

#include "isph/core/errors.hpp"
#include "isph/pressure/hypre_system.hpp"

namespace isph {

namespace {

using Op = SolverRanks::Op;
using Command = SolverRanks::Command;
enum Tag : int { command_tag = 1, row_start_tag, column_tag, value_tag, b_tag, x_tag, pid_tag };

// A helper waits for rank 0's next command in a blocking read of a named pipe, which costs no CPU (MPI's
// own receive polls a core at full speed, and even a sleeping poll slows the run's OpenMP sweeps): rank 0
// writes one byte to the helper's pipe before each command, and its exit closes the pipe.
std::string wake_pipe(pid_t rank0, int rank) {
  return "/tmp/isph-" + std::to_string(rank0) + "-rank" + std::to_string(rank);
}

// Rank 0's end of a helper's pipe, once the helper has opened the other end (within 30 s). Not inherited by
// what rank 0 starts (the plots), so that a helper still sees rank 0's end close when it ends.
int open_wake_pipe(const std::string& path) {
  for (int tries = 0; tries < 30000; ++tries) {
    const int fd = open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd >= 0) {
      fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK);
      return fd;
    }
    if (errno != ENXIO) break;  // ENXIO: no reader yet
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return -1;
}

Command wait_for_command(MPI_Comm comm, int wake) {
  char byte = 0;
  if (read(wake, &byte, 1) != 1) std::_Exit(1);  // rank 0 is gone
  Command c;
  MPI_Recv(&c, sizeof c, MPI_BYTE, 0, command_tag, comm, MPI_STATUS_IGNORE);
  return c;
}

}  // namespace

void SolverRanks::send_command(const Command& c, int rank) {
  const char byte = 1;
  const int gone = watchdog_ ? watchdog_->gone() : 0;
  if (gone != 0 || write(wake_[static_cast<std::size_t>(rank)], &byte, 1) != 1) {  // no reader: it is gone
    broken_ = true;
    throw NumericalFailure("the helper rank " + std::to_string(gone != 0 ? gone : rank) +
                           " of the pressure solve has stopped");
  }
  MPI_Send(&c, sizeof c, MPI_BYTE, rank, command_tag, comm_);
}

std::unique_ptr<SolverRanks> SolverRanks::spawn(int ranks, std::string& failure) {
  if (access(ISPH_PRESSURE_WORKER, X_OK) != 0) {  // Open MPI's spawn waits for ever on a missing program
    failure = std::string(ISPH_PRESSURE_WORKER) + " is missing (build the target isph_pressure_worker)";
    return nullptr;
  }
  ensure_mpi();
  std::signal(SIGPIPE, SIG_IGN);  // a helper that is gone shows as a failed write, not a killed run
  const pid_t pid = getpid();
  for (int r = 1; r < ranks; ++r) {
    unlink(wake_pipe(pid, r).c_str());
    if (mkfifo(wake_pipe(pid, r).c_str(), 0600) != 0) {
      failure = wake_pipe(pid, r) + ": cannot make the pipe";
      return nullptr;
    }
  }
  MPI_Comm_set_errhandler(MPI_COMM_SELF, MPI_ERRORS_RETURN);
  std::string pid_text = std::to_string(pid);
  char* argv[] = {pid_text.data(), nullptr};
  MPI_Info info;  // the helpers are not bound to a core: they share the cores with the run's threads
  MPI_Info_create(&info);
  MPI_Info_set(info, "bind_to", "none");
  std::vector<int> errors(static_cast<std::size_t>(ranks - 1));
  MPI_Comm inter;
  const int status =
      MPI_Comm_spawn(ISPH_PRESSURE_WORKER, argv, ranks - 1, info, 0, MPI_COMM_SELF, &inter, errors.data());
  MPI_Info_free(&info);
  if (status != MPI_SUCCESS) {
    char message[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(status, message, &length);
    failure =
        std::string(ISPH_PRESSURE_WORKER) + ": " + std::string(message, static_cast<std::size_t>(length));
    for (int r = 1; r < ranks; ++r) unlink(wake_pipe(pid, r).c_str());
    return nullptr;
  }
  MPI_Comm comm;
  MPI_Intercomm_merge(inter, 0, &comm);
  std::vector<int> wake(static_cast<std::size_t>(ranks), -1);
  for (int r = 1; r < ranks; ++r) {
    wake[static_cast<std::size_t>(r)] = open_wake_pipe(wake_pipe(pid, r));
    unlink(wake_pipe(pid, r).c_str());
  }
  auto solver_ranks = std::unique_ptr<SolverRanks>(new SolverRanks(inter, comm, std::move(wake)));
  if (std::find(solver_ranks->wake_.begin() + 1, solver_ranks->wake_.end(), -1) !=
      solver_ranks->wake_.end()) {
    solver_ranks->broken_ = true;  // started but never connected: left to end with this process
    failure = "a helper started but did not open its pipe within 30 s";
    return nullptr;
  }
  solver_ranks->receive_pids_and_watch();
  return solver_ranks;
}

// Each helper sends its process id once it is connected (serve_pressure_solves), for the watchdog's
// messages and for ending the others where one is gone.
void SolverRanks::receive_pids_and_watch() {
  std::vector<HelperWatchdog::Helper> helpers;
  for (int r = 1; r < size_; ++r) {
    int pid = 0;
    MPI_Recv(&pid, 1, MPI_INT, r, pid_tag, comm_, MPI_STATUS_IGNORE);
    helpers.push_back({r, static_cast<pid_t>(pid), wake_[static_cast<std::size_t>(r)]});
  }
  watchdog_ = std::make_unique<HelperWatchdog>(std::move(helpers));
}

SolverRanks::SolverRanks(MPI_Comm inter, MPI_Comm comm, std::vector<int> wake)
    : inter_(inter), comm_(comm), wake_(std::move(wake)) {
  MPI_Comm_size(comm_, &size_);
}

SolverRanks::~SolverRanks() {
  watchdog_.reset();  // the helpers' ends of their pipes close as they stop
  if (mpi_finalised()) return;
  for (int r = 1; r < size_; ++r) {
    try {
      if (!broken_ && wake_[static_cast<std::size_t>(r)] >= 0) send_command(Command{}, r);
    } catch (const NumericalFailure&) {
    }
    if (wake_[static_cast<std::size_t>(r)] >= 0) close(wake_[static_cast<std::size_t>(r)]);
  }
  if (broken_) return;  // a disconnect would wait for the helper that is gone
  MPI_Comm_free(&comm_);
  MPI_Comm_disconnect(&inter_);
}

int SolverRanks::first_row(int rank, int n) const {
  return static_cast<int>(static_cast<std::int64_t>(n) * rank / size_);
}

void SolverRanks::send_rows(const CsrMatrix& A, const Vector& b) {
  const int n = A.rows();
  for (int r = 1; r < size_; ++r) {
    const int first = first_row(r, n), count = first_row(r + 1, n) - first;
    const std::int32_t start = A.row_start[first];
    rebased_.resize(static_cast<std::size_t>(count) + 1);
    for (int i = 0; i <= count; ++i) rebased_[i] = A.row_start[first + i] - start;
    const Command c{Op::rows, n, first, count, rebased_[count], 0, 0, AmgSmoother::l1_gauss_seidel, 0.0};
    send_command(c, r);
    MPI_Send(rebased_.data(), count + 1, MPI_INT32_T, r, row_start_tag, comm_);
    MPI_Send(A.column.data() + start, c.entries, MPI_INT32_T, r, column_tag, comm_);
    MPI_Send(A.value.data() + start, c.entries, MPI_DOUBLE, r, value_tag, comm_);
    MPI_Send(b.data() + first, count, MPI_DOUBLE, r, b_tag, comm_);
  }
}

void SolverRanks::send_solve(const Vector& x, bool rebuild, double tolerance, int max_iterations,
                             AmgSmoother smoother) {
  const int n = static_cast<int>(x.size());
  for (int r = 1; r < size_; ++r) {
    const int first = first_row(r, n), count = first_row(r + 1, n) - first;
    send_command(Command{Op::solve, n, first, count, 0, rebuild ? 1 : 0, max_iterations, smoother, tolerance}, r);
    MPI_Send(x.data() + first, count, MPI_DOUBLE, r, x_tag, comm_);
  }
}

void SolverRanks::receive_solution(Vector& x) {
  const int n = static_cast<int>(x.size());
  for (int r = 1; r < size_; ++r) {
    const int first = first_row(r, n), count = first_row(r + 1, n) - first;
    MPI_Recv(x.data() + first, count, MPI_DOUBLE, r, x_tag, comm_, MPI_STATUS_IGNORE);
  }
}

int serve_pressure_solves(int argc, char** argv) {
  if (argc < 2) return 2;
  const auto rank0 = static_cast<pid_t>(std::atol(argv[1]));
  ensure_mpi();
  MPI_Comm parent, comm;
  MPI_Comm_get_parent(&parent);
  if (parent == MPI_COMM_NULL) return 2;  // not started by isph
  MPI_Intercomm_merge(parent, 1, &comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  // Not inherited by anything MPI or hypre might start: rank 0 sees this end close when this process ends.
  const int wake = open(wake_pipe(rank0, rank).c_str(), O_RDONLY | O_CLOEXEC);
  if (wake < 0) return 1;
  // Only now: rank 0 takes part in MPI again once it has opened every helper's pipe.
  const int pid = static_cast<int>(getpid());
  MPI_Send(&pid, 1, MPI_INT, 0, pid_tag, comm);
  std::unique_ptr<HypreSystem> system;
  std::vector<std::int32_t> row_start, column;
  std::vector<double> value;
  for (;;) {
    const Command c = wait_for_command(comm, wake);
    if (c.op == Op::stop) break;
    if (c.op == Op::rows) {
      if (!system || system->first() != c.first || system->count() != c.count)
        system = std::make_unique<HypreSystem>(comm, c.n, c.first, c.count);
      row_start.resize(static_cast<std::size_t>(c.count) + 1);
      column.resize(static_cast<std::size_t>(c.entries));
      value.resize(static_cast<std::size_t>(c.entries));
      MPI_Recv(row_start.data(), c.count + 1, MPI_INT32_T, 0, row_start_tag, comm, MPI_STATUS_IGNORE);
      MPI_Recv(column.data(), c.entries, MPI_INT32_T, 0, column_tag, comm, MPI_STATUS_IGNORE);
      MPI_Recv(value.data(), c.entries, MPI_DOUBLE, 0, value_tag, comm, MPI_STATUS_IGNORE);
      MPI_Recv(system->b(), c.count, MPI_DOUBLE, 0, b_tag, comm, MPI_STATUS_IGNORE);
      system->set_rows({row_start.data(), column.data(), value.data()});
    } else {
      MPI_Recv(system->x(), c.count, MPI_DOUBLE, 0, x_tag, comm, MPI_STATUS_IGNORE);
      if (c.rebuild) system->rebuild_hierarchy(c.tolerance, c.max_iterations, c.smoother);
      system->solve(c.tolerance);
      MPI_Send(system->x(), c.count, MPI_DOUBLE, 0, x_tag, comm);
    }
  }
  system.reset();
  close(wake);
  MPI_Comm_free(&comm);
  MPI_Comm_disconnect(&parent);
  return 0;
}

}  // namespace isph

#endif  // ISPH_HAVE_HYPRE
