#pragma once
// The two kinds of failure a user can act on; the command line maps them to exit codes 2 and 3.
#include <stdexcept>
#include <string>

namespace isph {

// Bad input: a case file, a key, a value, a variant name, a geometry. Exit status 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A run that failed numerically: NaN, runaway velocity, a pressure solve that did not converge. Exit status 3.
struct NumericalFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The exit statuses of the two (also for what ends a run without unwinding, as the helper ranks' watchdog).
inline constexpr int exit_status_input = 2, exit_status_numerical = 3;

}  // namespace isph
