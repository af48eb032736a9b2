#pragma once
/// @file block.hpp
/// @brief A validated scene block: every declared key has a value (given or default), values are
/// in internal units, and each remembers where it came from for error messages.

#include <map>
#include <string>
#include <variant>
#include <vector>

#include "core/errors.hpp"
#include "scene/keys.hpp"

#include <toml++/toml.h>

namespace inchm::scene {

using Value = std::variant<double, long, bool, std::string, std::vector<double>>;

class Block {
 public:
  Block() = default;
  Block(const BlockSpec* spec, std::string path) : spec_(spec), path_(std::move(path)) {}

  double real(const std::string& key) const;
  long integer(const std::string& key) const;
  bool flag(const std::string& key) const;
  const std::string& text(const std::string& key) const;  ///< Choice or Text
  const std::vector<double>& reals(const std::string& key) const;
  bool was_given(const std::string& key) const;
  SourceLocation where(const std::string& key) const;
  /// The block's own location (its table header), for errors about the block as a whole.
  const SourceLocation& location() const { return location_; }
  const std::string& path() const { return path_; }
  const BlockSpec& spec() const { return *spec_; }

  /// Raise an InputError at `key` (its given location, else the block's).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  /// What was read but probably not meant (a bare number in a dimensional key), in key order.
  const std::vector<Warning>& warnings() const { return warnings_; }

  /// TOML lines `key = value  # unit` for the effective scene.
  std::string to_toml() const;

  // Filled by read_block.
  void set(const std::string& key, Value v, SourceLocation where, bool given);
  void set_location(SourceLocation where) { location_ = std::move(where); }
  void add_warning(Warning w) { warnings_.push_back(std::move(w)); }

 private:
  const Value& get(const std::string& key) const;
  const BlockSpec* spec_ = nullptr;
  std::string path_;
  SourceLocation location_;
  std::map<std::string, Value> values_;
  std::map<std::string, SourceLocation> where_;
  std::map<std::string, bool> given_;
  std::vector<Warning> warnings_;
};

/// The source name of TOML parsed from a `--set` value: "command line: --set grid.cell=0.1"
/// (the value quoted when it holds spaces or quotes). Locations with this name carry no line.
std::string command_line_source(const std::string& override_text);
/// Whether a location is on the command line (a --set value), not in a file.
bool on_command_line(const SourceLocation& where);
/// Where a TOML node or key was read: FILE:LINE:COL, or the --set it came from.
SourceLocation source_location(const toml::source_region& src, const std::string& file);

/// Validate `table` against `spec`: unknown keys, wrong types, wrong units, bad choices and
/// missing required keys are InputErrors naming file, line, column and key. `ignore` lists
/// sub-table keys that the caller reads itself (e.g. "eos", "shape").
Block read_block(const toml::table& table, const BlockSpec& spec, const std::string& file, const std::string& path,
                 const std::vector<std::string>& ignore = {});

/// Markdown reference of a block table (for docs/scene_reference.md).
std::string block_reference_markdown(const BlockSpec& spec);

}  // namespace inchm::scene
