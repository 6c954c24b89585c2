// The progress line of a slow set-up step (core/step_progress.hpp), written to a file: nothing within the
// quiet time, lines at 1, 2, 4, ... quiet times past it with the share done, and the step's time at its end.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "isph/core/step_progress.hpp"

namespace isph {
namespace {

using namespace std::chrono_literals;

std::string text_of(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
  return text;
}

TEST(StepProgress, AQuickStepSaysNothing) {
  std::FILE* f = std::tmpfile();
  { StepProgress step("a quick step", 0.5s, f); }
  EXPECT_EQ(text_of(f), "");
  std::fclose(f);
}

TEST(StepProgress, ASlowStepShowsItsShareAndItsTime) {
  std::FILE* f = std::tmpfile();
  {
    StepProgress step("a slow step", 0.1s, f);
    step.done(0.25);
    std::this_thread::sleep_for(0.25s);  // lines at 0.1 and 0.2 s
  }
  const std::string text = text_of(f);
  EXPECT_EQ(text.rfind("set-up: a slow step: 25 % after 0 s\nset-up: a slow step: 25 % after 0 s\n", 0), 0u)
      << text;
  EXPECT_NE(text.find("\nset-up: a slow step: 0."), std::string::npos) << text;  // 0.25 s, to 0.1 s
  std::fclose(f);
}

TEST(StepProgress, AStepThatReportsNoShareShowsItsTime) {
  std::FILE* f = std::tmpfile();
  {
    StepProgress step("waiting", 0.1s, f);
    std::this_thread::sleep_for(0.15s);
  }
  EXPECT_EQ(text_of(f).rfind("set-up: waiting: 0 s so far\nset-up: waiting: 0.", 0), 0u) << text_of(f);
  std::fclose(f);
}

}  // namespace
}  // namespace isph
