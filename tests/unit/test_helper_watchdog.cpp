// The watchdog of the pressure solve's helper ranks on plain pipes (no MPI): a helper is "gone" when the read
// end of its pipe closes; inside a solve that ends the process with status 3, outside it is only recorded;
// a solve past its time bound ends the process too.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "isph/pressure/helper_watchdog.hpp"

namespace isph {
namespace {

using namespace std::chrono_literals;

// A pipe standing for a helper's wake-up pipe: the watchdog watches the write end, the test holds the
// read end (the helper's) and closes it to make the helper "gone".
struct FakeHelper {
  int fds[2] = {-1, -1};
  FakeHelper() { EXPECT_EQ(pipe(fds), 0); }
  ~FakeHelper() {
    for (int fd : fds)
      if (fd >= 0) close(fd);
  }
  void end() {
    close(fds[0]);
    fds[0] = -1;
  }
  HelperWatchdog::Helper helper(int rank) const { return {rank, 0, fds[1]}; }  // pid 0: nothing to kill
};

HelperWatchdog::Bounds quick_bounds() {
  HelperWatchdog::Bounds b;
  b.grace = 0.3s;
  b.stall_floor = 1.5s;
  b.stall_per_row = 0s;
  return b;
}

bool wait_for_gone(const HelperWatchdog& w, int rank) {
  for (int k = 0; k < 300 && w.gone() != rank; ++k) std::this_thread::sleep_for(10ms);
  return w.gone() == rank;
}

TEST(HelperWatchdog, AHelperGoneBetweenSolvesIsOnlyRecorded) {
  FakeHelper one, two;
  HelperWatchdog w({one.helper(1), two.helper(2)}, quick_bounds());
  EXPECT_EQ(w.gone(), 0);
  two.end();
  EXPECT_TRUE(wait_for_gone(w, 2));
}

TEST(HelperWatchdog, ASolveThatRank0LeavesWithinTheGraceIsNotEnded) {
  FakeHelper one;
  HelperWatchdog w({one.helper(1)}, quick_bounds());
  {
    HelperWatchdog::Solve solve(w, 100);
    one.end();
    std::this_thread::sleep_for(0.1s);  // rank 0 finds the helper gone at its next command and leaves
  }
  std::this_thread::sleep_for(0.5s);  // past the grace: the process is still here
  EXPECT_EQ(w.gone(), 1);
}

TEST(HelperWatchdog, SolvesWithinTheBoundGoOn) {
  FakeHelper one;
  HelperWatchdog w({one.helper(1)}, quick_bounds());
  for (int k = 0; k < 3; ++k) {
    HelperWatchdog::Solve solve(w, 100);
    std::this_thread::sleep_for(0.6s);  // 1.8 s in solves in all, each under the 1.5 s floor
  }
  EXPECT_EQ(w.gone(), 0);
}

// The death tests' rank 0: inside a solve that never ends by itself, with helper `ending` (if any) gone.
[[noreturn]] void blocked_in_a_solve(int ending) {
  FakeHelper one, two;
  HelperWatchdog w({one.helper(1), two.helper(2)}, quick_bounds());
  { HelperWatchdog::Solve quick(w, 100); }
  HelperWatchdog::Solve solve(w, 100);
  if (ending == 2) two.end();
  std::this_thread::sleep_for(30s);  // rank 0 blocked on a helper that is gone or stalled
  std::_Exit(0);
}

TEST(HelperWatchdogDeathTest, AHelperGoneInsideASolveEndsTheRunWithStatus3) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EXIT(blocked_in_a_solve(2), ::testing::ExitedWithCode(3),
              "^isph: run failed: the helper rank 2 of the pressure solve ended during a solve; the watchdog "
              "ends the run");
  // Within the grace (0.3 s), far from the 30 s the solve would wait.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
}

TEST(HelperWatchdogDeathTest, AStalledSolveEndsTheRunWithStatus3) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      blocked_in_a_solve(0), ::testing::ExitedWithCode(3),
      "^isph: run failed: a pressure solve on 3 ranks has taken [0-9]+ s, past the watchdog's bound of "
      "2 s .*: a helper rank has stalled");
}

}  // namespace
}  // namespace isph
