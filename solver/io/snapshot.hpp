#pragma once
/// @file snapshot.hpp
/// @brief Particle snapshots as flat HDF5 files: one dataset per field at the root group.
///
/// Layout: "/position" (N×2), "/density" (N), "/material" (N, int32) ..., each dataset with a
/// string attribute "unit"; file attributes "time", "step", "unit_system", "revision" plus any
/// extra numbers and strings. The flat layout keeps the XDMF index and h5py scripts trivial.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/communicator.hpp"

namespace inchm::io {

/// A real field to write, borrowed from the caller: row-major @c count × @c components.
struct FieldView {
  std::string name;
  const double* data;  ///< count x components values, row-major (unused when `parts` is given)
  std::size_t count;
  int components;
  std::string unit;
  /// Or: one array of `count` values per component, each written into its column of the
  /// dataset (no interleaved copy: the writer adds nothing to the run's peak memory).
  std::vector<const double*> parts = {};
};

/// An integer field to write (material ids, flags), borrowed from the caller.
struct IntFieldView {
  std::string name;
  const std::int32_t* data;
  std::size_t count;
};

/// The layout version this binary writes (attribute "format_version"). 2: adds the checksum.
/// Files without the attribute are version 1 (before 2026-12-23) or another program's.
constexpr int kSnapshotFormatVersion = 2;
/// Written by several ranks at once (parallel HDF5): the same layout with a checksum that
/// combines per rank ("v3", io/checksum.hpp). The newest version the reader reads.
constexpr int kParallelSnapshotFormatVersion = 3;
/// Whether this build writes snapshots with parallel HDF5 (an MPI build against
/// libhdf5-openmpi-dev): write_snapshot with a communicator below.
#ifdef INCHM_PARALLEL_HDF5
constexpr bool kParallelSnapshots = true;
#else
constexpr bool kParallelSnapshots = false;
#endif

/// File-level attributes of a snapshot.
struct SnapshotAttributes {
  double time = 0;
  long step = 0;
  int format_version = 1;          ///< as read (the writer always writes kSnapshotFormatVersion)
  bool checksum_verified = false;  ///< read: the file had a checksum and it matched
  std::string unit_system = "cm-g-us";
  std::string revision;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> strings;
};

/// Write one snapshot file atomically: the data go to `<file>.tmp`, which is closed (flushed)
/// and then renamed onto @p file, so a reader never sees a half-written snapshot and an existing
/// file is replaced whole. All fields must have the same count. Integer fields get the unit "1".
///
/// Throws std::runtime_error naming the path on any failure (bad field, HDF5 error, rename
/// error); the .tmp file is removed. HDF5's own error printing is silenced meanwhile.
void write_snapshot(const std::filesystem::path& file, const SnapshotAttributes& attributes,
                    const std::vector<FieldView>& fields, const std::vector<IntFieldView>& int_fields);

/// This rank's rows of a snapshot written by every rank at once: rows [first_row, first_row +
/// its fields' count) of datasets of total_rows rows.
struct RowsOfRank {
  std::size_t first_row = 0, total_rows = 0;
};

/// The same file written by every rank of `comm` at once (kParallelSnapshots only; elsewhere it
/// throws std::logic_error): each passes its rows, the attributes alike on every rank; format
/// version 3, whose checksum each rank computes over its rows and one sum over the ranks
/// completes. Collective; the root renames the file into place.
void write_snapshot(const std::filesystem::path& file, const SnapshotAttributes& attributes,
                    const std::vector<FieldView>& fields, const std::vector<IntFieldView>& int_fields,
                    const Communicator& comm, const RowsOfRank& rows);

/// A snapshot read back into memory.
struct Snapshot {
  SnapshotAttributes attributes;
  std::map<std::string, std::vector<double>> real_fields;  ///< row-major, N × components
  std::map<std::string, int> components;                   ///< per real field
  std::map<std::string, std::vector<std::int32_t>> int_fields;
  std::map<std::string, std::string> units;  ///< "unit" attribute per field ("" if absent)
  /// Read with a selection (read_snapshot's `keep`): the file's row of each row kept, and the
  /// file's row count. Without one: empty, and `total_rows` is the row count.
  std::vector<std::size_t> rows;
  std::size_t total_rows = 0;
  /// The file's row of row r of the datasets as read.
  std::size_t file_row(std::size_t r) const { return rows.empty() ? r : rows[r]; }
};

/// Which rows of a snapshot to keep, from each particle's position (dataset "position", N x 2).
using RowSelection = std::function<bool(double x, double y)>;

/// Read a snapshot back (restarts, tests). Throws inchm::InputError located at @p file, naming
/// what is wrong: not an HDF5 file (a truncated one included), missing or non-numeric
/// "time"/"step", a dataset of an unsupported type or rank, datasets of inconsistent lengths, a
/// format version newer than this binary's, or a checksum that does not match the contents (a
/// corrupted file). The checksum (attribute "checksum") covers time, step, every number and
/// string attribute and every dataset's values, in name order. Root attributes other than the
/// four standard ones land in `numbers`/`strings`; a missing "unit_system" reads as "" (unknown).
Snapshot read_snapshot(const std::filesystem::path& file);

/// The same, keeping only the rows `keep` selects (a distributed run reads its block's
/// particles). The file is read a slab of rows at a time, so no more than the kept rows and one
/// slab are held; the checks and the checksum cover every row. The dump must have "position".
Snapshot read_snapshot(const std::filesystem::path& file, const RowSelection& keep);

/// visit(x, y) for every row of the dataset "position" of a snapshot, a slab at a time (the
/// blocks of a distributed restart are cut from them). InputError as read_snapshot for a file
/// that is not a snapshot or has no N x 2 "position"; the rest is checked by the read.
void for_each_position(const std::filesystem::path& file, const std::function<void(double x, double y)>& visit);

/// The checksum of a snapshot's contents as the reader computes it (attribute "checksum"), for
/// tools that write a dump another way (the fuzzer's edited dumps).
std::string snapshot_checksum(const Snapshot& snapshot);

}  // namespace inchm::io
