#pragma once
/// @file restore.hpp
/// @brief Starting a run from a dump: a restart (the whole state, ledger, baseline and pistons
/// included, to continue bit for bit) or an initial state (only the particles, e.g. written by
/// another program).

#include <string>
#include <vector>

#include "io/snapshot.hpp"
#include "sim/balance.hpp"

namespace inchm {

class Simulation;

/// Read the particles (and each process's datasets) from `file`; with `restart` also the step,
/// every ledger term, the baseline and the pistons, after checking what the scene changed
/// (restart_policy.hpp). InputError naming the file and what is missing, wrong or may not
/// change. Returns notes for the log: each allowed change, and a thread count other than the
/// dump's (the continuation is then not bit for bit).
///
/// `keep` (a distributed run reading by block, after Simulation::spread_over): only the
/// particles it selects are read (io::read_snapshot with a selection); bad input found on any
/// rank is bad input on every rank (core/fail_together.hpp).
std::vector<std::string> restore(Simulation& sim, const std::string& file, Baseline& base, bool restart,
                                 const io::RowSelection& keep = {});

}  // namespace inchm
