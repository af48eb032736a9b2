#include "scene/block.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>

namespace inchm::scene {
namespace {

constexpr std::string_view kCommandLine = "command line: ";

/// A number as short as it can be written and still read back as the same double.
std::string shortest(double x) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, end);
}

std::string kind_name(const KeySpec& k) {
  switch (k.kind) {
    case KeyKind::Quantity:
      return k.dimension == units::dimensionless()
                 ? "a number"
                 : "a " + units::to_string(k.dimension) + " (number in internal units, or a string with a unit)";
    case KeyKind::Integer:
      return "an integer";
    case KeyKind::Boolean:
      return "true or false";
    case KeyKind::Choice: {
      std::string s = "one of";
      for (const auto& c : k.choices) s += " \"" + c + "\"";
      return s;
    }
    case KeyKind::Text:
      return "a string";
    case KeyKind::QuantityList:
      return "an array of " + units::to_string(k.dimension) + " values";
  }
  return "?";
}

/// A quantity is a TOML number (internal units) or a string with a unit.
double quantity_from(const toml::node& node, const KeySpec& k, const std::string& key_path,
                     const SourceLocation& where) {
  if (auto v = node.as_floating_point()) return v->get();
  if (auto v = node.as_integer()) return static_cast<double>(v->get());
  if (auto v = node.as_string()) {
    try {
      return units::parse_as(v->get(), k.dimension);
    } catch (const std::invalid_argument& e) {
      throw InputError(where, "key '" + key_path + "': " + e.what());
    }
  }
  throw InputError(where, "key '" + key_path + "' expects " + kind_name(k));
}

Value value_from(const toml::node& node, const KeySpec& k, const std::string& key_path, const SourceLocation& where) {
  auto wrong = [&]() -> InputError { return InputError(where, "key '" + key_path + "' expects " + kind_name(k)); };
  switch (k.kind) {
    case KeyKind::Quantity: {
      const double x = quantity_from(node, k, key_path, where);
      if (!std::isfinite(x)) throw InputError(where, "key '" + key_path + "' must be finite");
      return x;
    }
    case KeyKind::Integer:
      if (auto v = node.as_integer()) return static_cast<long>(v->get());
      throw wrong();
    case KeyKind::Boolean:
      if (auto v = node.as_boolean()) return v->get();
      throw wrong();
    case KeyKind::Choice:
      if (auto v = node.as_string()) {
        const std::string s = v->get();
        if (std::find(k.choices.begin(), k.choices.end(), s) != k.choices.end()) return s;
      }
      throw wrong();
    case KeyKind::Text:
      if (auto v = node.as_string()) return std::string(v->get());
      throw wrong();
    case KeyKind::QuantityList: {
      const auto* arr = node.as_array();
      if (!arr) throw wrong();
      std::vector<double> out;
      for (const auto& item : *arr) out.push_back(quantity_from(item, k, key_path, where));
      return out;
    }
  }
  throw wrong();
}

/// A value outside its key's declared range is an error naming the key, the value and the range.
void check_range(const KeySpec& k, const Value& value, const std::string& key_path, const SourceLocation& where) {
  if (k.range.empty()) return;
  const std::string range = k.range.to_string();
  const std::string expected = k.range.min && k.range.max ? "in " + range : range;
  const bool has_unit = !(k.dimension == units::dimensionless());
  auto check = [&](double x, const std::string& which) {
    if (k.range.contains(x)) return;
    std::ostringstream got;
    got.precision(15);
    got << x;
    if (has_unit) got << " [" << units::internal_unit_name(k.dimension) << "]";
    throw InputError(where, "key '" + key_path + "': " + which + "must be " + expected + ", got " + got.str());
  };
  if (const auto* x = std::get_if<double>(&value)) check(*x, "");
  else if (const auto* n = std::get_if<long>(&value)) check(static_cast<double>(*n), "");
  else if (const auto* xs = std::get_if<std::vector<double>>(&value))
    for (double x : *xs) check(x, "every element ");
  else throw std::logic_error("key '" + key_path + "' declares a range but is not a number");
}

std::string format_number(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  std::string s = os.str();
  // Keep it a TOML float so a re-read gives the same type.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

/// A given number without a unit in a dimensional key is read in internal units, which is
/// seldom what a person means by "density = 12" or "pressure = 100": a warning naming the key
/// and the unit it was read in. Zero means the same in every unit and passes in silence.
void warn_bare_number(Block& block, const toml::node& node, const KeySpec& k, const std::string& key_path,
                      const SourceLocation& where) {
  if (k.kind != KeyKind::Quantity && k.kind != KeyKind::QuantityList) return;
  if (k.dimension == units::dimensionless()) return;
  // A number, or a string holding only a number ("12"): both are read in internal units.
  auto bare = [](const toml::node& n) -> std::optional<double> {
    if (auto v = n.as_floating_point()) return v->get();
    if (auto v = n.as_integer()) return static_cast<double>(v->get());
    if (auto v = n.as_string()) {
      try {
        const auto q = units::parse_quantity(v->get());
        if (q.dimension == units::dimensionless()) return q.value;
      } catch (const std::invalid_argument&) {  // reported as an error by value_from already
      }
    }
    return std::nullopt;
  };
  const std::string unit = units::internal_unit_symbol(k.dimension);
  std::string written, meant;
  bool warn = false;
  if (const auto* arr = node.as_array()) {
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::node& item = *arr->get(i);
      const auto x = bare(item);
      if (x && *x != 0.0) warn = true;
      const std::string text = x ? shortest(*x) : std::string(item.as_string() ? item.as_string()->get() : "?");
      written += (i ? ", " : "") + (x ? text : "\"" + text + "\"");
      meant += (i ? ", " : "") + std::string("\"") + (x ? text + " " + unit : text) + "\"";
    }
    written = "[" + written + "]";
    meant = "[" + meant + "]";
  } else if (const auto x = bare(node)) {
    warn = *x != 0.0;
    written = shortest(*x);
    meant = "\"" + written + " " + unit + "\"";
  }
  if (!warn) return;
  std::string note = units::internal_unit_name(k.dimension);
  if (const auto paren = note.find(" ("); paren != std::string::npos) note.resize(paren);  // "100 GPa"
  note = note == unit ? "" : ", 1 " + unit + " = " + note;
  block.add_warning({where, "key '" + key_path + "' = " + written + " has no unit; read in internal units as " +
                                written + " " + unit + " (" + units::to_string(k.dimension) + note + "); write " +
                                meant + " to silence this"});
}

}  // namespace

std::string command_line_source(const std::string& override_text) {
  const auto eq = override_text.find('=');
  std::string shown = override_text;
  if (eq != std::string::npos) {
    const std::string value = override_text.substr(eq + 1);
    const bool plain = !value.empty() && value.find_first_of(" \t\"'[]{}$*?;&|<>()#") == std::string::npos;
    if (!plain) {
      if (value.find('"') == std::string::npos) shown = override_text.substr(0, eq + 1) + "\"" + value + "\"";
      else if (value.find('\'') == std::string::npos) shown = "'" + override_text + "'";
    }
  }
  return std::string(kCommandLine) + "--set " + shown;
}

bool on_command_line(const SourceLocation& where) { return where.file.rfind(kCommandLine, 0) == 0; }

SourceLocation source_location(const toml::source_region& src, const std::string& file) {
  const std::string path = src.path ? std::string(*src.path) : file;
  // A --set value: the command line has no lines to point at.
  if (path.rfind(kCommandLine, 0) == 0) return SourceLocation{path, 0, 0};
  return SourceLocation{path, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column)};
}

void Block::set(const std::string& key, Value v, SourceLocation where, bool given) {
  values_[key] = std::move(v);
  where_[key] = std::move(where);
  given_[key] = given;
}

const Value& Block::get(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw std::logic_error("scene block '" + path_ + "' has no key '" + key + "'");
  return it->second;
}

double Block::real(const std::string& key) const { return std::get<double>(get(key)); }
long Block::integer(const std::string& key) const { return std::get<long>(get(key)); }
bool Block::flag(const std::string& key) const { return std::get<bool>(get(key)); }
const std::string& Block::text(const std::string& key) const { return std::get<std::string>(get(key)); }
const std::vector<double>& Block::reals(const std::string& key) const {
  return std::get<std::vector<double>>(get(key));
}
bool Block::was_given(const std::string& key) const {
  auto it = given_.find(key);
  return it != given_.end() && it->second;
}
SourceLocation Block::where(const std::string& key) const {
  auto it = where_.find(key);
  if (it != where_.end() && (it->second.line > 0 || on_command_line(it->second))) return it->second;
  return location_;
}
void Block::fail(const std::string& key, const std::string& message) const {
  throw InputError(where(key), "key '" + (path_.empty() ? key : path_ + "." + key) + "': " + message);
}

std::string Block::to_toml() const {
  std::ostringstream os;
  for (const auto& k : spec_->keys) {
    auto it = values_.find(k.name);
    if (it == values_.end()) continue;
    os << k.name << " = ";
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) os << format_number(v);
          else if constexpr (std::is_same_v<T, long>) os << v;
          else if constexpr (std::is_same_v<T, bool>) os << (v ? "true" : "false");
          else if constexpr (std::is_same_v<T, std::string>) os << '"' << v << '"';
          else {
            os << "[";
            for (std::size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << format_number(v[i]);
            os << "]";
          }
        },
        it->second);
    std::string comment;
    if ((k.kind == KeyKind::Quantity || k.kind == KeyKind::QuantityList) && !(k.dimension == units::dimensionless()))
      comment = units::internal_unit_name(k.dimension);
    if (!was_given(k.name)) comment += comment.empty() ? "default" : ", default";
    if (!comment.empty()) os << "  # " << comment;
    os << "\n";
  }
  return os.str();
}

Block read_block(const toml::table& table, const BlockSpec& spec, const std::string& file, const std::string& path,
                 const std::vector<std::string>& ignore) {
  Block block(&spec, path);
  block.set_location(source_location(table.source(), file));
  auto key_path = [&](const std::string& k) { return path.empty() ? k : path + "." + k; };

  for (const auto& [key, node] : table) {
    const std::string name(key.str());
    if (std::find(ignore.begin(), ignore.end(), name) != ignore.end()) continue;
    auto it = std::find_if(spec.keys.begin(), spec.keys.end(), [&](const KeySpec& k) { return k.name == name; });
    if (it == spec.keys.end()) {
      std::string known;
      for (const auto& k : spec.keys) known += (known.empty() ? "" : ", ") + k.name;
      for (const auto& k : ignore) known += (known.empty() ? "" : ", ") + k;
      throw InputError(source_location(key.source(), file),
                       "unknown key '" + key_path(name) + "' (block [" + spec.name + "] accepts: " + known + ")");
    }
    const SourceLocation where = source_location(node.source(), file);
    Value value = value_from(node, *it, key_path(name), where);
    check_range(*it, value, key_path(name), where);
    warn_bare_number(block, node, *it, key_path(name), where);
    block.set(name, std::move(value), where, true);
  }
  for (const auto& k : spec.keys) {
    if (table.contains(k.name)) continue;
    if (k.default_value.empty())
      throw InputError(block.location(), "missing required key '" + key_path(k.name) + "': " + k.doc + " (expected " +
                                             kind_name(k) + ")");
    // Defaults are TOML literals, parsed the same way as user input.
    auto parsed = toml::parse("v = " + k.default_value);
    Value value = value_from(*parsed.get("v"), k, key_path(k.name), block.location());
    check_range(k, value, key_path(k.name), block.location());  // a default outside its range is a bug of the table
    block.set(k.name, std::move(value), block.location(), false);
  }
  return block;
}

namespace {
/// A "|" inside a Markdown table cell must be escaped.
std::string escape_pipes(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

/// The range column: "`(0, 1]`", "each `>= 0`" for a list, "–" for none.
std::string range_cell(const KeySpec& k) {
  if (k.range.empty()) return "–";
  return (k.kind == KeyKind::QuantityList ? "each `" : "`") + k.range.to_string() + "`";
}
}  // namespace

std::string block_reference_markdown(const BlockSpec& spec) {
  std::ostringstream os;
  os << "### `[" << spec.name << "]`\n\n" << spec.doc << "\n\n";
  os << "| key | type | default | unit | range | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& k : spec.keys) {
    std::string type;
    switch (k.kind) {
      case KeyKind::Quantity:
        type = "number";
        break;
      case KeyKind::Integer:
        type = "integer";
        break;
      case KeyKind::Boolean:
        type = "boolean";
        break;
      case KeyKind::Choice: {
        type = "one of:";
        for (const auto& c : k.choices) type += " `" + c + "`";
        break;
      }
      case KeyKind::Text:
        type = "string";
        break;
      case KeyKind::QuantityList:
        type = "array of numbers";
        break;
    }
    const bool has_unit =
        (k.kind == KeyKind::Quantity || k.kind == KeyKind::QuantityList) && !(k.dimension == units::dimensionless());
    os << "| `" << k.name << "` | " << type << " | "
       << (k.default_value.empty() ? "**required**" : "`" + k.default_value + "`") << " | "
       << (has_unit ? units::to_string(k.dimension) + " [" + units::internal_unit_name(k.dimension) + "]" : "–")
       << " | " << range_cell(k) << " | " << escape_pipes(k.doc) << " |\n";
  }
  os << "\n";
  return os.str();
}

}  // namespace inchm::scene
