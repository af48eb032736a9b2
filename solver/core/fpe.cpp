#include "core/fpe.hpp"

#include <fcntl.h>
#include <fenv.h>
#include <signal.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "core/errors.hpp"

namespace inchm {
namespace {

// Set once before the trap is armed, read by the handler (which may use nothing but write and
// _exit): what was running, and the log file of INCHM_TRAP_FPE_LOG (-1: none).
char trap_context[1024] = "";
int trap_log = -1;

void write_text(int fd, const char* text) {
  std::size_t left = std::strlen(text);
  while (left > 0) {
    const ssize_t n = ::write(fd, text, left);
    if (n <= 0) return;
    text += n;
    left -= static_cast<std::size_t>(n);
  }
}

/// Async-signal-safe: write(2) and _exit(2) only, the address formatted by hand.
void on_sigfpe(int, siginfo_t* info, void*) {
  const char* kind = "floating-point exception";
  switch (info->si_code) {
    case FPE_FLTINV:
      kind = "invalid operation (a NaN was made: 0/0, inf-inf, sqrt or log of a negative number, ...)";
      break;
    case FPE_FLTDIV:
      kind = "division by zero";
      break;
    case FPE_FLTOVF:
      kind = "overflow";
      break;
    case FPE_INTDIV:
      kind = "integer division by zero";
      break;
    default:
      break;
  }
  char address[2 + 2 * sizeof(void*) + 1];
  auto value = reinterpret_cast<std::uintptr_t>(info->si_addr);
  address[0] = '0';
  address[1] = 'x';
  for (std::size_t k = 0; k < 2 * sizeof(void*); ++k)
    address[2 + k] = "0123456789abcdef"[(value >> (4 * (2 * sizeof(void*) - 1 - k))) & 0xf];
  address[sizeof(address) - 1] = '\0';
  for (const int fd : {STDERR_FILENO, trap_log}) {
    if (fd < 0) continue;
    write_text(fd, "inchm: error: numerical failure: floating-point exception trapped (INCHM_TRAP_FPE): ");
    write_text(fd, kind);
    write_text(fd, " at ");
    write_text(fd, address);
    if (trap_context[0] != '\0') {
      write_text(fd, " in: ");
      write_text(fd, trap_context);
    }
    write_text(fd, "\n");
  }
  ::_exit(kExitNumericalFailure);
}

}  // namespace

void enable_fpe_traps(const std::string& context) {
  std::strncpy(trap_context, context.c_str(), sizeof(trap_context) - 1);
  if (const char* log = std::getenv(kTrapFpeLogVariable); log != nullptr && *log != '\0' && trap_log < 0)
    trap_log = ::open(log, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_sigaction = on_sigfpe;
  action.sa_flags = SA_SIGINFO;
  sigemptyset(&action.sa_mask);
  sigaction(SIGFPE, &action, nullptr);
  feclearexcept(FE_ALL_EXCEPT);
  feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
}

bool enable_fpe_traps_if_requested(const std::string& context) {
  const char* value = std::getenv(kTrapFpeVariable);
  if (value == nullptr || *value == '\0' || std::strcmp(value, "0") == 0) return false;
  enable_fpe_traps(context);
  return true;
}

}  // namespace inchm
