#include "sim/contracts.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace inchm {
namespace {

/// Logical arrays that live in another's storage. The grid's half-step velocity arrays are free
/// until advance_nodes, so pressure_at_n leaves the constrained v^n there for the predictor; the
/// predictor's c* lives in the sound-speed array until the EOS writes c^{n+1}.
const std::map<std::string, std::string>& shared_storage() {
  static const std::map<std::string, std::string> table{
      {"grid.held_velocity_n", "grid.half_velocity"},
      // The predictor's sound speed c* at n+1/2 sits in the sound-speed array until the EOS.
      {"particles.sound_speed_half", "particles.sound_speed"},
  };
  return table;
}

struct Holder {
  std::string logical;  ///< what the storage holds now ("" = nothing usable)
  std::string by;       ///< the stage that put it there ("" = carried from the previous step)
};

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::string describe_holder(const Holder& h) {
  if (h.logical.empty()) return h.by.empty() ? "nothing yet this step" : "scratch of stage '" + h.by + "'";
  return "'" + h.logical + "'" + (h.by.empty() ? " (carried)" : " from stage '" + h.by + "'");
}

/// The first stage after position k that reads `logical` before any stage writes it again.
const Stage* later_reader(const StepPlan& plan, std::size_t k, const std::string& logical) {
  for (std::size_t j = k + 1; j < plan.size(); ++j) {
    if (contains(plan[j].contract.reads, logical) || contains(plan[j].contract.reads, logical + "@n")) return &plan[j];
    if (contains(plan[j].contract.writes, logical)) return nullptr;
  }
  return nullptr;
}

}  // namespace

std::string storage_of(const std::string& logical) {
  const auto& t = shared_storage();
  const auto it = t.find(logical);
  return it == t.end() ? logical : it->second;
}

void check_contracts(const StepPlan& plan, const std::vector<std::string>& carried) {
  std::map<std::string, Holder> holds;  // storage -> what it holds
  for (const auto& c : carried) holds[storage_of(c)] = {c, ""};
  auto fail = [](const Stage& s, const std::string& what) {
    throw std::logic_error("step plan: stage '" + s.name + "' " + what);
  };
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const Stage& s = plan[k];
    for (const auto& read : s.contract.reads) {
      // "X@n": the value X was carried into the step with, before any stage wrote it.
      const bool at_n = read.size() > 2 && read.compare(read.size() - 2, 2, "@n") == 0;
      const std::string r = at_n ? read.substr(0, read.size() - 2) : read;
      const auto it = holds.find(storage_of(r));
      if (at_n && it != holds.end() && it->second.logical == r && !it->second.by.empty())
        fail(s, "reads '" + r + "' at time n, but stage '" + it->second.by +
                    "' has already advanced it (the stage must run before that one)");
      const Holder h = it == holds.end() ? Holder{} : it->second;
      if (h.logical != r)
        fail(s, "reads '" + r + "', but " +
                    (storage_of(r) == r ? "it holds " : "its storage '" + storage_of(r) + "' holds ") +
                    describe_holder(h) + " (the stage is placed before what it needs, or the array is not carried)");
    }
    for (const auto& x : s.contract.scratch) {
      const auto it = holds.find(storage_of(x));
      if (it != holds.end() && !it->second.logical.empty())
        if (const Stage* reader = later_reader(plan, k, it->second.logical))
          fail(s, "borrows '" + x + "' as scratch, but it holds " + describe_holder(it->second) + ", which stage '" +
                      reader->name + "' reads later");
      holds[storage_of(x)] = {"", s.name};
    }
    for (const auto& w : s.contract.writes) holds[storage_of(w)] = {w, s.name};
  }
  for (const auto& c : carried) {
    const Holder& h = holds[storage_of(c)];
    if (h.logical != c)
      throw std::logic_error("step plan: the carried array '" + c + "' holds " + describe_holder(h) +
                             " at the end of the step (the next step needs it)");
  }
}

}  // namespace inchm
