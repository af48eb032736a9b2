#include "scene/keys.hpp"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace inchm::scene {
namespace {

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

/// One bound of a range text; anything but a plain number is a bug in a key table.
double bound_value(std::string_view part, const char* text) {
  const std::string s(trimmed(part));
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') throw std::logic_error("malformed key range \"" + std::string(text) + "\"");
  return x;
}

}  // namespace

Range::Range(const char* text) {
  const std::string_view s = trimmed(text);
  if (s.empty()) return;
  if (s.starts_with(">=")) {
    min = Bound{bound_value(s.substr(2), text), false};
  } else if (s.starts_with(">")) {
    min = Bound{bound_value(s.substr(1), text), true};
  } else if (s.starts_with("<=")) {
    max = Bound{bound_value(s.substr(2), text), false};
  } else if (s.starts_with("<")) {
    max = Bound{bound_value(s.substr(1), text), true};
  } else {
    const auto comma = s.find(',');
    const bool bracketed = (s.front() == '(' || s.front() == '[') && (s.back() == ')' || s.back() == ']');
    if (!bracketed || comma == std::string_view::npos)
      throw std::logic_error("malformed key range \"" + std::string(text) + "\"");
    min = Bound{bound_value(s.substr(1, comma - 1), text), s.front() == '('};
    max = Bound{bound_value(s.substr(comma + 1, s.size() - comma - 2), text), s.back() == ')'};
    if (!(min->value < max->value))
      throw std::logic_error("key range \"" + std::string(text) + "\" has its minimum above its maximum");
  }
}

bool Range::contains(double x) const {
  if (min && !(min->open ? x > min->value : x >= min->value)) return false;
  if (max && !(max->open ? x < max->value : x <= max->value)) return false;
  return true;
}

std::string Range::to_string() const {
  std::ostringstream os;
  os.precision(15);
  if (min && max) os << (min->open ? "(" : "[") << min->value << ", " << max->value << (max->open ? ")" : "]");
  else if (min) os << (min->open ? "> " : ">= ") << min->value;
  else if (max) os << (max->open ? "< " : "<= ") << max->value;
  return os.str();
}

}  // namespace inchm::scene
