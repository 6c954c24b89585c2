#pragma once
// What a slow step of a run's set-up says while it works: nothing if it is done within a second; past that,
// a line "set-up: <what>: <share> % after <t> s" on stderr, rewritten every second on a terminal and written
// at 1, 2, 4, 8, ... s otherwise (a log stays short), and "set-up: <what>: <t> s" when it ends. The share is
// what the step last reported through done(); steps that report none show the time alone.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace isph {

class StepProgress {
 public:
  explicit StepProgress(std::string what, std::chrono::duration<double> quiet = std::chrono::seconds(1),
                        std::FILE* to = stderr);
  ~StepProgress();
  StepProgress(const StepProgress&) = delete;
  StepProgress& operator=(const StepProgress&) = delete;

  // The share of the step done, 0 to 1: cheap enough for every row of a loop.
  void done(double share) { share_.store(share, std::memory_order_relaxed); }
  // done() as a callback, for the functions that take one.
  std::function<void(double)> reporter() {
    return [this](double share) { done(share); };
  }

 private:
  using Clock = std::chrono::steady_clock;
  void watch();
  void print(bool last);

  std::string what_;
  std::chrono::duration<double> quiet_;
  std::FILE* to_;
  bool terminal_;
  Clock::time_point start_ = Clock::now();
  std::atomic<double> share_{-1.0};
  bool shown_ = false;
  std::mutex mutex_;
  std::condition_variable ended_;
  bool over_ = false;
  std::thread thread_;
};

}  // namespace isph
