#include "processes/process.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace inchm {

void SnapshotFields::add_interleaved(const std::string& name, const std::vector<const std::vector<double>*>& arrays,
                                     const std::string& unit) {
  const std::size_t n = arrays.front()->size(), c = arrays.size();
  std::vector<const double*> parts;
  for (const auto* a : arrays) parts.push_back(a->data());
  reals.push_back({name, nullptr, n, static_cast<int>(c), unit, std::move(parts)});  // interleaved by the writer
}

bool DumpReader::has(const std::string& name) const {
  return snap_.real_fields.count(name) > 0 || snap_.int_fields.count(name) > 0;
}

const std::vector<double>& DumpReader::reals(const std::string& name, int components) const {
  const auto it = snap_.real_fields.find(name);
  if (it == snap_.real_fields.end()) fail("dump has no dataset '" + name + "'");
  if (snap_.components.at(name) != components)
    fail("dataset '" + name + "' has " + std::to_string(snap_.components.at(name)) + " components, expected " +
         std::to_string(components));
  // A NaN or Inf in a state would run into the first stage (a cell index of NaN); a state
  // that went bad is not a state to continue from.
  const auto& values = it->second;
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k]))
      fail("dataset '" + name + "' has a value that is not finite (" + std::to_string(values[k]) + ") at particle " +
           std::to_string(k / static_cast<std::size_t>(components)));
  return values;
}

void DumpReader::split(const std::string& name, const std::vector<std::vector<double>*>& arrays) const {
  const std::size_t c = arrays.size();
  const auto& data = reals(name, static_cast<int>(c));
  const std::size_t n = data.size() / c;
  for (std::size_t k = 0; k < c; ++k) {
    arrays[k]->resize(n);
    for (std::size_t p = 0; p < n; ++p) (*arrays[k])[p] = data[c * p + k];
  }
}

const std::vector<std::int32_t>* DumpReader::ints(const std::string& name) const {
  const auto it = snap_.int_fields.find(name);
  return it == snap_.int_fields.end() ? nullptr : &it->second;
}

void DumpReader::fail(const std::string& what) const { throw InputError(SourceLocation{file_, 0, 0}, what); }

}  // namespace inchm
