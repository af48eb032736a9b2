#include "io/snapshot.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "core/errors.hpp"
#include "io/checksum.hpp"

#ifdef INCHM_PARALLEL_HDF5
#include <mpi.h>
#endif

namespace inchm::io {

namespace {

namespace fs = std::filesystem;

/// Owns an HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = H5I_INVALID_HID; }
  ~Handle() { close(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Close now and report whether that worked; for a file this is where data get flushed.
  bool close() {
    if (id_ < 0) return true;
    const herr_t status = closer_(id_);
    id_ = H5I_INVALID_HID;
    return status >= 0;
  }

 private:
  hid_t id_;
  Closer closer_;
};

/// Turns HDF5's automatic error-stack printing off for one call and restores it afterwards, so
/// that the library does not spray its stack on stderr; we report failures ourselves.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    saved_ = H5Eget_auto2(H5E_DEFAULT, &func_, &data_) >= 0;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;
  ~QuietHdf5Errors() {
    if (saved_) H5Eset_auto2(H5E_DEFAULT, func_, data_);
  }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
  bool saved_ = false;
};

// ---------------------------------------------------------------------------------------------
// Writing

/// Attribute names the writer sets itself; extra numbers/strings must not reuse them.
const std::set<std::string>& reserved_attribute_names() {
  static const std::set<std::string> names{"time", "step", "unit_system", "revision", "format_version", "checksum"};
  return names;
}

/// Values of one dataset, borrowed (row-major).
template <class T>
struct Values {
  const T* data;
  std::size_t size;
  const std::vector<const T*>* parts = nullptr;  ///< per component (FieldView::parts): value k is parts[k % c][k / c]
  T at(std::size_t k) const {
    if (!parts) return data[k];
    const std::size_t c = parts->size();
    return (*parts)[k % c][k / c];
  }
};

/// The attributes' part of a snapshot's checksum (its beginning).
void add_attributes(Checksum& c, const SnapshotAttributes& a) {
  c.add(a.time);
  c.add(static_cast<long long>(a.step));
  c.add(std::string_view(a.unit_system));
  c.add(std::string_view(a.revision));
  for (const auto& [name, value] : a.numbers) c.add(std::string_view(name)), c.add(value);
  for (const auto& [name, value] : a.strings) c.add(std::string_view(name)), c.add(std::string_view(value));
}

/// The checksum of a snapshot's contents: attributes, then real datasets, then integer ones,
/// each group in name order (the writer and the reader both see them sorted this way).
std::string contents_checksum(const SnapshotAttributes& a, const std::map<std::string, Values<double>>& reals,
                              const std::map<std::string, Values<std::int32_t>>& ints) {
  Checksum c;
  add_attributes(c, a);
  for (const auto& [name, v] : reals) {
    c.add(std::string_view(name));
    c.add(static_cast<long long>(v.size));
    for (std::size_t k = 0; k < v.size; ++k) c.add(v.at(k));
  }
  for (const auto& [name, v] : ints) {
    c.add(std::string_view(name));
    c.add(static_cast<long long>(v.size));
    for (std::size_t k = 0; k < v.size; ++k) c.add(v.data[k]);
  }
  return c.text();
}

/// Scheme v3: the sum of the shares of values `v`, the first being value `first` of its dataset.
template <class T>
std::uint64_t share_sum(const Values<T>& v, std::size_t first) {
  std::uint64_t sum = 0;
  for (std::size_t k = 0; k < v.size; ++k) sum += value_share(first + k, v.at(k));
  return sum;
}

/// A dataset's entry in a v3 checksum: its name, its value count in the file and its share sum.
struct DatasetSum {
  std::string name;
  std::uint64_t values = 0, sum = 0;
};

/// The v3 checksum: attributes, then per dataset (real ones by name, then integer ones) its
/// name, value count and share sum.
std::string combined_checksum(const SnapshotAttributes& a, const std::vector<DatasetSum>& datasets) {
  Checksum c;
  add_attributes(c, a);
  for (const auto& d : datasets) {
    c.add(std::string_view(d.name));
    c.add(static_cast<long long>(d.values));
    c.add(d.sum);
  }
  return c.text("v3");
}

/// The v3 checksum of a snapshot held whole.
std::string v3_checksum(const Snapshot& snapshot) {
  std::vector<DatasetSum> sums;
  for (const auto& [name, v] : snapshot.real_fields)
    sums.push_back({name, v.size(), share_sum(Values<double>{v.data(), v.size()}, 0)});
  for (const auto& [name, v] : snapshot.int_fields)
    sums.push_back({name, v.size(), share_sum(Values<std::int32_t>{v.data(), v.size()}, 0)});
  return combined_checksum(snapshot.attributes, sums);
}

class SnapshotWriter {
 public:
  SnapshotWriter(const fs::path& final_file, const fs::path& tmp_file) : final_(final_file), tmp_(tmp_file) {}
  /// Every rank of `comm` writes its rows of one file (parallel HDF5).
  SnapshotWriter(const fs::path& final_file, const fs::path& tmp_file, const Communicator& comm, const RowsOfRank& rows)
      : final_(final_file), tmp_(tmp_file), comm_(&comm), rows_(rows) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("cannot write snapshot '" + final_.string() + "': " + what);
  }

  void validate(const SnapshotAttributes& attributes, const std::vector<FieldView>& fields,
                const std::vector<IntFieldView>& int_fields) const {
    std::set<std::string> names;
    const auto check_name = [&](const std::string& name, const char* what) {
      if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") {
        fail(std::string("invalid ") + what + " name '" + name + "'");
      }
      if (!names.insert(name).second) fail(std::string("duplicate ") + what + " '" + name + "'");
    };
    for (const auto& f : fields) {
      check_name(f.name, "field");
      if (f.components < 1) fail("field '" + f.name + "' has no components");
      if (!f.parts.empty() && f.parts.size() != static_cast<std::size_t>(f.components))
        fail("field '" + f.name + "' has " + std::to_string(f.parts.size()) + " component arrays for " +
             std::to_string(f.components) + " components");
      for (const double* part : f.parts)
        if (f.count > 0 && part == nullptr) fail("field '" + f.name + "' has no data");
      if (f.count > 0 && f.parts.empty() && f.data == nullptr) fail("field '" + f.name + "' has no data");
    }
    for (const auto& f : int_fields) {
      check_name(f.name, "field");
      if (f.count > 0 && f.data == nullptr) fail("field '" + f.name + "' has no data");
    }
    // Every field is per particle; a file with mixed lengths would be refused on reading.
    std::optional<std::pair<std::string, std::size_t>> first;
    const auto check_count = [&](const std::string& name, std::size_t count) {
      if (!first) first.emplace(name, count);
      if (count != first->second) {
        fail("field '" + name + "' has " + std::to_string(count) + " entries but field '" + first->first + "' has " +
             std::to_string(first->second));
      }
    };
    for (const auto& f : fields) check_count(f.name, f.count);
    for (const auto& f : int_fields) check_count(f.name, f.count);

    names = reserved_attribute_names();
    for (const auto& [key, value] : attributes.numbers) check_name(key, "attribute");
    for (const auto& [key, value] : attributes.strings) check_name(key, "attribute");
  }

  void write(const SnapshotAttributes& attributes, const std::vector<FieldView>& fields,
             const std::vector<IntFieldView>& int_fields) const {
    Handle access(comm_ ? H5Pcreate(H5P_FILE_ACCESS) : H5I_INVALID_HID, H5Pclose);
#ifdef INCHM_PARALLEL_HDF5
    if (comm_ && H5Pset_fapl_mpio(access.get(), reinterpret_cast<MPI_Comm>(comm_->native_handle()), MPI_INFO_NULL) < 0)
      fail("cannot set up parallel HDF5");
#endif
    Handle file(H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, comm_ ? access.get() : H5P_DEFAULT), H5Fclose);
    if (!file.valid()) fail("cannot create '" + tmp_.string() + "'");

    write_number(file.get(), "time", attributes.time);
    const long long step = attributes.step;
    write_scalar(file.get(), "step", H5T_STD_I64LE, H5T_NATIVE_LLONG, &step);
    write_string(file.get(), "unit_system", attributes.unit_system);
    write_string(file.get(), "revision", attributes.revision);
    for (const auto& [key, value] : attributes.numbers) write_number(file.get(), key, value);
    for (const auto& [key, value] : attributes.strings) write_string(file.get(), key, value);
    const long long version = comm_ ? kParallelSnapshotFormatVersion : kSnapshotFormatVersion;
    write_scalar(file.get(), "format_version", H5T_STD_I64LE, H5T_NATIVE_LLONG, &version);
    std::map<std::string, Values<double>> reals;
    std::map<std::string, Values<std::int32_t>> ints;
    for (const auto& f : fields)
      reals[f.name] = {f.data, f.count * static_cast<std::size_t>(f.components), f.parts.empty() ? nullptr : &f.parts};
    for (const auto& f : int_fields) ints[f.name] = {f.data, f.count};
    write_string(
        file.get(), "checksum",
        comm_ ? parallel_checksum(attributes, fields, reals, ints) : contents_checksum(attributes, reals, ints));

    for (const auto& f : fields) {
      const auto components = static_cast<hsize_t>(f.components);
      if (f.parts.size() > 1) {
        write_component_dataset(file.get(), f);
        continue;
      }
      write_dataset(file.get(), f.name, f.count, f.components == 1 ? 0 : components, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                    f.parts.empty() ? f.data : f.parts[0], f.unit);
    }
    for (const auto& f : int_fields) {
      write_dataset(file.get(), f.name, f.count, 0, H5T_STD_I32LE, H5T_NATIVE_INT32, f.data, "1");
    }
    if (!file.close()) fail("closing (flushing) '" + tmp_.string() + "' failed");
  }

 private:
  void write_scalar(hid_t loc, const std::string& name, hid_t file_type, hid_t memory_type, const void* value) const {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attr.valid() || H5Awrite(attr.get(), memory_type, value) < 0) {
      fail("cannot write attribute '" + name + "'");
    }
  }

  void write_number(hid_t loc, const std::string& name, double value) const {
    write_scalar(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
  }

  void write_string(hid_t loc, const std::string& name, const std::string& value) const {
    // Fixed-length, NUL-terminated UTF-8 (units may contain "µ"); h5py and ParaView read it.
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    if (!type.valid() || H5Tset_size(type.get(), value.size() + 1) < 0 ||
        H5Tset_strpad(type.get(), H5T_STR_NULLTERM) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0) {
      fail("cannot make a string type for attribute '" + name + "'");
    }
    write_scalar(loc, name, type.get(), type.get(), value.c_str());
  }

  /// Rank 1 when @p components is 0, else rank 2 (count × components).
  void write_dataset(hid_t file, const std::string& name, std::size_t count, hsize_t components, hid_t file_type,
                     hid_t memory_type, const void* data, const std::string& unit) const {
    const hsize_t dims[2] = {comm_ ? static_cast<hsize_t>(rows_.total_rows) : static_cast<hsize_t>(count), components};
    Handle space(H5Screate_simple(components == 0 ? 1 : 2, dims, nullptr), H5Sclose);
    Handle set(H5Dcreate2(file, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    if (!set.valid()) fail("cannot create dataset '" + name + "'");
    if (comm_) {
      write_rows(set.get(), space.get(), name, count, 0, components == 0 ? 1 : components, memory_type, data);
    } else if (count > 0 && H5Dwrite(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
      // (An empty selection with a null buffer is not worth HDF5's special cases: skipped.)
      fail("cannot write dataset '" + name + "'");
    }
    write_string(set.get(), "unit", unit);
  }

  /// Parallel: this rank's rows, columns [column, column + columns) of them, from `data`
  /// (count x columns values), in one collective write; a rank with no rows takes part with an
  /// empty selection.
  void write_rows(hid_t set, hid_t space, const std::string& name, std::size_t count, hsize_t column, hsize_t columns,
                  hid_t memory_type, const void* data) const {
    const hsize_t values = static_cast<hsize_t>(count) * columns, one = 1;
    Handle memory(H5Screate_simple(1, values > 0 ? &values : &one, nullptr), H5Sclose);
    const hsize_t start[2] = {static_cast<hsize_t>(rows_.first_row), column}, size[2] = {count, columns};
    const bool selected = values > 0 ? H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, size, nullptr) >= 0
                                     : H5Sselect_none(space) >= 0 && H5Sselect_none(memory.get()) >= 0;
    Handle transfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
#ifdef INCHM_PARALLEL_HDF5
    if (H5Pset_dxpl_mpio(transfer.get(), H5FD_MPIO_COLLECTIVE) < 0) fail("cannot set up a collective write");
#endif
    const double none = 0.0;  // a rank with no rows still passes a buffer
    if (!selected || H5Dwrite(set, memory_type, memory.get(), space, transfer.get(), values > 0 ? data : &none) < 0)
      fail("cannot write dataset '" + name + "'");
  }

  /// The v3 checksum of the whole file: this rank's share sums, summed over the ranks.
  std::string parallel_checksum(const SnapshotAttributes& attributes, const std::vector<FieldView>& fields,
                                const std::map<std::string, Values<double>>& reals,
                                const std::map<std::string, Values<std::int32_t>>& ints) const {
    std::map<std::string, int> components;
    for (const auto& f : fields) components[f.name] = f.components;
    std::vector<DatasetSum> sums;
    for (const auto& [name, v] : reals) {
      const auto c = static_cast<std::size_t>(components.at(name));
      sums.push_back({name, rows_.total_rows * c, share_sum(v, rows_.first_row * c)});
    }
    for (const auto& [name, v] : ints) sums.push_back({name, rows_.total_rows, share_sum(v, rows_.first_row)});
    std::vector<std::uint64_t> partial(sums.size());
    for (std::size_t k = 0; k < sums.size(); ++k) partial[k] = sums[k].sum;
    comm_->sum(std::span<std::uint64_t>(partial));
    for (std::size_t k = 0; k < sums.size(); ++k) sums[k].sum = partial[k];
    return combined_checksum(attributes, sums);
  }

  /// An N x C dataset from C arrays of N values (FieldView::parts): each written into its column
  /// of the file's dataset (a strided selection), so no interleaved copy is made.
  void write_component_dataset(hid_t file, const FieldView& f) const {
    const hsize_t n = f.count, c = f.parts.size();
    const hsize_t dims[2] = {comm_ ? static_cast<hsize_t>(rows_.total_rows) : n, c};
    Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
    Handle set(H5Dcreate2(file, f.name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
               H5Dclose);
    if (!set.valid()) fail("cannot create dataset '" + f.name + "'");
    if (comm_) {
      // One contiguous block of rows per rank: a strided column at a time made MPI-IO's
      // collective writes 3x slower than the whole run (coarse EFP, 2 ranks: 4.5 s a snapshot).
      std::vector<double> rows(n * c);
      for (hsize_t r = 0; r < n; ++r)
        for (hsize_t k = 0; k < c; ++k) rows[r * c + k] = f.parts[k][r];
      write_rows(set.get(), space.get(), f.name, n, 0, c, H5T_NATIVE_DOUBLE, rows.data());
    } else if (n > 0) {
      Handle memory(H5Screate_simple(1, &n, nullptr), H5Sclose);
      for (hsize_t k = 0; k < c; ++k) {
        const hsize_t start[2] = {0, k}, count[2] = {n, 1};
        if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
            H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, memory.get(), space.get(), H5P_DEFAULT, f.parts[k]) < 0)
          fail("cannot write dataset '" + f.name + "'");
      }
    }
    write_string(set.get(), "unit", f.unit);
  }

  fs::path final_;
  fs::path tmp_;
  const Communicator* comm_ = nullptr;  ///< parallel: every rank writes its rows
  RowsOfRank rows_;
};

// ---------------------------------------------------------------------------------------------
// Reading

class SnapshotReader {
 public:
  explicit SnapshotReader(const fs::path& file) : file_(file), where_{file.string()} {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(where_, what); }

  /// Every row, or (`keep`) the rows it selects.
  Snapshot read(const RowSelection* keep) const {
    const Handle file = open();
    Snapshot snapshot;
    std::optional<std::string> checksum;
    read_attributes(file.get(), snapshot.attributes, checksum);
    if (!keep) {
      read_datasets(file.get(), snapshot);
      if (checksum) verify(snapshot, *checksum);
      return snapshot;
    }
    Checksum sum;  // v2: every value in order
    add_attributes(sum, snapshot.attributes);
    std::vector<DatasetSum> shares;  // v3
    read_selected(file.get(), snapshot, *keep, sum, shares);
    if (checksum)
      compare(checksum->rfind("v3:", 0) == 0 ? combined_checksum(snapshot.attributes, shares) : sum.text(), *checksum,
              snapshot);
    return snapshot;
  }

  void positions(const std::function<void(double, double)>& visit) const {
    const Handle file = open();
    const DatasetInfo position = position_info(survey_datasets(file.get()));
    Handle set(H5Dopen2(file.get(), "position", H5P_DEFAULT), H5Dclose);
    read_slabs<double>(set.get(), position, H5T_NATIVE_DOUBLE, [&](hsize_t, hsize_t rows, const double* v) {
      for (hsize_t r = 0; r < rows; ++r) visit(v[2 * r], v[2 * r + 1]);
    });
  }

 private:
  static herr_t collect_attribute_name(hid_t, const char* name, const H5A_info_t*, void* names) {
    try {
      static_cast<std::vector<std::string>*>(names)->emplace_back(name);
      return 0;
    } catch (...) {
      return -1;  // never let an exception cross HDF5's C frames
    }
  }

  Handle open() const {
    std::error_code ec;
    if (!fs::exists(file_, ec)) fail("snapshot file does not exist");
    if (fs::is_directory(file_, ec)) fail("snapshot path is a directory, not a file");
    if (H5Fis_hdf5(file_.c_str()) <= 0) fail("not an HDF5 file (expected a snapshot)");
    Handle file(H5Fopen(file_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) fail("cannot open HDF5 snapshot");
    return file;
  }

  void verify(Snapshot& snapshot, const std::string& stored) const {
    compare(stored.rfind("v3:", 0) == 0 ? v3_checksum(snapshot) : snapshot_checksum(snapshot), stored, snapshot);
  }

  void compare(const std::string& computed, const std::string& stored, Snapshot& snapshot) const {
    if (computed != stored)
      fail("checksum mismatch: the file says " + stored + ", its contents give " + computed +
           " (the file is corrupt or was changed after it was written)");
    snapshot.attributes.checksum_verified = true;
  }

  void read_attributes(hid_t file, SnapshotAttributes& out, std::optional<std::string>& checksum) const {
    std::vector<std::string> names;
    if (H5Aiterate2(file, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_attribute_name, &names) < 0) {
      fail("cannot list the file attributes");
    }
    bool have_time = false;
    bool have_step = false;
    out.unit_system.clear();  // absent means unknown, not "ours"
    for (const auto& name : names) {
      Handle attr(H5Aopen(file, name.c_str(), H5P_DEFAULT), H5Aclose);
      if (!attr.valid()) fail("cannot open attribute '" + name + "'");
      const std::optional<double> number = read_number(attr.get());
      std::optional<std::string> text;
      if (!number) text = read_string(attr.get(), "attribute '" + name + "'");
      if (name == "time") {
        if (!number || !std::isfinite(*number)) fail("attribute 'time' is not a finite number");
        out.time = *number;
        have_time = true;
      } else if (name == "step") {
        if (!number || *number != std::floor(*number) ||
            std::abs(*number) > static_cast<double>(std::numeric_limits<long>::max())) {
          fail("attribute 'step' is not an integer");
        }
        out.step = static_cast<long>(*number);
        have_step = true;
      } else if (name == "format_version") {
        if (!number || *number != std::floor(*number) || *number < 1) fail("attribute 'format_version' is not >= 1");
        if (*number > kParallelSnapshotFormatVersion)
          fail("format version " + std::to_string(static_cast<long>(*number)) + " is newer than this binary reads (" +
               std::to_string(kParallelSnapshotFormatVersion) + ")");
        out.format_version = static_cast<int>(*number);
      } else if (name == "checksum") {
        if (!text) fail("attribute 'checksum' is not a string");
        checksum = *text;
      } else if (name == "unit_system" || name == "revision") {
        if (!text) fail("attribute '" + name + "' is not a string");
        (name == "unit_system" ? out.unit_system : out.revision) = *text;
      } else if (number) {
        out.numbers[name] = *number;
      } else if (text) {
        out.strings[name] = *text;
      }
      // Attributes of other types (arrays, compounds) are someone else's notes: ignored.
    }
    if (!have_time) fail("attribute 'time' is missing");
    if (!have_step) fail("attribute 'step' is missing");
  }

  /// The value of a one-element integer or floating-point attribute, else nothing.
  std::optional<double> read_number(hid_t attr) const {
    Handle type(H5Aget_type(attr), H5Tclose);
    Handle space(H5Aget_space(attr), H5Sclose);
    const H5T_class_t cls = H5Tget_class(type.get());
    if ((cls != H5T_INTEGER && cls != H5T_FLOAT) || H5Sget_simple_extent_npoints(space.get()) != 1) {
      return std::nullopt;
    }
    double value = 0;
    if (H5Aread(attr, H5T_NATIVE_DOUBLE, &value) < 0) return std::nullopt;
    return value;
  }

  /// The value of a one-element string attribute (fixed or variable length), else nothing.
  std::optional<std::string> read_string(hid_t attr, const std::string& what) const {
    Handle type(H5Aget_type(attr), H5Tclose);
    Handle space(H5Aget_space(attr), H5Sclose);
    if (H5Tget_class(type.get()) != H5T_STRING || H5Sget_simple_extent_npoints(space.get()) != 1) {
      return std::nullopt;
    }
    Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_cset(memory.get(), H5Tget_cset(type.get()));
    if (H5Tis_variable_str(type.get()) > 0) {
      H5Tset_size(memory.get(), H5T_VARIABLE);
      char* value = nullptr;
      if (H5Aread(attr, memory.get(), &value) < 0) fail("cannot read " + what);
      std::string result = value != nullptr ? value : "";
      H5free_memory(value);
      return result;
    }
    const std::size_t size = H5Tget_size(type.get());
    if (size == 0) fail("cannot read " + what);
    std::string buffer(size + 1, '\0');
    H5Tset_size(memory.get(), size + 1);
    H5Tset_strpad(memory.get(), H5T_STR_NULLTERM);
    if (H5Aread(attr, memory.get(), buffer.data()) < 0) fail("cannot read " + what);
    buffer.resize(buffer.find('\0'));
    return buffer;
  }

  std::vector<std::string> root_link_names(hid_t file) const {
    H5G_info_t info;
    if (H5Gget_info(file, &info) < 0) fail("cannot list the datasets");
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      const ssize_t size = H5Lget_name_by_idx(file, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      if (size < 0) fail("cannot list the datasets");
      std::string name(static_cast<std::size_t>(size) + 1, '\0');
      H5Lget_name_by_idx(file, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
      name.resize(static_cast<std::size_t>(size));
      names.push_back(std::move(name));
    }
    return names;
  }

  /// A dataset of the snapshot, checked (rank, length, storage, type) but not read.
  struct DatasetInfo {
    std::string name;
    bool real = true;
    int rank = 1;
    hsize_t count = 0, components = 1;
    std::string unit;
  };

  /// Every dataset at the root, in name order (the checksum's order), checked as a whole.
  std::vector<DatasetInfo> survey_datasets(hid_t file) const {
    std::vector<DatasetInfo> sets;
    std::optional<std::pair<std::string, hsize_t>> reference;  // first dataset's name and length
    for (const auto& name : root_link_names(file)) {
      const std::string what = "dataset '" + name + "'";
      Handle object(H5Oopen(file, name.c_str(), H5P_DEFAULT), H5Oclose);
      if (!object.valid()) fail("cannot open " + what);
      if (H5Iget_type(object.get()) != H5I_DATASET) continue;  // groups are not ours: ignore

      Handle type(H5Dget_type(object.get()), H5Tclose);
      Handle space(H5Dget_space(object.get()), H5Sclose);
      const int rank = H5Sget_simple_extent_ndims(space.get());
      hsize_t dims[2] = {0, 1};
      if (rank < 1 || rank > 2 || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0) {
        fail(what + " has rank " + std::to_string(rank) + "; expected 1 or 2");
      }
      if (reference && dims[0] != reference->second) {
        fail(what + " has " + std::to_string(dims[0]) + " entries but dataset '" + reference->first + "' has " +
             std::to_string(reference->second));
      }
      if (!reference) reference.emplace(name, dims[0]);
      const std::size_t count = dims[0];
      // Dimensions cost nothing to claim: a dataset never written (no storage) would be read
      // as fill values into an allocation of whatever size it claims (found by fuzz_snapshot).
      H5D_space_status_t stored = H5D_SPACE_STATUS_ERROR;
      if (count > 0 && (H5Dget_space_status(object.get(), &stored) < 0 || stored == H5D_SPACE_STATUS_NOT_ALLOCATED))
        fail(what + " claims " + std::to_string(count) + " entries but has no data stored");

      const H5T_class_t cls = H5Tget_class(type.get());
      if (cls == H5T_FLOAT) {
        if (dims[1] < 1) fail(what + " has no components");
      } else if (cls == H5T_INTEGER) {
        if (rank != 1) fail(what + " is an integer field of rank 2; expected rank 1");
      } else {
        fail(what + " has an unsupported type (expected floating point or integer)");
      }
      sets.push_back({name, cls == H5T_FLOAT, rank, dims[0], dims[1], read_unit(object.get(), what)});
    }
    std::sort(sets.begin(), sets.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    return sets;
  }

  void read_datasets(hid_t file, Snapshot& out) const {
    for (const auto& d : survey_datasets(file)) {
      const std::string what = "dataset '" + d.name + "'";
      Handle set(H5Dopen2(file, d.name.c_str(), H5P_DEFAULT), H5Dclose);
      if (!set.valid()) fail("cannot open " + what);
      if (d.real) {
        std::vector<double> values(d.count * d.components);
        if (!values.empty() &&
            H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
          fail("cannot read " + what);
        }
        out.real_fields[d.name] = std::move(values);
        out.components[d.name] = static_cast<int>(d.components);
      } else {
        out.int_fields[d.name] = read_int32(set.get(), d.count, what);
      }
      out.units[d.name] = d.unit;
      out.total_rows = d.count;
    }
  }

  const DatasetInfo& position_info(const std::vector<DatasetInfo>& sets) const {
    for (const auto& d : sets)
      if (d.name == "position") {
        if (!d.real || d.rank != 2 || d.components != 2) fail("dataset 'position' is not N x 2 floating point");
        return d;
      }
    fail("dump has no dataset 'position'");
  }

  /// fn(first row, rows, values) for consecutive slabs of rows of a dataset, read as `memory`.
  template <class T, class Fn>
  void read_slabs(hid_t set, const DatasetInfo& d, hid_t memory, Fn&& fn) const {
    constexpr hsize_t kSlabRows = hsize_t{1} << 16;
    std::vector<T> buffer;
    Handle space(H5Dget_space(set), H5Sclose);
    for (hsize_t r0 = 0; r0 < d.count; r0 += kSlabRows) {
      const hsize_t rows = std::min(kSlabRows, d.count - r0), values = rows * d.components;
      buffer.resize(values);
      const hsize_t start[2] = {r0, 0}, count[2] = {rows, d.components};
      Handle slab(H5Screate_simple(1, &values, nullptr), H5Sclose);
      if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
          H5Dread(set, memory, slab.get(), space.get(), H5P_DEFAULT, buffer.data()) < 0)
        fail("cannot read dataset '" + d.name + "'");
      fn(r0, rows, buffer.data());
    }
  }

  /// The rows `keep` selects of every dataset, a slab at a time; `sum` gets every value, kept
  /// or not, in the checksum's order (real datasets by name, then integer ones).
  void read_selected(hid_t file, Snapshot& out, const RowSelection& keep, Checksum& sum,
                     std::vector<DatasetSum>& shares) const {
    const std::vector<DatasetInfo> sets = survey_datasets(file);
    const DatasetInfo& position = position_info(sets);
    out.total_rows = position.count;
    std::vector<std::uint8_t> kept(position.count, 0);
    {
      Handle set(H5Dopen2(file, "position", H5P_DEFAULT), H5Dclose);
      read_slabs<double>(set.get(), position, H5T_NATIVE_DOUBLE, [&](hsize_t r0, hsize_t rows, const double* v) {
        for (hsize_t r = 0; r < rows; ++r) kept[r0 + r] = keep(v[2 * r], v[2 * r + 1]) ? 1 : 0;
      });
    }
    for (std::size_t r = 0; r < kept.size(); ++r)
      if (kept[r]) out.rows.push_back(r);
    for (const bool reals : {true, false})
      for (const auto& d : sets) {
        if (d.real != reals) continue;
        const std::string what = "dataset '" + d.name + "'";
        Handle set(H5Dopen2(file, d.name.c_str(), H5P_DEFAULT), H5Dclose);
        if (!set.valid()) fail("cannot open " + what);
        sum.add(std::string_view(d.name));
        sum.add(static_cast<long long>(d.count * d.components));
        out.units[d.name] = d.unit;
        const std::size_t c = d.components;
        DatasetSum& share = shares.emplace_back(DatasetSum{d.name, d.count * d.components, 0});
        if (reals) {
          auto& values = out.real_fields[d.name];
          out.components[d.name] = static_cast<int>(c);
          values.reserve(out.rows.size() * c);
          read_slabs<double>(set.get(), d, H5T_NATIVE_DOUBLE, [&](hsize_t r0, hsize_t rows, const double* v) {
            for (std::size_t k = 0; k < rows * c; ++k) sum.add(v[k]), share.sum += value_share(r0 * c + k, v[k]);
            for (std::size_t r = 0; r < rows; ++r)
              if (kept[r0 + r]) values.insert(values.end(), v + r * c, v + (r + 1) * c);
          });
        } else {
          auto& values = out.int_fields[d.name];
          values.reserve(out.rows.size());
          read_slabs<long long>(set.get(), d, H5T_NATIVE_LLONG, [&](hsize_t r0, hsize_t rows, const long long* v) {
            for (std::size_t r = 0; r < rows; ++r) {
              const std::int32_t value = narrow_int32(v[r], r0 + r, what);
              sum.add(value);
              share.sum += value_share(r0 + r, value);
              if (kept[r0 + r]) values.push_back(value);
            }
          });
        }
      }
  }

  std::int32_t narrow_int32(long long v, std::size_t index, const std::string& what) const {
    if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
      fail(what + " has a value that does not fit in 32 bits at index " + std::to_string(index));
    return static_cast<std::int32_t>(v);
  }

  /// Integer data of any width (h5py writes int64 by default), checked to fit in 32 bits.
  std::vector<std::int32_t> read_int32(hid_t set, std::size_t count, const std::string& what) const {
    std::vector<long long> wide(count);
    if (!wide.empty() && H5Dread(set, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, wide.data()) < 0) {
      fail("cannot read " + what);
    }
    std::vector<std::int32_t> values(count);
    for (std::size_t i = 0; i < count; ++i) values[i] = narrow_int32(wide[i], i, what);
    return values;
  }

  std::string read_unit(hid_t set, const std::string& what) const {
    if (H5Aexists(set, "unit") <= 0) return "";
    Handle attr(H5Aopen(set, "unit", H5P_DEFAULT), H5Aclose);
    const std::string unit_what = "attribute 'unit' of " + what;
    if (!attr.valid()) fail("cannot open " + unit_what);
    std::optional<std::string> unit = read_string(attr.get(), unit_what);
    if (!unit) fail(unit_what + " is not a string");
    return *unit;
  }

  fs::path file_;
  SourceLocation where_;
};

}  // namespace

void write_snapshot(const fs::path& file, const SnapshotAttributes& attributes, const std::vector<FieldView>& fields,
                    const std::vector<IntFieldView>& int_fields) {
  const QuietHdf5Errors quiet;
  fs::path tmp = file;
  tmp += ".tmp";
  const SnapshotWriter writer(file, tmp);
  writer.validate(attributes, fields, int_fields);
  try {
    writer.write(attributes, fields, int_fields);
    // rename() replaces an existing snapshot in one step (POSIX): readers see old or new, whole.
    std::error_code ec;
    fs::rename(tmp, file, ec);
    if (ec) writer.fail("cannot rename '" + tmp.string() + "' into place: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

std::string snapshot_checksum(const Snapshot& snapshot) {
  std::map<std::string, Values<double>> reals;
  std::map<std::string, Values<std::int32_t>> ints;
  for (const auto& [name, v] : snapshot.real_fields) reals[name] = {v.data(), v.size()};
  for (const auto& [name, v] : snapshot.int_fields) ints[name] = {v.data(), v.size()};
  return contents_checksum(snapshot.attributes, reals, ints);
}

void write_snapshot(const fs::path& file, const SnapshotAttributes& attributes, const std::vector<FieldView>& fields,
                    const std::vector<IntFieldView>& int_fields, const Communicator& comm, const RowsOfRank& rows) {
  if (!kParallelSnapshots) throw std::logic_error("write_snapshot: this build has no parallel HDF5");
  const QuietHdf5Errors quiet;
  fs::path tmp = file;
  tmp += ".tmp";
  const SnapshotWriter writer(file, tmp, comm, rows);
  writer.validate(attributes, fields, int_fields);
  // A failure here on one rank ends the run on every rank (app/main.cpp: MPI_Abort).
  writer.write(attributes, fields, int_fields);
  comm.barrier();  // every rank has closed the file
  if (comm.is_root()) {
    std::error_code ec;
    fs::rename(tmp, file, ec);
    if (ec) writer.fail("cannot rename '" + tmp.string() + "' into place: " + ec.message());
  }
  comm.barrier();
}

Snapshot read_snapshot(const fs::path& file) {
  const QuietHdf5Errors quiet;
  return SnapshotReader(file).read(nullptr);
}

Snapshot read_snapshot(const fs::path& file, const RowSelection& keep) {
  const QuietHdf5Errors quiet;
  return SnapshotReader(file).read(&keep);
}

void for_each_position(const fs::path& file, const std::function<void(double x, double y)>& visit) {
  const QuietHdf5Errors quiet;
  SnapshotReader(file).positions(visit);
}

}  // namespace inchm::io
