// libFuzzer target: the snapshot reader and the restart/initial-state path.
//
// Structured mode (what scripts/fuzz mutates): the input is a list of edits applied to one of
// the real dumps corpus/snapshot/{gas,solid}_step5.h5 (read once at start): a dataset removed,
// renamed, cut or lengthened, given other components, another type (int, string) or special
// values (NaN, Inf, 1e300, -0, huge integers); a file attribute removed, set to a special value
// or to text. The edited state is written as a well-formed HDF5 file with the HDF5 API, read
// back with inchm::io::read_snapshot and restored, as a restart and as an initial state, into
// the two small fixed scenes (scenes/gas.toml, scenes/solid.toml: strength, fracture, contact
// fragments); a restored state small enough is taken through one step of the plan, as `inchm
// run --restart` would go on.
//
// Raw mode (inputs that start with the HDF5 signature, only with INCHM_FUZZ_RAW_HDF5=1): the
// bytes are the file. scripts/fuzz replays the committed raw dumps and their truncated and
// damaged variants (corpus/snapshot_raw) this way without mutating them: libFuzzer's
// mutations of HDF5 metadata crash HDF5 1.10.8's own parser (tests/fuzz/README.md), not our code.
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "io/snapshot.hpp"
#include "scene/scene.hpp"
#include "sim/balance.hpp"
#include "sim/restore.hpp"
#include "sim/simulation.hpp"
#include "sim/step_plan.hpp"

namespace {

constexpr std::size_t kMaxStepParticles = 4096;  // step only states of at most this many particles

std::unique_ptr<inchm::scene::Scene> gas, solid;
std::vector<inchm::io::Snapshot> bases;  // gas_step5.h5, solid_step5.h5
std::string path;
bool raw_mode = false;

constexpr unsigned char kHdf5Signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};

double special_value(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 11)) {
    case 0:
      return std::nan("");
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -std::numeric_limits<double>::infinity();
    case 3:
      return 0.0;
    case 4:
      return -0.0;
    case 5:
      return 1e300;
    case 6:
      return -1e300;
    case 7:
      return std::numeric_limits<double>::denorm_min();
    case 8:
      return 3e9;  // past int32
    case 9:
      return -1.0;
    case 10:
      return static_cast<double>(in.ConsumeIntegralInRange<int>(-5, 5));
    default:
      return in.ConsumeFloatingPoint<double>();
  }
}

/// A dataset of the edited state: doubles, integers or text, N x components.
struct Field {
  std::string name;
  enum class Type { Real, Int, Text } type = Type::Real;
  std::vector<double> values;
  std::size_t count = 0;
  int components = 1;
  int rank = 1;
  std::string unit;
  bool unwritten = false;  ///< dimensions only, no data written (fill values): a huge dataset in a small file
};

struct Attribute {
  std::string name;
  bool text = false;
  double number = 0;
  std::string string;
};

const char* const kExtraNames[] = {"velocity_divergence",
                                   "id",
                                   "material",
                                   "velocity_field",
                                   "body",
                                   "damage",
                                   "solid_volume",
                                   "stress_deviator",
                                   "plastic_strain",
                                   "initial_position",
                                   "x"};

/// Write the edited state with the HDF5 API (a well-formed file whatever the edits).
void write_file(const std::vector<Field>& fields, const std::vector<Attribute>& attributes) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) std::abort();
  for (const auto& f : fields) {
    hsize_t dims[3] = {f.count, static_cast<hsize_t>(f.components), 1};
    const hid_t space = H5Screate_simple(f.rank, dims, nullptr);
    hid_t type = H5Tcopy(f.type == Field::Type::Real ? H5T_NATIVE_DOUBLE : H5T_NATIVE_LLONG);
    if (f.type == Field::Type::Text) {
      H5Tclose(type);
      type = H5Tcopy(H5T_C_S1);
      H5Tset_size(type, 4);
    }
    const hid_t set = H5Dcreate2(file, f.name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (set >= 0) {
      std::size_t elements = 1;
      for (int k = 0; k < f.rank; ++k) elements *= dims[k];
      if (f.unwritten) {
      } else if (f.type == Field::Type::Real) {
        std::vector<double> v(elements);
        for (std::size_t k = 0; k < elements && k < f.values.size(); ++k) v[k] = f.values[k];
        if (elements) H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      } else if (f.type == Field::Type::Int) {
        std::vector<long long> v(elements);
        for (std::size_t k = 0; k < elements && k < f.values.size(); ++k)
          v[k] = std::isfinite(f.values[k]) && std::abs(f.values[k]) < 9e18 ? static_cast<long long>(f.values[k]) : 0;
        if (elements) H5Dwrite(set, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      }
      if (!f.unit.empty()) {
        const hid_t scalar = H5Screate(H5S_SCALAR), str = H5Tcopy(H5T_C_S1);
        H5Tset_size(str, f.unit.size());
        const hid_t a = H5Acreate2(set, "unit", str, scalar, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, str, f.unit.data());
        H5Aclose(a), H5Tclose(str), H5Sclose(scalar);
      }
      H5Dclose(set);
    }
    H5Tclose(type);
    H5Sclose(space);
  }
  for (const auto& a : attributes) {
    const hid_t scalar = H5Screate(H5S_SCALAR);
    if (a.text) {
      const hid_t str = H5Tcopy(H5T_C_S1);
      H5Tset_size(str, a.string.empty() ? 1 : a.string.size());
      const hid_t h = H5Acreate2(file, a.name.c_str(), str, scalar, H5P_DEFAULT, H5P_DEFAULT);
      if (h >= 0) H5Awrite(h, str, a.string.empty() ? "" : a.string.data()), H5Aclose(h);
      H5Tclose(str);
    } else {
      const hid_t h = H5Acreate2(file, a.name.c_str(), H5T_NATIVE_DOUBLE, scalar, H5P_DEFAULT, H5P_DEFAULT);
      if (h >= 0) H5Awrite(h, H5T_NATIVE_DOUBLE, &a.number), H5Aclose(h);
    }
    H5Sclose(scalar);
  }
  H5Fclose(file);
}

/// The structured input: which base dump, then edits until the input runs out.
void write_edited(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const auto& base = bases[in.ConsumeIntegralInRange<std::size_t>(0, bases.size() - 1)];
  std::vector<Field> fields;
  for (const auto& [name, values] : base.real_fields)
    fields.push_back({name, Field::Type::Real, values, values.size() / base.components.at(name),
                      base.components.at(name), base.components.at(name) > 1 ? 2 : 1, base.units.at(name)});
  for (const auto& [name, values] : base.int_fields)
    fields.push_back({name, Field::Type::Int, std::vector<double>(values.begin(), values.end()), values.size(), 1, 1,
                      base.units.at(name)});
  std::vector<Attribute> attributes{{"time", false, base.attributes.time, ""},
                                    {"step", false, static_cast<double>(base.attributes.step), ""},
                                    {"unit_system", true, 0, base.attributes.unit_system},
                                    {"revision", true, 0, base.attributes.revision}};
  for (const auto& [name, value] : base.attributes.numbers) attributes.push_back({name, false, value, ""});
  for (int edits = 0; in.remaining_bytes() > 0 && edits < 64; ++edits) {
    const int op = in.ConsumeIntegralInRange<int>(0, 11);
    if (op <= 7 && fields.empty()) continue;
    if (op >= 8 && attributes.empty() && op != 11) continue;
    Field& f =
        fields.empty() ? fields.emplace_back() : fields[in.ConsumeIntegralInRange<std::size_t>(0, fields.size() - 1)];
    switch (op) {
      case 0:
      case 1:
      case 2: {  // a value
        if (f.values.empty()) break;
        f.values[in.ConsumeIntegralInRange<std::size_t>(0, f.values.size() - 1)] = special_value(in);
        break;
      }
      case 3:  // removed
        fields.erase(fields.begin() + (&f - fields.data()));
        break;
      case 4:  // renamed (another dataset's name, or a new one)
        f.name = in.ConsumeBool() ? std::string(kExtraNames[in.ConsumeIntegralInRange<int>(0, 10)])
                                  : in.ConsumeRandomLengthString(12);
        if (f.name.empty() || f.name.find('/') != std::string::npos || f.name == ".") f.name = "y";
        break;
      case 5: {  // cut or lengthened
        const std::size_t count = in.ConsumeIntegralInRange<std::size_t>(0, f.unwritten ? 8 : f.count + 4);
        f.count = count;
        f.unwritten = false;
        f.values.resize(count * static_cast<std::size_t>(f.components), in.ConsumeBool() ? 0.0 : 1.0);
        if (in.ConsumeIntegralInRange<int>(0, 7) == 0) {  // huge, unwritten
          f.count = std::size_t{1} << in.ConsumeIntegralInRange<int>(20, 40);
          f.values.clear();
          f.unwritten = true;
        }
        break;
      }
      case 6:  // components or rank
        if (f.unwritten) break;
        f.components = in.ConsumeIntegralInRange<int>(1, 4);
        f.rank = in.ConsumeIntegralInRange<int>(1, 3);
        if (f.rank == 1) f.components = 1;
        f.values.resize(f.count * static_cast<std::size_t>(f.components));
        break;
      case 7:  // type
        f.type = static_cast<Field::Type>(in.ConsumeIntegralInRange<int>(0, 2));
        break;
      case 8:  // attribute removed
        attributes.erase(attributes.begin() + in.ConsumeIntegralInRange<std::size_t>(0, attributes.size() - 1));
        break;
      case 9: {  // attribute value
        auto& a = attributes[in.ConsumeIntegralInRange<std::size_t>(0, attributes.size() - 1)];
        a.text = false;
        a.number = special_value(in);
        break;
      }
      case 10: {  // attribute as text
        auto& a = attributes[in.ConsumeIntegralInRange<std::size_t>(0, attributes.size() - 1)];
        a.text = true;
        a.string = in.ConsumeRandomLengthString(16);
        break;
      }
      default:  // unit text
        f.unit = in.ConsumeRandomLengthString(8);
        break;
    }
  }
  write_file(fields, attributes);
}

/// Sets (replaces) a string attribute of the edited file.
void set_string_attribute(const char* name, const std::string& value) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) return;
  if (H5Aexists(file, name) > 0) H5Adelete(file, name);
  const hid_t scalar = H5Screate(H5S_SCALAR), str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, value.size() + 1);
  const hid_t a = H5Acreate2(file, name, str, scalar, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) H5Awrite(a, str, value.c_str()), H5Aclose(a);
  H5Tclose(str), H5Sclose(scalar), H5Fclose(file);
}

/// What a restart checks before anything else, given to the edited file: the scene it
/// continues (M21's policy) and a checksum of its contents, so that the restart path reaches the
/// state checks and a step instead of stopping at "no checksum". False when the file does not
/// read at all (that path is fuzzed already).
bool stamp_for_restart(const inchm::scene::Scene& scene) {
  set_string_attribute("scene", scene.effective_toml());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file >= 0) {
    if (H5Aexists(file, "checksum") > 0) H5Adelete(file, "checksum");
    H5Fclose(file);
  }
  try {
    set_string_attribute("checksum", inchm::io::snapshot_checksum(inchm::io::read_snapshot(path)));
  } catch (const inchm::InputError&) {
    return false;
  }
  return true;
}

void restore_and_step(const inchm::scene::Scene& scene, bool restart) {
  inchm::fuzz::expect_clean_failure([&] {
    inchm::Simulation sim(scene);
    inchm::Baseline base;
    inchm::restore(sim, path, base, restart);
    if (sim.particles.size() > kMaxStepParticles) return;
    if (!restart) base = inchm::baseline_of(sim);
    if (restart) inchm::limit_time_step(sim);
    else inchm::prepare_first_step(sim);
    sim.dt = sim.dt_stable;
    for (const auto& stage : sim.plan) stage.run(sim);
  });
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  omp_set_num_threads(1);
  // The scenes of corpus/snapshot/gas_*.h5 and solid_*.h5 (make_corpus.sh).
  gas = std::make_unique<inchm::scene::Scene>(inchm::scene::load_scene(INCHM_FUZZ_DIR "/scenes/gas.toml", {}));
  solid = std::make_unique<inchm::scene::Scene>(inchm::scene::load_scene(INCHM_FUZZ_DIR "/scenes/solid.toml", {}));
  const char* tmp = std::getenv("TMPDIR");
  path = std::string(tmp && *tmp ? tmp : "/tmp") + "/inchm_fuzz_snapshot_" + std::to_string(::getpid()) + ".h5";
  std::atexit([] { std::remove(path.c_str()); });
  for (const char* base : {"gas_step5.h5", "solid_step5.h5"})
    bases.push_back(inchm::io::read_snapshot(std::string(INCHM_FUZZ_DIR "/corpus/snapshot_raw/") + base));
  const char* raw = std::getenv("INCHM_FUZZ_RAW_HDF5");
  raw_mode = raw != nullptr && std::string(raw) == "1";
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the writer's errors (edited names) are expected
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool raw = size >= sizeof(kHdf5Signature) && std::memcmp(data, kHdf5Signature, sizeof(kHdf5Signature)) == 0;
  if (raw && !raw_mode) return -1;  // not mutated, not added to the corpus (see the top)
  if (raw) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) std::abort();
    if (std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
  } else {
    write_edited(data, size);
  }
  inchm::fuzz::expect_clean_failure([] { (void)inchm::io::read_snapshot(path); });
  // One input in eight restarts from the file as edited (no checksum, no scene: refused early);
  // the others are stamped for each scene first.
  const bool stamp = !raw && size % 8 != 0;
  for (const auto* scene : {gas.get(), solid.get()}) {
    restore_and_step(*scene, false);
    if (!stamp || stamp_for_restart(*scene)) restore_and_step(*scene, true);
  }
  return 0;
}
