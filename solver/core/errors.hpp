#pragma once
/// @file errors.hpp
/// @brief The two kinds of failure a run can end in, each mapped to its exit code.
///
/// Bad input (scene, command line, restart dump) -> InputError -> exit code 2.
/// A numerical failure (NaN, negative density, time-step collapse) -> NumericalFailure -> exit 3.
/// An interrupted run (signal, wall-time limit; not a failure) -> exit 4 (sim/interrupt.hpp).

#include <stdexcept>
#include <string>

namespace inchm {

/// Where in an input file something was found; line/column are 1-based, 0 = unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// Bad input. what() is formatted as `FILE:LINE:COL: error: MESSAGE` (the compiler convention),
/// so editors and scripts can jump to the offending key.
class InputError : public std::runtime_error {
 public:
  InputError(const SourceLocation& where, const std::string& message)
      : std::runtime_error(format(where, message)), where_(where), message_(message) {}
  explicit InputError(const std::string& message) : InputError(SourceLocation{}, message) {}
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

  /// `FILE:LINE:COL: SEVERITY: MESSAGE`; without a line `FILE: SEVERITY: MESSAGE` (the command
  /// line: `command line: --set grid.cell=0.1: error: ...`).
  static std::string format(const SourceLocation& where, const std::string& message, const char* severity = "error") {
    std::string s;
    if (!where.file.empty()) {
      s += where.file;
      if (where.line > 0) {
        s += ':';
        s += std::to_string(where.line);
        s += ':';
        s += std::to_string(where.column > 0 ? where.column : 1);
      }
      s += ": ";
    }
    return s + severity + ": " + message;
  }

 private:
  SourceLocation where_;
  std::string message_;
};

/// Input that runs but probably does not mean what it says (a bare number in a dimensional key,
/// a body partly outside the grid). text() is `FILE:LINE:COL: warning: MESSAGE`, as InputError's;
/// the scene keeps its warnings (Scene::warnings) so a run can list them in its output, and the
/// command line prints them on stderr.
struct Warning {
  SourceLocation where;
  std::string message;
  std::string text() const { return InputError::format(where, message, "warning"); }
};

/// The solution went bad (NaN, negative density, time-step collapse). The driver dumps the last
/// state and exits with code 3.
class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitNumericalFailure = 3;
/// SIGINT/SIGTERM or run.wall_time_limit: a final restartable snapshot was written.
constexpr int kExitInterrupted = 4;

}  // namespace inchm
