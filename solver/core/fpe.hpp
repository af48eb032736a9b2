#pragma once
/// @file fpe.hpp
/// @brief Floating-point trapping for debugging runs: with the environment variable
/// INCHM_TRAP_FPE=1, an invalid operation (NaN from 0/0, sqrt(-1), inf - inf), a division by
/// zero or an overflow stops the run at the instruction that made it, instead of a NaN or Inf
/// spreading silently until a later check (or never) notices.
///
/// A trapped exception ends the process with exit code 3 (kExitNumericalFailure) and one line
/// on stderr naming the kind of exception; no failure dump is written (run it under gdb, or
/// read the address in the message with addr2line, to find the instruction). Threads inherit the
/// trapping mode from the thread that created them, so it is switched on first thing in main,
/// before OpenMP starts its threads.

#include <string>

namespace inchm {

/// The environment variable that switches trapping on ("1"; unset, empty or "0": off).
constexpr const char* kTrapFpeVariable = "INCHM_TRAP_FPE";
/// Optional: a file the trap message is also appended to (scripts/fpe_check collects them).
constexpr const char* kTrapFpeLogVariable = "INCHM_TRAP_FPE_LOG";

/// Trap FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW in this thread (and the threads it creates
/// later) and install the SIGFPE handler that reports and exits with code 3; `context` (e.g.
/// the command line, at most 1 kB kept) is printed with the message.
void enable_fpe_traps(const std::string& context = "");

/// enable_fpe_traps(context) if INCHM_TRAP_FPE asks for it; returns whether it did.
bool enable_fpe_traps_if_requested(const std::string& context = "");

}  // namespace inchm
