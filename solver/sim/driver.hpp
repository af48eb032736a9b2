#pragma once
/// @file driver.hpp
/// @brief Runs a scene to its end time and writes the output folder:
/// effective_scene.toml, history.csv, materials.csv, summary.json, fields/*.h5, fields.xdmf.

#include <string>

#include "core/communicator.hpp"

#include "processes/process.hpp"
#include "scene/scene.hpp"

namespace inchm {

struct RunOptions {
  std::string out_dir = "out";
  int threads = 0;            ///< 0 = OpenMP default
  std::string restart_file;   ///< continue from this snapshot, ledger included (M20)
  std::string initial_state;  ///< start from particles in this HDF5 file instead of the bodies (M24)
  bool quiet = false;         ///< no progress lines
  /// The processes to choose from (null: process_registry(); tests add their own).
  const ProcessRegistry* processes = nullptr;
  /// The ranks of an MPI run (main: MPI_COMM_WORLD in an INCHM_MPI build; one rank otherwise).
  Communicator comm;
};

/// Returns the process exit code (0 ok, 3 numerical failure). Bad input throws InputError
/// before anything is written to the output folder.
int run_scene(const scene::Scene& scene, const RunOptions& options);

}  // namespace inchm
