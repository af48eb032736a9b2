#pragma once
/// @file interrupt.hpp
/// @brief SIGINT / SIGTERM turned into a request the time loop honours between steps.
///
/// A signal arriving mid-step (or mid-snapshot) only raises a flag; the time loop looks at it
/// after every step, writes a final restartable snapshot and a summary with status
/// "interrupted", and the run exits with kExitInterrupted. A second signal while the first is
/// being honoured ends the process at once (the default action), so a user who presses Ctrl-C
/// twice is never held hostage by a long snapshot.

namespace inchm {

/// Installs the handlers for its lifetime and restores the previous ones afterwards.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

/// The signal received since the guard was installed (SIGINT, SIGTERM) or 0.
int interrupt_signal();

/// "SIGINT", "SIGTERM" or "signal N".
const char* signal_name(int signal);

}  // namespace inchm
