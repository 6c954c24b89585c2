// The progress line of a slow set-up step (step_progress.hpp).
#include "isph/core/step_progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

namespace isph {

StepProgress::StepProgress(std::string what, std::chrono::duration<double> quiet, std::FILE* to)
    : what_(std::move(what)), quiet_(quiet), to_(to), terminal_(isatty(fileno(to)) != 0) {
  thread_ = std::thread([this] { watch(); });
}

StepProgress::~StepProgress() {
  {
    const std::lock_guard lock(mutex_);
    over_ = true;
  }
  ended_.notify_all();
  thread_.join();
  if (shown_) print(true);
}

void StepProgress::watch() {
  std::unique_lock lock(mutex_);
  auto next = start_ + std::chrono::duration_cast<Clock::duration>(quiet_);
  while (!ended_.wait_until(lock, next, [this] { return over_; })) {
    print(false);
    shown_ = true;
    const auto since = Clock::now() - start_;
    next = terminal_ ? Clock::now() + std::chrono::seconds(1) : start_ + 2 * since;  // 1, 2, 4, 8 ... s
  }
}

void StepProgress::print(bool last) {
  const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
  const double share = share_.load(std::memory_order_relaxed);
  std::string line = last ? fmt::format("set-up: {}: {:.1f} s", what_, seconds)
                     : share >= 0.0
                         ? fmt::format("set-up: {}: {:.0f} % after {:.0f} s", what_, 100.0 * share, seconds)
                         : fmt::format("set-up: {}: {:.0f} s so far", what_, seconds);
  if (terminal_)
    std::fprintf(to_, "\r%s\033[K%s", line.c_str(), last ? "\n" : "");
  else
    std::fprintf(to_, "%s\n", line.c_str());
  std::fflush(to_);
}

}  // namespace isph
