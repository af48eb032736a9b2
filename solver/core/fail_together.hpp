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

}  // namespace inchm
