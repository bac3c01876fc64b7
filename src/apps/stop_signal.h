#pragma once
// SIGINT/SIGTERM for the long-running commands (experiment, regress): the first signal only sets a
// flag that the runner polls between cells (RunnerSettings::cancelled), so the running cell is either
// recorded or discarded; a second one kills at once. What is on disk stays consistent either way:
// every write is atomic (core/atomic_file.h).

namespace vfsd::app {

/// Installs the one-shot handlers (SA_RESETHAND: the second signal takes the default action).
void install_stop_handlers();

/// The signal received since install_stop_handlers(), 0 if none.
int stop_signal();

/// The exit code of a command stopped by a signal: 128 + the signal (130 for SIGINT, 143 for SIGTERM);
/// SIGINT's when the runner reports an interruption without a signal.
int stopped_exit_code();

}  // namespace vfsd::app
