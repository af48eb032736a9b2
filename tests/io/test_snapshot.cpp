#include "io/snapshot.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "io/xdmf.hpp"

namespace fs = std::filesystem;
using inchm::InputError;
using namespace inchm::io;

namespace {

/// A fresh directory per test; unique across processes so parallel test runs never collide.
class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device entropy;
    const std::uint64_t salt = (std::uint64_t{entropy()} << 32) ^ entropy();
    std::ostringstream name;
    name << "inchm_" << info->test_suite_name() << "_" << info->name() << "_" << std::hex << salt;
    dir_ = fs::temp_directory_path() / name.str();
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

class SnapshotIo : public TempDir {};
class XdmfIndex : public TempDir {};

/// Small particle set used by most tests: N particles with recognisable values.
struct Sample {
  explicit Sample(std::size_t n) : position(2 * n), density(n), velocity(2 * n), material(n) {
    for (std::size_t i = 0; i < n; ++i) {
      position[2 * i] = 0.1 * static_cast<double>(i);
      position[2 * i + 1] = -1.0 / static_cast<double>(i + 3);
      density[i] = 7.85 + 1e-13 * static_cast<double>(i);
      velocity[2 * i] = 1e-300 * static_cast<double>(i);
      velocity[2 * i + 1] = -0.21;
      material[i] = static_cast<std::int32_t>(i % 3) - 1;
    }
  }
  std::vector<FieldView> fields() const {
    return {{"position", position.data(), density.size(), 2, "cm"},
            {"density", density.data(), density.size(), 1, "g/cm^3"},
            {"velocity", velocity.data(), density.size(), 2, "cm/us"}};
  }
  std::vector<IntFieldView> int_fields() const { return {{"material", material.data(), material.size()}}; }
  std::vector<double> position, density, velocity;
  std::vector<std::int32_t> material;
};

/// One density (row `row` of `rows`) one ulp up, in place: HDF5 itself sees a valid file.
void nudge_density(const fs::path& file, std::size_t rows, std::size_t row) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t set = H5Dopen2(f, "density", H5P_DEFAULT);
  std::vector<double> density(rows);
  ASSERT_GE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, density.data()), 0);
  density[row] = std::nextafter(density[row], 10.0);
  ASSERT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, density.data()), 0);
  H5Dclose(set);
  H5Fclose(f);
}

/// The what() of the InputError that reading @p file throws, or "" if none is thrown.
std::string read_error(const fs::path& file) {
  try {
    read_snapshot(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Adds a raw dataset to an existing file, the way another tool (h5py) might, and drops the
/// checksum as such a tool must (a changed file that keeps it is refused: see
/// ChangedValueIsCaughtByTheChecksum).
void add_dataset(const fs::path& file, const char* name, hid_t type, const void* data, hsize_t count) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  if (H5Aexists(f, "checksum") > 0) H5Adelete(f, "checksum");
  const hid_t space = H5Screate_simple(1, &count, nullptr);
  const hid_t set = H5Dcreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(set, 0);
  EXPECT_GE(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0);
  H5Dclose(set);
  H5Sclose(space);
  H5Fclose(f);
}

std::size_t count_of(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t pos = haystack.find(needle); pos != std::string::npos;
       pos = haystack.find(needle, pos + needle.size())) {
    ++n;
  }
  return n;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A small check that @p xml is well formed: tags nest and close, attribute quotes balance.
/// Returns "" when fine, else what is wrong.
std::string xml_problem(const std::string& xml) {
  std::vector<std::string> open;
  std::size_t pos = 0;
  while ((pos = xml.find('<', pos)) != std::string::npos) {
    const std::size_t end = xml.find('>', pos);
    if (end == std::string::npos) return "unterminated tag";
    const std::string tag = xml.substr(pos + 1, end - pos - 1);
    pos = end + 1;
    if (count_of(tag, "\"") % 2 != 0) return "unbalanced quotes in <" + tag + ">";
    if (tag.starts_with("?") || tag.starts_with("!")) continue;
    if (tag.starts_with("/")) {
      if (open.empty() || open.back() != tag.substr(1)) return "mismatched </" + tag.substr(1) + ">";
      open.pop_back();
      continue;
    }
    if (tag.ends_with("/")) continue;
    open.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
  }
  return open.empty() ? "" : "unclosed <" + open.back() + ">";
}

}  // namespace

TEST_F(SnapshotIo, RoundTripsFieldsAndAttributes) {
  const Sample sample(7);
  SnapshotAttributes attributes;
  attributes.time = 1.25e-3;
  attributes.step = 4200000000L;  // beyond 32 bits
  attributes.revision = "abc123def456";
  attributes.numbers = {{"cfl", 0.4}, {"energy_total", -1.5e-7}};
  attributes.strings = {{"scene", "taylor_bar.toml"}, {"note", "\xC2\xB5s & <stuff>"}};
  const fs::path file = dir_ / "snap.h5";
  write_snapshot(file, attributes, sample.fields(), sample.int_fields());

  const Snapshot s = read_snapshot(file);
  EXPECT_EQ(s.attributes.time, attributes.time);
  EXPECT_EQ(s.attributes.step, attributes.step);
  EXPECT_EQ(s.attributes.unit_system, "cm-g-us");
  EXPECT_EQ(s.attributes.revision, attributes.revision);
  EXPECT_EQ(s.attributes.numbers, attributes.numbers);
  EXPECT_EQ(s.attributes.strings, attributes.strings);

  ASSERT_EQ(s.real_fields.size(), 3u);
  EXPECT_EQ(s.real_fields.at("position"), sample.position);
  EXPECT_EQ(s.real_fields.at("density"), sample.density);
  EXPECT_EQ(s.real_fields.at("velocity"), sample.velocity);
  EXPECT_EQ(s.components.at("position"), 2);
  EXPECT_EQ(s.components.at("density"), 1);
  EXPECT_EQ(s.components.at("velocity"), 2);
  ASSERT_EQ(s.int_fields.size(), 1u);
  EXPECT_EQ(s.int_fields.at("material"), sample.material);
  EXPECT_EQ(s.units.at("density"), "g/cm^3");
  EXPECT_EQ(s.units.at("position"), "cm");
  EXPECT_EQ(s.units.at("material"), "1");
}

TEST_F(SnapshotIo, DatasetsLiveAtTheRootWithShapes) {
  const Sample sample(4);
  const fs::path file = dir_ / "snap.h5";
  write_snapshot(file, {}, sample.fields(), sample.int_fields());
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t set = H5Dopen2(f, "/position", H5P_DEFAULT);
  ASSERT_GE(set, 0);
  const hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 0};
  EXPECT_EQ(H5Sget_simple_extent_ndims(space), 2);
  H5Sget_simple_extent_dims(space, dims, nullptr);
  EXPECT_EQ(dims[0], 4u);
  EXPECT_EQ(dims[1], 2u);
  EXPECT_GT(H5Aexists(set, "unit"), 0);
  EXPECT_GT(H5Aexists(f, "time"), 0);
  EXPECT_GT(H5Aexists(f, "step"), 0);
  EXPECT_GT(H5Aexists(f, "unit_system"), 0);
  EXPECT_GT(H5Aexists(f, "revision"), 0);
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(f);
}

TEST_F(SnapshotIo, EmptyFieldsRoundTrip) {
  const Sample sample(0);
  const fs::path file = dir_ / "empty.h5";
  write_snapshot(file, {}, sample.fields(), sample.int_fields());
  const Snapshot s = read_snapshot(file);
  EXPECT_TRUE(s.real_fields.at("position").empty());
  EXPECT_EQ(s.components.at("position"), 2);
  EXPECT_TRUE(s.int_fields.at("material").empty());
}

TEST_F(SnapshotIo, WriteIsAtomicAndReplacesWhole) {
  const fs::path file = dir_ / "snap.h5";
  const Sample big(50);
  SnapshotAttributes first;
  first.numbers = {{"only_in_first", 1.0}};
  write_snapshot(file, first, big.fields(), big.int_fields());
  EXPECT_EQ(listing(), std::vector<std::string>{"snap.h5"});

  const Sample small(3);
  SnapshotAttributes second;
  second.step = 2;
  write_snapshot(file, second, {small.fields()[1]}, {});
  EXPECT_EQ(listing(), std::vector<std::string>{"snap.h5"});  // no .tmp left behind

  const Snapshot s = read_snapshot(file);
  EXPECT_EQ(s.attributes.step, 2);
  EXPECT_TRUE(s.attributes.numbers.empty());
  EXPECT_EQ(s.real_fields.size(), 1u);
  EXPECT_EQ(s.real_fields.at("density"), small.density);
  EXPECT_TRUE(s.int_fields.empty());
}

TEST_F(SnapshotIo, FailedWriteKeepsTheOldFileAndLeavesNoTmp) {
  const fs::path file = dir_ / "snap.h5";
  const Sample sample(5);
  write_snapshot(file, {}, sample.fields(), {});

  const Sample other(4);
  std::vector<FieldView> mixed = sample.fields();
  mixed.push_back({"pressure", other.density.data(), 4, 1, "100 GPa"});
  EXPECT_THROW(write_snapshot(file, {}, mixed, {}), std::runtime_error);

  std::vector<FieldView> duplicated = sample.fields();
  duplicated.push_back(duplicated.front());
  EXPECT_THROW(write_snapshot(file, {}, duplicated, {}), std::runtime_error);

  SnapshotAttributes clash;
  clash.numbers = {{"time", 3.0}};
  EXPECT_THROW(write_snapshot(file, clash, sample.fields(), {}), std::runtime_error);

  EXPECT_EQ(listing(), std::vector<std::string>{"snap.h5"});
  EXPECT_EQ(read_snapshot(file).real_fields.at("density"), sample.density);
}

TEST_F(SnapshotIo, UnwritablePathThrowsWithThePath) {
  const fs::path file = dir_ / "no_such_dir" / "snap.h5";
  const Sample sample(2);
  try {
    write_snapshot(file, {}, sample.fields(), {});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "no_such_dir"));
}

TEST_F(SnapshotIo, NonHdf5FileIsInputErrorNamingTheFile) {
  const fs::path file = dir_ / "garbage.h5";
  std::ofstream(file) << "this is not an HDF5 file\n";
  const std::string message = read_error(file);
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("not an HDF5 file"), std::string::npos) << message;

  const std::string missing = read_error(dir_ / "absent.h5");
  EXPECT_NE(missing.find("absent.h5"), std::string::npos) << missing;
}

TEST_F(SnapshotIo, WriterStampsFormatVersionAndAChecksumTheReaderVerifies) {
  const fs::path file = dir_ / "stamped.h5";
  const Sample sample(4);
  write_snapshot(file, {}, sample.fields(), sample.int_fields());
  const Snapshot snap = read_snapshot(file);
  EXPECT_EQ(snap.attributes.format_version, kSnapshotFormatVersion);
  EXPECT_TRUE(snap.attributes.checksum_verified);
  EXPECT_EQ(snap.attributes.numbers.count("format_version"), 0u);  // not an extra number
  EXPECT_EQ(snap.attributes.strings.count("checksum"), 0u);
}

TEST_F(SnapshotIo, ChangedValueIsCaughtByTheChecksum) {
  const fs::path file = dir_ / "changed.h5";
  const Sample sample(5);
  write_snapshot(file, {}, sample.fields(), sample.int_fields());
  nudge_density(file, 5, 3);
  const std::string message = read_error(file);
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("checksum mismatch"), std::string::npos) << message;
}

TEST_F(SnapshotIo, TruncatedFileIsInputErrorAtEveryLength) {
  const fs::path file = dir_ / "whole.h5";
  const Sample sample(2000);
  write_snapshot(file, {}, sample.fields(), sample.int_fields());
  const std::string bytes = slurp(file);
  ASSERT_GT(bytes.size(), 1000u);
  for (const double fraction : {0.0, 0.001, 0.1, 0.5, 0.9, 0.999}) {
    const std::size_t keep = static_cast<std::size_t>(fraction * static_cast<double>(bytes.size()));
    const fs::path cut = dir_ / ("cut_" + std::to_string(keep) + ".h5");
    std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(keep));
    const std::string message = read_error(cut);
    EXPECT_NE(message.find(cut.string()), std::string::npos) << keep << " of " << bytes.size() << ": " << message;
  }
}

TEST_F(SnapshotIo, NewerFormatVersionIsRefused) {
  const fs::path file = dir_ / "future.h5";
  const Sample sample(3);
  write_snapshot(file, {}, sample.fields(), {});
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t attr = H5Aopen(f, "format_version", H5P_DEFAULT);
  const long long future = kParallelSnapshotFormatVersion + 1;
  ASSERT_GE(H5Awrite(attr, H5T_NATIVE_LLONG, &future), 0);
  H5Aclose(attr);
  H5Fclose(f);
  EXPECT_NE(read_error(file).find("newer than this binary reads"), std::string::npos) << read_error(file);
}

TEST_F(SnapshotIo, MissingTimeIsInputError) {
  const fs::path file = dir_ / "no_time.h5";
  const Sample sample(3);
  write_snapshot(file, {}, sample.fields(), {});
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Adelete(f, "time"), 0);
  H5Fclose(f);
  const std::string message = read_error(file);
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("'time'"), std::string::npos) << message;
}

TEST_F(SnapshotIo, InconsistentLengthsIsInputError) {
  const fs::path file = dir_ / "ragged.h5";
  const Sample sample(3);
  write_snapshot(file, {}, sample.fields(), {});
  const double extra[5] = {1, 2, 3, 4, 5};
  add_dataset(file, "pressure", H5T_NATIVE_DOUBLE, extra, 5);
  const std::string message = read_error(file);
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("'pressure'"), std::string::npos) << message;
}

TEST_F(SnapshotIo, WideIntegersAreReadWhenTheyFit) {
  const fs::path file = dir_ / "wide.h5";
  const Sample sample(3);
  write_snapshot(file, {}, sample.fields(), {});
  const long long ids[3] = {7, -8, 9};
  add_dataset(file, "ids", H5T_NATIVE_LLONG, ids, 3);
  EXPECT_EQ(read_snapshot(file).int_fields.at("ids"), (std::vector<std::int32_t>{7, -8, 9}));

  const long long huge[3] = {1, 1LL << 40, 2};
  add_dataset(file, "huge", H5T_NATIVE_LLONG, huge, 3);
  EXPECT_NE(read_error(file).find("'huge'"), std::string::npos);
}

// Found by fuzz_snapshot: a dataset claiming 2^40 entries and never written (a small file) was
// read into an allocation of that size (here it would be 8 TiB of fill values). A dataset with
// no data stored is bad input, the first in name order too (it sets the length the others
// are compared with, so no length mismatch stops the read before its allocation).
TEST_F(SnapshotIo, DatasetWithoutStoredDataIsInputError) {
  const fs::path file = dir_ / "claims.h5";
  const Sample sample(3);
  write_snapshot(file, {}, sample.fields(), {});
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hsize_t dims[1] = {hsize_t{1} << 40};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t set = H5Dcreate2(f, "a_first", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(set, 0);
  H5Dclose(set);
  H5Sclose(space);
  H5Fclose(f);
  EXPECT_LT(fs::file_size(file), 100'000u);
  const std::string message = read_error(file);
  EXPECT_NE(message.find("'a_first' claims 1099511627776 entries but has no data stored"), std::string::npos)
      << message;
}

TEST_F(XdmfIndex, WritesWellFormedTemporalCollection) {
  std::vector<XdmfEntry> entries;
  entries.reserve(3);
  for (int i = 0; i < 3; ++i) {
    entries.push_back({"snap_" + std::to_string(i) + ".h5",
                       "vertices_5.h5",
                       0.5 * i,
                       5,
                       {{"position", 2, "cm", false},
                        {"density", 1, "g/cm^3", false},
                        {"velocity", 2, "cm/us", false},
                        {"stress_deviator", 3, "100 GPa", false},
                        {"material", 1, "1", true}}});
  }
  const fs::path file = dir_ / "run.xmf";
  write_xdmf(file, entries);
  EXPECT_EQ(listing(), std::vector<std::string>{"run.xmf"});

  const std::string xml = slurp(file);
  EXPECT_EQ(xml_problem(xml), "");
  EXPECT_TRUE(xml.starts_with("<?xml"));
  EXPECT_NE(xml.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_EQ(count_of(xml, "<Grid Name=\"step_"), 3u);
  EXPECT_EQ(count_of(xml, "<Time Value="), 3u);
  EXPECT_NE(xml.find("<Time Value=\"0.5\"/>"), std::string::npos);
  // One vertex per particle, with its connectivity (ParaView shows no cells without it).
  EXPECT_EQ(count_of(xml, "TopologyType=\"Polyvertex\" NumberOfElements=\"5\" NodesPerElement=\"1\""), 3u);
  EXPECT_EQ(count_of(xml,
                     "<DataItem Dimensions=\"5\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">"
                     "vertices_5.h5:/polyvertex<"),
            3u);
  EXPECT_EQ(count_of(xml, "GeometryType=\"XY\""), 3u);
  for (int i = 0; i < 3; ++i) {
    const std::string h5 = "snap_" + std::to_string(i) + ".h5";
    EXPECT_EQ(count_of(xml, h5 + ":/position<"), 1u) << h5;
    EXPECT_EQ(count_of(xml, h5 + ":/density<"), 1u) << h5;
    EXPECT_EQ(count_of(xml, h5 + ":/velocity<"), 1u) << h5;  // whole, no hyperslabs
    EXPECT_EQ(count_of(xml, h5 + ":/material<"), 1u) << h5;
  }
  EXPECT_EQ(count_of(xml, "HyperSlab"), 0u);
  EXPECT_EQ(count_of(xml, "<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"), 3u);
  EXPECT_EQ(
      count_of(xml, "Dimensions=\"5 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">snap_1.h5:/velocity<"), 1u);
  EXPECT_EQ(count_of(xml, "<Attribute Name=\"stress_deviator\" AttributeType=\"Matrix\" Center=\"Node\">"), 3u);
  EXPECT_EQ(count_of(xml, "Dimensions=\"5 3\""), 3u);
  EXPECT_EQ(count_of(xml, "<Attribute Name=\"density\" AttributeType=\"Scalar\""), 3u);
  EXPECT_EQ(count_of(xml, "Name=\"position"), 0u);  // geometry, not an attribute
  EXPECT_NE(xml.find("NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">snap_2.h5:/material<"), std::string::npos);
  // Units and component names once, in the domain's field table.
  EXPECT_EQ(count_of(xml, "<Information Name=\"unit:density\" Value=\"g/cm^3\"/>"), 1u);
  EXPECT_EQ(count_of(xml, "<Information Name=\"unit:velocity\" Value=\"cm/us\"/>"), 1u);
  EXPECT_EQ(count_of(xml, "<Information Name=\"unit:material\" Value=\"1\"/>"), 1u);
  EXPECT_EQ(count_of(xml, "<Information Name=\"components:velocity\" Value=\"x y\"/>"), 1u);
  EXPECT_EQ(count_of(xml, "<Information Name=\"components:stress_deviator\" Value=\"xx yy xy\"/>"), 1u);
  EXPECT_EQ(count_of(xml, "<Information Name=\"components:density\""), 0u);
  EXPECT_EQ(count_of(xml, "<Information Name=\"unit:position\""), 0u);
  EXPECT_LT(xml.find("<Information Name=\"unit:density\""), xml.find("<Grid Name=\"particles\""));
}

TEST_F(XdmfIndex, EscapesNamesAndReplacesWhole) {
  const fs::path file = dir_ / "run.xmf";
  write_xdmf(file, {{"a.h5", "v.h5", 0, 1, {{"position", 2, "cm", false}}},
                    {"b.h5", "v.h5", 1, 1, {{"position", 2, "cm", false}}}});
  write_xdmf(file, {{"a&b.h5", "v.h5", 0, 2, {{"x<y", 1, "g/cm^3", false}}}});
  const std::string xml = slurp(file);
  EXPECT_EQ(xml_problem(xml), "");
  EXPECT_EQ(count_of(xml, "<Grid Name=\"step_"), 1u);
  EXPECT_NE(xml.find("a&amp;b.h5:/x&lt;y"), std::string::npos);
  EXPECT_NE(xml.find("Name=\"unit:x&lt;y\""), std::string::npos);
  EXPECT_EQ(listing(), std::vector<std::string>{"run.xmf"});
}

TEST_F(XdmfIndex, RejectsBadComponentCountsWithoutWriting) {
  const fs::path file = dir_ / "run.xmf";
  EXPECT_THROW(write_xdmf(file, {{"a.h5", "v.h5", 0, 1, {{"stress", 4, "1", false}}}}), std::runtime_error);
  EXPECT_THROW(write_xdmf(file, {{"a.h5", "v.h5", 0, 1, {{"stress", 0, "1", false}}}}), std::runtime_error);
  EXPECT_TRUE(listing().empty());
}

TEST_F(XdmfIndex, VertexFileHoldsTheParticleIndices) {
  const fs::path file = dir_ / "polyvertex_4.h5";
  write_vertex_file(file, 4);
  EXPECT_EQ(listing(), std::vector<std::string>{"polyvertex_4.h5"});
  EXPECT_EQ(read_snapshot(file).int_fields.at("polyvertex"), (std::vector<std::int32_t>{0, 1, 2, 3}));
}

// A field given as one array per component (FieldView::parts) is written as the interleaved
// copy would be: the same dataset and the same checksum.
TEST_F(SnapshotIo, ComponentArraysWriteTheInterleavedDataset) {
  const std::vector<double> x{1.0, -2.5, 3e-300}, y{4.0, 0.0, -0.0}, xy{1.0, 4.0, -2.5, 0.0, 3e-300, -0.0};
  SnapshotAttributes attributes;
  attributes.time = 0.5;
  const fs::path copied = dir_ / "copied.h5", parts = dir_ / "parts.h5";
  write_snapshot(copied, attributes, {{"position", xy.data(), 3, 2, "cm"}}, {});
  write_snapshot(parts, attributes, {{"position", nullptr, 3, 2, "cm", {x.data(), y.data()}}}, {});
  const Snapshot a = read_snapshot(copied), b = read_snapshot(parts);
  ASSERT_EQ(a.real_fields.at("position"), xy);
  ASSERT_EQ(b.real_fields.at("position").size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {  // bit for bit, signed zero included
    EXPECT_EQ(b.real_fields.at("position")[k], xy[k]);
    EXPECT_EQ(std::signbit(b.real_fields.at("position")[k]), std::signbit(xy[k]));
  }
  EXPECT_EQ(b.components.at("position"), 2);
  auto checksum = [](const fs::path& f) {
    const hid_t file = H5Fopen(f.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t attr = H5Aopen(file, "checksum", H5P_DEFAULT);
    const hid_t type = H5Aget_type(attr);
    std::string text(H5Tget_size(type), '\0');
    H5Aread(attr, type, text.data());
    H5Tclose(type), H5Aclose(attr), H5Fclose(file);
    return text;
  };
  EXPECT_EQ(checksum(parts), checksum(copied));
  EXPECT_FALSE(checksum(parts).empty());
  // A component array missing is refused.
  EXPECT_THROW(write_snapshot(dir_ / "bad.h5", attributes, {{"position", nullptr, 3, 2, "cm", {x.data()}}}, {}),
               std::runtime_error);
}

namespace {

/// Reading by block (a distributed restart): the rows a selection keeps, in file order, with
/// the file row of each; the checksum still covers every row. 70 000 rows span two slabs.
TEST_F(SnapshotIo, ASelectionReadsItsRowsAndChecksEveryRow) {
  const fs::path file = dir_ / "blocks.h5";
  const Sample sample(70000);
  write_snapshot(file, {}, sample.fields(), sample.int_fields());
  const Snapshot whole = read_snapshot(file);
  auto right_half = [](double x, double) { return x >= 3500.0; };  // x = 0.1 row
  const Snapshot part = read_snapshot(file, right_half);
  EXPECT_TRUE(part.attributes.checksum_verified);
  EXPECT_EQ(part.total_rows, 70000u);
  ASSERT_EQ(part.rows.size(), 35000u);
  EXPECT_EQ(part.rows.front(), 35000u);
  EXPECT_EQ(part.file_row(1), 35001u);
  for (const auto& [name, values] : whole.real_fields) {
    const int c = whole.components.at(name);
    const auto& got = part.real_fields.at(name);
    ASSERT_EQ(got.size(), part.rows.size() * static_cast<std::size_t>(c)) << name;
    for (std::size_t r = 0; r < part.rows.size(); r += 997)
      for (int k = 0; k < c; ++k) EXPECT_EQ(got[r * c + k], values[part.rows[r] * c + k]) << name << " row " << r;
  }
  const auto& material = part.int_fields.at("material");
  ASSERT_EQ(material.size(), part.rows.size());
  EXPECT_EQ(material[10], whole.int_fields.at("material")[part.rows[10]]);
  std::size_t visited = 0;
  double sum_x = 0.0;
  for_each_position(file, [&](double x, double) { ++visited, sum_x += x; });
  EXPECT_EQ(visited, 70000u);
  EXPECT_DOUBLE_EQ(sum_x, 0.1 * 69999.0 * 70000.0 / 2.0);
  // A value changed in a row the selection leaves out is still caught.
  nudge_density(file, 70000, 5);
  try {
    read_snapshot(file, right_half);
    ADD_FAILURE() << "a changed value outside the selection was not caught";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << e.what();
  }
}

TEST_F(SnapshotIo, ASelectionNeedsPositions) {
  const fs::path file = dir_ / "no_position.h5";
  const Sample sample(3);
  write_snapshot(file, {}, {sample.fields()[1]}, {});
  try {
    read_snapshot(file, [](double, double) { return true; });
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no dataset 'position'"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

TEST_F(SnapshotIo, TheParallelWriterNeedsAParallelBuild) {
  if (kParallelSnapshots) GTEST_SKIP() << "a build with parallel HDF5: verification/mpi tests the writer";
  const Sample sample(3);
  const inchm::Communicator one;
  EXPECT_THROW(write_snapshot(dir_ / "p.h5", {}, sample.fields(), sample.int_fields(), one, {0, 3}), std::logic_error);
  EXPECT_FALSE(fs::exists(dir_ / "p.h5"));
}

}  // namespace
