#pragma once
// SIGINT and SIGTERM as a request to stop: the run finishes its step, writes a checkpoint and its summary
// and exits with 128 + the signal (run/run.cpp). A signal handler can reach nothing but process-wide
// state, so this is the one such state isph keeps: the number of the first signal received. A second
// signal of either kind ends the process at once, as a user pressing Ctrl-C twice expects.
namespace isph {

// Installs the handlers (the command line does, once).
void listen_for_stop_signals();
// The signal received since, or 0.
int stop_signal();

}  // namespace isph
