#pragma once
/// @file output_folder.hpp
/// @brief The run's output folder as it grows: history.csv and materials.csv rows, snapshots
/// (fields/*.h5, indexed by fields.xdmf). README "Output folder" documents the files.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/snapshot.hpp"
#include "io/xdmf.hpp"
#include "sim/balance.hpp"
#include "sim/diagnostics.hpp"
#include "sim/gather.hpp"

namespace inchm {

class Simulation;

class OutputFolder {
 public:
  /// Creates the folder and removes a previous run's files (they must not pass for this run's).
  /// In an MPI run the root rank writes every file; the others take part in the snapshots.
  OutputFolder(const std::filesystem::path& dir, Simulation& sim);

  /// One history.csv row (whole problem: the sums, the balance, every ledger term) and one
  /// materials.csv row per material. `sums`: per material, then the whole problem.
  void history_row(const std::vector<ConservedSums>& sums, const Balance& balance);
  /// fields/<stem>.h5: the core datasets, each process's, the ledger and the baseline; listed
  /// in fields.xdmf unless it is a failure dump. Collective in an MPI run: every rank's
  /// particles, ordered by id, go to the root, which writes the one file (sim/gather.hpp).
  void snapshot(const std::string& stem, const Baseline& base);

  const std::filesystem::path& dir() const { return dir_; }

 private:
  /// Every rank's numeric attributes made the root's (a parallel write needs them alike).
  void roots_numbers(io::SnapshotAttributes& attr) const;
  std::filesystem::path dir_;
  Simulation& sim_;
  bool writes_ = true;      ///< this rank writes the files (the root)
  GatherScratch gathered_;  ///< every rank's particles at a snapshot (the root; kept between snapshots)
  std::ofstream history_, materials_;
  std::vector<io::XdmfEntry> xdmf_;
  std::string effective_scene_;  ///< stored in every snapshot: a restart checks what it changes
};

}  // namespace inchm
