// The watch over the helper ranks of a pressure solve (helper_watchdog.hpp).
#include "isph/pressure/helper_watchdog.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <system_error>

#include "isph/core/errors.hpp"

namespace isph {

namespace {

constexpr int tick_ms = 1000;  // how often the watchdog looks at the time of a solve
// Two ticks further apart than this mean that this process was stopped (SIGSTOP, a suspended machine): the
// gap is not counted as time of the solve.
constexpr std::chrono::seconds stopped_gap{5};

}  // namespace

HelperWatchdog::HelperWatchdog(std::vector<Helper> helpers, Bounds bounds)
    : helpers_(std::move(helpers)), bounds_(bounds) {
  if (pipe2(stop_, O_CLOEXEC) != 0) throw std::system_error(errno, std::generic_category(), "pipe2");
  thread_ = std::thread([this] { watch(); });
}

HelperWatchdog::~HelperWatchdog() {
  close(stop_[1]);  // the thread sees the hang-up and returns
  thread_.join();
  close(stop_[0]);
}

int HelperWatchdog::gone() const {
  const std::lock_guard lock(mutex_);
  return gone_;
}

HelperWatchdog::Solve::Solve(HelperWatchdog& watchdog, long long rows) : watchdog_(watchdog) {
  const std::lock_guard lock(watchdog_.mutex_);
  watchdog_.in_solve_ = true;
  watchdog_.rows_ = rows;
  watchdog_.solve_start_ = Clock::now();
}

HelperWatchdog::Solve::~Solve() {
  {
    const std::lock_guard lock(watchdog_.mutex_);
    watchdog_.longest_ =
        std::max<std::chrono::duration<double>>(watchdog_.longest_, Clock::now() - watchdog_.solve_start_);
    watchdog_.in_solve_ = false;
  }
  watchdog_.solve_left_.notify_all();
}

void HelperWatchdog::watch() {
  // A pipe's write end reports POLLERR once no process holds its read end: with no events asked for, poll
  // returns for that (or for the stop pipe) only.
  std::vector<pollfd> fds{{stop_[0], POLLIN, 0}};
  for (const Helper& h : helpers_) fds.push_back({h.pipe, 0, 0});
  auto last_tick = Clock::now();
  for (;;) {
    if (poll(fds.data(), fds.size(), tick_ms) < 0 && errno != EINTR) return;  // nothing left to watch with
    if (fds[0].revents != 0) return;
    for (std::size_t k = 1; k < fds.size(); ++k)
      if (fds[k].revents != 0) return helper_gone(helpers_[k - 1]);
    const auto now = Clock::now();
    const std::lock_guard lock(mutex_);
    if (in_solve_ && now - last_tick > stopped_gap) solve_start_ += now - last_tick;
    last_tick = now;
    if (!in_solve_) continue;
    const std::chrono::duration<double> taken = now - solve_start_;
    const auto bound = std::max({bounds_.stall_floor, bounds_.stall_per_row * static_cast<double>(rows_),
                                 bounds_.stall_factor * longest_});
    if (taken > bound)
      end_run(fmt::format("a pressure solve on {} ranks has taken {:.0f} s, past the watchdog's bound of "
                          "{:.0f} s (the longest before it took {:.1f} s): a helper rank has stalled",
                          helpers_.size() + 1, taken.count(), bound.count(), longest_.count()),
              0);
  }
}

void HelperWatchdog::helper_gone(const Helper& h) {
  std::unique_lock lock(mutex_);
  gone_ = h.rank;
  if (solve_left_.wait_for(lock, bounds_.grace, [this] { return !in_solve_; })) return;
  end_run(fmt::format("the helper rank {} of the pressure solve{} ended during a solve", h.rank,
                      h.pid > 0 ? fmt::format(" (process {})", h.pid) : std::string()),
          h.rank);
}

void HelperWatchdog::end_run(const std::string& cause, int spare_rank) {
  const std::string line = "isph: run failed: " + cause +
                           "; the watchdog ends the run (the output of the steps before is kept; no "
                           "summary.json)\n";
  for (std::size_t written = 0; written < line.size();) {
    const ssize_t n = write(STDERR_FILENO, line.data() + written, line.size() - written);
    if (n <= 0) break;
    written += static_cast<std::size_t>(n);
  }
  for (const Helper& h : helpers_)  // the others would wait in the solve for ever
    if (h.rank != spare_rank && h.pid > 0) kill(h.pid, SIGKILL);
  _exit(exit_status_numerical);
}

}  // namespace isph
