#pragma once
/// @file fail_together.hpp
/// @brief A numerical failure found by one rank stops every rank at the same point, so that
/// the run can still write its last dump and summary collectively (a rank that threw alone
/// would leave the others waiting in the next collective).

#include <string>

#include "core/communicator.hpp"
#include "core/errors.hpp"

namespace inchm {

/// Collective (every rank calls it at the same point of the step): throws NumericalFailure on
/// every rank when `failed` on any; the message is the lowest failing rank's `message()`
/// (evaluated on failing ranks only). On one rank: throws when `failed`.
template <class Message>
void fail_together(const Communicator& comm, bool failed, Message&& message) {
  if (!comm.distributed()) {
    if (failed) throw NumericalFailure(message());
    return;
  }
  if (!comm.any(failed)) return;
  throw NumericalFailure(comm.first_text(failed ? std::string(message()) : std::string()));
}

/// Collective: run `work` (set-up that may find bad input on some ranks only: a dump read by
/// block, seeding by block), then throw InputError on every rank when it threw one on any,
/// located and worded as the lowest failing rank's. On one rank: just `work()`. Call it before
/// any collective that a failing rank would miss.
template <class Work>
void inputs_fail_together(const Communicator& comm, Work&& work) {
  if (!comm.distributed()) {
    work();
    return;
  }
  std::string said;  // file, line, column and message, separated by \x1f
  try {
    work();
  } catch (const InputError& e) {
    said = e.where().file + '\x1f' + std::to_string(e.where().line) + '\x1f' + std::to_string(e.where().column) +
           '\x1f' + e.message();
  }
  if (!comm.any(!said.empty())) return;
  const std::string first = comm.first_text(said);
  const std::size_t a = first.find('\x1f'), b = first.find('\x1f', a + 1), c = first.find('\x1f', b + 1);
  const SourceLocation where{first.substr(0, a), std::stoi(first.substr(a + 1, b - a - 1)),
                             std::stoi(first.substr(b + 1, c - b - 1))};
  throw InputError(where, first.substr(c + 1));
}

}  // namespace inchm
